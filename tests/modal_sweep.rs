//! Speed sweeps by the modal path (`integrator = "modal"`, issue 24): the modes computed
//! once for every speed, each speed stepped in modal coordinates with the static
//! correction. Against Frýba's series for a moving force (convergence in the number of
//! modes), against direct integration on the HSLM sweep of hslm_32m.toml, and sharded.

mod common;
use common::*;

/// The first analysis (A1) of hslm_32m.toml over 150–420 km/h in 30 km/h steps (no line
/// speed: not the EN check's range), with `keys` added to it.
fn hslm_a1(keys: &str) -> String {
    let text = example("hslm_32m.toml");
    let (model, rest) = text.split_once("[[analysis]]").unwrap();
    let a1 = rest.split("[[analysis]]").next().unwrap();
    let a1 = a1
        .replace("speeds_kmh = [150, 420, 5]", "speeds_kmh = [150, 420, 30]")
        .replace("line_speed_kmh = 350.0", "")
        .replace(
            "type = \"transient\"\n",
            &format!("type = \"transient\"\n{keys}"),
        );
    format!("{model}[[analysis]]{a1}").replace("[output]\nplots = true", "")
}

/// Every column of two envelope CSVs of the same speeds: the largest relative difference.
fn envelope_misfit(a: &std::path::Path, b: &std::path::Path) -> Vec<(String, f64)> {
    let (ha, hb) = (history(a), history(b));
    let mut out: Vec<(String, f64)> = ha
        .iter()
        .filter(|(c, _)| !c.starts_with("speed"))
        .map(|(c, x)| {
            let worst = x
                .iter()
                .zip(&hb[c])
                .map(|(p, q)| (p - q).abs() / p.abs())
                .fold(0.0, f64::max);
            (c.clone(), worst)
        })
        .collect();
    out.sort_by(|x, y| x.0.cmp(&y.0));
    out
}

#[test]
fn the_hslm_sweep_by_modes_agrees_with_direct_integration_within_half_a_percent() {
    // Direct integration at Δt = 1e-4 s (Newmark's own error there is below 0.1 %; at
    // the deck's 5e-4 s it is 1.1 % on the filtered acceleration, against this same
    // reference). The modal path at the deck's Δt = 5e-4 s, its modes by default: up to
    // 6 × the EN cut-off max(30 Hz, 1.5 f1, f3) = 46.8 Hz.
    let direct = hslm_a1("").replace("dt = 5e-4 ", "dt = 1e-4 ");
    let (_, out_d) = run("hslm_direct_1e-4", &direct);
    let (s, out_m) = run("hslm_modal", &hslm_a1("integrator = \"modal\"\n"));
    let misfit = envelope_misfit(
        &out_d.join("A1_envelope.csv"),
        &out_m.join("A1_envelope.csv"),
    );
    assert_eq!(misfit.len(), 4, "{misfit:?}");
    for (column, worst) in &misfit {
        assert!(*worst < 5e-3, "{column}: {worst:e} (all: {misfit:?})");
    }
    // the summary names the modes and the change when more are added
    let m = &s["analyses"]["A1"]["modal"];
    assert_eq!(m["modes"], 7, "{m}");
    assert_eq!(m["freq_hz"].as_array().unwrap().len(), 7);
    let top = m["freq_hz"][6].as_f64().unwrap();
    assert!(top <= m["modes_up_to_hz"].as_f64().unwrap(), "{m}");
    assert!((m["acceleration_cutoff_hz"].as_f64().unwrap() - 46.8179).abs() < 1e-3);
    let estimate = m["error_estimate"].as_f64().unwrap();
    assert!(estimate > 0.0 && estimate < 5e-3, "{m}");
}

#[test]
fn a_moving_force_by_modes_converges_to_frybas_series_in_the_number_of_modes() {
    // moving_force_fryba.toml's beam (refined to 200 elements, so that the FE modes and
    // static deflections are the continuous beam's to far below 1e-6) under −10 kN at
    // 180 km/h (α = 0.80), one speed of a sweep lasting the crossing and one step; the peak |uz|
    // at midspan against the series' largest |w| at the same instants t = i Δt.
    let v: f64 = 180.0 / 3.6;
    let dt: f64 = 1e-4;
    let steps = (10.0 / v / dt).round() as usize;
    let exact = (0..=steps)
        .map(|i| fryba_series(v, i as f64 * dt).abs())
        .fold(0.0, f64::max);
    let base = example("moving_force_fryba.toml")
        .split("[[analysis]]")
        .next()
        .unwrap()
        .replace("elements = 40", "elements = 200")
        .to_string();
    let mut errors = Vec::new();
    for modes in [1, 3, 5, 8, 16, 40] {
        let deck = format!(
            "{base}[[analysis]]\nname = \"sweep\"\ntype = \"transient\"\nintegrator = \"modal\"\nmodes = {modes}\ndt = {dt}\nduration = {dt}\nspeeds_kmh = [180, 180, 1]\npoints = [{{ name = \"mid\", beam = \"beam\", x = 5.0 }}]\n"
        );
        let (s, _) = run(&format!("fryba_modal_{modes}"), &deck);
        let got = s["analyses"]["sweep"]["points"]["mid"]["uz_abs_max_m"]
            .as_f64()
            .unwrap_or_else(|| panic!("{s}"));
        errors.push((modes, (got - exact).abs() / exact));
    }
    // measured: 1 mode 7.2e-5 (the static correction carries the rest), 3: 2.6e-5,
    // 5: 5.0e-6, 8: 1.2e-6, 16: 2.1e-7, 40: 2.1e-7 (the floor of the mesh and of the
    // loads taken linear over a step; the even modes are zero at midspan)
    assert!(errors[0].1 < 1e-4, "{errors:?}");
    assert!(errors[2].1 < errors[0].1 / 10.0, "{errors:?}");
    assert!(errors[4].1 < 1e-6 && errors[5].1 < 1e-6, "{errors:?}");
}

#[test]
fn a_sharded_modal_sweep_merges_to_the_unsharded_one() {
    let text = hslm_a1("integrator = \"modal\"\n");
    let dir = scratch("modal_shards");
    let deck = dir.join("deck.toml");
    std::fs::write(&deck, &text).unwrap();
    let deck = deck.to_str().unwrap();
    let folder = |name: &str| dir.join(name).to_str().unwrap().to_string();
    for (out, shard) in [("all", None), ("s1", Some("1/2")), ("s2", Some("2/2"))] {
        let out = folder(out);
        let mut args = vec!["run", deck, "--out", &out, "-q"];
        if let Some(s) = shard {
            args.extend(["--shard", s]);
        }
        let (code, _, err) = vbi(&args);
        assert_eq!(code, 0, "{err}");
    }
    let (code, _, err) = vbi(&[
        "merge",
        deck,
        "--out",
        &folder("merged"),
        &folder("s1"),
        &folder("s2"),
    ]);
    assert_eq!(code, 0, "{err}");
    let read = |d: &str| std::fs::read(dir.join(d).join("A1_envelope.csv")).unwrap();
    assert_eq!(read("all"), read("merged"));
    let summary = |d: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(dir.join(d).join("summary.json")).unwrap())
            .unwrap()
    };
    assert_eq!(
        summary("all")["analyses"]["A1"]["modal"],
        summary("merged")["analyses"]["A1"]["modal"]
    );
}
