//! A beam on a Winkler foundation (issue 20, point 4): a `[[layer]]` with
//! `lower = "ground"`, checked against the closed forms of the infinite beam on an
//! elastic foundation (Hetényi 1946; Frýba 1999, ch. 9).

mod common;
use common::*;

/// EI (N·m²), m (kg/m) and k (N/m²) of the beam and its foundation: β = (k/4EI)^¼ =
/// 0.7071 1/m, v_cr = (4kEI/m²)^¼ = 44.72 m/s.
const EI: f64 = 1e6;
const MASS: f64 = 1000.0;
const K: f64 = 1e6;
/// The force (N, downwards).
const P: f64 = 1e4;

/// A 400 m free–free beam of 0.25 m elements on the foundation, with `rest` appended.
fn on_foundation(rest: &str) -> String {
    format!(
        r#"[[section]]
name = "s"
EI = {EI:?}
m = {MASS:?}
[[beam]]
name = "b"
section = "s"
length = 400.0
elements = 1600
start = "free"
end = "free"
[[layer]]
name = "foundation"
upper = "b"
lower = "ground"
k = {K:?}
{rest}"#
    )
}

/// The static deflection under a point force on an infinite beam: w₀ = Pβ/(2k).
fn w0() -> f64 {
    P * (K / (4.0 * EI)).powf(0.25) / (2.0 * K)
}

#[test]
fn a_point_force_on_the_foundation_deflects_it_by_p_beta_over_2k() {
    // at mid-length, 200 m (283/β) from either end: the infinite beam's w₀ to 1e-5
    let text = on_foundation(&format!(
        "[[load]]\ntype = \"point\"\nbeam = \"b\"\nx = 200.0\nfz = {:?}\n[[analysis]]\ntype = \"static\"\nname = \"st\"",
        -P
    ));
    let w = static_uz(&text, "b");
    let mid = w.iter().find(|s| s.0 == 200.0).unwrap().1;
    assert!((-mid / w0() - 1.0).abs() < 1e-5, "{mid} against {}", -w0());
}

#[test]
fn a_moving_force_deflects_the_foundation_by_one_over_root_one_minus_alpha_squared() {
    // Frýba (1999), ch. 9, undamped steady state: the deflection under the force is
    // w₀ / √(1 − α²), α = v / v_cr. The force starts at x = 20 m with a 6 s smooth
    // start (so that it does not strike the beam); the peak at x = 300 m is the steady
    // state's. Tolerance 0.1 % (measured: 2.0e-5 at α = 0.5, 1.8e-4 at α = 0.8).
    let v_cr = (4.0 * K * EI / (MASS * MASS)).powf(0.25);
    for alpha in [0.5, 0.8] {
        let v = alpha * v_cr;
        let text = on_foundation(&format!(
            r#"[[load]]
type = "moving"
beam = "b"
fz = {:?}
speed = {v:?}
x0 = 20.0
ramp = 6.0
[[analysis]]
type = "transient"
name = "run"
dt = 1e-3
duration = {:?}
output_every = 50
points = [{{ name = "p", beam = "b", x = 300.0 }}]"#,
            -P,
            300.0 / v
        ));
        let (code, err, summary) = run_text(&format!("winkler_{alpha}"), &text);
        assert_eq!(code, 0, "{err}");
        let uz = summary.unwrap()["analyses"]["run"]["points"]["p"]["uz_min_m"]
            .as_f64()
            .unwrap();
        let exact = w0() / (1.0 - alpha * alpha).sqrt();
        let e = (-uz / exact - 1.0).abs();
        eprintln!("α = {alpha}: relative error {e:e}");
        assert!(e < 1e-3, "α = {alpha}: {uz} against {}, {e:e}", -exact);
    }
}
