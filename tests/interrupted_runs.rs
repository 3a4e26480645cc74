//! Interrupted runs (issue 12): a transient run killed mid-way (SIGKILL) leaves outputs
//! that parse, and `--restart` from its last checkpoint gives every output file of an
//! uninterrupted run bit for bit; Ctrl-C (SIGINT) stops at a step boundary with its
//! outputs and summary written; a checkpoint of another deck is refused.
//!
//! The model is the seed's Chapter 7 run at 100 m/s (examples/decks/ch7_v100.toml) cut
//! to its semi-active analysis: three trains (contacts), irregularity, the semi-active
//! controller and a VTK series, so every part of a run with state is exercised.

mod common;
use common::*;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// The semi-active Ch. 7 analysis alone, with VTK frames every 200 steps.
fn deck(dir: &Path) -> PathBuf {
    let text = example("ch7_v100.toml");
    let head = text.split("[[analysis]]").next().unwrap();
    let semi = text
        .split("[[analysis]]")
        .find(|a| a.contains("name = \"semi_active\""))
        .unwrap()
        .split("[study]")
        .next()
        .unwrap();
    let path = dir.join("ch7_semi.toml");
    std::fs::write(
        &path,
        format!("{head}[[analysis]]{semi}\n[output]\nvtk = true\nvtk_every = 200\n"),
    )
    .unwrap();
    path
}

fn spawn(args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_vbi"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start vbi")
}

/// Waits until `path` exists (the run is under way); panics after 60 s.
fn wait_for(path: &Path, child: &mut Child) {
    let start = Instant::now();
    while !path.exists() {
        assert!(child.try_wait().unwrap().is_none(), "the run ended early");
        assert!(start.elapsed() < Duration::from_secs(60), "no checkpoint");
        std::thread::sleep(Duration::from_millis(2));
    }
}

/// Starts `vbi run` on `deck` into `out` with a checkpoint every 500 steps and waits for
/// the first one (the run is then under way).
fn start_checkpointed(deck: &Path, out: &Path) -> Child {
    let mut child = spawn(&[
        "run",
        deck.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--checkpoint-every",
        "500",
    ]);
    wait_for(&out.join("semi_active.checkpoint"), &mut child);
    child
}

/// Sends SIGINT (Ctrl-C) to a run and waits for it.
fn ctrl_c(child: Child) -> std::process::Output {
    let pid = child.id().to_string();
    assert!(Command::new("kill")
        .args(["-INT", &pid])
        .status()
        .unwrap()
        .success());
    child.wait_with_output().unwrap()
}

/// Every line of a CSV has the header's field count and numbers only.
fn csv_parses(path: &Path) -> usize {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(text.ends_with('\n'), "{} ends mid-row", path.display());
    let mut lines = text.lines();
    let n = lines.next().unwrap().split(',').count();
    let mut rows = 0;
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        assert_eq!(f.len(), n, "{}: {l}", path.display());
        assert!(f.iter().all(|x| x.parse::<f64>().is_ok()), "{l}");
        rows += 1;
    }
    rows
}

