//! The `vbi` command line.
//!
//! * `vbi run DECK --out DIR`: run every analysis of the deck; write DIR/summary.json and CSVs.
//! * `vbi check DECK`: validate the deck only.
//!
//! Exit status: 0 success, 2 invalid deck or usage, 3 an analysis failed (numerical cause
//! named), 4 output could not be written.

use clap::{Parser, Subcommand};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use vbi::{analysis, deck, output};

#[derive(Parser)]
#[command(
    name = "vbi",
    version,
    about = "Finite-element dynamics of railway vehicle–track–bridge systems"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run every analysis of a deck.
    Run {
        /// The model deck (TOML).
        deck: PathBuf,
        /// Output folder (created if missing).
        #[arg(long, short)]
        out: PathBuf,
    },
    /// Validate a deck without running it.
    Check {
        /// The model deck (TOML).
        deck: PathBuf,
    },
}

const EXIT_DECK: u8 = 2;
const EXIT_SOLVE: u8 = 3;
const EXIT_IO: u8 = 4;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.cmd {
        Cmd::Check { deck } => match deck::load(&deck) {
            Ok(d) => {
                let _ = writeln!(
                    std::io::stdout(),
                    "{}: valid ({} beams, {} layers, {} analyses)",
                    deck.display(),
                    d.beam.len(),
                    d.layer.len(),
                    d.analysis.len()
                );
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(EXIT_DECK)
            }
        },
        Cmd::Run { deck, out } => run(&deck, &out),
    }
}

fn run(deck_path: &std::path::Path, out: &std::path::Path) -> ExitCode {
    let d = match deck::load(deck_path) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(EXIT_DECK);
        }
    };
    if let Err(e) = std::fs::create_dir_all(out) {
        eprintln!(
            "error: cannot create the output folder {}: {e}",
            out.display()
        );
        return ExitCode::from(EXIT_IO);
    }
    let mut analyses = serde_json::Map::new();
    let mut code = ExitCode::SUCCESS;
    for a in &d.analysis {
        match analysis::run_one(&d, a) {
            Ok(r) => {
                // a closed stdout (vbi run ... | head) must not abort the run
                let _ = std::io::stdout().write_all(output::table(&r).as_bytes());
                for w in &r.warnings {
                    eprintln!("warning: analysis \"{}\": {w}", r.name);
                }
                match output::write_analysis(out, &r) {
                    Ok(v) => {
                        analyses.insert(r.name.clone(), v);
                    }
                    Err(e) => {
                        eprintln!(
                            "error: cannot write the results of \"{}\" in {}: {e}",
                            r.name,
                            out.display()
                        );
                        return ExitCode::from(EXIT_IO);
                    }
                }
            }
            Err(e) => {
                eprintln!("error: {}: {e}", deck_path.display());
                analyses.insert(
                    a.name().to_string(),
                    serde_json::json!({"error": e.message}),
                );
                code = ExitCode::from(EXIT_SOLVE);
            }
        }
    }
    let summary = serde_json::json!({
        "vbi_version": env!("CARGO_PKG_VERSION"),
        "deck": deck_path.display().to_string(),
        "title": d.title,
        "units": "SI (N, m, kg, s); omega in rad/s, freq in Hz",
        "analyses": analyses,
    });
    let text = serde_json::to_string_pretty(&summary).expect("JSON of plain values");
    if let Err(e) = output::write_atomic(&out.join("summary.json"), &text) {
        eprintln!(
            "error: cannot write {}: {e}",
            out.join("summary.json").display()
        );
        return ExitCode::from(EXIT_IO);
    }
    code
}
