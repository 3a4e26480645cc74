//! The `vbi` command line.
//!
//! * `vbi run DECK --out DIR`: run every analysis of the deck; write DIR/summary.json and CSVs.
//! * `vbi verify DECK --out DIR`: FE against the exact double-beam solution; DIR/verify.json.
//! * `vbi plot DIR`: PNG and SVG plots of a results folder into DIR/plots.
//! * `vbi check DECK`: validate the deck only.
//!
//! Exit status: 0 success, 2 invalid deck or usage, 3 the model cannot be solved as asked
//! (a singular structure or mechanism, named by its DOFs), 4 output could not be written,
//! 5 `verify` found an error above the tolerance, 6 the solution diverged (not finite), 7
//! Newton or contact iterations did not converge, 8 the eigen solver did not converge,
//! 130 stopped by Ctrl-C (outputs so far kept valid).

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
    /// No progress bars and no result tables on stdout (warnings and errors still go to
    /// stderr; the files are the same).
    #[arg(long, short, global = true)]
    quiet: bool,
    /// Tell more on stderr: the deck, and every analysis' model size (DOFs, entries of
    /// K), steps or modes or speeds, warnings and wall time.
    #[arg(long, short, global = true, conflicts_with = "quiet")]
    verbose: bool,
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
        /// Write a checkpoint of each direct-integration transient analysis every N steps
        /// (OUT/<analysis>.checkpoint; removed when the analysis completes).
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
        checkpoint_every: Option<u64>,
        /// Resume transient analyses from their checkpoints in OUT (a run that was killed
        /// or stopped); the results equal those of an uninterrupted run bit for bit.
        #[arg(long)]
        restart: bool,
        /// Run shard I of N (1-based) of every speed sweep: its every N-th speed; the other
        /// analyses run in shard 1 only. `vbi merge` combines the shards' folders.
        #[arg(long, value_name = "I/N", value_parser = parse_shard)]
        shard: Option<(usize, usize)>,
        /// Treat the plausibility warnings (docs/diagnostics.md) as errors: an analysis
        /// that warns is recorded as failed (exit status 9), its files kept.
        #[arg(long)]
        strict: bool,
    },
    /// Combine the output folders of `vbi run --shard I/N` (one per shard) into the
    /// folder of the unsharded run: the same summary.json and envelope CSVs.
    Merge {
        /// The model deck the shards ran (as given to `vbi run`).
        deck: PathBuf,
        /// The merged output folder.
        #[arg(long, short)]
        out: PathBuf,
        /// The shards' output folders.
        #[arg(required = true)]
        shards: Vec<PathBuf>,
    },
    /// Run many single-span bridges through one template deck: each row of BRIDGES (CSV:
    /// name, span_m, mass_kg_m, EI_Nm2 or f1_hz, and optionally zeta and support) sets the
    /// template's first beam and its section; every bridge runs into OUT/bridges/<name>/
    /// and one table of their speed sweeps goes to OUT/batch.csv (docs/deck.md, "Batches
    /// of bridges").
    Batch {
        /// The template deck (TOML).
        template: PathBuf,
        /// The bridges (CSV, a header naming the columns).
        bridges: PathBuf,
        /// Output folder (created if missing).
        #[arg(long, short)]
        out: PathBuf,
        /// Run shard I of N (1-based): every N-th bridge from the I-th; `--merge` joins
        /// the shards' tables.
        #[arg(long, value_name = "I/N", value_parser = parse_shard)]
        shard: Option<(usize, usize)>,
        /// Instead of running, join the tables of these shards' output folders into
        /// OUT/batch.csv (the unsharded table, byte for byte).
        #[arg(long, num_args = 1.., value_name = "DIR")]
        merge: Vec<PathBuf>,
        /// Treat the plausibility warnings as errors (as `vbi run --strict`).
        #[arg(long)]
        strict: bool,
    },
    /// Solve a double-beam deck by FE and exactly and compare the frequencies.
    Verify {
        /// The model deck (TOML).
        deck: PathBuf,
        /// Output folder for verify.json (created if missing).
        #[arg(long, short)]
        out: PathBuf,
    },
    /// Plot the results in a folder written by `vbi run` (into DIR/plots, PNG and SVG).
    Plot {
        /// The results folder.
        dir: PathBuf,
    },
    /// Write the model's K, M and C (MatrixMarket) and its DOF numbering (dofs.csv).
    Export {
        /// The model deck (TOML).
        deck: PathBuf,
        /// Output folder (created if missing).
        #[arg(long, short)]
        out: PathBuf,
        /// The model as this analysis sees it (its layer overrides); default as defined.
        #[arg(long)]
        analysis: Option<String>,
    },
    /// Print the shell completion script for SHELL (bash, zsh, fish, elvish, powershell):
    /// e.g. `vbi completions bash > ~/.local/share/bash-completion/completions/vbi`.
    Completions {
        /// The shell.
        shell: clap_complete::Shell,
    },
    /// Print the man page (roff) of vbi, or with --out write it and one page per
    /// subcommand (vbi.1, vbi-run.1, …) into DIR: e.g.
    /// `vbi man --out ~/.local/share/man/man1`.
    Man {
        /// Folder for the pages (created if missing).
        #[arg(long, short)]
        out: Option<PathBuf>,
    },
    /// Print the deck's JSON Schema (draft 2020-12, generated from the deck types): for
    /// completion and checking in editors (docs/deck.md).
    Schema,
    /// Validate a deck without running it.
    Check {
        /// The model deck (TOML).
        deck: PathBuf,
    },
    /// Time the solver on this machine: assembly, factorisation, the per-step floor
    /// (substitution + K·x), a linear transient and the first modes of double-beam
    /// viaducts (0.5 m elements, 32 m spans); prints a Markdown table.
    Bench {
        /// Viaduct sizes in spans (about 255 DOFs per span), comma-separated.
        #[arg(long, value_delimiter = ',', default_values_t = [4usize, 39])]
        spans: Vec<usize>,
        /// Steps of the transient (Δt = 1e-4 s).
        #[arg(long, default_value_t = 5000, value_parser = clap::value_parser!(u64).range(1..))]
        steps: u64,
        /// Number of modes of the modal analysis.
        #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u64).range(1..))]
        modes: u64,
        /// Where the analyses write their files (default: a temporary folder).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Also time the EN HSLM check of examples/decks/hslm_32m.toml by the modal path
        /// (10 HSLM-A trains × 55 speeds over a 32 m girder).
        #[arg(long)]
        en_sweep: bool,
        /// Also time a batch of N single-span bridges (`vbi batch`: spans 10–50 m, f1 and
        /// damping by EN 1991-2) through examples/batch/hslm_template.toml.
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=100_000))]
        batch: Option<u64>,
    },
}

