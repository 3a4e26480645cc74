//! Seed (Li 2015) §2.5.1: free vibration of the double-beam system, Cases 1–5, against
//! the closed form (Case 1) and the seed's Tables 2-1 … 2-5 (Cases 2–5).
//!
//! Tolerances: the closed form to 1e-6 relative on a 200-element mesh (issue 2); printed
//! table values to their printed digits, i.e. ±0.005 rad/s. Every printed value that the
//! converged FE result contradicts is listed in [`DISCREPANCIES`] with its converged value
//! and the reason, and in README.md § Verification; the test asserts both that the printed
//! value is wrong and that vbi gives the converged value (to 1e-4 relative).

mod common;
use common::*;

/// Case 1 closed form (digest §2.6, Oniszczuk 2000): SS–SS identical beams,
/// ω_I = λ_n² √(e/m), ω_II = √(λ_n⁴ e/m + 2K/m), λ_n = nπ/L; all ω sorted.
fn case1_exact(k: f64, count: usize) -> Vec<f64> {
    let mut w: Vec<f64> = (1..=count)
        .flat_map(|n| {
            let l4 = (n as f64 * std::f64::consts::PI / L).powi(4);
            [(l4 * E / M).sqrt(), (l4 * E / M + 2.0 * k / M).sqrt()]
        })
        .collect();
    w.sort_by(f64::total_cmp);
    w.truncate(count);
    w
}

#[test]
fn case1_matches_the_closed_form_to_1e_6_on_a_fine_mesh() {
    let omegas = modal_omegas(&with_elements(&example("ch2_case1.toml"), 200));
    assert_eq!(omegas.len(), 5);
    for (i, (name, w)) in omegas.iter().enumerate() {
        let exact = case1_exact((i + 1) as f64 * 1e5, 6);
        for (n, (fe, ex)) in w.iter().zip(&exact).enumerate() {
            let rel = (fe - ex).abs() / ex;
            assert!(
                rel < 1e-6,
                "{name} mode {}: FE {fe} exact {ex} rel {rel:.1e}",
                n + 1
            );
        }
    }
}

#[test]
fn case1_frequencies_converge_at_fourth_order() {
    // consistent-mass cubic Hermite beams: eigenvalue error O(h⁴) (Strang and Fix 1973,
    // Thm 6.1: error h^{2(k+1-m)} with k = 3, m = 2). Observed order log2(e_h / e_{h/2})
    // over 10 → 20 → 40 elements must lie in [3.7, 4.3] for every one of ω₁…ω₆.
    let base = example("ch2_case1.toml");
    let exact = case1_exact(1e5, 6);
    let errs: Vec<Vec<f64>> = [10, 20, 40]
        .iter()
        .map(|&n| {
            let w = &modal_omegas(&with_elements(&base, n))[0].1;
            w.iter().zip(&exact).map(|(a, b)| (a - b) / b).collect()
        })
        .collect();
    for mode in 0..6 {
        assert!(
            errs.iter().all(|e| e[mode] > 0.0),
            "consistent mass converges from above"
        );
        for pair in errs.windows(2) {
            let order = (pair[0][mode] / pair[1][mode]).log2();
            assert!(
                (3.7..=4.3).contains(&order),
                "mode {}: order {order:.3} ({:?})",
                mode + 1,
                errs
            );
        }
    }
}

/// Printed values the converged FE solution contradicts: (case, K/1e5, mode n, printed,
/// converged ω from 200 elements per beam, reason).
pub const DISCREPANCIES: &[(usize, usize, usize, f64, f64, &str)] = &[
    (
        1,
        3,
        2,
        78.94,
        78.95684,
        "typo: closed form 4π²/L²·√(e/m) = 78.9568; Oniszczuk's 79 agrees",
    ),
    (
        1,
        3,
        3,
        79.96,
        79.93520,
        "typo: closed form √(λ₁⁴e/m + 2K/m) = 79.9352; digits swapped with n = 2",
    ),
    (
        2,
        3,
        5,
        100.77,
        100.77760,
        "last digit (truncated, or the secant tolerance ξ)",
    ),
    (
        2,
        5,
        1,
        18.97,
        18.97507,
        "last digit (truncated, or the secant tolerance ξ)",
    ),
    (
        2,
        5,
        3,
        104.99,
        100.00132,
        "mode at ω_Q0 = √(K(m1+m2)/(m1m2)) = 100.00 missed; printed n = 3..6 are modes 4..7",
    ),
    (
        2,
        5,
        4,
        117.23,
        104.98879,
        "shifted by the missed mode at ω_Q0 (printed n = 3)",
    ),
    (
        2,
        5,
        5,
        158.18,
        117.22690,
        "shifted by the missed mode at ω_Q0 (printed n = 4)",
    ),
    (
        2,
        5,
        6,
        191.80,
        158.18192,
        "shifted by the missed mode at ω_Q0 (printed n = 5)",
    ),
    (
        3,
        1,
        3,
        80.75,
        80.77557,
        "near ω_Q0 = 77.46, where the exponential basis degenerates",
    ),
    (
        3,
        3,
        3,
        137.32,
        137.32606,
        "last digit (truncated, or the secant tolerance ξ)",
    ),
    (
        3,
        5,
        5,
        197.21,
        197.21791,
        "last digit (truncated, or the secant tolerance ξ)",
    ),
    (
        4,
        1,
        3,
        45.45,
        45.27085,
        "near ω_Q0 = 44.72, where the exponential basis degenerates",
    ),
    (
        4,
        2,
        3,
        63.68,
        63.63528,
        "near ω_Q0 = 63.25, where the exponential basis degenerates",
    ),
    (
        4,
        3,
        3,
        77.79,
        77.77821,
        "near ω_Q0 = 77.46, where the exponential basis degenerates",
    ),
    (
        4,
        3,
        4,
        89.11,
        89.11832,
        "last digit (truncated, or the secant tolerance ξ)",
    ),
    (
        5,
        1,
        3,
        77.85,
        77.73492,
        "near ω_Q0 = 77.46, where the exponential basis degenerates",
    ),
    (
        5,
        5,
        4,
        173.20,
        172.59898,
        "spurious root at ω_Q0 = √(0.06K) = 173.205; the true mode 4 is 172.60",
    ),
];

