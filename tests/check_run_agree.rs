//! `vbi check` and `vbi run` accept exactly the same decks (issue 25). Every number of a
//! small but complete deck (rail on pads, slab, MRN layer, girder, a CRH5 train over
//! irregularity, a semi-active controller; static, modal and transient analyses) is
//! replaced in turn by 0, −1, 1e300 and 1e-300. A mutant that `check` rejects must be
//! rejected by `run` with the same status (2) and nothing computed (tests/bad_decks.rs
//! covers that for the corpus); a mutant that `check` accepts must never meet a deck
//! error (exit 2) or a panic in `run`: it runs, or fails with a named model, numerical or
//! output cause.

mod common;
use common::*;

/// The bad-deck corpus base, its transient cut to 0.02 s and no study (fast runs).
fn base() -> String {
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_decks/nan_value.toml"),
    )
    .unwrap();
    let text = text.replace("k = nan ", "k = 1e7 ");
    let text = text.split("[study]").next().unwrap().to_string();
    text.replace("duration = 0.2 ", "duration = 0.02 ")
}

/// Byte ranges of the numbers written as values (after `= ` or in lists).
fn numbers(text: &str) -> Vec<std::ops::Range<usize>> {
    let mut found = Vec::new();
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let code = line.split('#').next().unwrap();
        if let Some(eq) = code.find('=') {
            let mut i = eq + 1;
            let b = code.as_bytes();
            while i < b.len() {
                let start = i;
                while i < b.len() && (b[i].is_ascii_digit() || b"+-.eE".contains(&b[i])) {
                    i += 1;
                }
                if i > start && code[start..i].parse::<f64>().is_ok() {
                    let before = if start > 0 { b[start - 1] } else { b' ' };
                    if !before.is_ascii_alphanumeric() && before != b'_' && before != b'"' {
                        found.push(offset + start..offset + i);
                    }
                }
                i = i.max(start + 1);
            }
        }
        offset += line.len();
    }
    found
}

#[test]
fn every_mutant_that_check_accepts_runs_or_fails_with_a_cause() {
    let base = base();
    let dir = scratch("check_run_agree");
    let deck0 = dir.join("base.toml");
    std::fs::write(&deck0, &base).unwrap();
    let (code, _, err) = vbi(&[
        "run",
        deck0.to_str().unwrap(),
        "--out",
        dir.join("base").to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "the base deck runs: {err}");
    let mut mutants = Vec::new();
    for r in numbers(&base) {
        for v in ["0", "-1", "1e300", "1e-300"] {
            mutants.push(format!("{}{v}{}", &base[..r.start], &base[r.end..]));
        }
    }
    assert!(mutants.len() > 150, "{} mutants", mutants.len());
    let failures = std::sync::Mutex::new(Vec::new());
    let (accepted, next) = (
        std::sync::atomic::AtomicUsize::new(0),
        std::sync::atomic::AtomicUsize::new(0),
    );
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| loop {
                let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some(m) = mutants.get(i) else { break };
                let deck = dir.join(format!("m{i}.toml"));
                std::fs::write(&deck, m).unwrap();
                let d = deck.to_str().unwrap();
                let (code, _, _) = vbi(&["check", d]);
                if code != 0 {
                    continue;
                }
                accepted.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let out = dir.join(format!("o{i}"));
                let (code, _, err) = vbi(&["run", d, "--out", out.to_str().unwrap()]);
                if code == 2 || code == 101 || err.contains("panicked") {
                    failures
                        .lock()
                        .unwrap()
                        .push(format!("mutant {i} (exit {code}):\n{err}"));
                }
                let _ = std::fs::remove_dir_all(&out);
            });
        }
    });
    let failures = failures.into_inner().unwrap();
    let accepted = accepted.into_inner();
    println!(
        "{} mutants, {accepted} accepted by check, all run or fail with a cause",
        mutants.len()
    );
    assert!(accepted > 20, "{accepted} accepted");
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}
