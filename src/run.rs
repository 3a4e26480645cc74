//! Running a whole deck: every analysis in order, the study, summary.json, the plots and
//! report.md, the stale files of an earlier run named — what `vbi run` does, shared by
//! the command line and the Python package (`python/`), which differ only in how they
//! pass on what a run tells as it goes ([`Listener`]).

use crate::analysis::{self, Failure, RunOptions};
use crate::deck::{self, Deck};
use crate::output;
use std::path::Path;

/// The exit statuses of `vbi` (docs/reliability.md); the Python package raises one
/// exception class per status.
pub mod exit {
    use crate::analysis::Failure;

    /// Success.
    pub const OK: u8 = 0;
    /// An invalid deck or usage.
    pub const DECK: u8 = 2;
    /// The model cannot be solved as asked (singular, a mechanism, a failed study).
    pub const SOLVE: u8 = 3;
    /// Output could not be written.
    pub const IO: u8 = 4;
    /// `vbi verify` found an error above the tolerance.
    pub const VERIFY: u8 = 5;
    /// `vbi run --strict`: an analysis gave implausible results.
    pub const IMPLAUSIBLE: u8 = 9;

    /// The exit status of a failed analysis, by class.
    pub fn of(kind: Failure) -> u8 {
        match kind {
            Failure::Model => SOLVE,
            Failure::Output => IO,
            Failure::Diverged => 6,
            Failure::NotConverged => 7,
            Failure::Eigen => 8,
            Failure::Interrupted => 130,
        }
    }
}

/// What a run tells as it goes: the CLI prints it (tables and notes on stdout, warnings
/// and errors on stderr), the Python package collects it.
pub trait Listener {
    /// The result table of a finished analysis.
    fn table(&mut self, text: &str);
    /// A line of progress (the study's time).
    fn note(&mut self, text: &str);
    /// A plausibility warning, or a non-fatal note on the files (`warning: ` follows).
    fn warning(&mut self, text: &str);
    /// An error: an analysis, the study or an output failed (`error: ` follows).
    fn error(&mut self, text: &str);
    /// The deck, and each analysis' model size, steps and wall time: told only when the
    /// run is `verbose`.
    fn detail(&mut self, text: &str);
}

/// A [`Listener`] that keeps what it is told (the Python package, `vbi bench`).
#[derive(Default, Debug)]
pub struct Collected {
    /// The result tables.
    pub tables: Vec<String>,
    /// Notes and (verbose) details.
    pub notes: Vec<String>,
    /// Warnings.
    pub warnings: Vec<String>,
    /// Errors.
    pub errors: Vec<String>,
}

impl Listener for Collected {
    fn table(&mut self, text: &str) {
        self.tables.push(text.to_string());
    }
    fn note(&mut self, text: &str) {
        self.notes.push(text.to_string());
    }
    fn warning(&mut self, text: &str) {
        self.warnings.push(text.to_string());
    }
    fn error(&mut self, text: &str) {
        self.errors.push(text.to_string());
    }
    fn detail(&mut self, text: &str) {
        self.notes.push(text.to_string());
    }
}

/// One run of a deck: the validated deck, its file and text, where it writes, the shard
/// of its sweeps it takes and how it runs.
#[derive(Copy, Clone)]
pub struct DeckRun<'a> {
    /// The validated deck.
    pub deck: &'a Deck,
    /// The deck's file as given (messages and summary.json name it).
    pub deck_path: &'a Path,
    /// The deck's text (its hash is in summary.json and the checkpoints).
    pub deck_text: &'a str,
    /// The output folder (created if missing).
    pub out: &'a Path,
    /// Shard I of N of the speed sweeps (`vbi run --shard`).
    pub shard: Option<(usize, usize)>,
    /// Checkpoints, restarts, strictness, quiet.
    pub opts: &'a RunOptions,
}

/// What a run left: summary.json's content and the exit status ([`exit`]).
pub struct Outcome {
    /// summary.json as written.
    pub summary: serde_json::Value,
    /// The exit status: [`exit::OK`] or the class of the last failure.
    pub code: u8,
}

/// Creates the output folder `out` (and its parents) and takes its lock.
pub fn open_out(out: &Path) -> Result<crate::files::FolderLock, String> {
    std::fs::create_dir_all(out)
        .map_err(|e| format!("cannot create the output folder {}: {e}", out.display()))?;
    crate::files::FolderLock::take(out)
}

