//! Speed sweeps and the HSLM load model (issue 10, first part).

mod common;
use common::*;

/// A 15 m simply supported beam (f₁ = 5 Hz: EI = 5.1303e9 N·m², m̄ = 1e4 kg/m, 30
/// elements, ζ ≈ 1 % by Rayleigh damping) under 20 equal moving forces 15 m apart, swept
/// over [from, to, step] km/h.
fn regular_train(from: f64, to: f64, step: f64) -> String {
    let axles: Vec<String> = (0..20).map(|i| format!("{}", 15.0 * i as f64)).collect();
    format!(
        r#"
[[section]]
name = "s"
EI = 5.1303e9
m = 1e4
[[beam]]
name = "b"
section = "s"
length = 15.0
elements = 30
start = "simply_supported"
end = "simply_supported"
[[load]]
type = "moving"
beam = "b"
fz = -1e5
speed = 50.0
axles = [{}]
[[analysis]]
type = "transient"
name = "sweep"
dt = 2e-3
duration = 0.5
output_every = 50
speeds_kmh = [{from}, {to}, {step}]
rayleigh = {{ f1_hz = 5.0, zeta1 = 0.01, f2_hz = 15.0, zeta2 = 0.01 }}
points = [{{ name = "mid", beam = "b", x = 7.5 }}]
"#,
        axles.join(", ")
    )
}

#[test]
fn resonance_speeds_of_a_regular_train_are_n0_d_over_i() {
    // resonance of a simply supported beam under forces at regular spacing d: the
    // passage frequency v/d equals n₀/i, v_i = n₀ d / i (Frýba 1999 §9; EN 1991-2
    // 6.4.4): here n₀ = 5.000 Hz (FE, 30 elements: < 1e-5 off), d = 15 m, so 270, 135 and
    // 90 km/h. The sweep's peak midspan deflection must sit within 1 % of each (issue 10).
    let n0 = std::f64::consts::PI / (2.0 * 15.0f64.powi(2)) * (5.1303e9f64 / 1e4).sqrt();
    for (i, from, to, step) in [
        (1.0, 255.0, 285.0, 0.5),
        (2.0, 128.0, 142.0, 0.25),
        (3.0, 85.0, 95.0, 0.2),
    ] {
        let (s, out) = run(&format!("resonance_{i}"), &regular_train(from, to, step));
        let v_res = n0 * 15.0 / i * 3.6;
        let a = &s["analyses"]["sweep"];
        assert_eq!(a["type"], "speed_sweep");
        let v_peak = a["points"]["mid"]["speed_at_uz_max_kmh"].as_f64().unwrap();
        assert!(
            (v_peak / v_res - 1.0).abs() < 0.01,
            "i = {i}: peak at {v_peak} km/h, n0 d/i = {v_res}"
        );
        // the envelope CSV has every speed, and each case its own folder
        let env = history(&out.join("sweep_envelope.csv"));
        let n = ((to - from) / step).round() as usize + 1;
        assert_eq!(env["speed_kmh"].len(), n);
        assert!(out
            .join(format!("sweep_sweep/sweep_v{from}_history.csv"))
            .is_file());
    }
}