/// What `vbi bench` times besides the viaducts.
struct BenchExtras {
    /// The EN HSLM check of hslm_32m by modes.
    en_sweep: bool,
    /// A batch of this many bridges.
    batch: Option<usize>,
}

/// `vbi bench`: the table of [`vbi::bench`] on stdout, and with `en_sweep` the time of
/// the EN HSLM check by modes.
fn bench(
    spans: &[usize],
    (steps, modes): (usize, usize),
    out: Option<PathBuf>,
    extras: BenchExtras,
) -> ExitCode {
    let out = out.unwrap_or_else(|| std::env::temp_dir().join("vbi-bench"));
    if let Err(e) = std::fs::create_dir_all(&out) {
        let _ = writeln!(
            std::io::stderr(),
            "error: cannot create {}: {e}",
            out.display()
        );
        return ExitCode::from(EXIT_IO);
    }
    if let Some(bad) = spans.iter().find(|&&s| s == 0 || s > 100_000) {
        let _ = writeln!(
            std::io::stderr(),
            "error: --spans: expected 1 to 100000 spans, found {bad}"
        );
        return ExitCode::from(EXIT_DECK);
    }
    let mut rows = Vec::new();
    for &s in spans {
        let _ = writeln!(std::io::stderr(), "viaduct of {s} spans ...");
        rows.push(vbi::bench::measure(s, steps, modes, &out));
    }
    let mut stdout = std::io::stdout();
    let _ = writeln!(
        stdout,
        "vbi {} on {} threads; double-beam viaducts, 0.5 m elements, transient Δt = 1e-4 s (Newmark), modes by shift-invert Lanczos\n",
        env!("CARGO_PKG_VERSION"),
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
    if let Err(e) = vbi::bench::table(&rows, modes, &mut stdout) {
        let _ = writeln!(std::io::stderr(), "error: {e}");
        return ExitCode::from(EXIT_IO);
    }
    match bench_extras(&out, &extras, &mut stdout) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let _ = writeln!(std::io::stderr(), "error: {e}");
            ExitCode::from(EXIT_IO)
        }
    }
}

