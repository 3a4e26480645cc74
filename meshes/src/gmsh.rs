//! Gmsh meshes (MSH 4.1, ASCII or binary) for frames: the nodes, and per physical group
//! its point nodes or its 2-node line elements.
//!
//! The `$Entities`, `$Nodes` and `$Elements` sections are read by the `mshio` crate; the
//! group names of `$PhysicalNames` (always ASCII, Gmsh reference manual §10.1: "MSH file
//! format") here. An element belongs to the groups of its geometric entity. Node tags
//! that are contiguous are taken in file order, as Gmsh writes them (`mshio`'s reading).

use std::collections::HashMap;

/// A named physical group of a mesh and what it holds.
#[derive(Clone, Debug, PartialEq)]
pub struct PhysicalGroup {
    /// Its name.
    pub name: String,
    /// Its dimension: 0 points, 1 curves, 2 surfaces, 3 volumes.
    pub dim: i32,
    /// The nodes of its point elements (indices into [`GmshMesh::nodes`]).
    pub points: Vec<usize>,
    /// Its 2-node line elements (node indices), in file order.
    pub lines: Vec<[usize; 2]>,
}

/// A mesh read from a Gmsh file.
#[derive(Clone, Debug, PartialEq)]
pub struct GmshMesh {
    /// Node coordinates (m), in file order.
    pub nodes: Vec<[f64; 3]>,
    /// The named physical groups, in the order of `$PhysicalNames`.
    pub groups: Vec<PhysicalGroup>,
}

/// The (dimension, tag) → name table of `$PhysicalNames`.
fn physical_names(bytes: &[u8]) -> Result<HashMap<(i32, i32), String>, String> {
    let start = b"$PhysicalNames";
    let Some(at) = bytes.windows(start.len()).position(|w| w == start) else {
        return Ok(HashMap::new());
    };
    let rest = &bytes[at + start.len()..];
    let end = rest
        .windows(b"$EndPhysicalNames".len())
        .position(|w| w == b"$EndPhysicalNames")
        .ok_or("$PhysicalNames without $EndPhysicalNames")?;
    let text = std::str::from_utf8(&rest[..end]).map_err(|e| format!("$PhysicalNames: {e}"))?;
    let mut lines = text.lines().map(str::trim).filter(|l| !l.is_empty());
    let count: usize = lines
        .next()
        .and_then(|l| l.parse().ok())
        .ok_or("$PhysicalNames: expected the number of names")?;
    let mut out = HashMap::new();
    for line in lines.take(count) {
        let bad = || format!("$PhysicalNames: expected `dim tag \"name\"`, found `{line}`");
        let mut parts = line.splitn(3, char::is_whitespace);
        let dim = parts.next().and_then(|d| d.parse().ok()).ok_or_else(bad)?;
        let tag = parts
            .next()
            .and_then(|t| t.trim().parse().ok())
            .ok_or_else(bad)?;
        let name = parts
            .next()
            .ok_or_else(bad)?
            .trim()
            .trim_matches('"')
            .to_string();
        out.insert((dim, tag), name);
    }
    Ok(out)
}

