//! `vbi._vbi`: the extension module under the Python package `vbi` (python/vbi/). It
//! passes deck text to the same library calls as the command line — `deck::parse` for
//! `vbi check`, `run::run_deck` for `vbi run`, `export::matrices` for `vbi export` — and
//! hands back plain data (strings, tuples, little-endian byte buffers) that the Python
//! side turns into exceptions, dicts, numpy arrays, DataFrames and scipy matrices.

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use std::path::Path;
use std::time::Duration;

/// One located problem of a deck: key path, line, column (1-based, when known), message.
type IssueRow = (String, Option<usize>, Option<usize>, String);

/// The deck's problems as `vbi check` finds them: `None` when it is valid, else the
/// whole message as the CLI prints it and the issues one by one.
#[pyfunction]
fn check(text: &str, name: &str) -> Option<(String, Vec<IssueRow>)> {
    let e = vbi::deck::parse(text, name).err()?;
    let issues = e
        .issues
        .iter()
        .map(|i| {
            let (line, col) = i.line_col.unzip();
            (
                i.key.to_string(),
                line,
                col,
                vbi::deck::compact_numbers(&i.message),
            )
        })
        .collect();
    Some((e.to_string(), issues))
}

/// Deck text (TOML) of a deck given as JSON (`Deck.from_dict`): a ValueError
/// `(key path, message)` for a value TOML cannot hold (None).
#[pyfunction]
fn toml_from_json(json: &str) -> PyResult<String> {
    let v: serde_json::Value =
        serde_json::from_str(json).map_err(|e| PyValueError::new_err(("", e.to_string())))?;
    let toml::Value::Table(t) = to_toml(&v, "")? else {
        return Err(PyValueError::new_err((
            "",
            "expected a dict of deck tables at the top level",
        )));
    };
    toml::to_string(&t).map_err(|e| PyValueError::new_err(("", e.to_string())))
}

/// A JSON value as TOML's, `key` naming it in errors.
fn to_toml(v: &serde_json::Value, key: &str) -> PyResult<toml::Value> {
    use serde_json::Value as J;
    let at = |k: &str| match key {
        "" => k.to_string(),
        _ => format!("{key}.{k}"),
    };
    Ok(match v {
        J::Null => {
            return Err(PyValueError::new_err((
                key.to_string(),
                "None has no TOML form: leave the key out for its default".to_string(),
            )))
        }
        J::Bool(b) => toml::Value::Boolean(*b),
        J::Number(n) => match n.as_i64() {
            Some(i) => toml::Value::Integer(i),
            None => toml::Value::Float(n.as_f64().unwrap_or(f64::NAN)),
        },
        J::String(s) => toml::Value::String(s.clone()),
        J::Array(a) => toml::Value::Array(
            a.iter()
                .enumerate()
                .map(|(i, x)| to_toml(x, &format!("{key}[{i}]")))
                .collect::<PyResult<_>>()?,
        ),
        J::Object(o) => toml::Value::Table(
            o.iter()
                .map(|(k, x)| Ok((k.clone(), to_toml(x, &at(k))?)))
                .collect::<PyResult<_>>()?,
        ),
    })
}

/// A run's request, owned so that it can run on its own thread.
struct Job {
    text: String,
    name: String,
    out: String,
    threads: Option<usize>,
    opts: vbi::analysis::RunOptions,
}

/// The exit status, summary.json (JSON text), tables, notes, warnings and errors of a run.
type Ran = (
    u8,
    String,
    Vec<String>,
    Vec<String>,
    Vec<String>,
    Vec<String>,
);

impl Job {
    /// Runs the deck as `vbi run` does, on a pool of `threads` threads when given.
    fn run(self) -> Result<Ran, String> {
        let mut said = vbi::run::Collected::default();
        let d = match vbi::deck::parse(&self.text, &self.name) {
            Ok(d) => d,
            Err(e) => {
                let code = vbi::run::exit::DECK;
                return Ok((
                    code,
                    "null".into(),
                    vec![],
                    vec![],
                    vec![],
                    vec![e.to_string()],
                ));
            }
        };
        let r = vbi::run::DeckRun {
            deck: &d,
            deck_path: Path::new(&self.name),
            deck_text: &self.text,
            out: Path::new(&self.out),
            shard: None,
            opts: &self.opts,
        };
        let outcome = match self.threads {
            Some(n) => rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| format!("cannot start {n} threads: {e}"))?
                .install(|| vbi::run::run_deck(&r, &mut said)),
            None => vbi::run::run_deck(&r, &mut said),
        };
        let summary = serde_json::to_string(&outcome.summary).expect("JSON of plain values");
        let vbi::run::Collected {
            tables,
            notes,
            warnings,
            errors,
        } = said;
        Ok((outcome.code, summary, tables, notes, warnings, errors))
    }
}

