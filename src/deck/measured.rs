//! Measured data in CSV files (track irregularity, axle lists, load time series), read
//! with the `csv` crate: columns by header name (or, where the deck names none, the
//! first ones in order), a stated delimiter and comment character, and units converted
//! to SI. A bad cell is named by its file, line and column, never echoed (the file may
//! be anything the deck names).

use super::schema::{AxleColumns, MeasuredProfile, MeasuredSeries};
use std::path::Path;
use vehicle::irregularity::Profile;

/// How a CSV file is written: its delimiter and comment character as the deck gives them
/// (`None`: "," and no comment lines).
#[derive(Copy, Clone, Debug, Default)]
pub(crate) struct CsvFormat<'a> {
    /// One ASCII character.
    pub delimiter: Option<&'a str>,
    /// One ASCII character.
    pub comment: Option<&'a str>,
}

/// A unit of a measured column: 10^`pow10` of the SI unit. A cell is converted by
/// moving its decimal exponent (`1.5` mm is read as `1.5e-3` m), so that it gives the
/// double nearest to its exact SI value, as the same number written in SI would.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(crate) struct Unit {
    pow10: i32,
}

impl Unit {
    /// The SI unit itself.
    pub(crate) const SI: Unit = Unit { pow10: 0 };

    /// The value of the decimal `cell` in SI, if it is a number.
    fn si(self, cell: &str) -> Option<f64> {
        if self.pow10 == 0 {
            return cell.parse().ok();
        }
        // a decimal number only: Rust's parser also takes "inf" and "NaN"
        let (mantissa, exp) = match cell.find(['e', 'E']) {
            Some(i) => (&cell[..i], cell[i + 1..].parse::<i32>().ok()?),
            None => (cell, 0),
        };
        let decimal = |c: char| c.is_ascii_digit() || c == '.';
        let digits = mantissa.strip_prefix(['+', '-']).unwrap_or(mantissa);
        if digits.is_empty() || !digits.chars().all(decimal) {
            return None;
        }
        format!("{mantissa}e{}", exp.checked_add(self.pow10)?)
            .parse()
            .ok()
    }
}

/// A physical quantity of a column, and the unit names it takes.
#[derive(Copy, Clone, Debug)]
pub(crate) enum Quantity {
    /// m, mm or km.
    Length,
    /// N or kN.
    Force,
    /// s or ms.
    Time,
}

impl Quantity {
    /// The unit named `name` (the SI one when `None`), or what was expected.
    pub(crate) fn unit(self, name: Option<&str>) -> Result<Unit, String> {
        let units: &[(&str, i32)] = match self {
            Quantity::Length => &[("m", 0), ("mm", -3), ("km", 3)],
            Quantity::Force => &[("N", 0), ("kN", 3)],
            Quantity::Time => &[("s", 0), ("ms", -3)],
        };
        let Some(name) = name else {
            return Ok(Unit::SI);
        };
        units
            .iter()
            .find(|u| u.0 == name)
            .map(|u| Unit { pow10: u.1 })
            .ok_or_else(|| {
                let names: Vec<&str> = units.iter().map(|u| u.0).collect();
                format!("expected one of {names:?}, found \"{name}\"")
            })
    }
}

/// One column wanted from a measured CSV: `name` in its header, or the `position`-th
/// column (0-based) when the deck names none; `label` says what it holds in messages
/// (`x_m`), `unit` converts it to SI.
#[derive(Copy, Clone, Debug)]
pub(crate) struct Column<'a> {
    /// Header name, when the deck gives one.
    pub name: Option<&'a str>,
    /// The column taken when the deck names none.
    pub position: usize,
    /// What it holds, with its SI unit (`x_m`).
    pub label: &'a str,
    /// Its unit in the file.
    pub unit: Unit,
}

impl<'a> CsvFormat<'a> {
    /// The format of a deck's `delimiter` and `comment` keys.
    fn of(delimiter: &'a Option<String>, comment: &'a Option<String>) -> Self {
        CsvFormat {
            delimiter: delimiter.as_deref(),
            comment: comment.as_deref(),
        }
    }
}