/// The .pvd is a closed collection whose every frame file exists and reads as VTK.
fn pvd_parses(out: &Path, pvd: &str) -> usize {
    let text = std::fs::read_to_string(out.join(pvd)).unwrap();
    assert!(text.ends_with("</Collection>\n</VTKFile>\n"), "{text}");
    let files: Vec<&str> = text
        .lines()
        .filter_map(|l| l.split("file=\"").nth(1))
        .map(|f| f.trim_end_matches("\"/>"))
        .collect();
    for f in &files {
        vtkio::Vtk::import(out.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
    }
    files.len()
}

/// Every file under `a` equals the file of the same name under `b`, byte for byte.
fn same_files(a: &Path, b: &Path) -> usize {
    let mut n = 0;
    for e in std::fs::read_dir(a).unwrap() {
        let p = e.unwrap().path();
        let q = b.join(p.file_name().unwrap());
        if p.is_dir() {
            n += same_files(&p, &q);
        } else if p.file_name().unwrap() != "report.md" {
            // report.md states wall times
            let (x, y) = (std::fs::read(&p).unwrap(), std::fs::read(&q).unwrap());
            assert!(x == y, "{} differs from the uninterrupted run", p.display());
            n += 1;
        }
    }
    n
}

#[test]
fn a_killed_run_restarts_from_its_checkpoint_bit_for_bit() {
    let dir = scratch("killed_run");
    let deck = deck(&dir);
    let (full, killed) = (dir.join("full"), dir.join("killed"));
    let d = deck.to_str().unwrap();
    let (code, _, err) = vbi(&["run", d, "--out", full.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let ckpt = killed.join("semi_active.checkpoint");
    let mut child = start_checkpointed(&deck, &killed);
    std::thread::sleep(Duration::from_millis(30));
    assert!(child.try_wait().unwrap().is_none(), "killed mid-way");
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    // what the killed run left parses: whole CSV rows, a closed .pvd of readable frames
    let rows = csv_parses(&killed.join("semi_active_history.csv"));
    csv_parses(&killed.join("semi_active_vehicle.csv"));
    csv_parses(&killed.join("semi_active_control.csv"));
    let frames = pvd_parses(&killed, "semi_active.pvd");
    assert!(
        rows < 760 && frames < 2 * 39,
        "killed mid-way: {rows} rows, {frames} frames"
    );
    assert!(!killed.join("summary.json").exists());
    // a frame written after the checkpoint (as a later kill leaves it) rewrites the
    // collection's closing tags in place: the restart must take that in its stride
    let pvd = killed.join("semi_active.pvd");
    let close = "  </Collection>\n</VTKFile>\n";
    let text = std::fs::read_to_string(&pvd).unwrap();
    let later = format!(
        "{}    <DataSet timestep=\"9e9\" group=\"\" part=\"0\" file=\"later.vtu\"/>\n{close}",
        text.strip_suffix(close).unwrap()
    );
    std::fs::write(&pvd, later).unwrap();
    // the restart continues from the checkpoint and ends as the uninterrupted run
    let (code, _, err) = vbi(&["run", d, "--out", killed.to_str().unwrap(), "--restart"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("resumed from its checkpoint at step"), "{err}");
    assert!(!ckpt.exists(), "a completed analysis leaves no checkpoint");
    let n = same_files(&full, &killed);
    assert!(n > 40, "{n} files compared");
    assert_eq!(same_files(&killed, &full), n, "the same set of files");
}

#[test]
fn ctrl_c_stops_at_a_step_boundary_with_outputs_written() {
    let dir = scratch("ctrl_c");
    let deck = deck(&dir);
    let out = dir.join("out");
    let child = start_checkpointed(&deck, &out);
    let res = ctrl_c(child);
    let err = String::from_utf8_lossy(&res.stderr);
    assert_eq!(res.status.code(), Some(130), "{err}");
    assert!(err.contains("interrupted by the user"), "{err}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(s["analyses"]["semi_active"]["error"]
        .as_str()
        .unwrap()
        .contains("interrupted"));
    assert!(out.join("report.md").exists());
    let rows = csv_parses(&out.join("semi_active_history.csv"));
    assert!(rows > 50 && rows < 760, "{rows}");
    pvd_parses(&out, "semi_active.pvd");
    // and it can be resumed from its last checkpoint
    let (code, _, err) = vbi(&[
        "run",
        deck.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--restart",
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(csv_parses(&out.join("semi_active_history.csv")), 761);
}

#[test]
fn a_checkpoint_of_another_deck_is_refused() {
    let dir = scratch("foreign_checkpoint");
    let deck = deck(&dir);
    let out = dir.join("out");
    let mut child = start_checkpointed(&deck, &out);
    child.kill().unwrap();
    child.wait().unwrap();
    let text = std::fs::read_to_string(&deck).unwrap();
    std::fs::write(&deck, text.replace("k = 2e8 ", "k = 1.9e8 ")).unwrap();
    let (code, _, err) = vbi(&[
        "run",
        deck.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--restart",
    ]);
    assert_eq!(code, 4, "{err}");
    assert!(err.contains("another version of the deck"), "{err}");
}

#[test]
fn results_record_version_deck_hash_and_seeds_and_repeat_bit_for_bit() {
    // the same deck and seed give the same files, run after run; summary.json names the
    // vbi version, the SHA-256 of the deck (as `sha256sum` computes it) and the seeds
    let dir = scratch("reproducible");
    let deck = deck(&dir);
    let d = deck.to_str().unwrap();
    let (a, b) = (dir.join("a"), dir.join("b"));
    for out in [&a, &b] {
        let (code, _, err) = vbi(&["run", d, "--out", out.to_str().unwrap()]);
        assert_eq!(code, 0, "{err}");
    }
    assert!(same_files(&a, &b) > 40);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["vbi_version"], env!("CARGO_PKG_VERSION"));
    let sum = Command::new("sha256sum").arg(&deck).output().unwrap();
    let hex = String::from_utf8_lossy(&sum.stdout);
    assert_eq!(s["deck_sha256"], hex.split_whitespace().next().unwrap());
    assert_eq!(s["seeds"]["track.irregularity.seed"], 2015);
}

/// Kills a checkpointed run of the test deck in `out` after its first checkpoint.
fn killed_after_checkpoint(deck: &Path, out: &Path) {
    let mut child = start_checkpointed(deck, out);
    child.kill().unwrap();
    child.wait().unwrap();
}

#[test]
fn a_damaged_checkpoint_is_refused() {
    // issue 25, D3: one flipped bit in the state data was resumed from (other results,
    // exit 0); the checkpoint's SHA-256 now covers its whole content
    let dir = scratch("damaged_checkpoint");
    let deck = deck(&dir);
    let out = dir.join("out");
    killed_after_checkpoint(&deck, &out);
    let ckpt = out.join("semi_active.checkpoint");
    let mut bytes = std::fs::read(&ckpt).unwrap();
    let at = bytes.len() / 2;
    bytes[at] ^= 0x10;
    std::fs::write(&ckpt, &bytes).unwrap();
    let d = deck.to_str().unwrap();
    let (code, _, err) = vbi(&["run", d, "--out", out.to_str().unwrap(), "--restart"]);
    assert_eq!(code, 4, "{err}");
    assert!(err.contains("does not match its SHA-256 checksum"), "{err}");
    assert!(!err.contains("resumed"), "{err}");
}

#[test]
fn an_edited_history_is_refused_and_a_second_restart_keeps_the_results() {
    // issue 25, D23: a same-length edit of a history CSV survived a restart; D4: a second
    // restart after a failed one replaced the set-aside results by empty stubs
    let dir = scratch("edited_history");
    let deck = deck(&dir);
    let d = deck.to_str().unwrap();
    let (full, out) = (dir.join("full"), dir.join("out"));
    let (code, _, err) = vbi(&["run", d, "--out", full.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    killed_after_checkpoint(&deck, &out);
    let history = out.join("semi_active_history.csv");
    let text = std::fs::read_to_string(&history).unwrap();
    // one digit of the second row changed, the length kept
    let second = text.find('\n').unwrap() + 1;
    let digit = second + text[second..].find(|c: char| c.is_ascii_digit()).unwrap();
    let mut edited = text.clone().into_bytes();
    edited[digit] = if edited[digit] == b'7' { b'8' } else { b'7' };
    std::fs::write(&history, &edited).unwrap();
    let restart = || vbi(&["run", d, "--out", out.to_str().unwrap(), "--restart"]);
    let (code, _, err) = restart();
    assert_eq!(code, 4, "{err}");
    assert!(err.contains("was changed after the checkpoint"), "{err}");
    // the failed restart left the interrupted run's history aside; a second restart
    // refuses it again rather than setting its empty stub aside over it
    let aside = out.join("semi_active_history.csv.resume");
    assert_eq!(std::fs::read(&aside).unwrap(), edited);
    let (code, _, err) = restart();
    assert_eq!(code, 4, "{err}");
    assert_eq!(
        std::fs::read(&aside).unwrap(),
        edited,
        "the results set aside are kept"
    );
    // with the edit undone the restart completes as the uninterrupted run
    std::fs::write(&aside, &text).unwrap();
    let (code, _, err) = restart();
    assert_eq!(code, 0, "{err}");
    assert!(same_files(&full, &out) > 40);
}

#[test]
fn ctrl_c_during_the_study_exits_130() {
    // issue 25, D14: a Ctrl-C during the [study] reruns exited 3 (a model fault)
    let dir = scratch("ctrl_c_study");
    let base = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_decks/nan_value.toml"),
    )
    .unwrap()
    .replace("k = nan ", "k = 1e7 ");
    let deck = dir.join("study.toml");
    std::fs::write(&deck, base).unwrap();
    let out = dir.join("out");
    let mut child = spawn(&[
        "run",
        deck.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    wait_for(&out.join("study").join("crossing_refined"), &mut child);
    let res = ctrl_c(child);
    let err = String::from_utf8_lossy(&res.stderr);
    assert_eq!(res.status.code(), Some(130), "{err}");
    assert!(out.join("summary.json").exists() && out.join("report.md").exists());
}