/// Runs a deck into `out` as `vbi run` does, on a thread of its own while this one, the
/// GIL released, looks for signals every 20 ms: a KeyboardInterrupt asks the run to stop
/// at the end of its step (as Ctrl-C does the CLI) and is raised once it has stopped,
/// its outputs written.
#[pyfunction]
#[pyo3(signature = (text, name, out, threads=None, progress=false, strict=false, checkpoint_every=None, restart=false))]
#[allow(clippy::too_many_arguments)] // the keyword arguments of Deck.run
fn run(
    py: Python<'_>,
    text: String,
    name: String,
    out: String,
    threads: Option<usize>,
    progress: bool,
    strict: bool,
    checkpoint_every: Option<usize>,
    restart: bool,
) -> PyResult<Ran> {
    let job = Job {
        text,
        name,
        out,
        threads,
        opts: vbi::analysis::RunOptions {
            checkpoint_every,
            restart,
            deck_hash: String::new(),
            strict,
            quiet: !progress,
            verbose: true,
        },
    };
    vbi::interrupt::clear();
    let worker = std::thread::spawn(move || job.run());
    let mut signal = None;
    while !worker.is_finished() {
        py.detach(|| std::thread::sleep(Duration::from_millis(20)));
        if signal.is_none() {
            if let Err(e) = py.check_signals() {
                vbi::interrupt::request();
                signal = Some(e);
            }
        }
    }
    let ran = py.detach(|| worker.join());
    vbi::interrupt::clear();
    let ran = ran
        .map_err(|_| PyRuntimeError::new_err("vbi: the run panicked (a bug: please report it)"))?
        .map_err(PyRuntimeError::new_err)?;
    match signal {
        Some(e) => Err(e),
        None => Ok(ran),
    }
}

/// K, M or C as CSC arrays: column pointers and row indices (little-endian i64) and
/// values (little-endian f64).
type Csc<'py> = (
    Bound<'py, PyBytes>,
    Bound<'py, PyBytes>,
    Bound<'py, PyBytes>,
);

/// The CSC arrays of a matrix of the model, as bytes.
fn csc<'py>(py: Python<'py>, a: &vbi::export::SpMat) -> Csc<'py> {
    let ints =
        |v: &[usize]| -> Vec<u8> { v.iter().flat_map(|&i| (i as i64).to_le_bytes()).collect() };
    let vals: Vec<u8> = a.val().iter().flat_map(|x| x.to_le_bytes()).collect();
    (
        PyBytes::new(py, &ints(a.symbolic().col_ptr())),
        PyBytes::new(py, &ints(a.symbolic().row_idx())),
        PyBytes::new(py, &vals),
    )
}

/// The model's K, M and C (CSC arrays) on its free DOFs, their order, and the DOF table
/// (dofs.csv's text) of `vbi export`; a ValueError with the message when the model
/// cannot be built.
#[pyfunction]
#[pyo3(signature = (text, name, analysis=None))]
fn matrices<'py>(
    py: Python<'py>,
    text: &str,
    name: &str,
    analysis: Option<&str>,
) -> PyResult<(usize, Csc<'py>, Csc<'py>, Csc<'py>, String)> {
    let d = vbi::deck::parse(text, name).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let m = vbi::export::matrices(&d, analysis).map_err(PyValueError::new_err)?;
    Ok((
        m.k.nrows(),
        csc(py, &m.k),
        csc(py, &m.m),
        csc(py, &m.c),
        m.dofs,
    ))
}

/// The module `vbi._vbi`.
#[pymodule]
fn _vbi(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(check, m)?)?;
    m.add_function(wrap_pyfunction!(toml_from_json, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(matrices, m)?)?;
    Ok(())
}
