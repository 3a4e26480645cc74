//! Deck → model for the structure in space: named nodes, frame lines, supports (held,
//! elastic, skewed), bearings and constraints (docs/deck.md, "Frames, supports,
//! bearings").

use super::super::error::KeyPath;
use super::super::schema::*;
use super::{mass_kind, member_section, BeamInfo};
use elements::{Axes, Frame3d, PointMass, Releases, SpringDamper};
use fe_core::constraint::{self, from_relations, Constraint, ConstraintError};
use fe_core::reactions::Holding;
use fe_core::{Model, NodeDof, NodeId};
use std::collections::{HashMap, HashSet};

/// A deck frame line in the model.
#[derive(Clone, Debug)]
pub struct FrameInfo {
    /// Deck name.
    pub name: String,
    /// Its nodes in order along the line.
    pub nodes: Vec<NodeId>,
    /// Model element index of each member.
    pub elements: Vec<usize>,
    /// Each member as built (its axes and section forces; the model's element may be
    /// seen through constraints).
    pub members: Vec<Frame3d>,
}

/// The model nodes of the deck's `[[node]]`s, in deck order: a beam's node at its span
/// bound where the beam is given by `nodes`, else a new node.
pub(super) fn add_nodes(d: &Deck, model: &mut Model, beams: &[BeamInfo]) -> Vec<NodeId> {
    let mut on_beams: HashMap<&str, NodeId> = HashMap::new();
    for (b, info) in d.beam.iter().zip(beams) {
        for (name, &station) in b.nodes.iter().flatten().zip(&info.mesh.span_bounds) {
            on_beams.insert(name, info.nodes[station]);
        }
    }
    d.node
        .iter()
        .map(|n| match on_beams.get(n.name.as_str()) {
            Some(&id) => id,
            None => model.add_node_at(n.x, n.y, n.z),
        })
        .collect()
}

/// The masses lumped at named nodes (in a plane deck on u_x only where a frame gives
/// the node an axial DOF: a plane beam has none).
pub(super) fn add_masses(d: &Deck, model: &mut Model, named: &[NodeId]) {
    let framed: HashSet<usize> = d
        .frame
        .iter()
        .flat_map(|f| f.node_ids.iter().copied())
        .collect();
    for (i, (n, &id)) in d.node.iter().zip(named).enumerate() {
        if n.mass > 0.0 || n.inertia.iter().any(|j| *j > 0.0) {
            let m = match d.space {
                Space::Spatial => PointMass::spatial(id, n.mass, n.inertia),
                Space::Plane if framed.contains(&i) => {
                    PointMass::plane_frame(id, n.mass, n.inertia[1])
                }
                Space::Plane => PointMass::new(id, n.mass, n.inertia[1]),
            };
            model.add_element(Box::new(m));
        }
    }
}

/// The frame lines: each segment divided into equal members, the releases at the line's
/// two ends.
pub(super) fn add_frames(d: &Deck, model: &mut Model, named: &[NodeId]) -> Vec<FrameInfo> {
    let spatial = d.space == Space::Spatial;
    let mut out = Vec::new();
    for f in &d.frame {
        let (_, _, sec) = member_section(&d.section[f.section_id], f.theory);
        let kind = mass_kind(f.mass);
        let at = |i: usize| {
            let n = &d.node[f.node_ids[i]];
            [n.x, n.y, n.z]
        };
        let mut nodes = vec![named[f.node_ids[0]]];
        for s in 1..f.node_ids.len() {
            let (a, b) = (at(s - 1), at(s));
            let len = (0..3).map(|k| (b[k] - a[k]).powi(2)).sum::<f64>().sqrt();
            let n = f.element_count(len) as usize;
            for j in 1..n {
                let t = j as f64 / n as f64;
                let p: [f64; 3] = std::array::from_fn(|k| a[k] + t * (b[k] - a[k]));
                nodes.push(model.add_node_at(p[0], p[1], p[2]));
            }
            nodes.push(named[f.node_ids[s]]);
        }
        let coords: Vec<[f64; 3]> = (nodes.iter())
            .map(|n| {
                let p = model.nodes[n.0];
                [p.x, p.y, p.z]
            })
            .collect();
        let last = nodes.len() - 2;
        let (mut elements, mut members) = (Vec::new(), Vec::new());
        for (e, w) in nodes.windows(2).enumerate() {
            let axes = Axes::of_member(coords[e], coords[e + 1], f.orientation)
                .expect("validated frame geometry");
            let releases = Releases {
                a: flags(&f.release_start, e == 0),
                b: flags(&f.release_end, e == last),
            };
            let ends = [w[0], w[1]];
            let member = if spatial {
                Frame3d::new(ends, axes, sec, kind)
            } else {
                Frame3d::plane(ends, axes, sec, kind).expect("validated plane frame")
            };
            let member = member.with_releases(releases);
            members.push(member.clone());
            elements.push(model.add_element(Box::new(member)));
        }
        out.push(FrameInfo {
            name: f.name.clone(),
            nodes,
            elements,
            members,
        });
    }
    out
}