/// The EN sweep and the batch of `vbi bench`, their lines on `stdout`.
fn bench_extras(
    out: &std::path::Path,
    extras: &BenchExtras,
    stdout: &mut impl Write,
) -> Result<(), String> {
    if extras.en_sweep {
        let s = vbi::bench::en_sweep(&out.join("en_sweep"))
            .map_err(|e| format!("the EN sweep: {e}"))?;
        let _ = writeln!(
            stdout,
            "\nEN HSLM check by modes (hslm_32m: 32 m girder, 10 HSLM-A trains, 150–420 km/h): {} cases, {} modes, {:.2} s",
            s.cases, s.modes, s.seconds
        );
    }
    if let Some(n) = extras.batch {
        let b = vbi::bench::batch(&out.join("batch"), n).map_err(|e| format!("the batch: {e}"))?;
        let _ = writeln!(
            stdout,
            "\nbatch of {} single-span bridges × 10 HSLM-A trains × 55 speeds by modes: {} rows, {:.1} s ({:.3} s a bridge)",
            b.bridges,
            b.rows,
            b.seconds,
            b.seconds / b.bridges as f64
        );
    }
    Ok(())
}

use vbi::run::exit::{DECK as EXIT_DECK, IO as EXIT_IO, VERIFY as EXIT_VERIFY};

/// The command line's [`vbi::run::Listener`]: tables and notes on stdout (not with
/// `--quiet`; a closed stdout, as in `vbi run ... | head`, does not abort the run),
/// warnings and errors on stderr.
struct Terminal {
    quiet: bool,
}

impl vbi::run::Listener for Terminal {
    fn table(&mut self, text: &str) {
        if !self.quiet {
            let _ = std::io::stdout().write_all(text.as_bytes());
        }
    }

    fn note(&mut self, text: &str) {
        if !self.quiet {
            let _ = writeln!(std::io::stdout(), "{text}");
        }
    }

    fn warning(&mut self, text: &str) {
        eprintln!("warning: {text}");
    }

    fn error(&mut self, text: &str) {
        eprintln!("error: {text}");
    }

    fn detail(&mut self, text: &str) {
        eprintln!("vbi: {text}");
    }
}

