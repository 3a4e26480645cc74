//! Fuzz target (issue 25): any bytes as a deck, and when it is accepted and small, its
//! analyses run: bounded transients with checkpoints, their outputs written, then a
//! restart from the last checkpoint, and the plots of the folder. Every step must answer
//! a result or an error, never panic, and write nothing outside its scratch folder.
//! Run: `./fuzz/run.sh 600 run` (from the repository root).
#![no_main]

use libfuzzer_sys::fuzz_target;
use vbi::analysis::{run_one_with, RunOptions};
use vbi::deck::Analysis;

/// Largest model and run kept (each input must stay fast under the sanitizer: a dense
/// eigen solve of a 400-element model took minutes there).
const MAX_ELEMENTS: i64 = 60;
const MAX_STEPS: f64 = 200.0;

/// Whether analysis `a` is small enough to run here.
fn small(a: &Analysis) -> bool {
    match a {
        Analysis::Transient {
            dt,
            duration,
            speeds_kmh,
            ..
        } => speeds_kmh.is_none() && duration / dt <= MAX_STEPS,
        Analysis::WheelsetOscillation { .. } | Analysis::Hunting { .. } => false,
        Analysis::Modal { damped, .. } => !damped,
        _ => true,
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(d) = vbi::deck::parse(text, "fuzz.toml") else {
        return;
    };
    if d.beam.iter().flat_map(|b| b.element_counts()).sum::<f64>() > MAX_ELEMENTS as f64
        || !d.analysis.iter().all(small)
    {
        return;
    }
    let dir = std::env::temp_dir().join(format!("vbi-fuzz-run-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    let mut opts = RunOptions {
        checkpoint_every: Some(97),
        restart: false,
        deck_hash: vbi::checkpoint::deck_hash(text),
        quiet: true,
        ..RunOptions::default()
    };
    for restart in [false, true] {
        opts.restart = restart;
        for a in &d.analysis {
            if let Ok(r) = run_one_with(&d, a, Some(&dir), &opts) {
                let _ = vbi::output::write_analysis(&dir, &r);
            }
        }
    }
    let _ = vbi::plot::plot_folder(&dir);
});
