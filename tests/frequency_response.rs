//! Steady-state frequency response (K − Ω²M + iΩC)U = F against the exact viscoelastic
//! double-beam solution (transfer matrix with the load's shear jump; no modal truncation).
//! Issue 4: amplitudes at the resonances of the seed's Ch. 3 viscoelastic case within 1 %.

mod common;
use common::*;

/// FE midspan amplitudes of both beams (CSV columns 2 and 4) within 1 % of the exact
/// receptance of −10 kN at midspan of the upper beam, at every Ω of the file.
fn compare_midspans(
    csv: &str,
    omegas: &[f64],
    exact: &solvers::analytical::damped::DampedDoubleBeam,
) {
    for (line, &w) in csv.lines().skip(1).zip(omegas) {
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
    let exact = ch3_case2_exact(100.0);
    compare_midspans(&csv, &omegas, &exact);
}

/// (Ω, upper amplitude, lower amplitude) rows of a frequency-response CSV.
fn curve(path: &std::path::Path) -> Vec<(f64, f64, f64)> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            (v[0], v[2], v[4])
        })
        .collect()
}

#[test]
fn seed_fig_2_7_resonance_peaks_where_only_the_upper_beam_peaks() {
    // seed §2.5.2.1: the upper beam alone peaks at 62.22 rad/s (case 1) and at 80.75 and
    // 130.86 rad/s (case 2); the exact roots are 62.2185, 80.7756 (the seed's 80.75 is
    // perturbed near ω_Q0, see Table 2-3) and 130.8637. On the decks' 0.125 rad/s grid the
    // FE curve has a local maximum of the upper midspan amplitude within one grid step of
    // each, where it exceeds the lower beam's by more than 3×.
    for (deck, peaks) in [
        ("ch2_frf_fig2_7a", vec![62.2185]),
        ("ch2_frf_fig2_7b", vec![80.7756, 130.8637]),
    ] {
        let (code, err, _) = run_text(deck, &example(&format!("{deck}.toml")));
        assert_eq!(code, 0, "{err}");
        let c = curve(&out_dir(deck).join("frf_frf.csv"));
        for w in peaks {
            let i = c.iter().position(|r| r.0 >= w).unwrap();
            let j = (i - 2..=i + 1)
                .max_by(|&a, &b| c[a].1.total_cmp(&c[b].1))
                .unwrap();
            assert!(
                c[j].1 > c[j - 1].1 && c[j].1 > c[j + 1].1,
                "{deck}: no local maximum near {w}"
            );
            assert!(
                (c[j].0 - w).abs() <= 0.125,
                "{deck}: peak at {} vs exact {w}",
                c[j].0
            );
            assert!(
                c[j].1 > 3.0 * c[j].2,
                "{deck} at {}: upper {} lower {}",
                c[j].0,
                c[j].1,
                c[j].2
            );
        }
    }
}

#[test]
fn ch3_case3_resonance_amplitudes_match_the_exact_solution() {
    // the smaller upper beam of Ch. 3 (e₁ = 0.08e, m₁ = 0.2m), K = 1e4, C = 100: at its
    // damped frequencies (17.59, 27.02, 27.58, 41.30, 79.43 rad/s, Table 3-3/3-4 row) the FE
    // amplitudes of both midspans within 1 % of the exact receptance
    let omegas = [17.59, 27.02, 27.58, 41.30, 79.43];
    let list = omegas
        .iter()
        .map(|w| w.to_string())
        .collect::<Vec<_>>()
        .join(", ");
    let text = example("ch3_frf_case2.toml")
        .replace("omega_range_rad_s = [1.0, 150.0, 1491]", &format!("omega_rad_s = [{list}]"))
        .replacen("[[beam]]\nname = \"upper\"\nsection = \"s\"", "[[section]]\nname = \"small\"\nEI = 3.2e5\nm = 20\n\n[[beam]]\nname = \"upper\"\nsection = \"small\"", 1);
    assert!(text.contains("section = \"small\""), "deck edit");
    let (code, err, _) = run_text("frf3", &text);
    assert_eq!(code, 0, "{err}");
    let csv = std::fs::read_to_string(out_dir("frf3").join("frf_frf.csv")).unwrap();
    let mut exact = ch3_case2_exact(100.0);
    exact.elastic.upper.ei = 3.2e5;
    exact.elastic.upper.m = 20.0;
    compare_midspans(&csv, &omegas, &exact);
}