/// `vbi run`: every analysis of the deck into `out` ([`vbi::run::run_deck`]).
fn run(
    deck_path: &std::path::Path,
    out: &std::path::Path,
    opts: analysis::RunOptions,
    shard: Option<(usize, usize)>,
) -> ExitCode {
    vbi::interrupt::install();
    let d = match load(deck_path) {
        Ok(d) => d,
        Err(code) => return code,
    };
    let deck_text = vbi::files::read_input(deck_path).unwrap_or_default();
    let r = vbi::run::DeckRun {
        deck: &d,
        deck_path,
        deck_text: &deck_text,
        out,
        shard,
        opts: &opts,
    };
    let mut terminal = Terminal { quiet: opts.quiet };
    ExitCode::from(vbi::run::run_deck(&r, &mut terminal).code)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.cmd {
        Cmd::Check { deck } => match load(&deck) {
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
            Err(code) => code,
        },
        Cmd::Run {
            deck,
            out,
            checkpoint_every,
            restart,
            shard,
            strict,
        } => run(
            &deck,
            &out,
            analysis::RunOptions {
                checkpoint_every: checkpoint_every.map(|n| n as usize),
                restart,
                deck_hash: String::new(),
                strict,
                quiet: cli.quiet,
                verbose: cli.verbose,
            },
            shard,
        ),
        Cmd::Merge { deck, out, shards } => merge(&deck, &out, &shards),
        Cmd::Batch {
            template,
            bridges,
            out,
            shard,
            merge,
            strict,
        } => {
            let opts = analysis::RunOptions {
                strict,
                ..Default::default()
            };
            let r = vbi::batch::BatchRun {
                template: &template,
                bridges: &bridges,
                out: &out,
                shard,
                opts: &opts,
            };
            batch(&r, &merge, cli.quiet)
        }
        Cmd::Bench {
            spans,
            steps,
            modes,
            out,
            en_sweep,
            batch,
        } => {
            let extras = BenchExtras {
                en_sweep,
                batch: batch.map(|n| n as usize),
            };
            bench(&spans, (steps as usize, modes as usize), out, extras)
        }
        Cmd::Verify { deck, out } => verify(&deck, &out),
        Cmd::Schema => {
            let text = serde_json::to_string_pretty(&deck::json_schema()).expect("JSON");
            let _ = writeln!(std::io::stdout(), "{text}");
            ExitCode::SUCCESS
        }
        Cmd::Completions { shell } => {
            use clap::CommandFactory;
            clap_complete::generate(shell, &mut Cli::command(), "vbi", &mut std::io::stdout());
            ExitCode::SUCCESS
        }
        Cmd::Man { out } => match man_pages(out.as_deref()) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("error: cannot write the man pages: {e}");
                ExitCode::from(1)
            }
        },
        Cmd::Export {
            deck,
            out,
            analysis,
        } => export(&deck, &out, analysis.as_deref()),
        Cmd::Plot { dir } => match lock(&dir).map(|_lock| vbi::plot::plot_folder(&dir)) {
            Err(code) => code,
            Ok(r) => match r {
                Ok(files) => {
                    let _ = writeln!(
                        std::io::stdout(),
                        "{} plots in {}",
                        files.len(),
                        dir.join("plots").display()
                    );
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(EXIT_IO)
                }
            },
        },
    }
}

/// Creates the output folder `out` (and its parents) and takes its lock
/// ([`vbi::run::open_out`]).
fn open_out(out: &std::path::Path) -> Result<vbi::files::FolderLock, ExitCode> {
    vbi::run::open_out(out).map_err(|e| {
        eprintln!("error: {e}");
        ExitCode::from(EXIT_IO)
    })
}

/// The lock of output folder `dir` (see [`vbi::files::FolderLock`]); exit status 4 when
/// another command holds it.
fn lock(dir: &std::path::Path) -> Result<vbi::files::FolderLock, ExitCode> {
    vbi::files::FolderLock::take(dir).map_err(|e| {
        eprintln!("error: {e}");
        ExitCode::from(EXIT_IO)
    })
}

/// Loads a deck, printing its errors; the exit code on failure.
fn load(path: &std::path::Path) -> Result<deck::Deck, ExitCode> {
    deck::load(path).map_err(|e| {
        eprintln!("error: {e}");
        ExitCode::from(EXIT_DECK)
    })
}

