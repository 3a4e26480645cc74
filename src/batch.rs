//! Many bridges through one template deck (`vbi batch`, issue 24, point 3): a table of
//! bridges (span or spans, mass per metre, EI or f₁, damping, supports) read from a
//! CSV file; each bridge is the template with its first beam and that beam's section
//! set from its row, run as `vbi run` runs a deck into `OUT/bridges/<name>/`, and the
//! results of every bridge's speed sweeps gathered into one table, `OUT/batch.csv`: per
//! bridge, analysis (train) and output point the peak displacement and (filtered) deck
//! acceleration with their speeds, the DAF, the EN verdicts and f₁. Bridges run in
//! parallel (rayon), each sweep's speeds too; `--shard I/N` runs every N-th bridge and
//! [`merge`] joins the shards' tables into the unsharded one, byte for byte.
//!
//! What a row sets (docs/deck.md, "Batches of bridges"): `span_m` the beam's `length`
//! (or `spans_m`, its `spans`: a girder continuous over simply supported piers);
//! `mass_kg_m` the section's `A = m/ρ` (ρ the template's); `EI_Nm2` the section's
//! `I = EI/E`, or `f1_hz` EI from the first bending frequency of the supports,
//! f₁ = λ₁²/(2πL²) √(EI/m) (λ₁ = π simply supported, 4.730 clamped at both ends; Blevins
//! 1979, Table 8-1); `support` both ends (`simply_supported`, the default, or `clamped`);
//! `zeta` every analysis' Rayleigh damping, ζ at f₁ and at f₃ = (λ₃/λ₁)² f₁ (the
//! template's own damping otherwise: `en_damping` follows the span by itself). Output
//! points on the bridge keep their place relative to its first span (x scaled by that
//! span over the template's length). Plots are left out per bridge.

use crate::run::{Collected, DeckRun, Outcome};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// The table's columns, in order.
pub const COLUMNS: [&str; 14] = [
    "bridge",
    "analysis",
    "point",
    "f1_hz",
    "uz_abs_max_m",
    "speed_at_uz_max_kmh",
    "az_abs_max_m_s2",
    "az_filtered_abs_max_m_s2",
    "speed_at_az_filtered_max_kmh",
    "daf_max",
    "acceleration_pass",
    "governs_phi2",
    "governs_phi3",
    "error",
];

/// A bridge's supports at both ends.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Support {
    /// Pinned at both ends.
    SimplySupported,
    /// Clamped at both ends.
    Clamped,
}

impl Support {
    /// The deck's name of the support at an end.
    fn deck_name(self) -> &'static str {
        match self {
            Support::SimplySupported => "simply_supported",
            Support::Clamped => "clamped",
        }
    }

    /// λ₁ and λ₃ of the beam's modes, f_n = λ_n²/(2πL²) √(EI/m) (Blevins 1979, Table 8-1).
    fn lambdas(self) -> (f64, f64) {
        match self {
            Support::SimplySupported => (std::f64::consts::PI, 3.0 * std::f64::consts::PI),
            Support::Clamped => (4.730_040_745, 10.995_607_84),
        }
    }
}

/// One row of the bridges' table.
#[derive(Clone, Debug, PartialEq)]
pub struct Bridge {
    /// Its name (a plain name: its folder under `OUT/bridges/`).
    pub name: String,
    /// The row's line in the file (1-based, the header is line 1).
    pub line: usize,
    /// The span lengths (m): one for a single span, several for a girder continuous
    /// over simply supported piers.
    pub spans_m: Vec<f64>,
    /// Mass per metre m (kg/m).
    pub mass_kg_m: f64,
    /// Bending stiffness EI (N·m²).
    pub ei_nm2: f64,
    /// Damping ratio ζ (–), when the row gives one.
    pub zeta: Option<f64>,
    /// Its supports.
    pub support: Support,
}

impl Bridge {
    /// The length of the bridge (m): the sum of its spans.
    pub fn length_m(&self) -> f64 {
        self.spans_m.iter().sum()
    }

    /// f₁ and f₃ (Hz) of a single-span beam: λ²/(2πL²) √(EI/m).
    pub fn frequencies_hz(&self) -> (f64, f64) {
        let (l1, l3) = self.support.lambdas();
        let l = self.length_m();
        let scale = (self.ei_nm2 / self.mass_kg_m).sqrt() / (std::f64::consts::TAU * l * l);
        (l1 * l1 * scale, l3 * l3 * scale)
    }
}

