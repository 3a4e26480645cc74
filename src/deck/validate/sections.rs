//! Checks of the cross-sections: the material or the direct form, and the spatial keys.

use super::super::error::KeyPath;
use super::super::schema::*;
use super::Checker;

/// Checks every `[[section]]` and the keys that only spatial decks take.
pub(super) fn check(c: &mut Checker, d: &Deck) {
    let root = KeyPath::default();
    for (i, s) in d.section.iter().enumerate() {
        let k = root.key("section").index(i);
        let material = [
            (s.e, "E", "Pa"),
            (s.i, "I", "m^4"),
            (s.rho, "rho", "kg/m^3"),
            (s.a, "A", "m^2"),
        ];
        let direct = [(s.ei, "EI", "N·m^2"), (s.m, "m", "kg/m")];
        let n_mat = material.iter().filter(|v| v.0.is_some()).count();
        let n_dir = direct.iter().filter(|v| v.0.is_some()).count();
        if n_dir == 0 && n_mat == 4 || n_mat == 0 && n_dir == 2 {
            for (v, name, unit) in material.iter().chain(direct.iter()) {
                if let Some(v) = v {
                    c.positive(k.key(name), *v, unit);
                }
            }
        } else {
            c.fail(
                k,
                "expected either E (Pa), I (m^4), rho (kg/m^3) and A (m^2), or EI (N·m^2) and m (kg/m)".into(),
            );
        }
    }
    space(c, d, &root);
}

/// Spatial keys only in spatial decks (`G` also for the shear of Timoshenko beams);
/// spatial decks give every section its lateral, torsional, axial and rotary properties.
fn space(c: &mut Checker, d: &Deck, root: &KeyPath) {
    let spatial = d.space == Space::Spatial;
    let need = "needs `space = \"spatial\"` at the top of the deck";
    for (i, s) in d.section.iter().enumerate() {
        let k = root.key("section").index(i);
        let shear = d
            .beam
            .iter()
            .any(|b| b.section == s.name && b.theory == Theory::Timoshenko)
            || (d.frame.iter()).any(|f| f.section == s.name && f.theory == Theory::Timoshenko);
        let keys = [
            ("Iz", s.iz, "m^4"),
            ("EIz", s.eiz, "N·m^2"),
            ("G", s.g.filter(|_| !shear), "Pa"),
            ("J", s.j, "m^4"),
            ("GJ", s.gj, "N·m^2"),
            ("EA", s.ea, "N"),
            ("Ip", s.ip, "m^4"),
            ("mr", s.mr, "kg·m"),
        ];
        // plane frames carry axial force: EA is theirs in any deck
        let framed = d.frame.iter().any(|f| f.section == s.name);
        for (key, v, unit) in keys {
            match (spatial || (framed && key == "EA"), v) {
                (false, Some(_)) => c.fail(k.key(key), format!("`{key}` ({unit}) {need}")),
                (true, Some(v)) => c.positive(k.key(key), v, unit),
                _ => {}
            }
        }
        if framed && !spatial && !(s.ea.is_some() || (s.e.is_some() && s.a.is_some())) {
            c.fail(
                k.clone(),
                "a section of a frame needs its axial rigidity: EA (N), or E and A (m^2)".into(),
            );
        }
        if spatial {
            let has = |a: Option<f64>, b: Option<f64>| a.is_some() && b.is_some();
            for (ok, what) in [
                (
                    s.eiz.is_some() || has(s.e, s.iz),
                    "lateral bending: EIz (N·m^2), or E and Iz (m^4)",
                ),
                (
                    s.gj.is_some() || has(s.g, s.j),
                    "torsion: GJ (N·m^2), or G (Pa) and J (m^4)",
                ),
                (
                    s.ea.is_some() || has(s.e, s.a),
                    "axial: EA (N), or E and A (m^2)",
                ),
                (
                    s.mr.is_some() || s.rho.is_some(),
                    "rotary inertia: mr (kg·m), or rho with I, Iz or Ip",
                ),
            ] {
                if !ok {
                    c.fail(
                        k.clone(),
                        format!("a section of a spatial deck needs its {what}"),
                    );
                }
            }
        }
    }
    for (i, b) in d.beam.iter().enumerate() {
        let k = root.key("beam").index(i);
        if spatial {
            c.finite(k.key("y"), b.y, "m");
        } else if b.y != 0.0 {
            c.fail(k.key("y"), format!("a lateral position {need}"));
        }
    }
    for (i, l) in d.layer.iter().enumerate() {
        let k = root.key("layer").index(i);
        for (key, v, unit) in [
            ("ky", l.ky, "N/m^2"),
            ("cy", l.cy, "N·s/m^2"),
            ("kr", l.kr, "N·m/rad/m"),
            ("cr", l.cr, "N·m·s/rad/m"),
        ] {
            if spatial {
                c.non_negative(k.key(key), v, unit);
            } else if v != 0.0 {
                c.fail(k.key(key), format!("`{key}` ({unit}) {need}"));
            }
        }
    }
    for (i, s) in d.spring.iter().enumerate() {
        if !spatial && !matches!(s.dof, DofSpec::Uz | DofSpec::Ry) {
            c.fail(
                root.key("spring").index(i).key("dof"),
                format!("dof \"{}\" {need}", s.dof.dof().name()),
            );
        }
    }
}