/// `vbi export`: the matrices and the DOF table in `out` ([`vbi::export`]).
fn export(deck_path: &std::path::Path, out: &std::path::Path, analysis: Option<&str>) -> ExitCode {
    let d = match load(deck_path) {
        Ok(d) => d,
        Err(code) => return code,
    };
    if let Some(name) = analysis.filter(|n| d.analysis.iter().all(|a| a.name() != *n)) {
        eprintln!(
            "error: {}: --analysis: the deck has no analysis \"{name}\"",
            deck_path.display()
        );
        return ExitCode::from(EXIT_DECK);
    }
    let _lock = match open_out(out) {
        Ok(l) => l,
        Err(code) => return code,
    };
    match vbi::export::export(&d, analysis, out) {
        Ok(e) => {
            let _ = writeln!(
                std::io::stdout(),
                "{}: {} DOFs, {} entries in K; wrote {} in {}",
                deck_path.display(),
                e.dofs,
                e.nnz,
                e.files.join(", "),
                out.display()
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {}: {e}", deck_path.display());
            ExitCode::from(EXIT_IO)
        }
    }
}

/// Default relative tolerance of `vbi verify`.
const VERIFY_TOLERANCE: f64 = 1e-4;

fn verify(deck_path: &std::path::Path, out: &std::path::Path) -> ExitCode {
    let d = match load(deck_path) {
        Ok(d) => d,
        Err(code) => return code,
    };
    let tol = d.verify.as_ref().map_or(VERIFY_TOLERANCE, |v| v.tolerance);
    let mut results = serde_json::Map::new();
    let mut passed = true;
    let mut stdout = std::io::stdout();
    for a in d
        .analysis
        .iter()
        .filter(|a| matches!(a, deck::Analysis::Modal { .. }))
    {
        let v = match vbi::verify::verify_one(&d, a) {
            Ok(v) => v,
            Err(e) => {
                eprintln!(
                    "error: {}: analysis \"{}\": {e}",
                    deck_path.display(),
                    a.name()
                );
                return ExitCode::from(EXIT_DECK);
            }
        };
        let (ok, worst) = v.verdict(tol);
        passed &= ok;
        let _ = write!(stdout, "{}", v.table(tol));
        let (od_exact, od_fe) = v.over_damped_counts;
        results.insert(
            v.analysis.clone(),
            serde_json::json!({
                "modes": v.modes.iter().map(|m| serde_json::json!({
                    "mode": m.mode, "fe_omega_rad_s": m.fe, "exact_omega_rad_s": m.exact,
                    "fe_freq_hz": m.fe / std::f64::consts::TAU, "exact_freq_hz": m.exact / std::f64::consts::TAU,
                    "rel_error": m.rel_error})).collect::<Vec<_>>(),
                "over_damped": v.over_damped.iter().map(|m| serde_json::json!({
                    "mode": m.mode, "fe_decay_rate_1_s": m.fe, "exact_decay_rate_1_s": m.exact,
                    "rel_error": m.rel_error})).collect::<Vec<_>>(),
                "max_rel_error": worst,
                "cut_rad_s": v.cut,
                "exact_count_below_cut": v.exact_count_below_cut,
                "fe_count_below_cut": v.modes.len(),
                "over_damped_exact_count_below_cut": od_exact,
                "over_damped_fe_count_below_cut": od_fe,
                "passed": ok,
            }),
        );
    }
    if results.is_empty() {
        eprintln!(
            "error: {}: no modal analysis to verify",
            deck_path.display()
        );
        return ExitCode::from(EXIT_DECK);
    }
    let summary = serde_json::json!({
        "deck": deck_path.display().to_string(),
        "tolerance": tol,
        "passed": passed,
        "analyses": results,
    });
    if let Err(e) = std::fs::create_dir_all(out).and_then(|_| {
        output::write_atomic(
            &out.join("verify.json"),
            &serde_json::to_string_pretty(&summary).expect("JSON"),
        )
    }) {
        eprintln!(
            "error: cannot write {}: {e}",
            out.join("verify.json").display()
        );
        return ExitCode::from(EXIT_IO);
    }
    if passed {
        ExitCode::SUCCESS
    } else {
        eprintln!(
            "error: {}: FE and exact frequencies differ beyond the tolerance {tol:e}",
            deck_path.display()
        );
        ExitCode::from(EXIT_VERIFY)
    }
}

/// "I/N" with 1 ≤ I ≤ N.
fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let (i, n) = s
        .split_once('/')
        .ok_or_else(|| format!("expected I/N (shard I of N), found \"{s}\""))?;
    let (i, n): (usize, usize) = (
        i.trim()
            .parse()
            .map_err(|_| format!("expected a shard number, found \"{i}\""))?,
        n.trim()
            .parse()
            .map_err(|_| format!("expected a shard count, found \"{n}\""))?,
    );
    if i < 1 || i > n {
        return Err(format!("expected 1 ≤ I ≤ N, found {i}/{n}"));
    }
    Ok((i, n))
}

