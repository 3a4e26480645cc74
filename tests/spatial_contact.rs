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

/// A hunting deck on the seed geometry over [from, to] m/s, with `bogie` text appended.
fn hunting_deck(bogie: &str, extra: &str) -> String {
    format!(
        "[wheel_rail]\nwheel = \"lm\"\nrail = \"seed_rail\"\n\n[[analysis]]\ntype = \"hunting\"\nname = \"h\"\nspeeds = [60.0, 400.0, 340.0]\nduration = 0.05\n{extra}\n{bogie}"
    )
}

/// The CRH5 bogie of seed Table 6-4 as deck data, with the primary longitudinal stiffness
/// (N/m) given.
fn crh5_bogie_text(primary_kx: f64) -> String {
    let axle_load = (6.2904e4 / 4.0 + 2929.0 / 2.0 + 1950.0) * 9.81;
    format!(
        "[[bogie]]\nname = \"mine\"\nframe_mass = 2929.0\nframe_yaw_inertia = 2806.0\nhalf_wheelbase = 0.5\nwheelset_mass = 1950.0\nwheelset_yaw_inertia = 900.0\naxle_load = {axle_load:e}\nprimary = {{ kx = {primary_kx:e}, cx = 1.77e4, ky = 1.2944e6, cy = 1.77e4, d = 1.10 }}\nsecondary = {{ kx = 7e6, cx = 1e4, ky = 7e6, cy = 1e4, d = 1.10 }}\n"
    )
}

#[test]
fn a_bogie_defined_in_the_deck_runs_the_hunting_analysis() {
    // issue 19: the CRH5 bogie written out as [[bogie]] data gives the preset's critical
    // speed bit for bit; four times the primary longitudinal stiffness (the wheelsets'
    // yaw restraint 2 k_x d²) raises it, as bogie hunting theory has it (Wickens 1965;
    // Iwnicki, Handbook of Railway Vehicle Dynamics, 2006, §7.4: yaw stiffness stabilises
    // the wheelsets' kinematic mode)
    let critical = |test: &str, text: &str| {
        let (code, err, s) = run_text(test, text);
        assert_eq!(code, 0, "{err}");
        let a = &s.unwrap()["analyses"]["h"];
        (
            a["critical_speed_m_s"].as_f64().unwrap(),
            a["bogie"].clone(),
        )
    };
    let (preset, name) = critical("bogie_preset", &hunting_deck("", ""));
    assert_eq!(name, "crh5");
    let (own, name) = critical(
        "bogie_own",
        &hunting_deck(&crh5_bogie_text(1.2944e6), "bogie = \"mine\""),
    );
    assert_eq!(name, "mine");
    assert_eq!(own, preset, "the same data, the same critical speed");
    let (stiff, _) = critical(
        "bogie_stiff",
        &hunting_deck(&crh5_bogie_text(4.0 * 1.2944e6), "bogie = \"mine\""),
    );
    assert!(stiff > 1.05 * preset, "{stiff} vs {preset}");
}

#[test]
fn a_bogie_with_bad_data_or_name_is_refused_by_check() {
    let bad = crh5_bogie_text(1.2944e6).replace("frame_mass = 2929.0", "frame_mass = -1.0");
    let (code, err, _) = run_text("bogie_bad", &hunting_deck(&bad, "bogie = \"mine\""));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("frame_mass"), "{err}");
    let (code, err, _) = run_text(
        "bogie_unknown",
        &hunting_deck(&crh5_bogie_text(1.2944e6), "bogie = \"other\""),
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("[[bogie]]") && err.contains("\"other\""),
        "{err}"
    );
}