/// Seed Tables 2-1 … 2-5 (ω in rad/s, rows K = 1…5 × 10⁵ N/m², columns n = 1…6), verbatim
/// (Table 2-1: the "Present" columns).
const TABLES: [[[f64; 6]; 5]; 5] = [
    [
        [19.74, 48.88, 78.96, 90.74, 177.65, 183.20],
        [19.74, 66.25, 78.96, 101.16, 177.65, 188.58],
        [19.74, 78.94, 79.96, 110.61, 177.65, 193.81],
        [19.74, 78.96, 91.59, 119.31, 177.65, 198.90],
        [19.74, 78.96, 101.93, 127.41, 177.65, 203.86],
    ],
    [
        [17.03, 38.09, 46.85, 62.22, 85.51, 130.65],
        [18.11, 50.65, 64.63, 75.75, 92.80, 137.87],
        [18.56, 57.93, 78.44, 86.90, 100.77, 144.89],
        [18.82, 62.44, 90.02, 96.46, 109.04, 151.67],
        [18.97, 65.41, 104.99, 117.23, 158.18, 191.80],
    ],
    [
        [21.73, 75.18, 80.75, 96.60, 130.86, 180.87],
        [22.62, 80.70, 112.89, 129.53, 159.37, 186.58],
        [23.02, 82.99, 137.32, 156.03, 173.88, 200.61],
        [23.26, 84.58, 157.80, 178.09, 178.97, 220.37],
        [23.41, 85.81, 175.28, 182.17, 197.21, 239.86],
    ],
    [
        [7.03, 44.07, 45.45, 62.79, 123.39, 131.25],
        [7.03, 44.07, 63.68, 77.08, 123.39, 138.66],
        [7.03, 44.07, 77.79, 89.11, 123.39, 145.69],
        [7.03, 44.07, 89.72, 99.71, 123.39, 152.40],
        [7.03, 44.07, 100.25, 109.28, 123.39, 158.83],
    ],
    [
        [42.31, 69.30, 77.85, 114.64, 127.86, 243.89],
        [43.76, 94.38, 107.44, 134.43, 135.64, 246.05],
        [44.34, 108.35, 130.17, 144.84, 154.03, 248.31],
        [44.68, 115.34, 148.87, 158.34, 170.65, 250.74],
        [44.92, 119.06, 164.73, 173.20, 186.02, 253.41],
    ],
];

fn check_case(case: usize) {
    let omegas = modal_omegas(&with_elements(
        &example(&format!("ch2_case{case}.toml")),
        200,
    ));
    let mut listed = 0;
    for (ki, (name, w)) in omegas.iter().enumerate() {
        for n in 0..6 {
            let printed = TABLES[case - 1][ki][n];
            let fe = w[n];
            match DISCREPANCIES
                .iter()
                .find(|d| d.0 == case && d.1 == ki + 1 && d.2 == n + 1)
            {
                Some(&(_, _, _, p, converged, why)) => {
                    listed += 1;
                    assert_eq!(p, printed, "discrepancy list quotes the table");
                    assert!(
                        (fe - converged).abs() < 1e-4 * converged,
                        "{name} n={}: FE {fe} vs listed {converged}",
                        n + 1
                    );
                    assert!(
                        (fe - printed).abs() > 0.005,
                        "{name} n={}: listed as wrong ({why}) but FE {fe} agrees with {printed}",
                        n + 1
                    );
                }
                None => assert!(
                    (fe - printed).abs() <= 0.005 + 1e-9,
                    "Table 2-{case} {name} n={}: FE {fe:.5} vs printed {printed}",
                    n + 1
                ),
            }
        }
    }
    assert_eq!(listed, DISCREPANCIES.iter().filter(|d| d.0 == case).count());
}

#[test]
fn table_2_1_case1() {
    check_case(1);
}

#[test]
fn table_2_2_case2_spring_supported_upper_beam() {
    check_case(2);
}

#[test]
fn table_2_3_case3_floating_slab() {
    check_case(3);
}

#[test]
fn table_2_4_case4_cantilevers() {
    check_case(4);
}

#[test]
fn table_2_5_case5_beam_absorber() {
    check_case(5);
}