/// Runs every analysis of the deck and its study into `r.out` (locked while it runs),
/// writes summary.json and report.md (and the plots the deck asks for); a failure of an
/// analysis is told to `listen`, recorded in the summary and sets the exit status, and
/// the other analyses still run (not after Ctrl-C).
pub fn run_deck(r: &DeckRun, listen: &mut dyn Listener) -> Outcome {
    let _lock = match open_out(r.out) {
        Ok(l) => l,
        Err(e) => {
            listen.error(&e);
            return failed(exit::IO);
        }
    };
    let mut opts = r.opts.clone();
    opts.deck_hash = crate::checkpoint::deck_hash(r.deck_text);
    let r = DeckRun { opts: &opts, ..*r };
    if opts.verbose {
        listen.detail(&format!(
            "{}: {} beams, {} layers, {} analyses; {} threads; into {}",
            r.deck_path.display(),
            r.deck.beam.len(),
            r.deck.layer.len(),
            r.deck.analysis.len(),
            rayon::current_num_threads(),
            r.out.display()
        ));
    }
    // an earlier run's summary: the files this run does not rewrite are named after it
    // (not on a restart, which continues the earlier run and keeps its VTK frames)
    let started = crate::files::clock_of(r.out).unwrap_or_else(|_| std::time::SystemTime::now());
    let earlier = !opts.restart && r.out.join("summary.json").is_file();
    let Analysed {
        analyses,
        ran,
        records,
        mut code,
    } = run_analyses(&r, listen);
    let mut summary = serde_json::json!({
        "vbi_version": env!("CARGO_PKG_VERSION"),
        "deck": r.deck_path.display().to_string(),
        "deck_sha256": opts.deck_hash,
        "seeds": output::seeds(r.deck),
        "title": r.deck.title,
        "units": "SI (N, m, kg, s); omega in rad/s, freq in Hz",
        "analyses": analyses,
    });
    let study_text = run_study(&r, &records, (&mut summary, &mut code), listen);
    let written = write_summary(r.out, &summary)
        .and_then(|()| write_report(&r, (&summary, &ran), &study_text))
        .and_then(|()| match earlier {
            true => name_stale_files(r.out, started, &mut summary, listen),
            false => Ok(()),
        });
    if let Err(e) = written {
        listen.error(&e);
        code = exit::IO;
    }
    Outcome { summary, code }
}

/// The outcome of a run that wrote nothing.
fn failed(code: u8) -> Outcome {
    Outcome {
        summary: serde_json::Value::Null,
        code,
    }
}