/// The released local DOFs of one end (none away from the line's ends).
fn flags(list: &[ReleaseSpec], at_end: bool) -> [bool; 6] {
    std::array::from_fn(|i| at_end && list.iter().any(|r| r.local_index() == i))
}

/// A DOF along the axes turned by `angle_deg` about z, as weights of the node's global
/// DOFs: translations along x′ = (c, s, 0), y′ = (−s, c, 0), z; rotations in vbi's slope
/// form, r′_x = c R_x − s R_y, r′_y = s R_x + c R_y, r′_z = R_z ([`fe_core::Dof`]).
fn along(node: NodeId, dof: DofSpec, angle_deg: f64) -> Vec<(NodeDof, f64)> {
    use fe_core::Dof;
    let (s, c) = if angle_deg == 0.0 {
        (0.0, 1.0)
    } else {
        angle_deg.to_radians().sin_cos()
    };
    let terms: &[(Dof, f64)] = &match dof {
        DofSpec::Ux => [(Dof::Ux, c), (Dof::Uy, s)],
        DofSpec::Uy => [(Dof::Ux, -s), (Dof::Uy, c)],
        DofSpec::Rx => [(Dof::Rx, c), (Dof::Ry, -s)],
        DofSpec::Ry => [(Dof::Rx, s), (Dof::Ry, c)],
        DofSpec::Uz => [(Dof::Uz, 1.0), (Dof::Uz, 0.0)],
        DofSpec::Rz => [(Dof::Rz, 1.0), (Dof::Rz, 0.0)],
    };
    terms
        .iter()
        .filter(|(_, w)| *w != 0.0)
        .map(|&(d, w)| (NodeDof::new(node, d), w))
        .collect()
}

/// Every support's held DOFs: along the global axes the DOF itself (`model.fixed`);
/// skewed ones are relations, made constraints in [`constraints`].
pub(in crate::deck) fn held(d: &Deck, named: &[NodeId]) -> Vec<NodeDof> {
    let mut out = Vec::new();
    for s in &d.support {
        for &dof in &s.fixed {
            if let [(nd, w)] = along(named[s.node_id], dof, s.angle_deg)[..] {
                if w == 1.0 {
                    out.push(nd);
                }
            }
        }
    }
    out
}

/// The springs and dashpots of the supports (to the ground) and bearings (between their
/// nodes), along their axes; what holds each support's node along the global axes (its
/// fixed DOFs and its springs to ground: the reactions' rows; a skewed support's
/// directions are left out).
pub(super) fn add_springs(d: &Deck, model: &mut Model, named: &[NodeId]) -> Vec<Vec<Holding>> {
    let supports = d
        .support
        .iter()
        .map(|s| (&s.k, &s.c, s.angle_deg, named[s.node_id], None));
    let bearings = d.bearing.iter().map(|b| {
        let (below, above) = (named[b.node_ids.0], named[b.node_ids.1]);
        (&b.k, &b.c, b.angle_deg, above, Some(below))
    });
    let mut holdings: Vec<Vec<Holding>> = (d.support.iter())
        .map(|s| {
            let fixed = s
                .fixed
                .iter()
                .map(|&dof| along(named[s.node_id], dof, s.angle_deg));
            fixed
                .filter_map(|t| {
                    matches!(t[..], [(_, w)] if w == 1.0).then(|| Holding::Fixed(t[0].0))
                })
                .collect()
        })
        .collect();
    for (i, (k, c, angle, node, other)) in supports.chain(bearings).enumerate() {
        for ((dof, kv), (_, cv)) in k.values().into_iter().zip(c.values()) {
            if kv == 0.0 && cv == 0.0 {
                continue;
            }
            let mut terms = along(node, dof, angle);
            if let Some(o) = other {
                terms.extend(along(o, dof, angle).into_iter().map(|(nd, w)| (nd, -w)));
            }
            let single = matches!(terms[..], [(_, w)] if w == 1.0).then(|| terms[0].0);
            let e = model.add_element(Box::new(SpringDamper::combination(terms, kv, cv)));
            if let (Some(nd), Some(h)) = (single.filter(|_| other.is_none()), holdings.get_mut(i)) {
                h.push(Holding::Grounded(nd, vec![e]));
            }
        }
    }
    holdings
}