/// Reads the bridges' CSV file: a header naming the columns (`name`, one of `span_m` and
/// `spans_m`, `mass_kg_m`, one of `EI_Nm2` and `f1_hz`, optionally `zeta` and
/// `support`; others are refused), one bridge a row. Errors name the file, line and
/// column.
pub fn read_bridges(path: &Path) -> Result<Vec<Bridge>, String> {
    let file = path.display().to_string();
    let text = crate::files::read_input(path).map_err(|e| format!("{file}: {e}"))?;
    let mut rd = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let header: Vec<String> = rd
        .headers()
        .map_err(|e| format!("{file}: {e}"))?
        .iter()
        .map(String::from)
        .collect();
    let columns = Columns::of(&header).map_err(|e| format!("{file}:1: {e}"))?;
    let mut bridges: Vec<Bridge> = Vec::new();
    for (k, rec) in rd.records().enumerate() {
        let line = k + 2;
        let at = |e: String| format!("{file}:{line}: {e}");
        let rec = rec.map_err(|e| at(e.to_string()))?;
        let b = columns.bridge(&rec, line).map_err(at)?;
        if bridges.iter().any(|o| o.name == b.name) {
            return Err(at(format!("bridge \"{}\" is listed twice", b.name)));
        }
        bridges.push(b);
    }
    if bridges.is_empty() {
        return Err(format!(
            "{file}: no bridges (a header and one row per bridge)"
        ));
    }
    Ok(bridges)
}

/// Where the bridges' table holds each quantity: the column of each, and whether the
/// stiffness column is f₁ (else EI).
struct Columns<'a> {
    header: &'a [String],
    stiffness: usize,
    by_frequency: bool,
}

impl<'a> Columns<'a> {
    /// The columns of `header`, checked.
    fn of(header: &'a [String]) -> Result<Self, String> {
        let known = [
            "name",
            "span_m",
            "spans_m",
            "mass_kg_m",
            "EI_Nm2",
            "f1_hz",
            "zeta",
            "support",
        ];
        if let Some(c) = header.iter().find(|c| !known.contains(&c.as_str())) {
            return Err(format!(
                "unknown column \"{c}\" (expected {})",
                known.join(", ")
            ));
        }
        let col = |name: &str| header.iter().position(|c| c == name);
        if let Some(need) = ["name", "mass_kg_m"].iter().find(|n| col(n).is_none()) {
            return Err(format!("the column \"{need}\" is missing"));
        }
        if col("span_m").is_some() == col("spans_m").is_some() {
            return Err("expected exactly one of the columns \"span_m\" and \"spans_m\"".into());
        }
        let (stiffness, by_frequency) = match (col("EI_Nm2"), col("f1_hz")) {
            (Some(c), None) => (c, false),
            (None, Some(c)) => (c, true),
            _ => return Err("expected exactly one of the columns \"EI_Nm2\" and \"f1_hz\"".into()),
        };
        Ok(Self {
            header,
            stiffness,
            by_frequency,
        })
    }

