//! Checks of the deck as written, before its meaning: every number is finite (a NaN or
//! an infinity, written or overflowed as `1e400`, is never a valid quantity) and every
//! `name` is a plain name (names become parts of file names). Done on the TOML tree, so
//! no key of any table escapes them.

use super::super::error::{Issue, KeyPath, Locator};
use toml::de::{DeTable, DeValue};

/// The problems of the deck's raw values.
pub(super) fn issues(loc: &Locator) -> Vec<Issue> {
    let mut found = Vec::new();
    if let Some(root) = loc.root() {
        table(root.get_ref(), &KeyPath::default(), &mut found);
    }
    found
        .into_iter()
        .map(|(key, msg, span)| loc.issue(key, msg, Some(span)))
        .collect()
}

type Found = Vec<(KeyPath, String, std::ops::Range<usize>)>;

fn table(t: &DeTable, path: &KeyPath, found: &mut Found) {
    for (k, v) in t.iter() {
        let key = path.key(k.get_ref());
        if k.get_ref() == "name" {
            if let Some(why) = v
                .get_ref()
                .as_str()
                .and_then(crate::files::plain_name_problem)
            {
                found.push((key.clone(), why, v.span()));
            }
        }
        value(v.get_ref(), v.span(), &key, found);
    }
}

fn value(v: &DeValue, span: std::ops::Range<usize>, key: &KeyPath, found: &mut Found) {
    match v {
        DeValue::Float(f) => {
            let text = f.as_str().replace('_', "");
            let finite = !text.contains("nan")
                && !text.contains("inf")
                && text.parse::<f64>().is_ok_and(f64::is_finite);
            if !finite {
                found.push((
                    key.clone(),
                    format!("expected a finite number, found {} (NaN and infinities are never valid quantities)", f.as_str()),
                    span,
                ));
            }
        }
        DeValue::Array(a) => {
            for (i, e) in a.iter().enumerate() {
                value(e.get_ref(), e.span(), &key.index(i), found);
            }
        }
        DeValue::Table(t) => table(t, key, found),
        _ => {}
    }
}
