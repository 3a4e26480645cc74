//! The exact double-beam solution (issue 3): the seed's Tables 2-1 … 2-5 from the
//! semi-analytical method, FE convergence to it for Cases 2–5, and `vbi verify`.

mod common;
use common::seed_tables::{DISCREPANCIES, TABLES};
use common::*;
use vbi::deck;
use vbi::verify::exact_model;

/// Exact ω of every analysis of a Case deck (first six modes).
fn exact_case(case: usize) -> Vec<Vec<f64>> {
    let text = example(&format!("ch2_case{case}.toml"));
    let d = deck::parse(&text, "case.toml").unwrap();
    d.analysis
        .iter()
        .map(|a| {
            let db = exact_model(&d, a).unwrap();
            let w = db.natural_frequencies(300.0, &[]).unwrap();
            assert!(w.len() >= 6, "{w:?}");
            w[..6].to_vec()
        })
        .collect()
}

#[test]
fn tables_2_1_to_2_5_from_the_exact_solution() {
    // printed digits ±0.005 rad/s; listed discrepancies: the converged FE value of the list
    // agrees with the exact root to 2e-6 relative (200-element FE error is below 1e-6)
    for case in 1..=5 {
        for (ki, w) in exact_case(case).iter().enumerate() {
            for n in 0..6 {
                let printed = TABLES[case - 1][ki][n];
                match DISCREPANCIES
                    .iter()
                    .find(|d| d.0 == case && d.1 == ki + 1 && d.2 == n + 1)
                {
                    Some(d) => assert!(
                        (w[n] - d.4).abs() < 2e-6 * d.4,
                        "case {case} K{} n{}: exact {} vs listed {}",
                        ki + 1,
                        n + 1,
                        w[n],
                        d.4
                    ),
                    None => assert!(
                        (w[n] - printed).abs() <= 0.005 + 1e-9,
                        "Table 2-{case} K{} n{}: exact {} vs printed {printed}",
                        ki + 1,
                        n + 1,
                        w[n]
                    ),
                }
            }
        }
    }
}

#[test]
fn fe_converges_to_the_exact_frequencies_at_fourth_order_for_cases_2_to_5() {
    // below 1e-6 relative on 200 elements; observed order over 10 → 20 → 40 elements in
    // [3.5, 4.5] for every mode whose 40-element error is above 1e-9 (round-off floor)
    for case in 2..=5 {
        let exact = exact_case(case);
        let fine = modal_omegas(&with_elements(
            &example(&format!("ch2_case{case}.toml")),
            200,
        ));
        for (ki, (_, w)) in fine.iter().enumerate() {
            for n in 0..6 {
                let rel = (w[n] - exact[ki][n]).abs() / exact[ki][n];
                assert!(
                    rel < 1e-6,
                    "case {case} K{} n{}: FE {} exact {} rel {rel:.1e}",
                    ki + 1,
                    n + 1,
                    w[n],
                    exact[ki][n]
                );
            }
        }
        let errs: Vec<Vec<f64>> = [10, 20, 40]
            .iter()
            .map(|&ne| {
                let w = &modal_omegas(&with_elements(
                    &example(&format!("ch2_case{case}.toml")),
                    ne,
                ))[0]
                    .1;
                (0..6).map(|n| (w[n] - exact[0][n]) / exact[0][n]).collect()
            })
            .collect();
        for n in 0..6 {
            if errs[2][n].abs() < 1e-9 {
                continue;
            }
            for p in errs.windows(2) {
                let order = (p[0][n] / p[1][n]).log2();
                assert!(
                    (3.5..=4.5).contains(&order),
                    "case {case} mode {}: order {order:.2} ({:?})",
                    n + 1,
                    errs
                );
            }
        }
    }
}

#[test]
fn verify_command_compares_and_writes_full_precision_json() {
    let dir = scratch("verify");
    let deck = format!(
        "{}/examples/decks/ch2_case3.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let (code, stdout, err) = vbi(&["verify", &deck, "--out", dir.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        stdout.contains("exact omega [rad/s]") && stdout.contains("pass"),
        "{stdout}"
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("verify.json")).unwrap()).unwrap();
    assert_eq!(s["passed"], true);
    let m = &s["analyses"]["K4e5"]["modes"];
    // the nearly coincident pair ω₄ ≈ ω₅ of Case 3 at K = 4e5 (seed §2.5.1)
    let w4 = m[3]["exact_omega_rad_s"].as_f64().unwrap();
    let w5 = m[4]["exact_omega_rad_s"].as_f64().unwrap();
    assert!(
        (w4 - 178.09).abs() < 0.005 && (w5 - 178.97).abs() < 0.005,
        "{w4} {w5}"
    );
    assert_eq!(s["analyses"]["K4e5"]["exact_count_below_cut"], 6);
}

#[test]
fn verify_fails_when_the_error_exceeds_the_deck_tolerance() {
    // 100 elements give errors of about 1e-8: a stated tolerance of 1e-12 must fail (exit 5)
    let text = example("ch2_case1.toml") + "\n[verify]\ntolerance = 1e-12\n";
    let dir = scratch("verify-tol");
    let deck = dir.join("tight.toml");
    std::fs::write(&deck, text).unwrap();
    let (code, _, err) = vbi(&[
        "verify",
        deck.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 5, "{err}");
    assert!(err.contains("beyond the tolerance"), "{err}");
}

#[test]
fn decks_outside_the_exact_solution_are_rejected_clearly() {
    let base = example("ch2_case1.toml");
    let spans = base.replace(
        "length = 10.0           # m\nelements = 100          # per span",
        "spans = [5.0, 5.0]\nelements = 50",
    );
    let spans = spans
        .replacen("length = 10.0", "spans = [5.0, 5.0]", 1)
        .replacen("elements = 100\n", "elements = 50\n", 1);
    let viscous = base.replace(
        "k = 1e5                 #",
        "c = 100.0\nk = 1e5                 #",
    );
    let zero_k = base.replace(
        "layers = { layer = { k = 1e5 } }",
        "layers = { layer = { k = 0.0 } }",
    );
    for (name, text, expect) in [
        ("spans", spans, "several spans"),
        ("viscous", viscous, "elastic layers (c = 0) only"),
        ("zero-k", zero_k, "K must be positive"),
    ] {
        let dir = scratch(&format!("verify-{name}"));
        let deck = dir.join("d.toml");
        std::fs::write(&deck, &text).unwrap();
        let (code, _, err) = vbi(&[
            "verify",
            deck.to_str().unwrap(),
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{name}: {err}");
        assert!(
            err.contains(expect) && !err.contains("panicked"),
            "{name}: {err}"
        );
    }
}