    /// The text of column `name` in `rec` ("" where the row has no such column).
    fn text<'r>(&self, rec: &'r csv::StringRecord, name: &str) -> &'r str {
        self.header
            .iter()
            .position(|c| c == name)
            .and_then(|c| rec.get(c))
            .unwrap_or("")
    }

    /// The positive number of column `name`.
    fn positive(&self, rec: &csv::StringRecord, name: &str) -> Result<f64, String> {
        let text = self.text(rec, name);
        match text.parse::<f64>() {
            Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
            _ => Err(format!(
                "column \"{name}\": expected a positive number, found \"{text}\""
            )),
        }
    }

    /// The spans of row `rec`: `span_m`, or `spans_m` as lengths separated by `;` or
    /// spaces (each positive).
    fn spans(&self, rec: &csv::StringRecord) -> Result<Vec<f64>, String> {
        if self.header.iter().any(|c| c == "span_m") {
            return Ok(vec![self.positive(rec, "span_m")?]);
        }
        let text = self.text(rec, "spans_m");
        let spans: Option<Vec<f64>> = text
            .split([';', ' '])
            .filter(|p| !p.is_empty())
            .map(|p| p.parse::<f64>().ok().filter(|x| x.is_finite() && *x > 0.0))
            .collect();
        match spans {
            Some(s) if !s.is_empty() => Ok(s),
            _ => Err(format!(
                "column \"spans_m\": expected span lengths (m) separated by ';', found \"{text}\""
            )),
        }
    }

    /// The bridge of row `rec` (at `line`).
    fn bridge(&self, rec: &csv::StringRecord, line: usize) -> Result<Bridge, String> {
        let name = self.text(rec, "name").to_string();
        if let Some(why) = crate::files::plain_name_problem(&name) {
            return Err(format!("column \"name\": {why}"));
        }
        let support = match self.text(rec, "support") {
            "" | "simply_supported" => Support::SimplySupported,
            "clamped" => Support::Clamped,
            other => return Err(format!("column \"support\": expected \"simply_supported\" or \"clamped\", found \"{other}\"")),
        };
        let zeta = match self.text(rec, "zeta") {
            "" => None,
            text => match text.parse::<f64>() {
                Ok(z) if (0.0..1.0).contains(&z) => Some(z),
                _ => {
                    return Err(format!(
                        "column \"zeta\": expected a damping ratio in [0, 1), found \"{text}\""
                    ))
                }
            },
        };
        let spans_m = self.spans(rec)?;
        if spans_m.len() > 1 && (self.by_frequency || zeta.is_some()) {
            return Err("a continuous bridge (several spans) needs `EI_Nm2`, and its damping from the template (`en_damping` follows the model's f1 and f3): f1_hz and zeta assume one span".into());
        }
        if spans_m.len() > 1 && support == Support::Clamped {
            return Err(
                "column \"support\": a continuous bridge is simply supported at its ends and piers"
                    .into(),
            );
        }
        let mass_kg_m = self.positive(rec, "mass_kg_m")?;
        let given = self.positive(rec, &self.header[self.stiffness])?;
        // f₁ = λ₁²/(2πL²) √(EI/m): EI = m (2π f₁ L²/λ₁²)²
        let (l1, l) = (support.lambdas().0, spans_m[0]);
        let ei_nm2 = match self.by_frequency {
            false => given,
            true => mass_kg_m * (std::f64::consts::TAU * given * l * l / (l1 * l1)).powi(2),
        };
        Ok(Bridge {
            name,
            line,
            spans_m,
            mass_kg_m,
            ei_nm2,
            zeta,
            support,
        })
    }
}

/// The template's text with the bridge's row applied (see the module docs).
pub fn deck_text(template: &toml::Table, b: &Bridge) -> Result<String, String> {
    use toml::Value;
    let mut t = template.clone();
    let (beam, length, section) = set_beam(&mut t, b)?;
    set_section(&mut t, &section, b)?;
    let analyses = t.get_mut("analysis").and_then(Value::as_array_mut);
    for a in analyses
        .into_iter()
        .flatten()
        .filter_map(Value::as_table_mut)
    {
        scale_points(a, &beam, b.spans_m[0] / length);
        if let Some(zeta) = b.zeta {
            set_damping(a, zeta, b.frequencies_hz())?;
        }
    }
    let output = t
        .entry("output")
        .or_insert_with(|| Value::Table(toml::Table::new()));
    if let Some(o) = output.as_table_mut() {
        o.insert("plots".into(), Value::Boolean(false));
    }
    Ok(toml::to_string(&t).expect("TOML of a parsed table"))
}

/// A number of a TOML table (a float, or an integer taken as one).
fn number(t: &toml::Table, key: &str) -> Option<f64> {
    t.get(key)
        .and_then(|v| v.as_float().or(v.as_integer().map(|i| i as f64)))
}

/// The template's first beam given the bridge's span and supports; returns its name,
/// the template's length (m) and its section's name.
fn set_beam(t: &mut toml::Table, b: &Bridge) -> Result<(String, f64, String), String> {
    use toml::Value;
    let beam = t
        .get_mut("beam")
        .and_then(Value::as_array_mut)
        .and_then(|a| a.first_mut())
        .and_then(Value::as_table_mut)
        .ok_or("the template has no [[beam]]: the bridge is its first beam")?;
    if beam.contains_key("spans") {
        return Err(
            "the template's first beam has `spans`: a batch sets one span (`length`)".into(),
        );
    }
    let length = number(beam, "length").ok_or("the template's first beam needs a `length` (m)")?;
    let text = |key: &str| beam.get(key).and_then(Value::as_str).map(String::from);
    let name = text("name").unwrap_or_default();
    let section = text("section").ok_or("the template's first beam names no section")?;
    match b.spans_m.as_slice() {
        [one] => {
            beam.insert("length".into(), Value::Float(*one));
        }
        several => {
            beam.remove("length");
            let spans = several.iter().map(|l| Value::Float(*l)).collect();
            beam.insert("spans".into(), Value::Array(spans));
            beam.insert("supports".into(), Value::String("simply_supported".into()));
        }
    }
    for end in ["start", "end"] {
        beam.insert(end.into(), Value::String(b.support.deck_name().into()));
    }
    Ok((name, length, section))
}