/// Reads a Gmsh MSH 4.1 file's bytes (ASCII or binary).
pub fn read_gmsh(bytes: &[u8]) -> Result<GmshMesh, String> {
    let names = physical_names(bytes)?;
    let msh = mshio::parse_msh_bytes(bytes).map_err(|e| format!("not a Gmsh MSH 4.1 mesh: {e}"))?;
    let data = msh.data;
    // node tags → indices, in file order
    let (mut nodes, mut index) = (Vec::new(), HashMap::new());
    let node_data = data.nodes.ok_or("the mesh has no $Nodes")?;
    let mut next_tag = node_data.min_node_tag;
    for block in &node_data.node_blocks {
        let tags: Vec<u64> = match &block.node_tags {
            Some(map) => {
                let mut t: Vec<(u64, usize)> = map.iter().map(|(k, v)| (*k, *v)).collect();
                t.sort_by_key(|x| x.1);
                t.into_iter().map(|x| x.0).collect()
            }
            None => (0..block.nodes.len() as u64)
                .map(|i| next_tag + i)
                .collect(),
        };
        next_tag += block.nodes.len() as u64;
        for (tag, n) in tags.into_iter().zip(&block.nodes) {
            index.insert(tag, nodes.len());
            nodes.push([n.x, n.y, n.z]);
        }
    }
    // entity (dim, tag) → its physical tags
    let mut physical: HashMap<(i32, i32), Vec<i32>> = HashMap::new();
    if let Some(e) = &data.entities {
        physical.extend(
            e.points
                .iter()
                .map(|p| ((0, p.tag), p.physical_tags.clone())),
        );
        physical.extend(
            e.curves
                .iter()
                .map(|c| ((1, c.tag), c.physical_tags.clone())),
        );
        physical.extend(
            e.surfaces
                .iter()
                .map(|s| ((2, s.tag), s.physical_tags.clone())),
        );
        physical.extend(
            e.volumes
                .iter()
                .map(|v| ((3, v.tag), v.physical_tags.clone())),
        );
    }
    let mut order: Vec<((i32, i32), String)> = names.into_iter().collect();
    order.sort();
    let mut groups: Vec<PhysicalGroup> = order
        .iter()
        .map(|((dim, _), name)| PhysicalGroup {
            name: name.clone(),
            dim: *dim,
            points: Vec::new(),
            lines: Vec::new(),
        })
        .collect();
    let node = |t: &u64| {
        index.get(t).copied().ok_or(format!(
            "an element names node {t}, which the mesh does not have"
        ))
    };
    for block in data.elements.map(|e| e.element_blocks).unwrap_or_default() {
        let tags = physical
            .get(&(block.entity_dim, block.entity_tag))
            .cloned()
            .unwrap_or_default();
        for ptag in tags {
            let Some(g) = order
                .iter()
                .position(|((d, t), _)| (*d, *t) == (block.entity_dim, ptag))
            else {
                continue;
            };
            for e in &block.elements {
                match (block.entity_dim, e.nodes.as_slice()) {
                    (0, [a]) => groups[g].points.push(node(a)?),
                    (1, [a, b]) => groups[g].lines.push([node(a)?, node(b)?]),
                    (1, _) => {
                        return Err(format!(
                            "group \"{}\": only 2-node lines are frames, found {:?}",
                            groups[g].name, block.element_type
                        ))
                    }
                    _ => {}
                }
            }
        }
    }
    Ok(GmshMesh { nodes, groups })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn portal(file: &str) -> GmshMesh {
        let path = format!("{}/gmsh/{file}", env!("CARGO_MANIFEST_DIR"));
        read_gmsh(&std::fs::read(path).unwrap()).unwrap()
    }

    #[test]
    fn the_portal_mesh_reads_the_same_in_ascii_and_binary() {
        // meshes/gmsh/skewed_portal.geo meshed by Gmsh 4.15 (12 + 12 + 20 line elements,
        // 45 nodes): both encodings give the same groups and nodes (to the 16 digits the
        // ASCII file prints: 1e-15 relative)
        let (a, b) = (portal("skewed_portal.msh"), portal("skewed_portal_bin.msh"));
        assert_eq!(a.groups, b.groups);
        for (p, q) in a.nodes.iter().zip(&b.nodes) {
            for k in 0..3 {
                assert!(
                    (p[k] - q[k]).abs() <= 1e-15 * p[k].abs().max(1.0),
                    "{p:?} {q:?}"
                );
            }
        }
        assert_eq!(a.nodes.len(), 45);
        let group = |n: &str| a.groups.iter().find(|g| g.name == n).unwrap();
        assert_eq!(group("columns").lines.len(), 24);
        assert_eq!(group("beam").lines.len(), 20);
        let top = group("B_top");
        assert_eq!((top.dim, top.points.len()), (0, 1));
        let p = a.nodes[top.points[0]];
        assert!((p[0] - 10.0 * (30f64).to_radians().cos()).abs() < 1e-12 && p[2] == 6.0);
        // every line of the beam joins the two column tops through its own nodes
        let beam = &group("beam").lines;
        let ends: Vec<usize> = beam.iter().flatten().copied().collect();
        assert!(ends.contains(&group("A_top").points[0]) && ends.contains(&top.points[0]));
    }

    #[test]
    fn a_file_that_is_not_a_mesh_is_an_error() {
        assert!(read_gmsh(b"$MeshFormat\n2.2 0 8\n$EndMeshFormat\n").is_err());
        assert!(read_gmsh(b"hello").is_err());
    }
}
