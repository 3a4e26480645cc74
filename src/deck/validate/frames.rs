//! Checks of the structure in space: nodes, frame lines, supports, bearings and
//! constraints (what the plane deck admits of them, values, references, and the
//! constraints' consistency named by their deck keys).

use super::super::error::KeyPath;
use super::super::schema::*;
use super::Checker;
use std::collections::HashMap;

/// The DOFs of the x–z plane (plane decks).
const PLANE: [DofSpec; 3] = [DofSpec::Ux, DofSpec::Uz, DofSpec::Ry];
/// The releases of the x–z plane.
const PLANE_RELEASES: [ReleaseSpec; 3] = [ReleaseSpec::N, ReleaseSpec::Vz, ReleaseSpec::My];

/// Checks every `[[node]]`, `[[frame]]`, `[[support]]`, `[[bearing]]` and
/// `[[constraint]]`.
pub(super) fn check(c: &mut Checker, d: &Deck) {
    c.unique("node", d.node.iter().map(|n| n.name.as_str()));
    c.unique("frame", d.frame.iter().map(|n| n.name.as_str()));
    c.unique("bearing", d.bearing.iter().map(|n| n.name.as_str()));
    let root = KeyPath::default();
    let spatial = d.space == Space::Spatial;
    for (i, n) in d.node.iter().enumerate() {
        let k = root.key("node").index(i);
        c.finite(k.key("x"), n.x, "m");
        c.finite(k.key("y"), n.y, "m");
        c.finite(k.key("z"), n.z, "m");
        c.non_negative(k.key("mass"), n.mass, "kg");
        for (j, v) in n.inertia.iter().enumerate() {
            c.non_negative(k.key("inertia").index(j), *v, "kg·m²");
            if !spatial && j != 1 && *v != 0.0 {
                c.fail(
                    k.key("inertia").index(j),
                    "a plane deck's nodes take J_y only: give [0, J_y, 0]".into(),
                );
            }
        }
    }
    let at: HashMap<&str, [f64; 3]> = d
        .node
        .iter()
        .map(|n| (n.name.as_str(), [n.x, n.y, n.z]))
        .collect();
    for (i, f) in d.frame.iter().enumerate() {
        frame(c, f, &root.key("frame").index(i), &at, spatial);
    }
    // a node has DOFs when a frame passes through it or it carries a mass
    let massed = (d.node.iter())
        .filter(|n| n.mass > 0.0 || n.inertia.iter().any(|j| *j > 0.0))
        .map(|n| n.name.as_str());
    let on_frames: std::collections::HashSet<&str> = (d.frame.iter())
        .flat_map(|f| f.nodes.iter().map(String::as_str))
        .chain(massed)
        .collect();
    let on_frame = |c: &mut Checker, key: KeyPath, n: &str| {
        if at.contains_key(n) && !on_frames.contains(n) {
            c.fail(key, format!("node \"{n}\" is on no [[frame]] and carries no mass: it has no DOFs to hold or join"));
        }
    };
    for (i, s) in d.support.iter().enumerate() {
        let k = root.key("support").index(i);
        on_frame(c, k.key("node"), &s.node);
        dofs(c, &k.key("fixed"), &s.fixed, spatial);
        values(c, &k, [&s.k, &s.c], &s.fixed, spatial);
        angle(c, &k, s.angle_deg, spatial);
    }
    for (i, b) in d.bearing.iter().enumerate() {
        let k = root.key("bearing").index(i);
        on_frame(c, k.key("below"), &b.below);
        on_frame(c, k.key("above"), &b.above);
        if b.below == b.above {
            c.fail(
                k.key("above"),
                format!("expected a node other than `below` (\"{}\")", b.below),
            );
        }
        let fixed: Vec<DofSpec> = b.kind.fixed().iter().chain(&b.fixed).copied().collect();
        dofs(c, &k.key("fixed"), &fixed, spatial);
        values(c, &k, [&b.k, &b.c], &fixed, spatial);
        angle(c, &k, b.angle_deg, spatial);
    }
    for (i, s) in d.constraint.iter().enumerate() {
        let k = root.key("constraint").index(i);
        let (master, slaves) = s.nodes();
        on_frame(c, k.key("master"), master);
        for (j, n) in slaves.iter().enumerate() {
            on_frame(c, k.key("slaves").index(j), n);
            if n == master {
                c.fail(
                    k.key("slaves").index(j),
                    format!("expected a node other than the master \"{master}\""),
                );
            }
        }
        if slaves.is_empty() {
            c.fail(k.key("slaves"), "expected at least one slave node".into());
        }
        if let ConstraintSpec::EqualDof { dofs: list, .. } = s {
            dofs(c, &k.key("dofs"), list, spatial);
            if list.is_empty() {
                c.fail(k.key("dofs"), "expected at least one DOF to tie".into());
            }
        }
    }
}

/// The constraints of the deck against each other and the supports, as the build makes
/// them (deck node i as model node i), each error at the key of the constraint it names.
/// Run once the names resolve.
pub(super) fn consistent(c: &mut Checker, d: &Deck) {
    let named: Vec<fe_core::NodeId> = (0..d.node.len()).map(fe_core::NodeId).collect();
    let fixed = super::super::build::held(d, &named).into_iter().collect();
    match super::super::build::deck_constraints(d, &named, &fixed) {
        Err(key) => c.fail(key, "these fixed directions leave no DOF to eliminate: every DOF they name is held by a support or already follows a constraint".into()),
        Ok((cs, keys)) => {
            if let Err(e) = fe_core::constraint::check(&cs, &fixed) {
                let name = |n: fe_core::NodeId| format!("\"{}\"", d.node[n.0].name);
                let (key, msg) = super::super::build::explain_constraint(&e, &keys, name);
                c.fail(key, msg);
            }
        }
    }
}