/// The delimiter and comment bytes of a CSV format (validated: one ASCII character
/// each, the comment optional).
pub(crate) fn bytes_of(f: &CsvFormat) -> Result<(u8, Option<u8>), (&'static str, String)> {
    let one = |s: &str| -> Option<u8> {
        let b = s.as_bytes();
        (b.len() == 1 && b[0].is_ascii() && b[0] != b'"' && b[0] != b'\n').then(|| b[0])
    };
    let delimiter = match f.delimiter {
        None => b',',
        Some(s) => one(s).ok_or((
            "delimiter",
            format!("expected one ASCII character (\",\", \";\", \"\\t\", …), found {s:?}"),
        ))?,
    };
    let comment = match f.comment {
        None => None,
        Some(s) => Some(one(s).ok_or((
            "comment",
            format!("expected one ASCII character (\"#\", \"%\", …), found {s:?}"),
        ))?),
    };
    if comment == Some(delimiter) {
        return Err((
            "comment",
            "the comment character is the delimiter".to_string(),
        ));
    }
    Ok((delimiter, comment))
}

/// The columns read from a measured CSV, in SI, and the line of each row in the file.
pub(crate) struct Measured {
    /// One vector per wanted column, in the order wanted.
    pub columns: Vec<Vec<f64>>,
    /// The file's line (1-based) of each row.
    pub lines: Vec<u64>,
}

impl Measured {
    /// An error at the `row`-th row: "file:line: what".
    pub(crate) fn at(&self, path: &Path, row: usize, what: &str) -> String {
        format!("{}:{}: {what}", path.display(), self.lines[row])
    }
}

/// The columns `wanted` of the CSV file `path` (a header line, then rows; blank lines
/// and comment lines skipped), each in SI, every value finite. With unnamed columns, a
/// row must hold exactly as many cells as are wanted (the two-column files of earlier
/// decks).
pub(crate) fn read_columns(
    path: &Path,
    format: CsvFormat,
    wanted: &[Column],
) -> Result<Measured, String> {
    let (delimiter, comment) = bytes_of(&format).map_err(|(k, e)| format!("`{k}`: {e}"))?;
    let text = crate::files::read_input(path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let mut rdr = csv::ReaderBuilder::new()
        .delimiter(delimiter)
        .comment(comment)
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(text.as_bytes());
    let at_file = |e: csv::Error| format!("{}: {}", path.display(), csv_error(&e));
    let header = rdr.headers().map_err(at_file)?.clone();
    let table = Wanted {
        index: header_index(path, &header, wanted)?,
        header,
        wanted,
        named: wanted.iter().any(|w| w.name.is_some()),
    };
    let mut read = Measured {
        columns: vec![Vec::new(); wanted.len()],
        lines: Vec::new(),
    };
    for record in rdr.records() {
        let record = record.map_err(at_file)?;
        if record.iter().all(str::is_empty) {
            continue;
        }
        let line = record.position().map_or(0, |p| p.line());
        let row = table
            .row(&record)
            .map_err(|what| format!("{}:{line}: {what}", path.display()))?;
        for (column, v) in read.columns.iter_mut().zip(row) {
            column.push(v);
        }
        read.lines.push(line);
    }
    Ok(read)
}

/// The wanted columns of a CSV file: where each stands in its header.
struct Wanted<'a> {
    header: csv::StringRecord,
    index: Vec<usize>,
    wanted: &'a [Column<'a>],
    named: bool,
}

impl Wanted<'_> {
    /// The wanted values of a record, in SI, or what is wrong with it.
    fn row(&self, record: &csv::StringRecord) -> Result<Vec<f64>, String> {
        let labels = || {
            let l: Vec<&str> = self.wanted.iter().map(|w| w.label).collect();
            format!("{} finite numbers \"{}\"", count(l.len()), l.join(", "))
        };
        if !self.named && record.len() != self.wanted.len() {
            return Err(format!(
                "expected {}, found {} cells",
                labels(),
                record.len()
            ));
        }
        self.wanted
            .iter()
            .zip(&self.index)
            .map(|(w, &i)| {
                let v = record.get(i).and_then(|c| w.unit.si(c));
                v.filter(|v| v.is_finite()).ok_or_else(|| match self.named {
                    true => format!(
                        "column \"{}\" ({}): expected a finite number",
                        self.header.get(i).unwrap_or_default(),
                        w.label
                    ),
                    false => format!(
                        "expected {}, found a cell that is not a finite number",
                        labels()
                    ),
                })
            })
            .collect()
    }
}

