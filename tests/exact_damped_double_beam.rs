//! Seed Ch. 3: complex natural frequencies of the double beam on a viscoelastic layer from
//! the exact transfer-matrix solution, against Tables 3-2 and 3-3 (verbatim), and the
//! computation of the missing Table 3-4.
//!
//! Tolerance: printed digits (±0.005 rad/s). The seed's damped tables list the damped
//! frequencies ω_D = Re ω in ascending order and leave out some modes ("-"); a printed
//! value must match one of the computed ω_D, or be listed below with the reason.

use solvers::analytical::damped::{ComplexMode, DampedDoubleBeam};
use solvers::analytical::double_beam::{Beam, DoubleBeam, End};

/// Seed Ch. 3 cases: upper beam spring supported (K and C at its ends, Eq. 3-13), lower
/// simply supported; e₁ = f_e·e, m₁ = f_m·m with e = 4e6 N m², m = 100 kg/m, L = 10 m.
fn system(k: f64, c: f64, f_e: f64, f_m: f64) -> DampedDoubleBeam {
    let sp = End::Elastic { kz: k, kr: 0.0 };
    let ss = End::SimplySupported;
    DampedDoubleBeam {
        elastic: DoubleBeam {
            length: 10.0,
            upper: Beam {
                ei: f_e * 4e6,
                m: f_m * 100.0,
                start: sp,
                end: sp,
            },
            lower: Beam {
                ei: 4e6,
                m: 100.0,
                start: ss,
                end: ss,
            },
            k,
        },
        c,
        end_dashpots: [[c, c], [0.0, 0.0]],
    }
}

/// The complex modes followed from the six lowest undamped ones.
fn modes(db: &DampedDoubleBeam) -> Vec<ComplexMode> {
    let w = db.elastic.natural_frequencies(200.0, &[]).unwrap();
    db.complex_frequencies(&w[..6]).unwrap()
}

/// Oscillating damped frequencies ω_D, ascending.
fn damped(m: &[ComplexMode]) -> Vec<f64> {
    let mut w: Vec<f64> = m
        .iter()
        .filter(|m| !m.over_damped())
        .map(|m| m.damped_frequency())
        .collect();
    w.sort_by(f64::total_cmp);
    w
}

/// Checks printed values (NaN = "-") against the computed ω_D; `wrong` lists (printed,
/// reason) pairs the computation contradicts; returns the computed values.
fn check_row(
    label: &str,
    db: &DampedDoubleBeam,
    printed: &[f64],
    wrong: &[(f64, &str)],
) -> Vec<f64> {
    let w = damped(&modes(db));
    for &p in printed.iter().filter(|p| !p.is_nan()) {
        let hit = w.iter().any(|x| (x - p).abs() <= 0.005 + 1e-9);
        match wrong.iter().find(|x| x.0 == p) {
            Some((_, why)) => assert!(
                !hit,
                "{label}: {p} listed as wrong ({why}) but computed {w:?}"
            ),
            None => assert!(hit, "{label}: printed {p} not among computed {w:?}"),
        }
    }
    w
}

#[test]
fn table_3_2_case2_identical_beams_k_1e4() {
    let nan = f64::NAN;
    check_row(
        "C = 0",
        &system(1e4, 0.0, 1.0, 1.0),
        &[9.90, 12.60, 22.58, 46.73, 79.59, 124.08],
        &[],
    );
    check_row(
        "C = 100",
        &system(1e4, 100.0, 1.0, 1.0),
        &[9.90, 12.57, 22.55, 46.72, 79.59, 124.07],
        &[],
    );
    check_row(
        "C = 1e3",
        &system(1e4, 1e3, 1.0, 1.0),
        &[9.86, 10.18, 19.10, 45.53, 79.20, 123.35],
        &[],
    );
    let w = check_row(
        "C = 1e4",
        &system(1e4, 1e4, 1.0, 1.0),
        &[nan, nan, 19.05, nan, 78.59, nan],
        &[(
            19.05,
            "computed 19.25 (ξ = 0.100); the digest's FE gives 19.25 too",
        )],
    );
    // three modes are over-damped; 14.59 (ξ = 0.99) still oscillates but is not printed
    assert_eq!(w.len(), 3, "{w:?}");
    assert!(
        (w[0] - 14.59).abs() < 0.005
            && (w[1] - 19.25).abs() < 0.005
            && (w[2] - 78.59).abs() < 0.005,
        "{w:?}"
    );
}

#[test]
fn section_3_5_2_3_damping_ratio_of_mode_4() {
    // seed Sec. 3.5.2.3: "C = 100 (ξ = 0.0196)" is the ratio of mode 4 (46.72 rad/s)
    let m = modes(&system(1e4, 100.0, 1.0, 1.0));
    let m4 = m
        .iter()
        .find(|m| (m.damped_frequency() - 46.72).abs() < 0.005)
        .unwrap();
    assert!(
        (m4.damping_ratio() - 0.0196).abs() < 5e-5,
        "{}",
        m4.damping_ratio()
    );
}

#[test]
fn table_3_3_case3_small_upper_beam() {
    // e₁ = 0.08e (seed Ch. 3 Case 3; 0.8e does not reproduce the table, digest §10.14)
    let nan = f64::NAN;
    let spurious =
        "spurious root at ω_Q0 = √(K(m₁+m₂)/(m₁m₂)) = 24.495, where the seed's basis degenerates";
    let w = check_row(
        "C = 0",
        &system(1e4, 0.0, 0.08, 0.2),
        &[17.52, 24.49, 27.26, 41.57, 79.47, 83.82],
        &[(24.49, spurious)],
    );
    // the genuine mode 27.79 that the table misses
    assert!((w[2] - 27.79).abs() < 0.005, "{w:?}");
    check_row(
        "C = 50",
        &system(1e4, 50.0, 0.08, 0.2),
        &[17.54, 24.45, 27.20, nan, 79.46, nan],
        &[(24.45, spurious)],
    );
    check_row(
        "C = 100",
        &system(1e4, 100.0, 0.08, 0.2),
        &[17.59, 24.31, 27.02, nan, 79.43, nan],
        &[(24.31, spurious)],
    );
    check_row(
        "C = 500",
        &system(1e4, 500.0, 0.08, 0.2),
        &[18.33, nan, nan, nan, 78.50, nan],
        &[],
    );
}

#[test]
fn table_3_4_case4_computed() {
    // the seed prints only the caption of Table 3-4 (Case 4: e₁ = 0.08e, m₁ = 0.2m,
    // C = 100, K = 1…5 × 10⁴). Computed here and published in README.md; checked against
    // the digest's independent FE reconstruction (§3.6) to its printed digits.
    let fe = [
        [17.59, 27.02, 27.58, 41.30, 79.43, 83.64],
        [18.25, 36.54, 38.48, 51.43, 80.09, 89.17],
        [18.43, 44.10, 46.26, 59.78, 80.94, 94.46],
        [18.51, 50.51, 52.28, 66.96, 82.01, 99.55],
        [18.55, 56.18, 57.03, 73.30, 83.37, 104.44],
    ];
    for (i, row) in fe.iter().enumerate() {
        let k = (i + 1) as f64 * 1e4;
        let w = damped(&modes(&system(k, 100.0, 0.08, 0.2)));
        for (a, b) in w.iter().zip(row) {
            assert!((a - b).abs() <= 0.005 + 1e-9, "K = {k}: {w:?} vs {row:?}");
        }
    }
}