/// A frame line: two nodes or more, distinct consecutive positions, a valid division,
/// an orientation off every segment, and what a plane deck admits.
fn frame(c: &mut Checker, f: &Frame, k: &KeyPath, at: &HashMap<&str, [f64; 3]>, spatial: bool) {
    if f.nodes.len() < 2 {
        c.fail(
            k.key("nodes"),
            format!("expected at least two node names, found {}", f.nodes.len()),
        );
    }
    match (f.elements, f.element_size) {
        (Some(n), None) if !(1..=10_000_000).contains(&n) => c.fail(
            k.key("elements"),
            format!("expected 1 to 10⁷ elements per segment, found {n}"),
        ),
        (None, Some(h)) => c.positive(k.key("element_size"), h, "m"),
        (Some(_), None) => {}
        _ => c.fail(
            k.clone(),
            "expected exactly one of `elements` (per segment) or `element_size` (m)".into(),
        ),
    }
    if let Some(v) = f.orientation {
        if !v.iter().all(|x| x.is_finite()) || (!spatial && v[1] != 0.0) {
            c.fail(
                k.key("orientation"),
                format!(
                    "expected three finite components{}, found {v:?}",
                    if spatial {
                        ""
                    } else {
                        " with y = 0 (the x–z plane)"
                    }
                ),
            );
        }
    }
    let points: Vec<Option<&[f64; 3]>> = f.nodes.iter().map(|n| at.get(n.as_str())).collect();
    for (j, w) in points.windows(2).enumerate() {
        let (Some(a), Some(b)) = (w[0], w[1]) else {
            continue;
        };
        let key = k.key("nodes").index(j + 1);
        match elements::Axes::of_member(*a, *b, f.orientation) {
            Err(e) => c.fail(
                key,
                format!(
                    "segment from \"{}\" to \"{}\": {e}",
                    f.nodes[j],
                    f.nodes[j + 1]
                ),
            ),
            Ok(axes) if !spatial && (a[1] != b[1] || (axes.e[1][1].abs() - 1.0).abs() > 1e-9) => c
                .fail(
                    key,
                    format!(
                        "a plane deck's frames lie in the x–z plane: \"{}\" and \"{}\" differ in y",
                        f.nodes[j],
                        f.nodes[j + 1]
                    ),
                ),
            Ok(_) => {
                let n = f.element_count(
                    ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2)).sqrt(),
                );
                if !(n <= 1e7) {
                    c.fail(
                        key,
                        format!("the segment would have {n:.3e} elements: at most 10⁷"),
                    );
                }
            }
        }
    }
    for (key, list) in [
        ("release_start", &f.release_start),
        ("release_end", &f.release_end),
    ] {
        if let Some(r) = list
            .iter()
            .find(|r| !spatial && !PLANE_RELEASES.contains(r))
        {
            c.fail(
                k.key(key),
                format!("a plane deck's frames release only \"n\", \"vz\" or \"my\", found {r:?}"),
            );
        }
    }
    for r in [
        ReleaseSpec::N,
        ReleaseSpec::Vy,
        ReleaseSpec::Vz,
        ReleaseSpec::T,
    ] {
        if f.release_start.contains(&r) && f.release_end.contains(&r) && f.nodes.len() == 2 {
            c.fail(
                k.key("release_end"),
                format!("{r:?} released at both ends leaves the member a mechanism"),
            );
        }
    }
}

/// DOF names a plane deck admits (ux, uz, ry), and no DOF named twice.
fn dofs(c: &mut Checker, k: &KeyPath, list: &[DofSpec], spatial: bool) {
    for (j, d) in list.iter().enumerate() {
        if !spatial && !PLANE.contains(d) {
            c.fail(
                k.index(j),
                format!("a plane deck has the DOFs ux, uz and ry only, found {d:?}"),
            );
        }
        if list[..j].contains(d) {
            c.fail(k.index(j), format!("{d:?} is named twice"));
        }
    }
}

/// Springs and dashpots ≥ 0, none on a fixed DOF, none off the plane of a plane deck.
fn values(
    c: &mut Checker,
    k: &KeyPath,
    [ks, cs]: [&DofValues; 2],
    fixed: &[DofSpec],
    spatial: bool,
) {
    for (what, v, unit) in [
        ("k", ks, ["N/m", "N·m/rad"]),
        ("c", cs, ["N·s/m", "N·m·s/rad"]),
    ] {
        for (dof, x) in v.values() {
            let key = k.key(what).key(&format!("{dof:?}").to_lowercase());
            let unit = unit[usize::from(dof.dof().is_rotation())];
            c.non_negative(key.clone(), x, unit);
            if x != 0.0 && fixed.contains(&dof) {
                c.fail(
                    key.clone(),
                    format!("{dof:?} is fixed: it takes no spring or dashpot"),
                );
            }
            if x != 0.0 && !spatial && !PLANE.contains(&dof) {
                c.fail(
                    key,
                    format!("a plane deck has the DOFs ux, uz and ry only, found {dof:?}"),
                );
            }
        }
    }
}

/// A plan angle: finite, and 0 in plane decks.
fn angle(c: &mut Checker, k: &KeyPath, a: f64, spatial: bool) {
    c.finite(k.key("angle_deg"), a, "degrees");
    if !spatial && a != 0.0 {
        c.fail(
            k.key("angle_deg"),
            "a skewed support or bearing needs `space = \"spatial\"`".into(),
        );
    }
}