/// Where each wanted column stands in `header`: by its name, or its position when it
/// has none; a missing name is an error naming the header's columns.
fn header_index(
    path: &Path,
    header: &csv::StringRecord,
    wanted: &[Column],
) -> Result<Vec<usize>, String> {
    wanted
        .iter()
        .map(|w| match w.name {
            None => Ok(w.position),
            Some(n) => header.iter().position(|h| h == n).ok_or_else(|| {
                let found: Vec<&str> = header.iter().take(20).collect();
                format!(
                    "{}: no column \"{n}\" ({}); the header has {found:?}",
                    path.display(),
                    w.label
                )
            }),
        })
        .collect()
}

/// A small count in words, for messages.
fn count(n: usize) -> String {
    match n {
        1 => "one".into(),
        2 => "two".into(),
        3 => "three".into(),
        n => n.to_string(),
    }
}

/// A CSV reader's error as a line and a reason, without the data.
fn csv_error(e: &csv::Error) -> String {
    let line = e.position().map(|p| p.line());
    let what = match e.kind() {
        csv::ErrorKind::Utf8 { .. } => "not UTF-8 text".to_string(),
        csv::ErrorKind::UnequalLengths {
            expected_len, len, ..
        } => {
            format!("{len} cells where the header has {expected_len}")
        }
        _ => "not a readable CSV row".to_string(),
    };
    match line {
        Some(l) => format!("line {l}: {what}"),
        None => what,
    }
}

/// The first row at which `x` decreases (`strict`: does not increase).
pub(crate) fn first_out_of_order(x: &[f64], strict: bool) -> Option<usize> {
    (1..x.len()).find(|&i| {
        if strict {
            x[i] <= x[i - 1]
        } else {
            x[i] < x[i - 1]
        }
    })
}

/// What a measured source of the deck says of its file: the format, the units of its
/// columns (deck key, unit name, quantity) and the column names (deck key, name).
pub(crate) struct Source<'a> {
    /// Delimiter and comment character.
    pub format: CsvFormat<'a>,
    /// Deck key, unit name and quantity of each unit the deck may state.
    pub units: Vec<(&'static str, Option<&'a str>, Quantity)>,
    /// Deck key and header name of each column.
    pub names: Vec<(&'static str, Option<&'a str>)>,
}

impl Source<'_> {
    /// The problems of the source's keys (deck key, message): units, format, and columns
    /// named all or none.
    pub(crate) fn problems(&self) -> Vec<(&'static str, String)> {
        let mut found: Vec<(&'static str, String)> = self
            .units
            .iter()
            .filter_map(|(key, name, q)| q.unit(*name).err().map(|e| (*key, e)))
            .collect();
        if let Err(e) = bytes_of(&self.format) {
            found.push(e);
        }
        let named: Vec<bool> = self.names.iter().map(|n| n.1.is_some()).collect();
        if named.contains(&true) && named.contains(&false) {
            let keys: Vec<String> = self.names.iter().map(|n| format!("`{}`", n.0)).collect();
            let missing = self
                .names
                .iter()
                .find(|n| n.1.is_none())
                .map_or("", |n| n.0);
            found.push((
                missing,
                format!(
                    "name every column ({}) or none (the first columns, in order)",
                    keys.join(" and ")
                ),
            ));
        }
        found
    }

    /// The unit of the `i`-th entry of `units` (SI where it is not valid: validation
    /// reports it).
    fn unit(&self, i: usize) -> Unit {
        let (_, name, q) = self.units[i];
        q.unit(name).unwrap_or(Unit::SI)
    }

    /// The columns (by name or position) with their labels and units: column `i` has
    /// the unit of `units[unit_of[i]]`, or SI where `None`.
    fn columns<'c>(&'c self, labels: &[&'c str], unit_of: &[Option<usize>]) -> Vec<Column<'c>> {
        (0..labels.len())
            .map(|i| Column {
                name: self.names[i].1,
                position: i,
                label: labels[i],
                unit: unit_of[i].map_or(Unit::SI, |u| self.unit(u)),
            })
            .collect()
    }
}

impl MeasuredProfile {
    /// Its keys as a [`Source`].
    pub(crate) fn source(&self) -> Source<'_> {
        Source {
            format: CsvFormat::of(&self.delimiter, &self.comment),
            units: vec![
                ("x_unit", self.x_unit.as_deref(), Quantity::Length),
                ("unit", self.unit.as_deref(), Quantity::Length),
            ],
            names: vec![("x", self.x.as_deref()), ("value", self.value.as_deref())],
        }
    }

    /// The profile r(x) of the file (SI; x strictly increasing), the file relative to
    /// `dir`.
    pub(crate) fn read(&self, dir: &Path) -> Result<Profile, String> {
        let path = dir.join(&self.file);
        let src = self.source();
        let t = read_columns(
            &path,
            src.format,
            &src.columns(&["x_m", "r_m"], &[Some(0), Some(1)]),
        )?;
        let [x, r] = [&t.columns[0], &t.columns[1]];
        if let Some(i) = first_out_of_order(x, true) {
            return Err(t.at(
                &path,
                i,
                &format!(
                    "x must increase strictly (x = {} m follows x = {} m)",
                    x[i],
                    x[i - 1]
                ),
            ));
        }
        Profile::new(x.clone(), r.clone()).map_err(|e| format!("{}: {e}", path.display()))
    }
}

