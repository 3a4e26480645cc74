//! Checks of the parts joined to the beams: layers, springs and point masses.

use super::super::error::KeyPath;
use super::super::schema::*;
use super::beams::{off_node, Beams};
use super::{Checker, GEOM_TOL};
use meshes::LineMesh;

/// Checks every `[[layer]]`, `[[spring]]` and `[[mass]]`: the beams they join, their
/// positions on nodes, their values.
pub(super) fn check(c: &mut Checker, d: &Deck, beams: &Beams) {
    let root = KeyPath::default();
    for (i, l) in d.layer.iter().enumerate() {
        let k = root.key("layer").index(i);
        let up = beams.get(c, k.key("upper"), &l.upper);
        // on the ground: a foundation of the upper beam alone
        let lo = (l.lower != GROUND)
            .then(|| beams.get(c, k.key("lower"), &l.lower))
            .flatten();
        if l.upper == l.lower {
            c.fail(
                k.key("lower"),
                "expected a beam other than the upper one".into(),
            );
        } else if let (Some(u), Some(w)) = (up, lo) {
            let len = |m: &LineMesh| m.x[m.x.len() - 1] - m.x[0];
            let tol = GEOM_TOL * len(&u).max(1.0);
            if (len(&u) - len(&w)).abs() > tol || (u.x[0] - w.x[0]).abs() > tol {
                c.fail(
                    k.key("lower"),
                    format!(
                        "a layer joins beams of equal length and position: \"{}\" spans {}..{} m but \"{}\" spans {}..{} m",
                        l.upper, u.x[0], u.x[u.x.len() - 1], l.lower, w.x[0], w.x[w.x.len() - 1]
                    ),
                );
            } else if u.x.len() != w.x.len()
                || u.x.iter().zip(&w.x).any(|(a, b)| (a - b).abs() > tol)
            {
                c.fail(
                    k.key("lower"),
                    format!("a layer joins beams with matching meshes: give \"{}\" and \"{}\" the same spans and elements", l.upper, l.lower),
                );
            }
        }
        c.non_negative(k.key("k"), l.k, "N/m^2");
        c.non_negative(k.key("c"), l.c, "N·s/m^2");
    }

    for (i, s) in d.spring.iter().enumerate() {
        let k = root.key("spring").index(i);
        let row_ok = match (s.spacing, s.x_end) {
            (None, None) => true,
            (Some(sp), Some(e)) => {
                c.positive(k.key("spacing"), sp, "m");
                c.finite(k.key("x_end"), e, "m");
                let (n, misfit) = s.row();
                if !(sp > 0.0 && e.is_finite() && e >= s.x) {
                    if e < s.x {
                        c.fail(
                            k.key("x_end"),
                            format!("expected x_end ≥ x = {} (m), found {e}", s.x),
                        );
                    }
                    false
                } else if (e - s.x) / sp >= 1e7 {
                    c.fail(k.key("spacing"), format!("expected fewer than 1e7 springs in the row, found a spacing of {sp} m over {} m", e - s.x));
                    false
                } else if misfit > GEOM_TOL * (e - s.x).max(1.0) {
                    c.fail(k.key("x_end"), format!("expected x_end − x ({} m) to be a whole number of spacings ({sp} m); {n} spacings reach {}", e - s.x, s.x + n as f64 * sp));
                    false
                } else {
                    true
                }
            }
            (Some(_), None) => {
                c.fail(
                    k.key("spacing"),
                    "a row of springs needs both `spacing` and `x_end` (m)".into(),
                );
                false
            }
            (None, Some(_)) => {
                c.fail(
                    k.key("x_end"),
                    "a row of springs needs both `spacing` and `x_end` (m)".into(),
                );
                false
            }
        };
        let ends =
            std::iter::once((k.key("beam"), &s.beam)).chain(s.to.iter().map(|t| (k.key("to"), t)));
        for (key, name) in ends {
            if let Some(m) = beams.get(c, key, name) {
                if row_ok {
                    // the first misplaced spring of the row is enough to report
                    if let Some(x) = s.positions().find(|&x| off_node(&m, x)) {
                        beams.at_node(c, k.key("x"), &m, x, name);
                    }
                }
            }
        }
        c.non_negative(k.key("k"), s.k, "N/m or N·m/rad");
        c.non_negative(k.key("c"), s.c, "N·s/m or N·m·s/rad");
        if let Some(kt) = s.k_tension {
            c.non_negative(k.key("k_tension"), kt, "N/m or N·m/rad");
            if s.c != 0.0 {
                c.fail(
                    k.key("c"),
                    "a bilinear spring (`k_tension`) has no dashpot: give the damping as a separate [[spring]] with k = 0 at the same place".into(),
                );
            }
        }
    }

    for (i, s) in d.mass.iter().enumerate() {
        let k = root.key("mass").index(i);
        if let Some(m) = beams.get(c, k.key("beam"), &s.beam) {
            beams.at_node(c, k.key("x"), &m, s.x, &s.beam);
        }
        c.positive(k.key("m"), s.m, "kg");
        c.non_negative(k.key("J"), s.j, "kg·m^2");
    }
}