/// The template's section `section` given the bridge's I = EI/E and A = m/ρ.
fn set_section(t: &mut toml::Table, section: &str, b: &Bridge) -> Result<(), String> {
    use toml::Value;
    let s = t
        .get_mut("section")
        .and_then(Value::as_array_mut)
        .and_then(|a| {
            a.iter_mut()
                .filter_map(Value::as_table_mut)
                .find(|s| s.get("name").and_then(Value::as_str) == Some(section))
        })
        .ok_or_else(|| format!("the template has no [[section]] \"{section}\""))?;
    let get = |key: &str| {
        number(s, key)
            .ok_or_else(|| format!("the template's section \"{section}\" needs a number `{key}`"))
    };
    let (e, rho) = (get("E")?, get("rho")?);
    s.insert("I".into(), Value::Float(b.ei_nm2 / e));
    s.insert("A".into(), Value::Float(b.mass_kg_m / rho));
    Ok(())
}

/// Analysis `a`'s Rayleigh damping: ζ at f₁ and f₃ (Hz).
fn set_damping(a: &mut toml::Table, zeta: f64, (f1, f3): (f64, f64)) -> Result<(), String> {
    use toml::Value;
    if a.contains_key("en_damping") {
        return Err(
            "the template's analyses take `en_damping`, and the row gives `zeta`: remove one"
                .into(),
        );
    }
    let mut r = toml::Table::new();
    r.insert("f1_hz".into(), Value::Float(f1));
    r.insert("zeta1".into(), Value::Float(zeta));
    r.insert("f2_hz".into(), Value::Float(f3));
    r.insert("zeta2".into(), Value::Float(zeta));
    a.insert("rayleigh".into(), Value::Table(r));
    Ok(())
}

/// The output points of analysis `a` on the beam `beam` moved with its (first) span: x
/// times `ratio` (a point at the template's midspan stays at the first span's middle).
fn scale_points(a: &mut toml::Table, beam: &str, ratio: f64) {
    let points = a.get_mut("points").and_then(toml::Value::as_array_mut);
    for p in points
        .into_iter()
        .flatten()
        .filter_map(toml::Value::as_table_mut)
    {
        if p.get("beam").and_then(toml::Value::as_str) != Some(beam) {
            continue;
        }
        if let Some(x) = number(p, "x") {
            p.insert("x".into(), toml::Value::Float(x * ratio));
        }
    }
}

/// A batch to run: the template deck, the bridges, the output folder, the shard and
/// the options of each bridge's run.
pub struct BatchRun<'a> {
    /// The template deck's file.
    pub template: &'a Path,
    /// The bridges' CSV file.
    pub bridges: &'a Path,
    /// The output folder.
    pub out: &'a Path,
    /// Shard I of N: every N-th bridge from the I-th.
    pub shard: Option<(usize, usize)>,
    /// The options of each bridge's run (quiet is forced).
    pub opts: &'a crate::analysis::RunOptions,
}

/// What a batch left: the table's rows (one per bridge, analysis and point; a bridge
/// that failed has one row with its error) and the exit status.
pub struct BatchOutcome {
    /// The rows, in the bridges' order.
    pub rows: Vec<Vec<String>>,
    /// The exit status (the last failure's class, [`crate::run::exit`]).
    pub code: u8,
    /// The bridges run.
    pub bridges: usize,
}