impl AxleColumns {
    /// Its keys as a [`Source`].
    pub(crate) fn source(&self) -> Source<'_> {
        Source {
            format: CsvFormat::of(&self.delimiter, &self.comment),
            units: vec![
                ("x_unit", self.x_unit.as_deref(), Quantity::Length),
                ("load_unit", self.load_unit.as_deref(), Quantity::Force),
            ],
            names: vec![("x", self.x.as_deref()), ("load", self.load.as_deref())],
        }
    }
}

/// A measured axle sequence: each axle's distance behind the first (m, from 0,
/// non-decreasing) and its load (N, downward, ≥ 0), from the CSV `file` (relative to
/// `dir`) written as `columns` says (default: two columns in m and N).
pub(crate) fn read_axles(
    dir: &Path,
    file: &str,
    columns: Option<&AxleColumns>,
) -> Result<Vec<(f64, f64)>, String> {
    let path = dir.join(file);
    let plain = AxleColumns::default();
    let src = columns.unwrap_or(&plain).source();
    let t = read_columns(
        &path,
        src.format,
        &src.columns(&["x_m", "load_N"], &[Some(0), Some(1)]),
    )?;
    let [x, load] = [&t.columns[0], &t.columns[1]];
    if x.first().is_none_or(|&a| a != 0.0) {
        return Err(format!(
            "{}: the first axle must be at x = 0",
            path.display()
        ));
    }
    if let Some(i) = first_out_of_order(x, false) {
        return Err(t.at(&path, i, "x must not decrease"));
    }
    if let Some(i) = load.iter().position(|&p| p < 0.0) {
        return Err(t.at(&path, i, "expected an axle load ≥ 0 (N)"));
    }
    Ok(x.iter().copied().zip(load.iter().copied()).collect())
}

impl MeasuredSeries {
    /// Its keys as a [`Source`].
    pub(crate) fn source(&self) -> Source<'_> {
        Source {
            format: CsvFormat::of(&self.delimiter, &self.comment),
            units: vec![("t_unit", self.t_unit.as_deref(), Quantity::Time)],
            names: vec![("t", self.t.as_deref()), ("value", self.value.as_deref())],
        }
    }

    /// The times (s, strictly increasing, at least one) and factors of the file,
    /// relative to `dir`.
    pub(crate) fn read(&self, dir: &Path) -> Result<(Vec<f64>, Vec<f64>), String> {
        let path = dir.join(&self.file);
        let src = self.source();
        let mut t = read_columns(
            &path,
            src.format,
            &src.columns(&["t_s", "g"], &[Some(0), None]),
        )?;
        if t.lines.is_empty() {
            return Err(format!("{}: no rows after the header", path.display()));
        }
        if let Some(i) = first_out_of_order(&t.columns[0], true) {
            return Err(t.at(&path, i, "t must increase strictly"));
        }
        let g = t.columns.pop().unwrap_or_default();
        let ts = t.columns.pop().unwrap_or_default();
        Ok((ts, g))
    }
}

/// A transverse profile's points (s_m, z_m): the two columns of a CSV with a header line.
pub(crate) fn read_transverse(path: &Path) -> Result<Vec<(f64, f64)>, String> {
    let columns = [("s_m", 0), ("z_m", 1)].map(|(label, position)| Column {
        name: None,
        position,
        label,
        unit: Unit::SI,
    });
    let t = read_columns(path, CsvFormat::default(), &columns)?;
    Ok(t.columns[0]
        .iter()
        .copied()
        .zip(t.columns[1].iter().copied())
        .collect())
}
