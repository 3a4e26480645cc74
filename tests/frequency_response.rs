//! Steady-state frequency response (K − Ω²M + iΩC)U = F against the exact viscoelastic
//! double-beam solution (transfer matrix with the load's shear jump; no modal truncation).
//! Issue 4: amplitudes at the resonances of the seed's Ch. 3 viscoelastic case within 1 %.

mod common;
use common::*;
use solvers::analytical::damped::DampedDoubleBeam;
use solvers::analytical::double_beam::{Beam, DoubleBeam, End};

#[test]
fn ch3_case2_resonance_amplitudes_match_the_exact_solution() {
    // at the damped frequencies of Table 3-2 (C = 100 row) and between them
    let omegas = [
        9.90, 12.57, 22.55, 46.72, 79.59, 124.07, 5.0, 17.0, 35.0, 60.0, 100.0,
    ];
    let list = omegas
        .iter()
        .map(|w| w.to_string())
        .collect::<Vec<_>>()
        .join(", ");
    let text = example("ch3_frf_case2.toml").replace(
        "omega_range_rad_s = [1.0, 150.0, 1491]",
        &format!("omega_rad_s = [{list}]"),
    );
    let (code, err, summary) = run_text("frf", &text);
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        summary.unwrap()["analyses"]["frf"]["frequencies"],
        omegas.len()
    );
    let csv = std::fs::read_to_string(out_dir("frf").join("frf_frf.csv")).unwrap();
    let sp = End::Elastic { kz: 1e4, kr: 0.0 };
    let ss = End::SimplySupported;
    let exact = DampedDoubleBeam {
        elastic: DoubleBeam {
            length: L,
            upper: Beam {
                ei: E,
                m: M,
                start: sp,
                end: sp,
            },
            lower: Beam {
                ei: E,
                m: M,
                start: ss,
                end: ss,
            },
            k: 1e4,
        },
        c: 100.0,
        end_dashpots: [[100.0, 100.0], [0.0, 0.0]],
    };
    for (line, &w) in csv.lines().skip(1).zip(&omegas) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        assert!((v[0] - w).abs() < 1e-12);
        for (beam, col) in [(0usize, 2usize), (1, 4)] {
            let z = exact.point_receptance(-1e4, (0, 5.0), (beam, 5.0), w);
            let rel = (v[col] - z.norm()).abs() / z.norm();
            assert!(
                rel < 0.01,
                "Ω = {w}, beam {beam}: FE {} exact {} ({rel:.1e})",
                v[col],
                z.norm()
            );
        }
    }
}
