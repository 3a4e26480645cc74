//! Nothing outside the output folder, nothing lost (issue 25): planted symbolic links are
//! never written through (D5), names read back from summary.json stay plain (D6), FIFOs
//! and devices are not read (D11), a second writer is locked out (D12), a full disk leaves
//! whole rows and a valid collection (D20), a short CSV row is an error, not a panic (D10).
//!
//! The model is the seed's forced simply supported double beam
//! (examples/decks/ch2_forced_ss.toml): a modal analysis, a transient with a history CSV,
//! a VTK series and plots.

#![cfg(unix)]

mod common;
use common::*;
use std::path::{Path, PathBuf};

fn forced() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/decks/ch2_forced_ss.toml")
}

#[test]
fn planted_links_are_not_written_through() {
    let dir = scratch("planted_links");
    let (out, outside) = (dir.join("out"), dir.join("outside"));
    std::fs::create_dir_all(&out).unwrap();
    std::fs::create_dir_all(outside.join("vtk")).unwrap();
    let mut victims = Vec::new();
    for name in ["summary.tmp", "report.tmp", "forced_history.csv"] {
        let victim = outside.join(name);
        std::fs::write(&victim, "keep").unwrap();
        std::os::unix::fs::symlink(&victim, out.join(name)).unwrap();
        victims.push(victim);
    }
    std::os::unix::fs::symlink(outside.join("vtk"), out.join("forced_vtk")).unwrap();
    let (code, _, err) = vbi(&[
        "run",
        forced().to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 4, "{err}");
    assert!(err.contains("is a symbolic link"), "{err}");
    for v in &victims {
        assert_eq!(
            std::fs::read_to_string(v).unwrap(),
            "keep",
            "{} written",
            v.display()
        );
    }
    assert_eq!(std::fs::read_dir(outside.join("vtk")).unwrap().count(), 0);
}

#[test]
fn names_read_back_from_a_summary_stay_plain() {
    // issue 25, D6: `vbi plot` made file names of the analysis names in summary.json
    let dir = scratch("plot_names");
    for (name, csv) in [("../../escaped", "x.csv"), ("ok", "../../x.csv")] {
        let summary = serde_json::json!({
            "analyses": { name: { "type": "modal", "omega_rad_s": [1.0], "modes_csv": csv } }
        });
        std::fs::write(dir.join("summary.json"), summary.to_string()).unwrap();
        let (code, _, err) = vbi(&["plot", dir.to_str().unwrap()]);
        assert_eq!(code, 4, "{err}");
        assert!(err.contains("expected a plain name"), "{err}");
    }
    assert!(!dir.parent().unwrap().join("escaped_mode1.png").exists());
}

#[test]
fn a_short_csv_row_is_an_error_not_a_panic() {
    // issue 25, D10: `vbi plot` on a modes CSV with a short row panicked (exit 101)
    let dir = scratch("short_row");
    let summary = serde_json::json!({
        "analyses": { "m": { "type": "modal", "omega_rad_s": [1.0], "modes_csv": "m.csv" } }
    });
    std::fs::write(dir.join("summary.json"), summary.to_string()).unwrap();
    std::fs::write(
        dir.join("m.csv"),
        "beam,node,x_m,z_m,uz_mode1\nb,0,0,0,0\nb,1\n",
    )
    .unwrap();
    let (code, _, err) = vbi(&["plot", dir.to_str().unwrap()]);
    assert_eq!(code, 4, "{err}");
    assert!(err.contains("row 3 has 2 cells"), "{err}");
}

#[test]
fn fifos_and_devices_are_not_read() {
    // issue 25, D11: a FIFO as the deck or as a CSV input hung; /dev/zero was read until
    // the allocator failed
    let dir = scratch("fifos");
    let fifo = dir.join("fifo");
    assert!(std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    for deck in [fifo.to_str().unwrap(), "/dev/zero", "/dev/urandom"] {
        let (code, _, err) = vbi(&["check", deck]);
        assert_eq!(code, 2, "{deck}: {err}");
        assert!(err.contains("not a regular file"), "{err}");
    }
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_decks/axles_file_missing.toml"),
    )
    .unwrap()
    .replace("no_such_axles.csv", fifo.to_str().unwrap());
    let deck = dir.join("deck.toml");
    std::fs::write(&deck, text).unwrap();
    let (code, _, err) = vbi(&["check", deck.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("not a regular file"), "{err}");
}

#[test]
fn a_second_writer_is_locked_out() {
    // issue 25, D12: two runs into one --out both exited 0 with mixed files
    let dir = scratch("locked");
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let lock = std::fs::File::create(out.join(".vbi.lock")).unwrap();
    lock.try_lock().unwrap();
    let deck = forced();
    let (code, _, err) = vbi(&[
        "run",
        deck.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 4, "{err}");
    assert!(err.contains("another vbi command is writing into"), "{err}");
    assert!(!out.join("summary.json").exists());
    let (code, _, err) = vbi(&["plot", out.to_str().unwrap()]);
    assert_eq!(code, 4, "{err}");
    drop(lock);
    let (code, _, err) = vbi(&[
        "run",
        deck.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn a_full_disk_leaves_whole_rows_and_a_valid_collection() {
    // issue 25, D20: on a full disk the history CSV ended mid-row and a 0-byte .pvd was
    // left. A file-size limit (EFBIG instead of SIGXFSZ) stands in for the full disk.
    let dir = scratch("full_disk");
    let out = dir.join("out");
    let run = format!(
        "trap '' XFSZ; ulimit -f 200; exec '{}' run '{}' --out '{}'",
        env!("CARGO_BIN_EXE_vbi"),
        forced().display(),
        out.display()
    );
    let res = std::process::Command::new("sh")
        .args(["-c", &run])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&res.stderr);
    assert_eq!(res.status.code(), Some(4), "{err}");
    assert!(err.contains("File too large"), "{err}");
    let mut checked = 0;
    for e in std::fs::read_dir(&out).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        if name.ends_with(".csv") {
            let text = std::fs::read_to_string(&p).unwrap();
            assert!(text.ends_with('\n'), "{name} ends mid-row");
            let n = text.lines().next().unwrap().split(',').count();
            assert!(text.lines().all(|l| l.split(',').count() == n), "{name}");
            checked += 1;
        } else if name.ends_with(".pvd") {
            let text = std::fs::read_to_string(&p).unwrap();
            assert!(
                text.ends_with("</Collection>\n</VTKFile>\n"),
                "{name}: {text}"
            );
            checked += 1;
        } else if name.ends_with(".tmp") {
            panic!("{name} left behind");
        }
    }
    assert!(checked >= 3, "{checked} files checked");
}

#[test]
fn files_of_an_earlier_run_that_this_run_does_not_rewrite_are_named() {
    // a deck with two transients, then the same folder with one of them: the other's
    // history is left in place (it may be the user's) and named as stale, on stderr
    // and in summary.json; a first run into a fresh folder names none
    let two = example("moving_force_fryba.toml");
    let dir = scratch("stale_files");
    let out = dir.join("out");
    let deck = dir.join("deck.toml");
    std::fs::write(&deck, &two).unwrap();
    let run = || {
        vbi(&[
            "run",
            deck.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
    };
    let (code, _, err) = run();
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("earlier run"), "{err}");
    let summary = |out: &std::path::Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
    };
    assert!(summary(&out).get("stale_files").is_none());
    let names: Vec<String> = summary(&out)["analyses"]
        .as_object()
        .unwrap()
        .keys()
        .cloned()
        .collect();
    assert!(names.len() >= 2, "{names:?}");
    // keep only the first analysis
    let first = two
        .split("[[analysis]]")
        .take(2)
        .collect::<Vec<_>>()
        .join("[[analysis]]");
    std::fs::write(&deck, first).unwrap();
    let (code, _, err) = run();
    assert_eq!(code, 0, "{err}");
    let s = summary(&out);
    let stale: Vec<&str> = s["stale_files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    let gone = &names[1];
    assert!(
        stale.contains(&format!("{gone}_history.csv").as_str()),
        "{stale:?}"
    );
    assert!(!stale.iter().any(|f| f.starts_with(&names[0])), "{stale:?}");
    assert!(!stale.contains(&"summary.json"), "{stale:?}");
    assert!(
        err.contains("are from an earlier run and were not rewritten by this one"),
        "{err}"
    );
    assert!(
        out.join(format!("{gone}_history.csv")).exists(),
        "left in place"
    );
}
