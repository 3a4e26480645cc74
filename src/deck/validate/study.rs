//! Checks of the `[study]` table: every analysis and point it names exists and suits
//! what is asked of it.

use super::super::error::KeyPath;
use super::super::schema::*;
use super::Checker;

/// The output point names of a transient analysis, or `None` for another kind.
fn transient_points(a: &Analysis) -> Option<Vec<&str>> {
    match a {
        Analysis::Transient { points, .. } => {
            Some(points.iter().map(|p| p.name.as_str()).collect())
        }
        _ => None,
    }
}

/// Checks the `[study]` table.
pub(super) fn check(c: &mut Checker, d: &Deck) {
    let Some(s) = &d.study else { return };
    let root = KeyPath::default().key("study");
    compare(c, d, s, &root);
    trends(c, d, s, &root);
    if let Some(cv) = &s.convergence {
        convergence(c, d, cv, root.key("convergence"));
    }
    if let Some(r) = &s.resonance {
        resonance(c, d, r, root.key("resonance"));
    }
    if let Some(m) = &s.moving_load_check {
        moving_load_check(c, d, m, root.key("moving_load_check"));
    }
}

/// The points of the named single-run transient analysis, after reporting what is
/// wrong with the name.
fn single_run_points(c: &mut Checker, d: &Deck, key: KeyPath, name: &str) -> Option<Vec<String>> {
    let Some(a) = d.analysis.iter().find(|a| a.name() == name) else {
        c.fail(
            key,
            format!("expected the name of an [[analysis]], found \"{name}\""),
        );
        return None;
    };
    let Some(points) = transient_points(a) else {
        c.fail(
            key,
            format!("expected a transient analysis, \"{name}\" is not one"),
        );
        return None;
    };
    if let Analysis::Transient {
        speeds_kmh: Some(_),
        ..
    } = a
    {
        c.fail(
            key,
            format!("expected a single-run transient analysis, \"{name}\" is a speed sweep"),
        );
        return None;
    }
    Some(points.into_iter().map(String::from).collect())
}

/// Reports `p` unless it is one of the output points `has` of analysis `of`.
fn point_of(c: &mut Checker, key: KeyPath, p: &str, has: &[String], of: &str) {
    if !has.iter().any(|h| h == p) {
        c.fail(
            key,
            format!(
                "expected an output point of analysis \"{of}\" ({}), found \"{p}\"",
                has.join(", ")
            ),
        );
    }
}

/// Each comparison: two single-run transients sharing an output point.
fn compare(c: &mut Checker, d: &Deck, s: &StudySpec, root: &KeyPath) {
    for (i, cmp) in s.compare.iter().enumerate() {
        let k = root.key("compare").index(i);
        let b = single_run_points(c, d, k.key("baseline"), &cmp.baseline);
        let e = single_run_points(c, d, k.key("case"), &cmp.case);
        if let (Some(b), Some(e)) = (b, e) {
            if !b.iter().any(|p| e.contains(p)) {
                c.fail(
                    k.key("case"),
                    format!(
                        "expected analyses \"{}\" and \"{}\" to share an output point",
                        cmp.baseline, cmp.case
                    ),
                );
            }
        }
    }
}

/// Each trend: at least two analyses, expectations on points they all have.
fn trends(c: &mut Checker, d: &Deck, s: &StudySpec, root: &KeyPath) {
    for (i, t) in s.trend.iter().enumerate() {
        let k = root.key("trend").index(i);
        if t.analyses.len() < 2 {
            c.fail(
                k.key("analyses"),
                format!(
                    "expected at least two analyses along the trend, found {}",
                    t.analyses.len()
                ),
            );
        }
        let all: Vec<(String, Option<Vec<String>>)> = t
            .analyses
            .iter()
            .enumerate()
            .map(|(j, n)| {
                (
                    n.clone(),
                    single_run_points(c, d, k.key("analyses").index(j), n),
                )
            })
            .collect();
        if t.expect.is_empty() {
            c.fail(
                k.key("expect"),
                "expected at least one { point, quantity, change }".into(),
            );
        }
        for (j, x) in t.expect.iter().enumerate() {
            for (n, pts) in &all {
                if let Some(pts) = pts {
                    point_of(c, k.key("expect").index(j).key("point"), &x.point, pts, n);
                }
            }
        }
    }
}

/// The convergence check: its limit, analyses and points.
fn convergence(c: &mut Checker, d: &Deck, cv: &ConvergenceSpec, k: KeyPath) {
    c.positive(k.key("limit"), cv.limit, "relative change");
    if cv.analyses.is_empty() || cv.points.is_empty() {
        c.fail(
            k.clone(),
            "expected at least one analysis and one point".into(),
        );
    }
    for (j, n) in cv.analyses.iter().enumerate() {
        if let Some(pts) = single_run_points(c, d, k.key("analyses").index(j), n) {
            for (q, p) in cv.points.iter().enumerate() {
                point_of(c, k.key("points").index(q), p, &pts, n);
            }
        }
    }
}

/// The resonance table: a modal analysis and mode, spacings, band, analyses with trains.
fn resonance(c: &mut Checker, d: &Deck, r: &ResonanceSpec, k: KeyPath) {
    match d.analysis.iter().find(|a| a.name() == r.modal) {
        Some(Analysis::Modal { modes, .. }) => {
            if r.mode < 1 || modes.is_some_and(|n| r.mode > n) {
                c.fail(
                    k.key("mode"),
                    format!(
                        "expected a mode number from 1 to the modes of \"{}\" ({}), found {}",
                        r.modal,
                        modes.map_or("?".into(), |n| n.to_string()),
                        r.mode
                    ),
                );
            }
        }
        _ => c.fail(
            k.key("modal"),
            format!(
                "expected the name of a modal [[analysis]], found \"{}\"",
                r.modal
            ),
        ),
    }
    if r.spacings.is_empty() {
        c.fail(
            k.key("spacings"),
            "expected at least one load spacing (m)".into(),
        );
    }
    for (j, x) in r.spacings.iter().enumerate() {
        c.positive(k.key("spacings").index(j), *x, "m");
    }
    c.positive(k.key("band"), r.band, "relative band");
    for (j, n) in r.analyses.iter().enumerate() {
        let trains = d.analysis.iter().find_map(|a| match a {
            Analysis::Transient { name, trains, .. } if name == n => Some(trains.len()),
            _ => None,
        });
        if trains.is_none_or(|t| t == 0) {
            c.fail(
                k.key("analyses").index(j),
                format!("expected a transient analysis with trains, found \"{n}\""),
            );
        }
    }
}

/// The moving-load check: its limit, an analysis with trains and its points.
fn moving_load_check(c: &mut Checker, d: &Deck, m: &MovingLoadCheckSpec, k: KeyPath) {
    c.positive(k.key("limit"), m.limit, "relative difference");
    if let Some(pts) = single_run_points(c, d, k.key("analysis"), &m.analysis) {
        for (q, p) in m.points.iter().enumerate() {
            point_of(c, k.key("points").index(q), p, &pts, &m.analysis);
        }
        if m.points.is_empty() {
            c.fail(k.key("points"), "expected at least one output point".into());
        }
        let trains = d.analysis.iter().find_map(|a| match a {
            Analysis::Transient { name, trains, .. } if name == &m.analysis => Some(trains.len()),
            _ => None,
        });
        if trains == Some(0) {
            c.fail(
                k.key("analysis"),
                format!(
                    "expected an analysis with trains, \"{}\" has none",
                    m.analysis
                ),
            );
        }
    }
}
