//! Helpers shared by the integration tests.
#![allow(dead_code)]

use vbi::analysis::{run_one, Outcome};
use vbi::deck;

/// The text of an example deck.
pub fn example(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/examples/decks/{name}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .expect("example deck")
}

/// ω (rad/s) of every modal analysis of a deck text, in deck order.
pub fn modal_omegas(text: &str) -> Vec<(String, Vec<f64>)> {
    let d = deck::parse(text, "test.toml").unwrap_or_else(|e| panic!("{e}"));
    d.analysis
        .iter()
        .map(|a| {
            let r = run_one(&d, a).unwrap_or_else(|e| panic!("{e}"));
            match r.outcome {
                Outcome::Modal(m) => (r.name, m.omega()),
                Outcome::Static(_) => panic!("not modal"),
            }
        })
        .collect()
}

/// A deck text with every `elements = N` set to `n`.
pub fn with_elements(text: &str, n: usize) -> String {
    text.lines()
        .map(|l| {
            if l.trim_start().starts_with("elements =") {
                format!("elements = {n}")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Standard parameter set of the seed (§2.5.1): e = EI (N m²), m = ρA (kg/m), L (m).
pub const E: f64 = 4e6;
pub const M: f64 = 100.0;
pub const L: f64 = 10.0;
