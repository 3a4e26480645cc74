//! The floating-slab bridge of the seed's Chapters 6 and 7 (issue 9), run from the example
//! decks exactly as the README runs them: each run's study (report.md, summary.json)
//! must hold its consistency and convergence checks, and the findings documented in
//! docs/floating_slab.md must stay as documented.

mod common;
use common::*;
use serde_json::Value;

/// Runs `examples/decks/<deck>.toml` with the binary; returns (summary, output folder).
fn run_example(deck: &str) -> (Value, std::path::PathBuf) {
    let path = format!("{}/examples/decks/{deck}.toml", env!("CARGO_MANIFEST_DIR"));
    let out = scratch(deck).join("out");
    let (code, _, err) = vbi(&["run", &path, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let s = std::fs::read_to_string(out.join("summary.json")).unwrap();
    (serde_json::from_str(&s).unwrap(), out)
}

/// Peak |q| of a point of an analysis: q = "uz_abs_max_m", "az_abs_max_m_s2", …
fn peak(s: &Value, analysis: &str, point: &str, q: &str) -> f64 {
    s["analyses"][analysis]["points"][point][q]
        .as_f64()
        .unwrap()
}

/// The checks every study of these decks must pass: the coupled model with constant
/// wheel forces reproduces the moving-load solution within 1 % (issue 9), and halving
/// Δt and the element size changes the girder's peak displacement and acceleration by
/// less than 2 %.
fn study_checks_hold(s: &Value, report: &str) {
    let st = &s["study"];
    let m = &st["moving_load_check"];
    assert_eq!(m["limit"], 0.01);
    for (p, e) in m["points"].as_object().unwrap() {
        for (q, v) in e.as_object().unwrap() {
            let d = v["difference"].as_f64().unwrap();
            assert!(d < 0.01, "moving-load check {p} {q}: {d}");
        }
    }
    assert_eq!(m["holds"], true);
    for c in st["convergence"].as_array().unwrap() {
        assert_eq!(c["limit"], 0.02);
        for q in ["uz_abs_max_m", "az_abs_max_m_s2"] {
            let d = c["points"]["girder_mid"][q]["change"].as_f64().unwrap();
            assert!(d < 0.02, "{}: {q} changes by {d}", c["analysis"]);
        }
        assert!(c["refined"]["dt_s"].as_f64().unwrap() < c["base"]["dt_s"].as_f64().unwrap());
        assert!(c["refined"]["dofs"].as_u64().unwrap() > c["base"]["dofs"].as_u64().unwrap());
    }
    for section in [
        "## Study",
        "### Findings",
        "### Mesh and time-step convergence",
        "### Moving-load consistency",
        "Consistency check passed.",
    ] {
        assert!(report.contains(section), "report lacks {section}");
    }
    assert!(!st["findings"].as_array().unwrap().is_empty());
}

#[test]
fn chapter_7_at_80_m_s_semi_active_against_passive() {
    let (s, out) = run_example("ch7_v80");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    study_checks_hold(&s, &report);
    let red = |case: &str, p: &str, q: &str| {
        s["study"]["comparisons"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["case"] == case && c["baseline"] == "passive")
            .map(|c| c["points"][p][q]["reduction"].as_f64().unwrap())
            .unwrap()
    };
    // seed 7.6 holds for the displacements and the slab: the MRN layer lowers them
    for case in ["semi_active", "semi_active_lag"] {
        for q in [
            "uz_abs_max_m",
            "vz_abs_max_m_s",
            "az_abs_max_m_s2",
            "uz_rms_m",
        ] {
            assert!(red(case, "slab_mid", q) > 0.05, "{case} slab {q}");
        }
        assert!(
            red(case, "girder_mid", "uz_abs_max_m") > 0.0,
            "{case} girder uz"
        );
    }
    // documented exception (docs/floating_slab.md): instantaneous switching of K steps
    // the layer force, and the girder's peak acceleration rises; a 20 ms current lag
    // removes most of the rise
    let (inst, lag) = (
        red("semi_active", "girder_mid", "az_abs_max_m_s2"),
        red("semi_active_lag", "girder_mid", "az_abs_max_m_s2"),
    );
    assert!(inst < -0.5 && lag > inst + 0.5, "{inst} {lag}");
    // the semi-active layer spends most of the crossing at K_max: its displacements are
    // those of the layer held stiff, within 1 %
    for p in ["slab_mid", "girder_mid"] {
        let r = peak(&s, "semi_active_lag", p, "uz_abs_max_m")
            / peak(&s, "passive_stiff", p, "uz_abs_max_m");
        assert!((r - 1.0).abs() < 0.01, "{p}: {r}");
    }
    // K, C and I stay within the MRN limits at every step, and their plots exist
    let c = &s["analyses"]["semi_active"]["control"];
    assert!(c["layer_k_min_N_m2"].as_f64().unwrap() >= 5e6);
    assert!(c["layer_k_max_N_m2"].as_f64().unwrap() <= 2e7);
    assert!(c["layer_c_min_N_s_m2"].as_f64().unwrap() >= 2e4);
    assert!(c["layer_c_max_N_s_m2"].as_f64().unwrap() <= 8e4);
    for f in [
        "semi_active_layer_k.png",
        "semi_active_layer_c.png",
        "semi_active_current.png",
        "compare_girder_mid_uz_m.png",
        "compare_slab_mid_az_m_s2.png",
    ] {
        assert!(out.join("plots").join(f).is_file(), "{f}");
    }
    // the trains crossing in ParaView: vehicles are part of every frame of the series
    let pvd = std::fs::read_to_string(out.join("semi_active.pvd")).unwrap();
    assert!(pvd.matches("part=\"1\"").count() > 10, "{pvd}");
    // not at resonance: 80 m/s lies 19 % above the first resonance speed of mode 1
    let r = &s["study"]["resonance"]["analyses"][0];
    assert_eq!(r["resonance"], false);
    assert!((r["ratio"].as_f64().unwrap() - 1.19).abs() < 0.01, "{r}");
}

#[test]
fn chapter_7_at_100_m_s_semi_active_with_current_lag_lowers_every_response() {
    let (s, out) = run_example("ch7_v100");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    study_checks_hold(&s, &report);
    let lag = s["study"]["comparisons"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["case"] == "semi_active_lag" && c["baseline"] == "passive")
        .unwrap();
    assert_eq!(lag["holds"], true, "{lag}");
    assert!(report.contains("\"semi_active_lag\" down against \"passive\" everywhere (seed 7.6, with a 20 ms current lag): holds."));
}

#[test]
fn chapter_6_layer_trends_as_documented() {
    let (s, out) = run_example("ch6_layer_study");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    study_checks_hold(&s, &report);
    let trends = s["study"]["trends"].as_array().unwrap();
    let found = |t: usize| -> Vec<(String, String, bool)> {
        trends[t]["expectations"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| {
                (
                    x["point"].as_str().unwrap().to_string(),
                    x["quantity"].as_str().unwrap().to_string(),
                    x["holds"].as_bool().unwrap(),
                )
            })
            .collect()
    };
    // seed 6.6.1 (stiffer layer): the slab's peaks fall and the girder's velocity and
    // acceleration rise; the girder's peak displacement is not monotonic (lowest at
    // K = 2e6): the documented exception
    for (p, q, holds) in found(0) {
        let exception = p == "girder_mid" && q == "uz_abs_max_m";
        assert_eq!(holds, !exception, "K trend {p} {q}");
    }
    // seed 6.6.2 (more damping): every peak falls except the girder's acceleration,
    // which is flat between C = 2e4 and 3.5e4 (+1 %): the documented exception
    for (p, q, holds) in found(1) {
        let exception = p == "girder_mid" && q == "az_abs_max_m_s2";
        assert_eq!(holds, !exception, "C trend {p} {q}");
    }
}