/// Runs the batch into `r.out`: each bridge into `bridges/<name>/`, the table into
/// `batch.csv`. Errors before any bridge ran (the template, the table) are returned.
pub fn run(r: &BatchRun) -> Result<BatchOutcome, String> {
    let template_text = crate::files::read_input(r.template)
        .map_err(|e| format!("{}: {e}", r.template.display()))?;
    crate::deck::parse(&template_text, &r.template.display().to_string())
        .map_err(|e| e.to_string())?;
    let template: toml::Table = template_text
        .parse()
        .map_err(|e| format!("{}: {e}", r.template.display()))?;
    let bridges = read_bridges(r.bridges)?;
    let mine: Vec<&Bridge> = bridges
        .iter()
        .enumerate()
        .filter(|(k, _)| r.shard.is_none_or(|(i, n)| k % n == i - 1))
        .map(|(_, b)| b)
        .collect();
    let opts = crate::analysis::RunOptions {
        quiet: true,
        verbose: false,
        ..r.opts.clone()
    };
    let results: Vec<(Vec<Vec<String>>, u8)> = mine
        .par_iter()
        .map(|b| run_bridge(r, (&template, b), &opts))
        .collect();
    let code = results
        .iter()
        .map(|(_, c)| *c)
        .fold(0, |a, c| if c != 0 { c } else { a });
    let rows: Vec<Vec<String>> = results.into_iter().flat_map(|(rows, _)| rows).collect();
    write_table(&r.out.join("batch.csv"), &rows)?;
    Ok(BatchOutcome {
        rows,
        code,
        bridges: mine.len(),
    })
}

/// One bridge: its deck from the template, its run into `bridges/<name>/`, its rows.
fn run_bridge(
    r: &BatchRun,
    (template, b): (&toml::Table, &Bridge),
    opts: &crate::analysis::RunOptions,
) -> (Vec<Vec<String>>, u8) {
    let failed = |e: String, code: u8| (vec![error_row(b, &e)], code);
    let origin = format!("{}:{} (bridge \"{}\")", r.bridges.display(), b.line, b.name);
    let text = match deck_text(template, b) {
        Ok(t) => t,
        Err(e) => return failed(format!("{origin}: {e}"), crate::run::exit::DECK),
    };
    let deck = match crate::deck::parse(&text, &origin) {
        Ok(d) => d,
        Err(e) => return failed(e.to_string(), crate::run::exit::DECK),
    };
    let out: PathBuf = r.out.join("bridges").join(&b.name);
    let path = PathBuf::from(&origin);
    let run = DeckRun {
        deck: &deck,
        deck_path: &path,
        deck_text: &text,
        out: &out,
        shard: None,
        opts,
    };
    let mut told = Collected::default();
    let Outcome { summary, code } = crate::run::run_deck(&run, &mut told);
    let order: Vec<&str> = deck.analysis.iter().map(|a| a.name()).collect();
    let mut rows = rows_of(b, &summary, &order);
    if rows.is_empty() || code != 0 {
        let why = told.errors.join("; ");
        let why = if why.is_empty() {
            "no speed sweep in the template".to_string()
        } else {
            why
        };
        rows.push(error_row(b, &why));
    }
    (rows, code)
}

/// The rows of a bridge's summary: every speed sweep's points, the analyses in the
/// deck's `order`.
fn rows_of(b: &Bridge, summary: &serde_json::Value, order: &[&str]) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    let analyses = order
        .iter()
        .map(|n| (n.to_string(), &summary["analyses"][n]));
    for (name, a) in analyses.filter(|(_, a)| a["type"] == "speed_sweep") {
        let Some(points) = a["points"].as_object() else {
            continue;
        };
        for (point, p) in points {
            let num = |v: &serde_json::Value| v.as_f64().map_or(String::new(), |x| x.to_string());
            let text = |v: &serde_json::Value| match v {
                serde_json::Value::Bool(x) => x.to_string(),
                serde_json::Value::String(s) => s.clone(),
                _ => String::new(),
            };
            let checks = &p["checks"];
            rows.push(vec![
                b.name.clone(),
                name.clone(),
                point.clone(),
                num(&a["f1_hz"]),
                num(&p["uz_abs_max_m"]),
                num(&p["speed_at_uz_max_kmh"]),
                num(&p["az_abs_max_m_s2"]),
                num(&p["az_filtered_abs_max_m_s2"]),
                num(&p["speed_at_az_filtered_max_kmh"]),
                num(&p["daf_max"]),
                text(&checks["acceleration_pass"]),
                text(&checks["lm71"]["governs_phi2"]),
                text(&checks["lm71"]["governs_phi3"]),
                String::new(),
            ]);
        }
    }
    rows
}

