//! Checks of the beam theories: what a Timoshenko beam needs of its section.

use super::super::error::KeyPath;
use super::super::schema::*;
use super::Checker;

/// Checks the shear keys of every section and, for each `theory = "timoshenko"` beam,
/// that its section gives the shear rigidity κGA and the rotary inertia ρI.
pub(super) fn check(c: &mut Checker, d: &Deck) {
    let root = KeyPath::default();
    for (i, s) in d.section.iter().enumerate() {
        let k = root.key("section").index(i);
        if let Some(v) = s.kappa {
            c.positive(k.key("kappa"), v, "shear coefficient");
        }
        if let Some(v) = s.gas {
            c.positive(k.key("GAs"), v, "N");
        }
        if let (Some(v), false) = (s.g, d.space == Space::Spatial) {
            c.positive(k.key("G"), v, "Pa");
        }
    }
    let spatial = d.space == Space::Spatial;
    let beams = (d.beam.iter().enumerate()).map(|(i, b)| ("beam", i, &b.section, b.theory));
    let frames = (d.frame.iter().enumerate()).map(|(i, f)| ("frame", i, &f.section, f.theory));
    for (what, i, section, theory) in beams.chain(frames) {
        let Some(s) = d.section.iter().find(|s| &s.name == section) else {
            continue;
        };
        if theory != Theory::Timoshenko {
            continue;
        }
        let k = root.key(what).index(i).key("theory");
        let shear = s.gas.is_some() || (s.g.is_some() && s.kappa.is_some() && s.a.is_some());
        if !shear {
            c.fail(k.clone(), format!("a Timoshenko beam needs the shear rigidity of its section \"{}\": GAs (N), or G (Pa), kappa and A (m^2)", s.name));
        }
        let lateral = !spatial || s.iz.is_some();
        if !(s.rho.is_some() && s.i.is_some() && lateral) {
            let iz = if spatial { " and Iz (m^4)" } else { "" };
            c.fail(k, format!("a Timoshenko beam needs the rotary inertia ρI of its section \"{}\": give E, I, rho and A{iz} (not EI and m)", s.name));
        }
    }
}
