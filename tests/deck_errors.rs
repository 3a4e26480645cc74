//! Bad decks: every case gives an error naming the file, the line, the key and what was
//! expected, a non-zero exit status (2) and no panic (issue 2, "Done means").

mod common;
use common::*;

/// Writes `text` as a deck, runs `vbi check` and `vbi run` on it, and checks the common
/// contract; returns the stderr of `check`.
fn rejected(test: &str, text: &str, line: usize, key: &str, expect: &str) -> String {
    let dir = scratch(test);
    let deck = dir.join("bad.toml");
    std::fs::write(&deck, text).unwrap();
    let deck_s = deck.to_str().unwrap();
    let (code, _, err) = vbi(&["check", deck_s]);
    assert_eq!(code, 2, "exit status of a bad deck; stderr: {err}");
    assert!(!err.contains("panicked"), "{err}");
    let located = format!("{deck_s}:{line}:");
    assert!(err.contains(&located), "expected `{located}` in: {err}");
    assert!(
        err.contains(&format!("key `{key}`")),
        "expected key `{key}` in: {err}"
    );
    assert!(err.contains(expect), "expected `{expect}` in: {err}");
    let out = dir.join("out");
    let (code, _, err_run) = vbi(&["run", deck_s, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2, "{err_run}");
    assert!(
        !out.join("summary.json").exists(),
        "nothing is computed from a bad deck"
    );
    err
}

/// The Case 1 deck with the first line starting with `prefix` replaced by `with`.
fn case1_with(prefix: &str, with: &str) -> String {
    replace_line(&example("ch2_case1.toml"), prefix, with)
}

/// `text` with its first line starting with `prefix` replaced by `with`.
fn replace_line(text: &str, prefix: &str, with: &str) -> String {
    let mut done = false;
    text.lines()
        .map(|l| {
            if !done && l.starts_with(prefix) {
                done = true;
                with.to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines()
        .position(|l| l.starts_with(needle))
        .expect("line present")
        + 1
}

#[test]
fn unknown_key_is_named_with_the_accepted_ones() {
    let t = case1_with("length = 10.0", "lenght = 10.0");
    rejected(
        "unknown",
        &t,
        line_of(&t, "lenght"),
        "beam[0].lenght",
        "unknown field `lenght`, expected one of",
    );
}

#[test]
fn missing_field_is_named() {
    let t = case1_with("elements = 100", "");
    rejected(
        "missing",
        &t,
        line_of(&t, "[[beam]]"),
        "beam[0]",
        "expected exactly one of `elements` (per span) or `element_size` (m)",
    );
}

#[test]
fn zero_length_is_rejected() {
    let t = case1_with("length = 10.0", "length = 0.0");
    rejected(
        "zero-length",
        &t,
        line_of(&t, "length = 0.0"),
        "beam[0].length",
        "expected a positive finite number (m), found 0",
    );
}

#[test]
fn negative_length_is_rejected() {
    let t = case1_with("length = 10.0", "length = -10.0");
    rejected(
        "neg-length",
        &t,
        line_of(&t, "length = -10"),
        "beam[0].length",
        "expected a positive finite number (m), found -10",
    );
}

#[test]
fn zero_young_modulus_is_rejected() {
    let t = case1_with("E = 1e10", "E = 0.0");
    rejected(
        "zero-e",
        &t,
        line_of(&t, "E = 0.0"),
        "section[0].E",
        "expected a positive finite number (Pa)",
    );
}

#[test]
fn negative_second_moment_is_rejected() {
    let t = case1_with("I = 4e-4", "I = -4e-4");
    rejected(
        "neg-i",
        &t,
        line_of(&t, "I = -4e-4"),
        "section[0].I",
        "expected a positive finite number (m^4)",
    );
}

#[test]
fn zero_mass_is_rejected() {
    // sections given directly by EI and m (kg/m)
    let t = case1_with("E = 1e10", "EI = 4e6");
    let t = replace_line(
        &replace_line(&replace_line(&t, "I = 4e-4", "m = 0.0"), "rho = 2000", ""),
        "A = 0.05",
        "",
    );
    rejected(
        "zero-m",
        &t,
        line_of(&t, "m = 0.0"),
        "section[0].m",
        "expected a positive finite number (kg/m), found 0",
    );
}

#[test]
fn negative_density_is_rejected() {
    let t = case1_with("rho = 2000", "rho = -2000");
    rejected(
        "neg-rho",
        &t,
        line_of(&t, "rho = -2000"),
        "section[0].rho",
        "expected a positive finite number (kg/m^3)",
    );
}

#[test]
fn nan_is_rejected() {
    let t = case1_with("E = 1e10", "E = nan");
    rejected(
        "nan",
        &t,
        line_of(&t, "E = nan"),
        "section[0].E",
        "found NaN",
    );
}

#[test]
fn layer_between_beams_of_different_length_is_rejected() {
    // the lower beam is the second `length = 10.0` line
    let text = example("ch2_case1.toml");
    let idx = text.match_indices("length = 10.0").nth(1).unwrap().0;
    let t = format!(
        "{}length = 12.0{}",
        &text[..idx],
        &text[idx + "length = 10.0".len()..]
    );
    let line = line_of(&t, "lower = \"lower\"");
    rejected(
        "layer-len",
        &t,
        line,
        "layer[0].lower",
        "a layer joins beams of equal length",
    );
}

#[test]
fn wrong_type_is_rejected() {
    let t = case1_with("length = 10.0", "length = \"ten\"");
    rejected(
        "type",
        &t,
        line_of(&t, "length = \"ten\""),
        "beam[0].length",
        "invalid type: string \"ten\", expected",
    );
}

#[test]
fn several_problems_are_reported_at_once() {
    let t = replace_line(
        &case1_with("length = 10.0", "length = -1.0"),
        "k = 1e5",
        "k = -1e5",
    );
    let err = rejected(
        "several",
        &t,
        line_of(&t, "length = -1.0"),
        "beam[0].length",
        "positive",
    );
    assert!(err.contains("key `layer[0].k`"), "{err}");
}

#[test]
fn unreadable_deck_is_an_error_not_a_panic() {
    let (code, _, err) = vbi(&["check", "/nonexistent/deck.toml"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("/nonexistent/deck.toml") && err.contains("cannot read the deck"),
        "{err}"
    );
}

#[test]
fn mechanism_is_named_by_beam_position_and_dof() {
    // both beams free-free with a layer: a singular K; the static analysis names the DOF
    let t = model_part(&example("ch2_case1.toml").replace("\"simply_supported\"", "\"free\""))
        + "[[load]]\ntype = \"point\"\nbeam = \"upper\"\nx = 5.0\nfz = -1e4\n\n[[analysis]]\nname = \"s\"\ntype = \"static\"\n";
    let (code, err, summary) = run_text("mechanism", &t);
    assert_eq!(code, 3, "{err}");
    assert!(
        err.contains("singular") && err.contains("beam \"") && err.contains("DOF"),
        "{err}"
    );
    let s = summary.expect("summary.json of a failed run");
    assert!(s["analyses"]["s"]["error"]
        .as_str()
        .unwrap()
        .contains("singular"));
}