/// Writes OUT/summary.json (atomically).
pub fn write_summary(out: &Path, summary: &serde_json::Value) -> Result<(), String> {
    let text = serde_json::to_string_pretty(summary).expect("JSON of plain values");
    let path = out.join("summary.json");
    output::write_atomic(&path, &text).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// The files of an earlier run in `out` that this run (started at `started`) did not
/// rewrite: left in place (they may be the user's), named in a warning and in
/// summary.json's `stale_files` (docs/reliability.md).
fn name_stale_files(
    out: &Path,
    started: std::time::SystemTime,
    summary: &mut serde_json::Value,
    listen: &mut dyn Listener,
) -> Result<(), String> {
    let stale = crate::files::stale_files(out, started);
    if stale.is_empty() {
        return Ok(());
    }
    let names: Vec<String> = stale.iter().map(|p| p.display().to_string()).collect();
    let shown = names
        .iter()
        .take(10)
        .cloned()
        .collect::<Vec<_>>()
        .join(", ");
    listen.warning(&format!(
        "{} file(s) in {} are from an earlier run and were not rewritten by this one: {shown}{}; they do not belong to these results (remove them, or run into a fresh folder)",
        names.len(),
        out.display(),
        if names.len() > 10 { ", …" } else { "" }
    ));
    summary["stale_files"] = serde_json::json!(names);
    write_summary(out, summary)
}

/// What the analyses of a run left: the summary entries, what ran (for the report), the
/// records the study reads and the exit status.
struct Analysed {
    analyses: serde_json::Map<String, serde_json::Value>,
    ran: Vec<crate::report::Ran>,
    records: crate::study::Records,
    code: u8,
}

/// Runs every analysis of the deck by its type, telling its table and warnings and
/// recording its entry; a failed analysis is told and recorded, Ctrl-C stops the loop.
fn run_analyses(r: &DeckRun, listen: &mut dyn Listener) -> Analysed {
    let ctx = analysis::Context {
        deck: r.deck,
        out: r.out,
        opts: r.opts,
        shard: r.shard,
    };
    let mut done = Analysed {
        analyses: serde_json::Map::new(),
        ran: Vec::new(),
        records: Default::default(),
        code: exit::OK,
    };
    for a in &r.deck.analysis {
        let kind = analysis::type_of(a);
        // a shard other than the first runs its share of the sweeps only
        if r.shard.is_some_and(|(i, _)| i != 1) && !kind.sharded() {
            continue;
        }
        let clock = std::time::Instant::now();
        let name = a.name().to_string();
        let table = match kind.run(&ctx, a) {
            Ok(f) => {
                listen.table(&f.table);
                let strict = r.opts.strict;
                for w in &f.warnings {
                    let w = format!("analysis \"{name}\": {}", deck::compact_numbers(w));
                    match strict {
                        true => listen.error(&w),
                        false => listen.warning(&w),
                    }
                }
                let mut entry = f.entry;
                if strict && !f.warnings.is_empty() {
                    // its results stay (files and entry): the warnings make it fail
                    let listed = f.warnings.join("; ");
                    entry["error"] = serde_json::json!(format!(
                        "implausible results (--strict): {}",
                        deck::compact_numbers(&listed)
                    ));
                    done.code = exit::IMPLAUSIBLE;
                }
                if r.opts.verbose {
                    listen.detail(&described(&name, &entry, clock.elapsed().as_secs_f64()));
                }
                done.analyses.insert(name.clone(), entry);
                done.records.insert(name.clone(), f.record);
                f.table
            }
            Err(mut e) => {
                e.message = deck::compact_numbers(&e.message);
                listen.error(&format!("{}: {e}", r.deck_path.display()));
                done.analyses
                    .insert(e.analysis.clone(), serde_json::json!({"error": e.message}));
                done.code = exit::of(e.kind);
                if e.kind == Failure::Interrupted {
                    done.ran.push(ran(name, clock, String::new()));
                    break;
                }
                String::new()
            }
        };
        done.ran.push(ran(name, clock, table));
    }
    done
}

/// What `--verbose` tells of a finished analysis, from its summary entry: type, model
/// size, steps or modes or speeds, wall time.
fn described(name: &str, entry: &serde_json::Value, wall_s: f64) -> String {
    let mut parts = Vec::new();
    let m = &entry["model"];
    if let (Some(dofs), Some(nnz)) = (m["dofs"].as_u64(), m["nnz"].as_u64()) {
        parts.push(format!("{dofs} DOFs, {nnz} entries in K"));
    }
    if let Some(n) = entry["vehicle"]["dofs"].as_u64() {
        let iterations = entry["vehicle"]["contact_iterations_max"]
            .as_u64()
            .unwrap_or(0);
        parts.push(format!(
            "{n} vehicle DOFs, at most {iterations} contact iterations a step"
        ));
    }
    if let (Some(steps), Some(dt)) = (entry["steps"].as_u64(), entry["dt_s"].as_f64()) {
        parts.push(format!("{steps} steps of {dt:e} s"));
    }
    let round_off = &entry["round_off"];
    if let (Some(form), Some(loss)) = (
        round_off["products"].as_str(),
        round_off["products_loss_estimate"].as_f64(),
    ) {
        parts.push(format!("K u, C v: {form} (ε κ = {loss:.1e})"));
    }
    if let Some(n) = entry["modal"]["modes"].as_u64() {
        parts.push(format!("{n} modes superposed"));
    }
    if let Some(n) = entry["n_modes"].as_u64() {
        let method = entry["method"].as_str().unwrap_or("");
        parts.push(format!("{n} modes ({method})"));
    }
    if let Some(n) = entry["speeds"].as_u64() {
        parts.push(format!("{n} speeds"));
    }
    let warned = entry["warnings"].as_array().map_or(0, Vec::len);
    parts.push(format!("{warned} warnings"));
    format!(
        "analysis \"{name}\" ({}): {}; {wall_s:.3} s",
        entry["type"].as_str().unwrap_or("?"),
        parts.join("; ")
    )
}

/// The report's line of an analysis that ran since `clock`.
fn ran(name: String, clock: std::time::Instant, table: String) -> crate::report::Ran {
    crate::report::Ran {
        name,
        wall_s: clock.elapsed().as_secs_f64(),
        table,
    }
}

/// The deck's study (not in a shard, nor after Ctrl-C) into the summary; returns its
/// report text. A failed study is told and recorded and sets the exit status.
fn run_study(
    r: &DeckRun,
    records: &crate::study::Records,
    (summary, code): (&mut serde_json::Value, &mut u8),
    listen: &mut dyn Listener,
) -> String {
    let Some(spec) = r
        .deck
        .study
        .as_ref()
        .filter(|_| !crate::interrupt::requested() && r.shard.is_none())
    else {
        return String::new();
    };
    let clock = std::time::Instant::now();
    let input = crate::study::StudyInput {
        deck: r.deck,
        deck_path: r.deck_path,
        deck_text: r.deck_text,
        records,
        out: r.out,
    };
    match crate::study::run(spec, &input) {
        Ok(s) => {
            summary["study"] = s.summary;
            listen.note(&format!(
                "study: {:.2} s, findings in report.md and summary.json",
                clock.elapsed().as_secs_f64()
            ));
            s.markdown
        }
        Err(e) => {
            listen.error(&format!("{}: study: {e}", r.deck_path.display()));
            summary["study"] = serde_json::json!({ "error": e });
            // a Ctrl-C during the study's reruns is an interruption, not a model fault
            *code = if crate::interrupt::requested() {
                exit::of(Failure::Interrupted)
            } else {
                exit::SOLVE
            };
            String::new()
        }
    }
}

/// The plots (when the deck asks for them) and report.md.
fn write_report(
    r: &DeckRun,
    (summary, ran): (&serde_json::Value, &[crate::report::Ran]),
    study_text: &str,
) -> Result<(), String> {
    let mut plots = Vec::new();
    if r.deck.output.as_ref().is_some_and(|o| o.plots) {
        plots = crate::plot::plot_folder(r.out).map_err(|e| format!("plots: {e}"))?;
    }
    let report = crate::report::text(
        r.deck_path,
        r.deck_text,
        summary,
        ran,
        &plots,
        r.out,
        study_text,
    );
    let path = r.out.join("report.md");
    output::write_atomic(&path, &report)
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}
