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
    let on_beams = d
        .beam
        .iter()
        .flat_map(|b| b.nodes.iter().flatten().map(String::as_str));
    let on_frames: std::collections::HashSet<&str> = (d.frame.iter())
        .flat_map(|f| f.nodes.iter().map(String::as_str))
        .chain(massed)
        .chain(on_beams)
        .collect();
    let on_frame = |c: &mut Checker, key: KeyPath, n: &str| {
        if at.contains_key(n) && !on_frames.contains(n) {
            c.fail(key, format!("node \"{n}\" is on no [[frame]] or [[beam]] and carries no mass: it has no DOFs to hold or join"));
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
    plane_beam_nodes(c, d);
    for (i, s) in d.constraint.iter().enumerate() {
        let k = root.key("constraint").index(i);
        let (master, slaves) = s.nodes();
        on_frame(c, k.key("master"), master);
        for (j, n) in slaves.iter().enumerate() {
            on_frame(c, k.key("slaves").index(j), n);
            if let Some(b) = d
                .beam
                .iter()
                .find(|b| b.nodes.iter().flatten().any(|x| x == n))
            {
                c.fail(k.key("slaves").index(j), format!("node \"{n}\" is on beam \"{}\", whose nodes stay retained (its loads, points and wheels read them): make it the master", b.name));
            }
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
        Err(key) => c.fail(key, "these fixed directions leave no DOF to eliminate: every DOF they name is held by a support, on a beam or already follows a constraint".into()),
        Ok((cs, keys)) => {
            if let Err(e) = fe_core::constraint::check(&cs, &fixed) {
                let name = |n: fe_core::NodeId| format!("\"{}\"", d.node[n.0].name);
                let (key, mut msg) = super::super::build::explain_constraint(&e, &keys, name);
                // name the support too
                if let fe_core::constraint::ConstraintError::SlaveHeld(nd, _) = e {
                    let by = (d.support.iter()).position(|s| {
                        s.node_id == nd.node.0 && s.fixed.iter().any(|f| f.dof() == nd.dof)
                    });
                    if let Some(j) = by {
                        msg = msg.replace("a [[support]]", &format!("support[{j}]"));
                    }
                }
                c.fail(key, msg);
            }
        }
    }
}

/// A frame line: two nodes or more, distinct consecutive positions, a valid division,
/// an orientation off every segment, and what a plane deck admits.
fn frame(c: &mut Checker, f: &Frame, k: &KeyPath, at: &HashMap<&str, [f64; 3]>, spatial: bool) {
    if f.group.is_some() {
        c.fail(
            k.key("group"),
            "a frame by `group` needs the deck's `[mesh]`".into(),
        );
    } else if f.nodes.len() < 2 {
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
                if n.is_nan() || n > 1e7 {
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

/// Each beam given by `nodes`: its named nodes on a line parallel to x with increasing x
/// give x0 (the first), y, z and the spans (one span: `length`), each the difference of
/// two nodes' x to the nearest nanometre; no other placement key beside them, and no
/// node on two beams.
pub(super) fn place_beams(c: &mut Checker, d: &mut Deck) {
    let at: HashMap<String, [f64; 3]> = d
        .node
        .iter()
        .map(|n| (n.name.clone(), [n.x, n.y, n.z]))
        .collect();
    let mut owner: HashMap<String, usize> = HashMap::new();
    for (i, b) in d.beam.iter_mut().enumerate() {
        let Some(names) = b.nodes.clone() else {
            continue;
        };
        let k = KeyPath::default().key("beam").index(i);
        if b.length.is_some() || b.spans.is_some() || b.x0 != 0.0 || b.y != 0.0 || b.z != 0.0 {
            c.fail(k.key("nodes"), "expected `nodes` alone, without `x0`, `y`, `z`, `length` or `spans`: the nodes place the beam".into());
            continue;
        }
        let mut points = Vec::new();
        for (j, n) in names.iter().enumerate() {
            match at.get(n) {
                Some(p) => points.push(*p),
                None => c.fail(
                    k.key("nodes").index(j),
                    format!("expected the name of a [[node]], found \"{n}\""),
                ),
            }
            if let Some(other) = owner.insert(n.clone(), i) {
                c.fail(k.key("nodes").index(j), format!("node \"{n}\" is already on beam[{other}]: each beam has its own nodes (tie two with a [[constraint]])"));
            }
        }
        if points.len() != names.len() {
            continue;
        }
        if points.len() < 2 {
            c.fail(k.key("nodes"), "expected at least two node names".into());
            continue;
        }
        let [x0, y, z] = points[0];
        for (j, p) in points.iter().enumerate().skip(1) {
            if p[1] != y
                || p[2] != z
                || p[0].partial_cmp(&points[j - 1][0]) != Some(std::cmp::Ordering::Greater)
            {
                c.fail(k.key("nodes").index(j), format!("a beam runs along +x: node \"{}\" must have the first node's y = {y}, z = {z} and a larger x than the node before", names[j]));
            }
        }
        // the decimal span the deck means: the difference of two decimal coordinates,
        // to the nearest nanometre (−40.96 to 72.96 is 113.92, not 113.91999999999999)
        let spans: Vec<f64> = (points.windows(2))
            .map(|w| ((w[1][0] - w[0][0]) * 1e9).round() / 1e9)
            .collect();
        (b.x0, b.y, b.z) = (x0, y, z);
        if spans.len() == 1 {
            b.length = Some(spans[0]);
        } else {
            b.spans = Some(spans);
        }
    }
}

/// A plane deck's beams have no axial DOF (u_z, r_y only): a bearing may not fix or
/// spring u_x at a node only a beam passes through, and no rigid link may reach one
/// (its u_x would follow r_y).
fn plane_beam_nodes(c: &mut Checker, d: &Deck) {
    if d.space == Space::Spatial {
        return;
    }
    let framed: std::collections::HashSet<&str> = d
        .frame
        .iter()
        .flat_map(|f| f.nodes.iter().map(String::as_str))
        .collect();
    let beam_only = |n: &str| {
        !framed.contains(n)
            && d.beam
                .iter()
                .any(|b| b.nodes.iter().flatten().any(|x| x == n))
    };
    let why = "a plane deck's beams have no axial DOF (uz and ry only)";
    for (i, b) in d.bearing.iter().enumerate() {
        let ux = b
            .kind
            .fixed()
            .iter()
            .chain(&b.fixed)
            .any(|x| *x == DofSpec::Ux)
            || b.k.ux != 0.0
            || b.c.ux != 0.0;
        if let Some(n) = [&b.below, &b.above]
            .into_iter()
            .find(|n| beam_only(n))
            .filter(|_| ux)
        {
            c.fail(KeyPath::default().key("bearing").index(i), format!("{why}: this bearing fixes or springs ux at \"{n}\"; use type = \"free\" or `space = \"spatial\"`"));
        }
    }
    for (i, s) in d.constraint.iter().enumerate() {
        let (master, slaves) = s.nodes();
        let reaches = std::iter::once(master)
            .chain(slaves.iter().map(String::as_str))
            .find(|n| beam_only(n));
        match (s, reaches) {
            (ConstraintSpec::RigidLink { .. }, Some(n)) => c.fail(KeyPath::default().key("constraint").index(i), format!("{why}: a rigid link cannot reach \"{n}\"; tie uz and ry with `equal_dof`, or use `space = \"spatial\"`")),
            (ConstraintSpec::EqualDof { dofs, .. }, Some(n)) if dofs.contains(&DofSpec::Ux) => c.fail(KeyPath::default().key("constraint").index(i).key("dofs"), format!("{why}: \"{n}\" has no ux to tie")),
            _ => {}
        }
    }
}
