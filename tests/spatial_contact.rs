//! Spatial wheel–rail contact (issue 7) from the example decks, through the binary:
//! Klingel's kinematic wavelength of a free wheelset within 3 %, and the hunting sweep of
//! the CRH5 bogie: the motion decays below the critical speed and does not above it.

mod common;
use common::*;

fn run_example(deck: &str) -> (serde_json::Value, std::path::PathBuf) {
    let path = format!("{}/examples/decks/{deck}.toml", env!("CARGO_MANIFEST_DIR"));
    let out = scratch(deck).join("out");
    let (code, _, err) = vbi(&["run", &path, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let s = std::fs::read_to_string(out.join("summary.json")).unwrap();
    (serde_json::from_str(&s).unwrap(), out)
}

#[test]
fn klingel_wheelset_deck_reproduces_klingels_wavelength() {
    // λ = 2π √(r₀ b / γ_e) (Klingel 1883): the simulated wavelength within 3 %
    let (s, out) = run_example("klingel_wheelset");
    let a = &s["analyses"]["klingel"];
    let (sim, kl) = (
        a["simulated_wavelength_m"].as_f64().unwrap(),
        a["klingel_wavelength_m"].as_f64().unwrap(),
    );
    assert!((sim / kl - 1.0).abs() < 0.03, "{sim} vs {kl}");
    // γ_e of the LM tread on the 1:40 canted seed rail, b from the contact points
    let (g, b, r0) = (
        a["equivalent_conicity"].as_f64().unwrap(),
        a["contact_half_spacing_m"].as_f64().unwrap(),
        a["rolling_radius_m"].as_f64().unwrap(),
    );
    assert!((kl - 2.0 * std::f64::consts::PI * (r0 * b / g).sqrt()).abs() < 1e-12);
    for f in [
        "klingel_radius_difference.png",
        "klingel_contact_angles.png",
    ] {
        assert!(out.join("plots").join(f).is_file(), "{f}");
    }
    // the contact geometry curve: antisymmetric radius difference
    let h = history(&out.join("klingel_contact_geometry.csv"));
    let dr = &h["radius_difference_m"];
    let n = dr.len();
    for i in 0..n {
        assert!((dr[i] + dr[n - 1 - i]).abs() < 1e-12, "{i}");
    }
}

#[test]
fn hunting_sweep_decays_below_the_critical_speed_only() {
    let (s, _) = run_example("crh5_hunting_sweep");
    let a = &s["analyses"]["bogie"];
    let vcr = a["critical_speed_m_s"].as_f64().unwrap();
    assert!(vcr > 60.0 && vcr < 160.0, "{vcr}");
    assert!((a["critical_speed_km_h"].as_f64().unwrap() - 3.6 * vcr).abs() < 1e-9);
    for r in a["speeds"].as_array().unwrap() {
        let (v, ratio) = (
            r["speed_m_s"].as_f64().unwrap(),
            r["amplitude_ratio"].as_f64().unwrap(),
        );
        // the nonlinear runs from 3 mm: decaying below, growing above (away from the
        // critical speed itself, where the decay is too slow to tell in 2 s)
        if v < 0.95 * vcr {
            assert!(ratio < 1.0, "{v} m/s below {vcr}: {ratio}");
        }
        if v > 1.05 * vcr {
            assert!(ratio > 1.0, "{v} m/s above {vcr}: {ratio}");
        }
        assert_eq!(r["growth_rate_1_s"].as_f64().unwrap() < 0.0, v < vcr, "{v}");
    }
}
