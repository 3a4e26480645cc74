//! A deck's `[mesh]`: a Gmsh file whose physical groups become named nodes and frame
//! members before the deck is checked (docs/deck.md, "Meshes from Gmsh").

use super::super::error::KeyPath;
use super::super::schema::*;
use super::Checker;
use std::collections::{BTreeSet, HashMap};

/// The prefix of the names of a mesh's unnamed nodes (`mesh:17`, its 1-based index).
pub(crate) const MESH_NODE: &str = "mesh:";

/// Reads the deck's mesh: each mesh node used by a group becomes a `[[node]]` (named by
/// its point group where one holds it alone, else `mesh:I`), and each `[[frame]]` with a
/// `group` becomes one frame per line element of the group (`NAME:K`, the element divided
/// into `elements`, default 1).
pub(super) fn expand(c: &mut Checker, d: &mut Deck) {
    let Some(spec) = &d.mesh else { return };
    let key = KeyPath::default().key("mesh").key("file");
    let path = d.dir.join(&spec.file);
    let mesh = match std::fs::read(&path)
        .map_err(|e| e.to_string())
        .and_then(|b| meshes::read_gmsh(&b))
    {
        Ok(m) => m,
        Err(e) => return c.fail(key, format!("cannot read the mesh {}: {e}", path.display())),
    };
    let mut names: HashMap<usize, String> = HashMap::new();
    for g in mesh.groups.iter().filter(|g| g.dim == 0) {
        match g.points[..] {
            [n] => {
                names.insert(n, g.name.clone());
            }
            _ => c.fail(
                key.clone(),
                format!(
                    "point group \"{}\" holds {} points: a group that names a node holds one",
                    g.name,
                    g.points.len()
                ),
            ),
        }
    }
    let used: BTreeSet<usize> = (mesh.groups.iter())
        .flat_map(|g| {
            g.points
                .iter()
                .copied()
                .chain(g.lines.iter().flatten().copied())
        })
        .collect();
    let name = |i: usize| {
        names
            .get(&i)
            .cloned()
            .unwrap_or_else(|| format!("{MESH_NODE}{}", i + 1))
    };
    let taken: BTreeSet<String> = d.node.iter().map(|n| n.name.clone()).collect();
    for &i in &used {
        let n = name(i);
        if taken.contains(&n) {
            c.fail(
                key.clone(),
                format!("the mesh's node \"{n}\" is also a [[node]] of the deck"),
            );
        }
        let [x, y, z] = mesh.nodes[i];
        d.node.push(NodeSpec {
            name: n,
            x,
            y,
            z,
            mass: 0.0,
            inertia: [0.0; 3],
        });
    }
    let frames = std::mem::take(&mut d.frame);
    for (i, f) in frames.into_iter().enumerate() {
        let Some(group) = f.group.clone() else {
            d.frame.push(f);
            continue;
        };
        let k = KeyPath::default().key("frame").index(i);
        let Some(g) = mesh.groups.iter().find(|g| g.name == group && g.dim == 1) else {
            c.fail(
                k.key("group"),
                format!("expected the name of a line group of the mesh, found \"{group}\""),
            );
            continue;
        };
        if !f.nodes.is_empty()
            || f.element_size.is_some()
            || !f.release_start.is_empty()
            || !f.release_end.is_empty()
        {
            c.fail(k.key("group"), "a frame by `group` takes its members from the mesh: no `nodes`, `element_size` or releases beside it".into());
            continue;
        }
        for (j, [a, b]) in g.lines.iter().enumerate() {
            d.frame.push(Frame {
                name: format!("{}:{}", f.name, j + 1),
                section: f.section.clone(),
                section_id: 0,
                nodes: vec![name(*a), name(*b)],
                group: None,
                node_ids: Vec::new(),
                elements: Some(f.elements.unwrap_or(1)),
                element_size: None,
                orientation: f.orientation,
                theory: f.theory,
                mass: f.mass,
                release_start: Vec::new(),
                release_end: Vec::new(),
            });
        }
    }
}