/// Copies the regular files of `from` (not its summary and report) into `to`, and the
/// files of its sub-folders named in `folders`.
fn copy_outputs(
    from: &std::path::Path,
    to: &std::path::Path,
    folders: &[String],
) -> std::io::Result<()> {
    std::fs::create_dir_all(to)?;
    for e in std::fs::read_dir(from)? {
        let p = e?.path();
        let name = p
            .file_name()
            .unwrap_or_default()
            .to_string_lossy()
            .to_string();
        let skip = ["summary.json", "report.md", ".vbi.lock"];
        if p.is_file() && !skip.contains(&name.as_str()) {
            vbi::files::refuse_link(&p)?;
            std::io::copy(
                &mut std::fs::File::open(&p)?,
                &mut vbi::files::create(&to.join(&name))?,
            )?;
        } else if p.is_dir() && folders.contains(&name) {
            vbi::files::refuse_link(&to.join(&name))?;
            copy_outputs(&p, &to.join(&name), &[])?;
        }
    }
    Ok(())
}

/// `vbi batch`: the bridges through the template ([`vbi::batch::run`]), or the shards'
/// tables joined ([`vbi::batch::merge`]); a line on what was done, and the exit status
/// of the last failure.
fn batch(r: &vbi::batch::BatchRun, shards: &[PathBuf], quiet: bool) -> ExitCode {
    vbi::interrupt::install();
    let _lock = match open_out(r.out) {
        Ok(l) => l,
        Err(code) => return code,
    };
    if !shards.is_empty() {
        return match vbi::batch::merge(r.bridges, r.out, shards) {
            Ok(n) => {
                if !quiet {
                    println!(
                        "batch: {n} bridges from {} shards into {}",
                        shards.len(),
                        r.out.join("batch.csv").display()
                    );
                }
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(EXIT_IO)
            }
        };
    }
    match vbi::batch::run(r) {
        Ok(o) => {
            let failed = o.rows.iter().filter(|row| !row[row.len() - 1].is_empty());
            for row in failed.clone() {
                eprintln!("error: bridge \"{}\": {}", row[0], row[row.len() - 1]);
            }
            if !quiet {
                println!("{}", vbi::batch::described(&o));
            }
            ExitCode::from(o.code)
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(EXIT_DECK)
        }
    }
}