#[test]
fn an_hslm_train_is_a_moving_load() {
    // HSLM-A1 (EN 1991-2 Table E.1: 50 axles of 170 kN; the axle sequence is tested in
    // vehicle::axles) runs as a moving load with its DAF against the quasi-static
    // crossing, and a bad train name is a deck error
    let deck = regular_train(200.0, 200.0, 1.0)
        .replace("fz = -1e5\n", "train = \"hslm_a1\"\n")
        .replace(
            &format!(
                "axles = [{}]\n",
                (0..20)
                    .map(|i| format!("{}", 15.0 * i as f64))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            "",
        )
        .replace(
            "speeds_kmh = [200, 200, 1]",
            "speeds_kmh = [200, 200, 1]\ndaf = true",
        );
    let (s, _) = run("hslm_a1", &deck);
    let p = &s["analyses"]["sweep"]["points"]["mid"];
    assert!(p["daf_max"].as_f64().unwrap() > 1.0, "{p}");
    let (code, err, _) = run_text("hslm_bad", &deck.replace("hslm_a1", "hslm_a11"));
    assert_eq!(code, 2);
    assert!(
        err.contains("load[0].train") && err.contains("\"hslm_a1\" … \"hslm_a10\""),
        "{err}"
    );
}

#[test]
fn hslm_study_reports_en_checks_and_resonance_speeds() {
    // examples/decks/hslm_32m.toml cut to HSLM-A1 over 320…350 km/h: f₁ of the 32 m
    // girder, the EN 1990 A2.4.4.2.1 cut-off max(30 Hz, 1.5 f₁, f₃) = f₃ = 9 f₁ (simply
    // supported), the resonance speeds n₀ D/i with D = 18 m (EN 1991-2 Table E.1), and
    // Φ₂ = 1.44/(√32 − 0.2) + 0.82 = 1.0839, Φ₃ = 2.16/(√32 − 0.2) + 0.73 = 1.1258
    let deck = example("hslm_32m.toml");
    let model = deck.split("[[analysis]]").next().unwrap();
    let a1 = deck
        .split("[[analysis]]")
        .nth(1)
        .unwrap()
        .replace("[150, 420, 5]", "[320, 350, 5]")
        .replace("line_speed_kmh = 350.0", "line_speed_kmh = 290.0");
    let (s, out) = run(
        "hslm_study",
        &format!("{model}[[analysis]]{a1}\n[output]\nplots = true\n"),
    );
    let a = &s["analyses"]["A1"];
    let (f1, f3) = (a["f1_hz"].as_f64().unwrap(), a["f3_hz"].as_f64().unwrap());
    let exact_f1 =
        std::f64::consts::PI / (2.0 * 32.0f64.powi(2)) * (3.45e10 * 10.0 / 30_000.0f64).sqrt();
    assert!(
        (f1 / exact_f1 - 1.0).abs() < 1e-5 && (f3 / (9.0 * f1) - 1.0).abs() < 1e-4,
        "{f1} {f3}"
    );
    assert_eq!(a["acceleration_cutoff_hz"].as_f64().unwrap(), f3);
    let res = a["resonance_speeds_kmh"].as_array().unwrap();
    assert!((res[0].as_f64().unwrap() - f1 * 18.0 * 3.6).abs() < 1e-9);
    let p = &a["points"]["midspan"];
    let c = &p["checks"];
    assert!((c["phi2"].as_f64().unwrap() - 1.0839).abs() < 1e-4);
    assert!((c["phi3"].as_f64().unwrap() - 1.1258).abs() < 1e-4);
    let azf = p["az_filtered_abs_max_m_s2"].as_f64().unwrap();
    assert_eq!(c["acceleration_pass"].as_bool().unwrap(), azf <= 3.5);
    // EN 1991-2 6.4.6.5(3): LM71 (4 × 250 kN at 1.6 m, 80 kN/m beyond the 6.4 m zone)
    // centred on the 32 m span, by hand: Σ P a(3L² − 4a²)/(48EI) over a = 15.2, 13.6 m
    // (twice) and 2q [3L²e²/2 − e⁴]/(48EI), e = 12.8 m; EI = 3.45e11 N·m², to 1e-9
    let (l, ei): (f64, f64) = (32.0, 3.45e11);
    let w = |a: f64| a * (3.0 * l * l - 4.0 * a * a) / (48.0 * ei);
    let e: f64 = 12.8;
    let hand = 2.0 * 250e3 * (w(15.2) + w(13.6))
        + 2.0 * 80e3 * (1.5 * l * l * e * e - e.powi(4)) / (48.0 * ei);
    let lm = &c["lm71"];
    let y71 = lm["static_m"].as_f64().unwrap();
    assert!((y71 / hand - 1.0).abs() < 1e-9, "{y71} against {hand}");
    let phi2 = c["phi2"].as_f64().unwrap();
    assert!((lm["phi2_m"].as_f64().unwrap() / (phi2 * hand) - 1.0).abs() < 1e-9);
    // the dynamic effect with the irregularity enhancement (1 + φ′dyn + φ″/2) y_stat,
    // φ″ of EN 1991-2 Annex C at L_Φ = 32 m and n₀ = f₁ above 22 m/s (a = 1), y_stat the
    // largest deflection over (1 + φ′dyn), to 1e-12; the verdict is which effect
    // governs, as EN words it; no pass or fail of a DAF
    let peak = p["uz_abs_max_m"].as_f64().unwrap();
    assert_eq!(lm["dynamic_max_m"].as_f64().unwrap(), peak);
    let phi_dd = (56.0 * (-(3.2f64).powi(2)).exp()
        + 50.0 * (32.0 * f1 / 80.0 - 1.0) * (-(1.6f64).powi(2)).exp())
        / 100.0;
    assert!((lm["phi_dd"].as_f64().unwrap() - phi_dd).abs() < 1e-12);
    let phi_dyn = lm["phi_dyn_prime"].as_f64().unwrap();
    let dynamic = peak + 0.5 * phi_dd * peak / (1.0 + phi_dyn);
    assert!((lm["dynamic_m"].as_f64().unwrap() / dynamic - 1.0).abs() < 1e-12);
    let governs = if dynamic > phi2 * y71 {
        "dynamic"
    } else {
        "lm71"
    };
    assert_eq!(lm["governs_phi2"], governs);
    assert!(c.get("daf_within_phi2").is_none());
    assert_eq!(c["line_speed_kmh"].as_f64(), Some(290.0));
    // the resonance (i = 1, 336.9 km/h) lies inside the range: the peak is next to it
    let v = p["speed_at_uz_max_kmh"].as_f64().unwrap();
    assert!((v - f1 * 18.0 * 3.6).abs() <= 5.0, "peak at {v} km/h");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains("## EN checks of the speed sweeps") && report.contains("| A1 | midspan |")
    );
    assert!(out
        .join("plots/envelope_midspan_uz_abs_max_m.png")
        .is_file());
}

