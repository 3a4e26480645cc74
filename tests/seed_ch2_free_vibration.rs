//! Seed (Li 2015) §2.5.1: free vibration of the double-beam system, Cases 1–5, against
//! the closed form (Case 1) and the seed's Tables 2-1 … 2-5 (Cases 2–5).
//!
//! Tolerances: the closed form to 1e-6 relative on a 200-element mesh (issue 2); printed
//! table values to their printed digits, i.e. ±0.005 rad/s. Every printed value that the
//! converged FE result contradicts is listed in [`DISCREPANCIES`] with its converged value
//! and the reason, and in README.md § Verification; the test asserts both that the printed
//! value is wrong and that vbi gives the converged value (to 1e-4 relative).

mod common;
use common::seed_tables::{DISCREPANCIES, TABLES};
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