fn merge(deck_path: &std::path::Path, out: &std::path::Path, shards: &[PathBuf]) -> ExitCode {
    let d = match load(deck_path) {
        Ok(d) => d,
        Err(code) => return code,
    };
    let _lock = match open_out(out) {
        Ok(l) => l,
        Err(code) => return code,
    };
    let hash = vbi::checkpoint::deck_hash(&vbi::files::read_input(deck_path).unwrap_or_default());
    let mut summaries = Vec::new();
    for dir in shards {
        let path = dir.join("summary.json");
        match vbi::files::read_input(&path)
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).map_err(|e| e.to_string()))
        {
            Ok(s) if s["deck_sha256"] != hash.as_str() => {
                eprintln!(
                    "error: the shard {} was run from another deck (deck_sha256 {} differs from {hash} of {}); merge only the shards of this deck",
                    dir.display(),
                    s["deck_sha256"],
                    deck_path.display()
                );
                return ExitCode::from(EXIT_DECK);
            }
            Ok(s) => summaries.push(s),
            Err(e) => {
                eprintln!(
                    "error: cannot read the shard summary {}: {e}",
                    path.display()
                );
                return ExitCode::from(EXIT_IO);
            }
        }
    }
    // shard 1 ran everything that is not a sweep
    let first = summaries
        .iter()
        .position(|s| {
            s["analyses"]
                .as_object()
                .is_some_and(|a| a.values().any(|e| e["shard"][0] == 1))
        })
        .unwrap_or(0);
    let sweeps: Vec<String> = d
        .analysis
        .iter()
        .filter(|a| {
            matches!(
                a,
                deck::Analysis::Transient {
                    speeds_kmh: Some(_),
                    ..
                }
            )
        })
        .map(|a| format!("{}_sweep", a.name()))
        .collect();
    for dir in shards {
        if let Err(e) = copy_outputs(dir, out, &sweeps) {
            eprintln!(
                "error: cannot copy {} into {}: {e}",
                dir.display(),
                out.display()
            );
            return ExitCode::from(EXIT_IO);
        }
    }
    let mut analyses = serde_json::Map::new();
    for a in &d.analysis {
        let name = a.name();
        let entry = match a {
            deck::Analysis::Transient {
                speeds_kmh: Some(range),
                ..
            } => {
                let parts: Vec<&serde_json::Value> =
                    summaries.iter().map(|s| &s["analyses"][name]).collect();
                match vbi::sweep::merge(&d, a, *range, out, &parts) {
                    Ok(f) => f.entry,
                    Err(e) => {
                        eprintln!("error: {}: {e}", deck_path.display());
                        return ExitCode::from(EXIT_DECK);
                    }
                }
            }
            _ => summaries[first]["analyses"][name].clone(),
        };
        analyses.insert(name.to_string(), entry);
    }
    let mut summary = summaries[first].clone();
    summary["analyses"] = serde_json::Value::Object(analyses);
    if let Err(e) = vbi::run::write_summary(out, &summary) {
        eprintln!("error: {e}");
        return ExitCode::from(EXIT_IO);
    }
    let _ = writeln!(
        std::io::stdout(),
        "merged {} shards into {}",
        shards.len(),
        out.display()
    );
    ExitCode::SUCCESS
}

/// The man pages (clap_mangen): vbi.1 to stdout, or vbi.1 and vbi-SUB.1 for every
/// subcommand into `out`.
fn man_pages(out: Option<&std::path::Path>) -> std::io::Result<()> {
    use clap::CommandFactory;
    let cmd = Cli::command();
    let Some(dir) = out else {
        return clap_mangen::Man::new(cmd).render(&mut std::io::stdout());
    };
    std::fs::create_dir_all(dir)?;
    let mut pages = vec![("vbi".to_string(), cmd.clone())];
    for sub in cmd.get_subcommands().filter(|s| s.get_name() != "help") {
        let name = format!("vbi-{}", sub.get_name());
        let page = sub
            .clone()
            .display_name(&name)
            .bin_name(format!("vbi {}", sub.get_name()));
        pages.push((name, page));
    }
    for (name, page) in pages {
        let mut text = Vec::new();
        let source = format!("vbi {}", env!("CARGO_PKG_VERSION"));
        clap_mangen::Man::new(page)
            .title(name.clone())
            .source(source)
            .render(&mut text)?;
        std::fs::write(dir.join(format!("{name}.1")), text)?;
    }
    Ok(())
}