#[test]
fn a_measured_axle_sequence_from_csv_is_the_same_moving_load() {
    // two 100 kN axles 5 m apart: from a CSV (x_m, load_N) and as fz/axles give
    // identical histories; a decreasing x is an error naming the file and row
    let dir = scratch("axles_csv");
    std::fs::write(dir.join("train.csv"), "x_m,load_N\n0,1e5\n5,1e5\n").unwrap();
    let base = example("moving_force_fryba.toml");
    let plain = base.split("[[analysis]]").next().unwrap().to_string();
    let analysis = "[[analysis]]\ntype = \"transient\"\nname = \"t\"\ndt = 1e-3\nduration = 1.0\npoints = [{ name = \"mid\", beam = \"beam\", x = 5.0 }]\n";
    let load = |l: &str| {
        let mut text = String::new();
        let mut skip = false;
        for line in plain.lines() {
            if line.starts_with("[[load]]") {
                skip = true;
            } else if line.starts_with("[[") {
                skip = false;
            }
            if !skip {
                text += line;
                text.push('\n');
            }
        }
        text + l + analysis
    };
    let from_csv = load(
        "[[load]]\ntype = \"moving\"\nbeam = \"beam\"\naxles_csv = \"train.csv\"\nspeed = 20.0\n",
    );
    let direct = load("[[load]]\ntype = \"moving\"\nbeam = \"beam\"\nfz = -1e5\naxles = [0.0, 5.0]\nspeed = 20.0\n");
    std::fs::write(dir.join("deck.toml"), &from_csv).unwrap();
    let out_a = dir.join("a");
    let (code, _, err) = vbi(&[
        "run",
        dir.join("deck.toml").to_str().unwrap(),
        "--out",
        out_a.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let (_, out_b) = run("axles_direct", &direct);
    let (a, b) = (
        history(&out_a.join("t_history.csv")),
        history(&out_b.join("t_history.csv")),
    );
    assert_eq!(a["mid_uz_m"], b["mid_uz_m"]);
    std::fs::write(dir.join("train.csv"), "x_m,load_N\n0,1e5\n5,1e5\n4,1e5\n").unwrap();
    let (code, _, err) = vbi(&[
        "run",
        dir.join("deck.toml").to_str().unwrap(),
        "--out",
        out_a.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains("load[0].axles_csv") && err.contains("train.csv:4: x must not decrease"),
        "{err}"
    );
}

#[test]
fn a_sweep_gives_identical_files_on_one_and_on_two_threads() {
    // the cases are independent and each runs sequentially, so the thread count must not
    // change a single byte of the envelope or of any case's history
    let dir = scratch("threads");
    std::fs::write(dir.join("deck.toml"), regular_train(250.0, 290.0, 5.0)).unwrap();
    let run_with = |threads: &str| {
        let out = dir.join(format!("out{threads}"));
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_vbi"))
            .args([
                "run",
                dir.join("deck.toml").to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ])
            .env("RAYON_NUM_THREADS", threads)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        out
    };
    let (one, two) = (run_with("1"), run_with("2"));
    let read = |d: &std::path::Path, f: &str| std::fs::read(d.join(f)).unwrap();
    assert_eq!(
        read(&one, "sweep_envelope.csv"),
        read(&two, "sweep_envelope.csv")
    );
    for v in [250, 270, 290] {
        let f = format!("sweep_sweep/sweep_v{v}_history.csv");
        assert_eq!(read(&one, &f), read(&two, &f), "{f}");
    }
}

#[test]
fn three_shards_merge_into_the_unsharded_run_exactly() {
    // `vbi run --shard i/3` runs every third speed; `vbi merge` must give the summary,
    // the envelope and every case's history of the unsharded run, byte for byte (issue 11)
    let dir = scratch("shards");
    let deck = dir.join("deck.toml");
    // a static analysis besides the sweep: shard 1 runs it, the merge carries it over
    let text = regular_train(250.0, 290.0, 5.0)
        + "\n[[analysis]]\ntype = \"modal\"\nname = \"modes\"\nmodes = 3\n";
    std::fs::write(&deck, text).unwrap();
    let d = deck.to_str().unwrap();
    let out = |name: &str| dir.join(name).to_str().unwrap().to_string();
    let (code, _, err) = vbi(&["run", d, "--out", &out("full")]);
    assert_eq!(code, 0, "{err}");
    for i in 1..=3 {
        let (code, _, err) = vbi(&[
            "run",
            d,
            "--out",
            &out(&format!("s{i}")),
            "--shard",
            &format!("{i}/3"),
        ]);
        assert_eq!(code, 0, "{err}");
    }
    let (code, _, err) = vbi(&[
        "merge",
        d,
        "--out",
        &out("merged"),
        &out("s1"),
        &out("s2"),
        &out("s3"),
    ]);
    assert_eq!(code, 0, "{err}");
    let read = |d: &str, f: &str| {
        std::fs::read(dir.join(d).join(f)).unwrap_or_else(|e| panic!("{d}/{f}: {e}"))
    };
    for f in ["summary.json", "sweep_envelope.csv", "modes_modes.csv"] {
        assert!(read("full", f) == read("merged", f), "{f} differs");
    }
    for v in [250, 255, 260, 265, 270, 275, 280, 285, 290] {
        let f = format!("sweep_sweep/sweep_v{v}_history.csv");
        assert!(read("full", &f) == read("merged", &f), "{f} differs");
    }
    // a missing shard is an error, not a partial envelope
    let (code, _, err) = vbi(&["merge", d, "--out", &out("partial"), &out("s1"), &out("s3")]);
    assert_ne!(code, 0);
    assert!(err.contains("6 of the 9 speeds"), "{err}");
    let (code, _, err) = vbi(&["run", d, "--out", &out("bad"), "--shard", "4/3"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("1 ≤ I ≤ N"), "{err}");
    // issue 25, D13: a shard of another deck (here one more modal analysis) is refused
    let other = dir.join("other.toml");
    let text = std::fs::read_to_string(&deck).unwrap();
    std::fs::write(&other, text.replace("modes = 3", "modes = 4")).unwrap();
    let (code, _, err) = vbi(&[
        "run",
        other.to_str().unwrap(),
        "--out",
        &out("s2x"),
        "--shard",
        "2/3",
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = vbi(&[
        "merge",
        d,
        "--out",
        &out("mixed"),
        &out("s1"),
        &out("s2x"),
        &out("s3"),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("was run from another deck"), "{err}");
}

#[test]
fn en_damping_is_table_6_6_plus_eq_6_13_as_rayleigh_damping() {
    // the 15 m beam as prestressed concrete: Table 6.6 gives 1.0 + 0.07 (20 − 15) =
    // 1.35 %, Eq. (6.13) adds (0.2805 − 0.144)/(1 − 0.6615 − 0.99 + 0.860625) = 0.6528 %;
    // the sweep runs with that ratio at f₁ and f₃ and gives the peaks of the same
    // Rayleigh damping written out (bit for bit)
    let base = regular_train(200.0, 220.0, 10.0);
    let en = base.replace(
        "rayleigh = { f1_hz = 5.0, zeta1 = 0.01, f2_hz = 15.0, zeta2 = 0.01 }",
        "en_damping = { bridge = \"prestressed_concrete\", additional = true }",
    );
    assert_ne!(en, base);
    let (s, _) = run("en_damping", &en);
    let e = &s["analyses"]["sweep"]["en_damping"];
    let zeta = 0.0135 + (0.2805 - 0.144) / (1.0 - 0.6615 - 0.99 + 0.860_625) / 100.0;
    assert!((e["zeta"].as_f64().unwrap() - zeta).abs() < 1e-15, "{e}");
    assert_eq!(e["span_m"], 15.0);
    let (f1, f2) = (
        e["rayleigh_f1_hz"].as_f64().unwrap(),
        e["rayleigh_f2_hz"].as_f64().unwrap(),
    );
    let zeta = e["zeta"].as_f64().unwrap();
    let written = base.replace(
        "rayleigh = { f1_hz = 5.0, zeta1 = 0.01, f2_hz = 15.0, zeta2 = 0.01 }",
        &format!(
            "rayleigh = {{ f1_hz = {f1:e}, zeta1 = {zeta:e}, f2_hz = {f2:e}, zeta2 = {zeta:e} }}"
        ),
    );
    let (w, _) = run("en_damping_written", &written);
    let peak = |s: &serde_json::Value| {
        s["analyses"]["sweep"]["points"]["mid"]["uz_abs_max_m"]
            .as_f64()
            .unwrap()
    };
    assert_eq!(peak(&s), peak(&w));
    // with rayleigh as well: refused by key
    let both = en.replace("en_damping =", "rayleigh = { alpha = 0.1 }\nen_damping =");
    let (code, err, _) = run_text("en_damping_both", &both);
    assert_ne!(code, 0);
    assert!(
        err.contains("en_damping") && err.contains("leave out `rayleigh`"),
        "{err}"
    );
}
