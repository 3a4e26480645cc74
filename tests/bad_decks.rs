//! The bad-deck corpus (issue 12): every file in tests/bad_decks/ is a valid deck with one
//! fault, and its header says what vbi must answer:
//!
//! ```text
//! # exit: 2                 the exit status
//! # command: run            optional: found when running (default: by `vbi check`)
//! # expect: key `beam[0].length`   substrings of stderr, one per line
//! ```
//!
//! Each runs through the binary: the status and every expected text must appear, no
//! panic; a deck error also names the file and the line, and `vbi run` on it computes
//! nothing (no summary.json).

mod common;
use common::*;

struct Case {
    file: std::path::PathBuf,
    exit: i32,
    run: bool,
    expect: Vec<String>,
}

fn corpus() -> Vec<Case> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_decks");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|file| {
            let text = std::fs::read_to_string(&file).unwrap();
            let header = |key: &str| -> Vec<String> {
                text.lines()
                    .filter_map(|l| l.strip_prefix(&format!("# {key}: ")))
                    .map(str::to_string)
                    .collect()
            };
            Case {
                exit: header("exit")[0].parse().unwrap(),
                run: header("command").first().is_some_and(|c| c == "run"),
                expect: header("expect"),
                file,
            }
        })
        .collect()
}

#[test]
fn every_bad_deck_gets_its_own_message_and_exit_status() {
    let cases = corpus();
    assert!(cases.len() >= 40, "the corpus holds {} decks", cases.len());
    let mut failures = Vec::new();
    for c in &cases {
        let name = c.file.file_stem().unwrap().to_str().unwrap();
        let deck = c.file.to_str().unwrap();
        let out = scratch(&format!("bad_{name}")).join("out");
        let (code, _, err) = if c.run {
            vbi(&["run", deck, "--out", out.to_str().unwrap()])
        } else {
            vbi(&["check", deck])
        };
        let mut why = Vec::new();
        if code != c.exit {
            why.push(format!("exit {code}, expected {}", c.exit));
        }
        if err.contains("panicked") {
            why.push("panicked".into());
        }
        for e in &c.expect {
            if !err.contains(e.as_str()) {
                why.push(format!("no `{e}`"));
            }
        }
        if c.exit == 2 {
            // file and line: "<deck>:<line>:"
            let located = err.match_indices(&format!("{deck}:")).any(|(i, m)| {
                err[i + m.len()..]
                    .chars()
                    .next()
                    .is_some_and(|ch| ch.is_ascii_digit())
            });
            if !located {
                why.push("no file:line".into());
            }
            let (code, _, _) = vbi(&["run", deck, "--out", out.to_str().unwrap()]);
            if code != 2 || out.join("summary.json").exists() {
                why.push(format!("`vbi run` exit {code} or computed something"));
            }
        }
        if !why.is_empty() {
            failures.push(format!("{name}: {}\n{err}", why.join("; ")));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}
