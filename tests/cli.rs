//! `vbi run` end to end: summary.json with the headline numbers and units, mode shapes as
//! CSV, a readable table on stdout; `vbi check` on every example deck; shell completions
//! and the man page.

mod common;
use common::*;

#[test]
fn run_writes_summary_and_mode_shapes() {
    let dir = scratch("run");
    let deck = format!(
        "{}/examples/decks/ch2_case2.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let out = dir.join("out");
    let (code, stdout, err) = vbi(&["run", &deck, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        stdout.contains("omega [rad/s]") && stdout.contains("f [Hz]"),
        "{stdout}"
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let a = &s["analyses"]["K1e5"];
    let w: Vec<f64> = a["omega_rad_s"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let f: Vec<f64> = a["freq_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(w.len(), 6);
    for (w, f) in w.iter().zip(&f) {
        assert!((w / (2.0 * std::f64::consts::PI) - f).abs() < 1e-12 * f);
    }
    // Table 2-2, K = 1e5, n = 4: 62.22 rad/s (100 elements: within the printed digits)
    assert!((w[3] - 62.22).abs() < 0.005, "{}", w[3]);
    let csv = std::fs::read_to_string(out.join(a["mode_shapes_csv"].as_str().unwrap())).unwrap();
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    assert!(
        header.starts_with("beam,node,x_m,z_m,uz_mode1,"),
        "{header}"
    );
    assert_eq!(header.split(',').count(), 4 + 12);
    assert_eq!(lines.count(), 2 * 101, "two beams of 101 nodes");
    assert_eq!(s["analyses"].as_object().unwrap().len(), 5);
}

#[test]
fn a_quiet_run_prints_nothing_and_writes_the_same_summary() {
    // `vbi run -q` (issue 21, point 6): no tables on stdout, no progress bars, the same
    // files; a sweep shows one bar for its cases (drawn on a terminal only)
    let deck = format!(
        "{}/examples/decks/ch2_case2.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let dir = scratch("quiet");
    let (loud, quiet) = (dir.join("loud"), dir.join("quiet"));
    let (code, stdout, err) = vbi(&["run", &deck, "--out", loud.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(!stdout.is_empty());
    let (code, stdout, err) = vbi(&["run", "-q", &deck, "--out", quiet.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.is_empty() && err.is_empty(), "{stdout}{err}");
    let read = |d: &std::path::Path| std::fs::read_to_string(d.join("summary.json")).unwrap();
    let strip = |s: String| {
        let mut v: serde_json::Value = serde_json::from_str(&s).unwrap();
        v.as_object_mut().unwrap().remove("run");
        v
    };
    assert_eq!(strip(read(&loud)), strip(read(&quiet)));
}

#[test]
fn every_example_deck_is_valid() {
    let dir = format!("{}/examples/decks", env!("CARGO_MANIFEST_DIR"));
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            let (code, _, err) = vbi(&["check", p.to_str().unwrap()]);
            assert_eq!(code, 0, "{}: {err}", p.display());
            n += 1;
        }
    }
    assert!(n >= 5);
}

#[test]
fn vbi_bench_prints_its_table_of_sizes_and_timings() {
    // the command runs end to end on a small viaduct and reports the model size and the
    // floor multiple (timings themselves are benchmarks, not tested); 0 spans is an error
    let dir = common::scratch("bench");
    let (code, out, err) = common::vbi(&[
        "bench",
        "--spans",
        "1",
        "--steps",
        "50",
        "--modes",
        "4",
        "--out",
        dir.to_str().unwrap(),
        "--en-sweep",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("EN HSLM check by modes") && out.contains(": 550 cases, 7 modes, "),
        "{out}"
    );
    let row = out
        .lines()
        .find(|l| l.starts_with("| 1 |"))
        .unwrap_or_else(|| panic!("no row in {out}"));
    let cells: Vec<&str> = row.trim_matches('|').split('|').map(str::trim).collect();
    assert_eq!(cells.len(), 13, "{row}");
    assert_eq!(
        cells[2], "258",
        "DOFs of one span (2 × 65 nodes × 2 − 2 supports): {row}"
    );
    let multiple: f64 = cells[11].parse().unwrap();
    assert!(multiple.is_finite() && multiple > 0.0, "{row}");
    let (code, _, err) = common::vbi(&["bench", "--spans", "0"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--spans"), "{err}");
}

/// Every subcommand of `vbi`.
const SUBCOMMANDS: [&str; 11] = [
    "run",
    "merge",
    "batch",
    "verify",
    "plot",
    "check",
    "bench",
    "export",
    "completions",
    "man",
    "schema",
];

#[test]
fn shell_completions_name_every_subcommand() {
    // `vbi completions SHELL` (clap_complete) prints a script that knows the
    // subcommands; bash parses it (`bash -n`); an unknown shell is a usage error
    let (code, script, err) = vbi(&["completions", "bash"]);
    assert_eq!(code, 0, "{err}");
    for sub in SUBCOMMANDS {
        assert!(script.contains(sub), "{sub} missing");
    }
    let dir = scratch("completions");
    let file = dir.join("vbi.bash");
    std::fs::write(&file, &script).unwrap();
    if let Ok(o) = std::process::Command::new("bash")
        .arg("-n")
        .arg(&file)
        .output()
    {
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let (code, _, _) = vbi(&["completions", "cmd.exe"]);
    assert_eq!(code, 2);
}

#[test]
fn the_man_pages_cover_every_subcommand() {
    // `vbi man` (clap_mangen) prints vbi.1 (roff) with the SUBCOMMANDS section;
    // `vbi man --out DIR` writes it and one page per subcommand, titled vbi-SUB, whose
    // synopsis is `vbi SUB`; `man` renders them (headed vbi-SUB(1)) where it is installed
    let (code, page, err) = vbi(&["man"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        page.contains(".TH vbi 1") && page.contains(".SH SUBCOMMANDS"),
        "{page}"
    );
    let dir = scratch("man");
    let (code, _, err) = vbi(&["man", "--out", dir.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    for sub in SUBCOMMANDS {
        assert!(
            page.contains(&format!("vbi\\-{sub}(1)")),
            "{sub} missing in vbi.1"
        );
        let file = dir.join(format!("vbi-{sub}.1"));
        let text = std::fs::read_to_string(&file).unwrap_or_else(|e| panic!("{sub}: {e}"));
        assert!(text.contains(&format!(".TH vbi-{sub} 1")), "{text}");
        assert!(text.contains(&format!("\\fBvbi {sub}\\fR")), "{text}");
        if let Ok(o) = std::process::Command::new("man")
            .arg(&file)
            .env("MANPAGER", "cat")
            .output()
        {
            if o.status.success() {
                assert!(String::from_utf8_lossy(&o.stdout).contains(&format!("vbi-{sub}(1)")));
            }
        }
    }
}

/// The deck's JSON Schema in docs/ is `vbi schema`'s output (regenerate it with
/// `cargo run --release -- schema > docs/vbi-deck.schema.json` after changing a deck
/// type); python/tests/test_schema.py validates every example deck against it.
#[test]
fn the_schema_in_docs_is_the_one_vbi_schema_prints() {
    let (code, stdout, err) = vbi(&["schema"]);
    assert_eq!(code, 0, "{err}");
    let printed: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let path = format!("{}/docs/vbi-deck.schema.json", env!("CARGO_MANIFEST_DIR"));
    let kept: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert!(
        printed == kept,
        "{path} is not `vbi schema`'s output: regenerate it with `cargo run --release -- schema > docs/vbi-deck.schema.json`"
    );
    assert_eq!(
        printed["$schema"],
        "https://json-schema.org/draft/2020-12/schema"
    );
    for key in [
        "beam", "section", "layer", "analysis", "train", "vehicle", "track",
    ] {
        assert!(printed["properties"][key].is_object(), "{key}");
    }
    assert_eq!(printed["additionalProperties"], false);
}

#[test]
fn verbose_tells_each_analysis_model_size_and_time_and_conflicts_with_quiet() {
    let dir = scratch("verbose");
    let deck = format!(
        "{}/examples/decks/ch2_case1.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let out = dir.join("out");
    let (code, _, err) = vbi(&["run", &deck, "--out", out.to_str().unwrap(), "-v"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("vbi: ") && err.contains("2 beams, 1 layers, 5 analyses"),
        "{err}"
    );
    for k in 1..=5 {
        let line = format!("vbi: analysis \"K{k}e5\" (modal): 400 DOFs, 4760 entries in K; 6 modes (dense); 0 warnings; ");
        assert!(err.contains(&line), "no {line:?} in {err}");
    }
    let (code, _, err) = vbi(&["run", &deck, "--out", out.to_str().unwrap(), "-v", "-q"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("cannot be used with"), "{err}");
}