/// The deck's constraints with the key each comes from (`origin` indexes the keys):
/// the `[[constraint]]`s first (their slaves as given), then the skewed supports' held
/// directions, then the bearings' fixed DOFs (the lower node the slave where it is
/// free to be, else the upper; never a beam's node). `None` with the key of a relation
/// that has no DOF left to eliminate (its DOFs all held, on beams, or slaves already).
pub(in crate::deck) fn constraints(
    d: &Deck,
    named: &[NodeId],
    fixed: &HashSet<NodeDof>,
) -> Result<(Vec<Constraint>, Vec<KeyPath>), KeyPath> {
    let root = KeyPath::default();
    let position = |i: usize| {
        let n = &d.node[i];
        [n.x, n.y, n.z]
    };
    let (mut out, mut keys) = (Vec::new(), Vec::new());
    for (i, c) in d.constraint.iter().enumerate() {
        let (master, slaves) = c.node_ids();
        for &s in slaves {
            let o = keys.len();
            out.extend(match c {
                ConstraintSpec::RigidLink { .. } => constraint::rigid_link(
                    (named[*master], position(*master)),
                    (named[s], position(s)),
                    o,
                ),
                ConstraintSpec::EqualDof { dofs, .. } => {
                    let list: Vec<_> = dofs.iter().map(|d| d.dof()).collect();
                    constraint::equal_dof(named[*master], named[s], &list, o)
                }
            });
            keys.push(root.key("constraint").index(i));
        }
    }
    // a beam's nodes stay retained: its loads, probes, wheels and layers read them by
    // equation
    let on_beams: HashSet<NodeId> = (d.beam.iter())
        .flat_map(|b| b.nodes.iter().flatten())
        .filter_map(|n| d.node.iter().position(|x| &x.name == n))
        .map(|i| named[i])
        .collect();
    let mut slaves: HashSet<NodeDof> = out.iter().map(|c| c.slave).collect();
    let mut relate = |rows: Vec<Vec<(NodeDof, f64)>>, prefer: Option<NodeId>, key: KeyPath| {
        if rows.is_empty() {
            return Ok(());
        }
        let free = |n: NodeDof, s: &HashSet<NodeDof>| {
            !fixed.contains(&n) && !s.contains(&n) && !on_beams.contains(&n.node)
        };
        let o = keys.len();
        let first =
            prefer.and_then(|p| from_relations(&rows, |n| n.node == p && free(n, &slaves), o));
        let made = first
            .or_else(|| from_relations(&rows, |n| free(n, &slaves), o))
            .ok_or_else(|| key.clone())?;
        slaves.extend(made.iter().map(|c| c.slave));
        out.extend(made);
        keys.push(key);
        Ok(())
    };
    for (i, s) in d.support.iter().enumerate() {
        let rows = (s.fixed.iter())
            .map(|&dof| along(named[s.node_id], dof, s.angle_deg))
            .filter(|t| !matches!(t[..], [(_, w)] if w == 1.0))
            .collect();
        relate(rows, None, root.key("support").index(i).key("angle_deg"))?;
    }
    for (i, b) in d.bearing.iter().enumerate() {
        let (below, above) = (named[b.node_ids.0], named[b.node_ids.1]);
        let rows = (b.kind.fixed().iter().chain(&b.fixed))
            .map(|&dof| {
                let mut t = along(above, dof, b.angle_deg);
                t.extend(
                    along(below, dof, b.angle_deg)
                        .into_iter()
                        .map(|(n, w)| (n, -w)),
                );
                t
            })
            .collect();
        relate(rows, Some(below), root.key("bearing").index(i).key("fixed"))?;
    }
    Ok((out, keys))
}

/// The message of a constraint error, with the deck keys of the constraints it names and
/// the deck name of the node; and the key it belongs to.
pub(in crate::deck) fn explain(
    e: &ConstraintError,
    keys: &[KeyPath],
    node_name: impl Fn(NodeId) -> String,
) -> (KeyPath, String) {
    let dof = |nd: &NodeDof| format!("{} of node {}", nd.dof.name(), node_name(nd.node));
    match e {
        ConstraintError::SlaveTwice(nd, a, b) => (
            keys[*b].clone(),
            format!("{} is already tied by {}: a DOF may follow one constraint only (make the other node the slave, or tie through the same master)", dof(nd), keys[*a]),
        ),
        ConstraintError::SlaveHeld(nd, o) => (
            keys[*o].clone(),
            format!("{} is held by a [[support]] and would follow this constraint: hold the master instead, or drop one of the two", dof(nd)),
        ),
        ConstraintError::Cycle(nd, o) => (
            keys[*o].clone(),
            format!("the constraints make {} depend on itself: a master must not follow its own slave", dof(nd)),
        ),
        ConstraintError::TooManyDofs(_) => (keys.last().cloned().unwrap_or_default(), e.to_string()),
    }
}
