//! Deck errors that name the file, the line, the key and what was expected.

use std::fmt;
use std::ops::Range;

/// One step of a key path: a table key or an array index.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Seg {
    /// `table.key`
    Key(String),
    /// `array[i]`
    Index(usize),
}

/// A key path such as `beam[0].length`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct KeyPath(pub Vec<Seg>);

impl KeyPath {
    /// `self` extended by a key.
    pub fn key(&self, k: &str) -> KeyPath {
        let mut p = self.clone();
        p.0.push(Seg::Key(k.to_string()));
        p
    }

    /// `self` extended by an index.
    pub fn index(&self, i: usize) -> KeyPath {
        let mut p = self.clone();
        p.0.push(Seg::Index(i));
        p
    }
}

impl fmt::Display for KeyPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_empty() {
            return f.write_str("(top level)");
        }
        for (n, s) in self.0.iter().enumerate() {
            match s {
                Seg::Key(k) if n == 0 => write!(f, "{k}")?,
                Seg::Key(k) => write!(f, ".{k}")?,
                Seg::Index(i) => write!(f, "[{i}]")?,
            }
        }
        Ok(())
    }
}

/// One problem in a deck.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Issue {
    /// The key concerned.
    pub key: KeyPath,
    /// What is wrong and what was expected.
    pub message: String,
    /// 1-based line and column, when known.
    pub line_col: Option<(usize, usize)>,
    /// The source line, for display.
    pub source_line: Option<String>,
}

/// All problems found in a deck (at least one).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DeckError {
    /// The deck file.
    pub file: String,
    /// The problems, in the order found.
    pub issues: Vec<Issue>,
}

impl DeckError {
    /// An error that is not tied to a position (unreadable file).
    pub fn plain(file: &str, message: String) -> Self {
        DeckError {
            file: file.to_string(),
            issues: vec![Issue {
                key: KeyPath::default(),
                message,
                line_col: None,
                source_line: None,
            }],
        }
    }
}

impl fmt::Display for DeckError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (n, i) in self.issues.iter().enumerate() {
            if n > 0 {
                writeln!(f)?;
            }
            match i.line_col {
                Some((l, c)) => write!(f, "{}:{}:{}: ", self.file, l, c)?,
                None => write!(f, "{}: ", self.file)?,
            }
            write!(f, "key `{}`: {}", i.key, compact_numbers(&i.message))?;
            if let (Some(src), Some((l, c))) = (&i.source_line, i.line_col) {
                // the deck's own line, cut to a screen
                let src: String = src.chars().take(160).collect();
                let c = c.min(161);
                write!(
                    f,
                    "\n  {l:>4} | {src}\n       | {}^",
                    " ".repeat(c.saturating_sub(1))
                )?;
            }
        }
        Ok(())
    }
}

impl std::error::Error for DeckError {}

/// `text` with every number written out in more than 15 digits (as Rust writes 1e300 or
/// 1e-300 in full) in scientific notation: messages stay readable whatever the input.
pub fn compact_numbers(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(start) = rest.find(|c: char| c.is_ascii_digit()) {
        let (head, tail) = rest.split_at(start);
        let len = tail
            .find(|c: char| !(c.is_ascii_digit() || c == '.'))
            .unwrap_or(tail.len());
        let (number, after) = tail.split_at(len);
        let digits = number.chars().filter(char::is_ascii_digit).count();
        out.push_str(head);
        match number.trim_end_matches('.').parse::<f64>() {
            Ok(v) if digits > 15 => {
                // 6 significant digits: 6.6 for 6.6000000000000005, 1e300 for 1 and 300 zeros
                let short = if (1e-4..1e15).contains(&v) {
                    let s = format!("{v:.*}", (5 - v.log10().floor() as i32).max(0) as usize);
                    match s.contains('.') {
                        true => s.trim_end_matches('0').trim_end_matches('.').to_string(),
                        false => s,
                    }
                } else {
                    let s = format!("{v:.5e}");
                    let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
                    let m = m.trim_end_matches('0').trim_end_matches('.');
                    format!("{m}e{e}")
                };
                out.push_str(&short);
                // a trailing full stop ends the sentence
                if number.ends_with('.') {
                    out.push('.');
                }
            }
            _ => out.push_str(number),
        }
        rest = after;
    }
    out.push_str(rest);
    out
}

/// Maps byte offsets of the deck text to lines and key paths to spans.
pub struct Locator<'a> {
    text: &'a str,
    table: Option<toml::Spanned<toml::de::DeTable<'a>>>,
}

impl<'a> Locator<'a> {
    /// Parses `text` for spans (a syntax error leaves only offset lookup).
    pub fn new(text: &'a str) -> Self {
        Self {
            text,
            table: toml::de::DeTable::parse(text).ok(),
        }
    }

    /// The parsed deck with the spans of its values (none after a syntax error).
    pub(crate) fn root(&self) -> Option<&toml::Spanned<toml::de::DeTable<'a>>> {
        self.table.as_ref()
    }

    /// The span of the value at `path`, or of its deepest existing ancestor.
    pub fn span(&self, path: &KeyPath) -> Option<Range<usize>> {
        let root = self.table.as_ref()?;
        let mut span = root.span();
        let mut cur: Option<&toml::de::DeValue> = None;
        let mut table = Some(root.get_ref());
        for seg in &path.0 {
            let next = match (seg, table, cur) {
                (Seg::Key(k), Some(t), _) => t.get(k.as_str()),
                (Seg::Index(i), _, Some(v)) => v.as_array().and_then(|a| a.get(*i)),
                _ => None,
            };
            let Some(next) = next else { break };
            span = next.span();
            cur = Some(next.get_ref());
            table = next.get_ref().as_table();
        }
        Some(span)
    }

    /// An issue at `path` (its span looked up) or at `span` when given.
    pub fn issue(&self, key: KeyPath, message: String, span: Option<Range<usize>>) -> Issue {
        let span = span.or_else(|| self.span(&key));
        let (line_col, source_line) = match span {
            Some(s) => {
                let start = s.start.min(self.text.len());
                let line_start = self.text[..start].rfind('\n').map_or(0, |p| p + 1);
                let line_end = self.text[start..]
                    .find('\n')
                    .map_or(self.text.len(), |p| start + p);
                let line = self.text[..start].matches('\n').count() + 1;
                let col = self.text[line_start..start].chars().count() + 1;
                (
                    Some((line, col)),
                    Some(self.text[line_start..line_end].trim_end().to_string()),
                )
            }
            None => (None, None),
        };
        Issue {
            key,
            message,
            line_col,
            source_line,
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn long_numbers_are_compacted() {
        let big = format!("found {} and {}.", 1e300, 1e-300);
        assert_eq!(super::compact_numbers(&big), "found 1e300 and 1e-300.");
        let plain = "beam[2].x = 12.5, 1e5 N/m, 0.0001 s, 123456789012345";
        assert_eq!(super::compact_numbers(plain), plain);
        assert_eq!(
            super::compact_numbers("t = 6.6000000000000005 s"),
            "t = 6.6 s"
        );
        assert_eq!(super::compact_numbers("0.30000000000000004"), "0.3");
    }
}
