//! Checks of the beams, and the look-up of beams and their nodes for everything that
//! refers to them.

use super::super::error::KeyPath;
use super::super::schema::*;
use super::{beam_mesh, Checker, GEOM_TOL, MAX_ELEMENTS};
use meshes::LineMesh;
use std::collections::{BTreeMap, HashSet};

/// The deck's beam meshes by name (those small enough to mesh), for references to them.
pub(super) struct Beams<'a> {
    deck: &'a Deck,
    /// Mesh of each beam that was meshed.
    pub meshes: BTreeMap<&'a str, LineMesh>,
}

impl<'a> Beams<'a> {
    /// The mesh of the beam called `name` (`None` when it was not meshed); an issue at
    /// `key` when no beam has that name.
    pub fn get(&self, c: &mut Checker, key: KeyPath, name: &str) -> Option<LineMesh> {
        if self.deck.beam.iter().any(|b| b.name == name) {
            self.meshes.get(name).cloned()
        } else {
            c.fail(
                key,
                format!("expected the name of a [[beam]], found \"{name}\""),
            );
            None
        }
    }

    /// An issue at `key` unless x (m) is a node of beam `beam` (mesh m).
    pub fn at_node(&self, c: &mut Checker, key: KeyPath, m: &LineMesh, x: f64, beam: &str) {
        if off_node(m, x) {
            let st = m.nearest_station(x).0;
            c.fail(key, format!("expected the x (m) of a node of beam \"{beam}\"; found {x}, nearest node at {}", m.x[st]));
        }
    }
}

/// Whether x is not within the geometric tolerance of a node of m.
pub(super) fn off_node(m: &LineMesh, x: f64) -> bool {
    let span = m.x[m.x.len() - 1] - m.x[0];
    !x.is_finite() || m.nearest_station(x).1 > GEOM_TOL * span.max(1.0)
}

/// Checks every `[[beam]]` (section, spans, elements, ends) and meshes those that the
/// size check let through (`sized`).
pub(super) fn check<'a>(
    c: &mut Checker,
    d: &'a Deck,
    layers: &HashSet<&str>,
    sized: bool,
) -> Beams<'a> {
    let root = KeyPath::default();
    let sections: HashSet<&str> = d.section.iter().map(|s| s.name.as_str()).collect();
    let mut meshes: BTreeMap<&str, LineMesh> = BTreeMap::new();
    for (i, b) in d.beam.iter().enumerate() {
        let k = root.key("beam").index(i);
        if !sections.contains(b.section.as_str()) {
            c.fail(
                k.key("section"),
                format!(
                    "expected the name of a [[section]], found \"{}\"",
                    b.section
                ),
            );
        }
        match (&b.length, &b.spans) {
            (Some(l), None) => c.positive(k.key("length"), *l, "m"),
            (None, Some(s)) if s.is_empty() => c.fail(
                k.key("spans"),
                "expected at least one span length (m)".into(),
            ),
            (None, Some(s)) => {
                for (j, l) in s.iter().enumerate() {
                    c.positive(k.key("spans").index(j), *l, "m");
                }
            }
            _ => c.fail(
                k.clone(),
                "expected exactly one of `length` (m) or `spans` (list of m)".into(),
            ),
        }
        match (b.elements, b.element_size) {
            (Some(n), None) if !(1..=MAX_ELEMENTS).contains(&n) => c.fail(
                k.key("elements"),
                format!(
                    "expected an integer from 1 to {MAX_ELEMENTS} (elements per span), found {n}"
                ),
            ),
            (None, Some(h)) => {
                c.positive(k.key("element_size"), h, "m");
                let most = b.element_counts().into_iter().fold(0.0, f64::max);
                if h.is_finite() && h > 0.0 && most > MAX_ELEMENTS as f64 {
                    c.fail(k.key("element_size"), format!("expected at most {MAX_ELEMENTS} elements per span, found {most} (element_size {h} m)"));
                }
            }
            (Some(_), None) => {}
            _ => c.fail(
                k.clone(),
                "expected exactly one of `elements` (per span) or `element_size` (m)".into(),
            ),
        }
        if b.name == GROUND {
            c.fail(
                k.key("name"),
                format!("\"{GROUND}\" is reserved for the rigid ground (a layer's `lower`): name the beam otherwise"),
            );
        }
        c.finite(k.key("x0"), b.x0, "m");
        c.finite(k.key("z"), b.z, "m");
        c.end(k.key("start"), &b.start, layers);
        c.end(k.key("end"), &b.end, layers);
        c.end(k.key("supports"), &b.supports, layers);
        if let Some(m) = beam_mesh(b).filter(|_| sized) {
            meshes.insert(b.name.as_str(), m);
        }
    }
    Beams { deck: d, meshes }
}

/// An issue when the deck has no beam although an analysis needs one (the wheelset
/// analyses run without a structure).
pub(super) fn required(c: &mut Checker, d: &Deck) {
    let root = KeyPath::default();
    let wheelset_only = !d.analysis.is_empty()
        && d.analysis.iter().all(|a| {
            matches!(
                a,
                Analysis::WheelsetOscillation { .. } | Analysis::Hunting { .. }
            )
        });
    if d.beam.is_empty() && d.frame.is_empty() && !wheelset_only {
        c.fail(
            root.key("beam"),
            "expected at least one [[beam]] or [[frame]]".into(),
        );
    }
}