/// The row of a bridge that failed: its name and the error.
fn error_row(b: &Bridge, e: &str) -> Vec<String> {
    let mut row = vec![String::new(); COLUMNS.len()];
    row[0] = b.name.clone();
    row[COLUMNS.len() - 1] = e.to_string();
    row
}

/// Writes the table (header and rows) to `path`, atomically.
fn write_table(path: &Path, rows: &[Vec<String>]) -> Result<(), String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let fail = |e: csv::Error| format!("cannot write {}: {e}", path.display());
    w.write_record(COLUMNS).map_err(fail)?;
    for row in rows {
        w.write_record(row).map_err(fail)?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    let text = String::from_utf8(bytes).expect("CSV of UTF-8 fields");
    crate::output::write_atomic(path, &text)
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// Joins the tables of the shards' folders (each `vbi batch --shard I/N` of the same
/// bridges) into `out/batch.csv`, in the bridges' order: the unsharded table, byte for
/// byte. Every bridge must be in exactly one shard.
pub fn merge(bridges: &Path, out: &Path, shards: &[PathBuf]) -> Result<usize, String> {
    let order = read_bridges(bridges)?;
    let mut by_bridge: std::collections::HashMap<String, (usize, Vec<Vec<String>>)> =
        Default::default();
    for (k, dir) in shards.iter().enumerate() {
        let path = dir.join("batch.csv");
        let text =
            crate::files::read_input(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut rd = csv::Reader::from_reader(text.as_bytes());
        let header: Vec<String> = rd
            .headers()
            .map_err(|e| format!("{}: {e}", path.display()))?
            .iter()
            .map(String::from)
            .collect();
        if header != COLUMNS {
            return Err(format!("{}: not a batch table", path.display()));
        }
        for rec in rd.records() {
            let rec = rec.map_err(|e| format!("{}: {e}", path.display()))?;
            let row: Vec<String> = rec.iter().map(String::from).collect();
            let (shard, rows) = by_bridge.entry(row[0].clone()).or_insert((k, Vec::new()));
            if *shard != k {
                return Err(format!(
                    "bridge \"{}\" is in two shards' tables ({} and {})",
                    row[0],
                    shards[*shard].display(),
                    dir.display()
                ));
            }
            rows.push(row);
        }
    }
    let mut rows = Vec::new();
    for b in &order {
        let (_, mine) = by_bridge
            .remove(&b.name)
            .ok_or_else(|| format!("bridge \"{}\" is in none of the shards' tables", b.name))?;
        rows.extend(mine);
    }
    if let Some(extra) = by_bridge.keys().next() {
        return Err(format!(
            "bridge \"{extra}\" of a shard's table is not in {}",
            bridges.display()
        ));
    }
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    write_table(&out.join("batch.csv"), &rows)?;
    Ok(order.len())
}

/// One line on a batch: bridges, rows, failures, the verdicts of the acceleration check
/// and the largest filtered (else unfiltered) deck acceleration with its bridge,
/// analysis and speed.
pub fn described(o: &BatchOutcome) -> String {
    let col = |name: &str| COLUMNS.iter().position(|c| *c == name).expect("a column");
    let (pass, az, azf, speed) = (
        col("acceleration_pass"),
        col("az_abs_max_m_s2"),
        col("az_filtered_abs_max_m_s2"),
        col("speed_at_az_filtered_max_kmh"),
    );
    let failed = o
        .rows
        .iter()
        .filter(|r| !r[COLUMNS.len() - 1].is_empty())
        .count();
    let over = o.rows.iter().filter(|r| r[pass] == "false").count();
    let value = |r: &Vec<String>| r[azf].parse::<f64>().or(r[az].parse::<f64>()).ok();
    let top = o
        .rows
        .iter()
        .filter_map(|r| value(r).map(|v| (v, r)))
        .max_by(|a, b| a.0.total_cmp(&b.0));
    let largest = top.map_or(String::new(), |(v, r)| {
        format!(
            "; the largest deck acceleration {v:.4e} m/s² on bridge \"{}\" ({}, {} at {} km/h)",
            r[0], r[1], r[2], r[speed]
        )
    });
    format!(
        "batch: {} bridges, {} rows ({failed} failed), {over} over the EN acceleration limit{largest}",
        o.bridges,
        o.rows.len()
    )
}
