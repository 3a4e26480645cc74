//! Deck → FE model: meshes, elements, supports, layers, springs, masses and loads.

use super::schema::*;
use super::validate::beam_mesh;
use elements::{
    Beam2d, Beam3d, Bending, ElasticLayer, LayerAction, LayerHandle, LayerOverlap, LineElement,
    LineShape, MassKind, Plane, PointMass, Section3d, Shear, SpringDamper,
};
use fe_core::reactions::Holding;
use fe_core::{Dof, Model, NodalLoad, NodeDof, NodeId};
use meshes::{LayeredMesh, LineMesh};
use std::collections::BTreeMap;

mod frames;
pub use frames::FrameInfo;
pub(in crate::deck) use frames::{
    constraints as deck_constraints, explain as explain_constraint, held,
};

/// Where a deck beam lives in the model.
#[derive(Clone, Debug)]
pub struct BeamInfo {
    /// Deck name.
    pub name: String,
    /// Its stations.
    pub mesh: LineMesh,
    /// Node at each station.
    pub nodes: Vec<NodeId>,
    /// Model element index of each beam element.
    pub elements: Vec<usize>,
    /// Each element's vertical bending plane: its DOFs [uz_a, ry_a, uz_b, ry_b] and
    /// interpolation, as the element gives them.
    pub vertical: Vec<([NodeDof; 4], LineShape)>,
    /// Each element's lateral bending plane [uy_a, rz_a, uy_b, rz_b] (spatial decks;
    /// empty in plane decks).
    pub lateral: Vec<([NodeDof; 4], LineShape)>,
    /// Each element's twist DOFs [rx_a, rx_b] and torsional stiffness GJ/L (N·m/rad)
    /// (spatial decks; empty in plane decks).
    pub twist: Vec<([NodeDof; 2], f64)>,
    /// Elevation (m).
    pub z: f64,
    /// Lateral position (m).
    pub y: f64,
    /// Each support (span bound that is held): its station and what holds it there.
    pub supports: Vec<(usize, Vec<Holding>)>,
}

/// The vertical and lateral bending planes of a validated section for a beam of the
/// given theory: EI (N·m²) and EI_z = E·I_z unless given; for Timoshenko the shear
/// rigidity κGA = GAs or G·κ·A (N) in both planes and the rotary inertia per length
/// ρI (kg·m) = rho·I (rho·I_z for the lateral plane).
fn bending_planes(sec: &Section, theory: Theory, ei: f64) -> [Bending; 2] {
    let iz = sec.iz.unwrap_or(0.0);
    let eiz = sec.eiz.unwrap_or(sec.e.unwrap_or(0.0) * iz);
    let plane = |ei: f64, i: f64| Bending {
        ei,
        shear: (theory == Theory::Timoshenko).then(|| Shear {
            gas: sec.gas.unwrap_or_else(|| {
                sec.g.unwrap_or(0.0) * sec.kappa.unwrap_or(0.0) * sec.a.unwrap_or(0.0)
            }),
            rotary_inertia: sec.rho.unwrap_or(0.0) * i,
        }),
    };
    [plane(ei, sec.i.unwrap_or(0.0)), plane(eiz, iz)]
}

/// The spatial constants of a validated section (seed-independent: EA = E·A,
/// GJ = G·J, ρI_p with I_p = I + I_z unless given) with its bending planes.
pub fn section_3d(sec: &Section, [vertical, lateral]: [Bending; 2], mpl: f64) -> Section3d {
    let e = sec.e.unwrap_or(0.0);
    let ip = sec
        .ip
        .unwrap_or(sec.i.unwrap_or(0.0) + sec.iz.unwrap_or(0.0));
    Section3d {
        ea: sec.ea.unwrap_or(e * sec.a.unwrap_or(0.0)),
        vertical,
        lateral,
        gj: sec
            .gj
            .unwrap_or(sec.g.unwrap_or(0.0) * sec.j.unwrap_or(0.0)),
        mass_per_length: mpl,
        polar_inertia: sec.mr.unwrap_or(sec.rho.unwrap_or(0.0) * ip),
    }
}

/// A member's bending planes, mass per length (kg/m) and spatial constants from its
/// validated section: EI = `EI` or E·I, m = `m` or ρA ([`bending_planes`],
/// [`section_3d`]).
fn member_section(sec: &Section, theory: Theory) -> ([Bending; 2], f64, Section3d) {
    let ei = sec
        .ei
        .unwrap_or_else(|| sec.e.unwrap_or(0.0) * sec.i.unwrap_or(0.0));
    let mpl = sec
        .m
        .unwrap_or_else(|| sec.rho.unwrap_or(0.0) * sec.a.unwrap_or(0.0));
    let planes = bending_planes(sec, theory, ei);
    (planes, mpl, section_3d(sec, planes, mpl))
}

/// The element mass formulation of a deck's `mass` key.
fn mass_kind(m: MassSpec) -> MassKind {
    match m {
        MassSpec::Consistent => MassKind::Consistent,
        MassSpec::Lumped => MassKind::Lumped,
        MassSpec::Translational => MassKind::Translational,
    }
}

/// A model built from a deck.
#[derive(Debug)]
pub struct Built {
    /// The FE model; `model.loads` holds every point and distributed load at its
    /// amplitude (time factor 1), as statics uses them.
    pub model: Model,
    /// The deck's beams, in deck order.
    pub beams: Vec<BeamInfo>,
    /// The deck's frame lines, in deck order.
    pub frames: Vec<FrameInfo>,
    /// The model node of each deck `[[node]]`, in deck order.
    pub named: Vec<NodeId>,
    /// What holds the node of each deck `[[support]]` along the global axes (its
    /// reactions' places), in deck order.
    pub node_supports: Vec<Vec<Holding>>,
    /// The same loads grouped by deck load with their time functions (transients).
    pub load_groups: Vec<(Vec<NodalLoad>, TimeFunction)>,
    /// Each layer's nominal (k, c) after the analysis' overrides (N/m², N·s/m²).
    pub layers: BTreeMap<String, (f64, f64)>,
    /// Each deck layer's values in force (deck order), shared with its elements: a
    /// controller sets them, outputs read them.
    pub layer_values: Vec<LayerHandle>,
    /// Each layer element: its model element index, the upper and lower nodes at its
    /// start station, and its layer's values in force.
    pub layer_cells: Vec<LayerCell>,
    /// Each discrete spring element: its deck `[[spring]]`, its x (m) and its model
    /// element index.
    pub spring_cells: Vec<SpringCell>,
}

/// One spring element of a deck `[[spring]]` (a pad of a row), as output sees it.
#[derive(Copy, Clone, Debug)]
pub struct SpringCell {
    /// The deck spring's index.
    pub spring: usize,
    /// Its x (m) on the spring's beam.
    pub x: f64,
    /// Model element index.
    pub element: usize,
}

/// A validated deck with the model built from it and its DOF numbering: what the parts
/// of an analysis (trains, controllers, outputs) are set up from.
#[derive(Copy, Clone)]
pub struct ModelView<'a> {
    /// The deck.
    pub deck: &'a Deck,
    /// The model built from it.
    pub built: &'a Built,
    /// The numbering of its free DOFs.
    pub dofs: &'a fe_core::DofMap,
}

/// One layer element as output sees it.
#[derive(Clone, Debug)]
pub struct LayerCell {
    /// Model element index.
    pub element: usize,
    /// Upper node at the element's start station.
    pub upper: NodeId,
    /// Lower node at the same station.
    pub lower: NodeId,
    /// The k (N/m²) and c (N·s/m²) in force, shared by the whole layer.
    pub values: LayerHandle,
    /// Upper nodes at the element's two stations.
    pub upper_nodes: [NodeId; 2],
    /// Lower nodes at the element's two stations.
    pub lower_nodes: [NodeId; 2],
    /// Element length (m).
    pub length: f64,
    /// Index of the deck layer.
    pub layer: usize,
    /// The element's overlap of the two beams' deflection functions (m).
    pub overlap: LayerOverlap,
}

/// Layer k and c (N/m², N·s/m²) after the analysis' overrides.
fn layer_values(
    d: &Deck,
    overrides: &BTreeMap<String, LayerOverride>,
) -> BTreeMap<String, (f64, f64)> {
    d.layer
        .iter()
        .map(|l| {
            let o = overrides.get(&l.name).cloned().unwrap_or_default();
            (l.name.clone(), (o.k.unwrap_or(l.k), o.c.unwrap_or(l.c)))
        })
        .collect()
}

/// Builds the model of a validated deck with the given layer overrides.
///
/// Beams with identical meshes (x0, spans, elements) share their stations: their nodes
/// are numbered station by station (a layered mesh), so layered systems stay banded.
pub fn build(d: &Deck, overrides: &BTreeMap<String, LayerOverride>) -> Built {
    let layers = layer_values(d, overrides);
    let mut model = Model::default();
    let beams = mesh_beams(d, &mut model, &layers);
    let (layer_cells, layer_values) = add_layers(d, &mut model, &beams, &layers);
    let spring_cells = add_springs(d, &mut model, &beams);
    add_masses(d, &mut model, &beams);
    let (named, frame_lines, node_supports) = add_space(d, &mut model, &beams);
    let load_groups: Vec<(Vec<NodalLoad>, TimeFunction)> = d
        .load
        .iter()
        .filter_map(|l| nodal_loads(l, &beams, &named))
        .collect();
    model.loads = load_groups
        .iter()
        .flat_map(|g| g.0.iter().copied())
        .collect();
    Built {
        model,
        beams,
        frames: frame_lines,
        named,
        node_supports,
        load_groups,
        layers,
        layer_values,
        layer_cells,
        spring_cells,
    }
}

/// The structure in space: named nodes, frame lines, supports, bearings and the
/// constraints, applied by elimination (checked by validation: they cannot fail here).
fn add_space(
    d: &Deck,
    model: &mut Model,
    beams: &[BeamInfo],
) -> (Vec<NodeId>, Vec<FrameInfo>, Vec<Vec<Holding>>) {
    let named = frames::add_nodes(d, model, beams);
    let lines = frames::add_frames(d, model, &named);
    frames::add_masses(d, model, &named);
    model.fixed.extend(frames::held(d, &named));
    let holdings = frames::add_springs(d, model, &named);
    let fixed = model.fixed.iter().copied().collect();
    let (constraints, _) = frames::constraints(d, &named, &fixed).expect("validated constraints");
    model.constraints = constraints;
    fe_core::constraint::apply(model).expect("validated constraints");
    (named, lines, holdings)
}

/// The node of beam b nearest to x (m): a node, by validation.
fn node_at(b: &BeamInfo, x: f64) -> NodeId {
    b.nodes[b.mesh.nearest_station(x).0]
}

/// Meshes the beams into `model`: beams on the same stations share them (a double beam,
/// rail–slab–girder), in order of first appearance; their elements and supports.
fn mesh_beams(d: &Deck, model: &mut Model, layers: &BTreeMap<String, (f64, f64)>) -> Vec<BeamInfo> {
    // group beams by mesh identity, in order of first appearance
    let mut groups: Vec<(LineMesh, Vec<usize>)> = Vec::new();
    for (i, b) in d.beam.iter().enumerate() {
        let m = beam_mesh(b).expect("validated beam geometry");
        match groups.iter_mut().find(|g| g.0 == m) {
            Some(g) => g.1.push(i),
            None => groups.push((m, vec![i])),
        }
    }
    let mut beams: Vec<Option<BeamInfo>> = vec![None; d.beam.len()];
    for (line, members) in groups {
        let lm = LayeredMesh::new(line, members.iter().map(|&i| d.beam[i].z).collect());
        let first = model.nodes.len();
        let ys: Vec<f64> = members.iter().map(|&i| d.beam[i].y).collect();
        for (k, (x, z)) in lm.coordinates().into_iter().enumerate() {
            model.add_node_at(x, ys[k % ys.len()], z);
        }
        for (level, &bi) in members.iter().enumerate() {
            let b = &d.beam[bi];
            let (planes, mpl, sec3) = member_section(&d.section[b.section_id], b.theory);
            let kind = mass_kind(b.mass);
            let nodes: Vec<NodeId> = (0..lm.line.x.len())
                .map(|s| NodeId(first + lm.node(level, s)))
                .collect();
            let spatial = d.space == Space::Spatial;
            let (mut elements, mut vertical, mut lateral) = (vec![], vec![], vec![]);
            let mut twist = vec![];
            for e in 0..lm.line.n_elements() {
                let (_, _, len) = lm.element(level, e);
                let (a, b) = (nodes[e], nodes[e + 1]);
                let line: Box<dyn LineElement> = if spatial {
                    Box::new(Beam3d::new(a, b, len, sec3, kind))
                } else {
                    Box::new(Beam2d::new(a, b, len, planes[0], mpl, kind))
                };
                vertical.extend(line.bending(Plane::Vertical));
                lateral.extend(line.bending(Plane::Lateral));
                twist.extend(line.twist());
                elements.push(model.add_element(line));
            }
            let last = lm.line.span_bounds.len() - 1;
            let mut supports = Vec::new();
            for (j, &st) in lm.line.span_bounds.iter().enumerate() {
                let spec = match j {
                    0 => &b.start,
                    j if j == last => &b.end,
                    _ => &b.supports,
                };
                let held = support(model, nodes[st], spec, layers, (spatial, j == 0));
                if !held.is_empty() {
                    supports.push((st, held));
                }
            }
            beams[bi] = Some(BeamInfo {
                name: b.name.clone(),
                mesh: lm.line.clone(),
                nodes,
                elements,
                vertical,
                lateral,
                twist,
                z: b.z,
                y: b.y,
                supports,
            });
        }
    }
    beams
        .into_iter()
        .map(|b| b.expect("every beam meshed"))
        .collect()
}

/// The layers' elements between their beams (with the lateral and rocking layers of a
/// spatial deck) and their cells for output and control; each layer's values in force.
fn add_layers(
    d: &Deck,
    model: &mut Model,
    beams: &[BeamInfo],
    layers: &BTreeMap<String, (f64, f64)>,
) -> (Vec<LayerCell>, Vec<LayerHandle>) {
    let mut layer_cells = Vec::new();
    let mut layer_values = Vec::new();
    for (li, l) in d.layer.iter().enumerate() {
        let (k, c) = layers[&l.name];
        let values = LayerHandle::new(k, c);
        layer_values.push(values.clone());
        let up = &beams[l.beam_ids.0];
        // the lower beam's nodes and element shapes, or fixed ground nodes under the
        // upper beam's stations (any shapes: their DOFs are not equations)
        let (lower_nodes, lo) = match l.beam_ids.1 {
            Some(i) => (beams[i].nodes.clone(), &beams[i]),
            None => (ground_nodes(model, up), up),
        };
        for e in 0..up.mesh.n_elements() {
            let len = up.mesh.x[e + 1] - up.mesh.x[e];
            let lower = [lower_nodes[e], lower_nodes[e + 1]];
            let el = ElasticLayer::new([up.nodes[e], up.nodes[e + 1]], lower, len, k, c)
                .with_shapes(&up.vertical[e].1, &lo.vertical[e].1)
                .with_handle(&values);
            if d.space == Space::Spatial {
                for (action, k, c) in [
                    (LayerAction::Lateral, l.ky, l.cy),
                    (LayerAction::Rocking, l.kr, l.cr),
                ] {
                    if k > 0.0 || c > 0.0 {
                        let lateral = ElasticLayer::acting(
                            action,
                            [up.nodes[e], up.nodes[e + 1]],
                            lower,
                            len,
                            k,
                            c,
                        )
                        .with_shapes(&up.lateral[e].1, &lo.lateral[e].1);
                        model.add_element(Box::new(lateral));
                    }
                }
            }
            let overlap = el.overlap;
            layer_cells.push(LayerCell {
                overlap,
                element: model.add_element(Box::new(el)),
                upper: up.nodes[e],
                lower: lower[0],
                values: values.clone(),
                upper_nodes: [up.nodes[e], up.nodes[e + 1]],
                lower_nodes: lower,
                length: len,
                layer: li,
            });
        }
    }
    (layer_cells, layer_values)
}

/// Depth (m) of the ground points of a foundation below its beam (where VTK draws them,
/// as for a spring to ground).
const GROUND_DEPTH: f64 = 0.25;

/// Nodes of the rigid ground under the stations of `beam`, every DOF fixed: the lower
/// side of a layer on the ground (a Winkler foundation).
fn ground_nodes(model: &mut Model, beam: &BeamInfo) -> Vec<NodeId> {
    beam.mesh
        .x
        .iter()
        .map(|&x| {
            let n = model.add_node_at(x, beam.y, beam.z - GROUND_DEPTH);
            model
                .fixed
                .extend(fe_core::ALL_DOFS.map(|d| NodeDof::new(n, d)));
            n
        })
        .collect()
}

/// The discrete springs, to ground or between beams (with rigid offsets in space).
fn add_springs(d: &Deck, model: &mut Model, beams: &[BeamInfo]) -> Vec<SpringCell> {
    let mut cells = Vec::new();
    for (spring, s) in d.spring.iter().enumerate() {
        let dof = s.dof.dof();
        let (from, to) = (&beams[s.beam_ids.0], s.beam_ids.1.map(|i| &beams[i]));
        for x in s.positions() {
            let a = NodeDof::new(node_at(from, x), dof);
            let el = match to {
                Some(other) if d.space == Space::Spatial => SpringDamper::combination(
                    offset_terms(a, node_at(other, x), from.y - other.y, from.z - other.z),
                    s.k,
                    s.c,
                ),
                Some(other) => {
                    SpringDamper::between(a, NodeDof::new(node_at(other, x), dof), s.k, s.c)
                }
                None => SpringDamper::to_ground(a, s.k, s.c),
            };
            let el = match s.k_tension {
                Some(kt) => el.with_tension(kt),
                None => el,
            };
            let element = model.add_element(Box::new(el));
            cells.push(SpringCell { spring, x, element });
        }
    }
    cells
}

/// The point masses.
fn add_masses(d: &Deck, model: &mut Model, beams: &[BeamInfo]) {
    for m in &d.mass {
        model.add_element(Box::new(PointMass::new(
            node_at(&beams[m.beam_id], m.x),
            m.m,
            m.j,
        )));
    }
}

/// The stretch terms of a spring on DOF a.dof from node a (at its beam's axis) to the
/// same point carried rigidly by node b, whose axis lies (dy, dz) (m) away: the point's
/// displacement on b is u_b + φ × r with r = (0, dy, dz), in slope form
/// w = w_b + dy·φ_b, v = v_b − dz·φ_b, u = u_b − dz·θy_b − dy·θz_b (Dof docs).
fn offset_terms(a: NodeDof, b: NodeId, dy: f64, dz: f64) -> Vec<(NodeDof, f64)> {
    let on_b = |d| NodeDof::new(b, d);
    let mut t = vec![(a, 1.0), (on_b(a.dof), -1.0)];
    let lever: &[(Dof, f64)] = match a.dof {
        Dof::Uz => &[(Dof::Rx, -dy)],
        Dof::Uy => &[(Dof::Rx, dz)],
        Dof::Ux => &[(Dof::Ry, dz), (Dof::Rz, dy)],
        _ => &[],
    };
    t.extend(
        lever
            .iter()
            .filter(|(_, w)| *w != 0.0)
            .map(|&(d, w)| (on_b(d), w)),
    );
    t
}

/// A support at a beam node: fixed DOFs or springs to ground, returned as what holds
/// each DOF (the reactions' places). In space a simple support is a fork (w, v and the
/// twist held) and the first support of a beam also holds u (a fixed bearing; the
/// others slide); a clamp holds all six.
fn support(
    model: &mut Model,
    n: NodeId,
    spec: &EndSpec,
    layers: &BTreeMap<String, (f64, f64)>,
    (spatial, first): (bool, bool),
) -> Vec<Holding> {
    let at = |d| NodeDof::new(n, d);
    let (uz, ry) = (at(Dof::Uz), at(Dof::Ry));
    let fixed: Vec<NodeDof> = match spec {
        EndSpec::SimplySupported if spatial => {
            let fork = [uz, at(Dof::Uy), at(Dof::Rx)].into_iter();
            fork.chain(first.then(|| at(Dof::Ux))).collect()
        }
        EndSpec::Clamped if spatial => fe_core::ALL_DOFS.map(at).to_vec(),
        EndSpec::SimplySupported => vec![uz],
        EndSpec::Clamped => vec![uz, ry],
        EndSpec::Free | EndSpec::Elastic { .. } | EndSpec::SeedSpring { .. } => vec![],
    };
    model.fixed.extend(&fixed);
    let mut held: Vec<Holding> = fixed.into_iter().map(Holding::Fixed).collect();
    let springs = match spec {
        EndSpec::Elastic { kz, kr, cz, cr } => vec![(uz, *kz, *cz), (ry, *kr, *cr)],
        // seed Eq. 2-5d / 3-13: point spring and dashpot numerically equal to the layer's K, C
        EndSpec::SeedSpring { layer } => vec![(uz, layers[layer].0, layers[layer].1)],
        _ => vec![],
    };
    let seed = matches!(spec, EndSpec::SeedSpring { .. });
    for (d, k, c) in springs {
        if k > 0.0 || c > 0.0 || seed {
            let e = model.add_element(Box::new(SpringDamper::to_ground(d, k, c)));
            held.push(Holding::Grounded(d, vec![e]));
        }
    }
    held
}

/// Consistent nodal loads of a point or distributed deck load (asked of the loaded
/// elements, [`LineShape`]) with its time function; `None` for moving loads.
fn nodal_loads(
    l: &Load,
    beams: &[BeamInfo],
    named: &[NodeId],
) -> Option<(Vec<NodalLoad>, TimeFunction)> {
    let mut out = Vec::new();
    let mut push = |d: [NodeDof; 4], f: [f64; 4]| {
        out.extend(
            d.into_iter()
                .zip(f)
                .map(|(dof, value)| NodalLoad { dof, value }),
        )
    };
    let time = match l {
        Load::Point {
            beam_id,
            x,
            fz,
            my,
            fy,
            mx,
            mz,
            time,
            ..
        } => {
            let b = &beams[*beam_id];
            let (e, xi) = b.mesh.locate(*x).expect("validated load position");
            let (dofs, shape) = &b.vertical[e];
            push(*dofs, shape.point_load(xi, *fz, *my));
            // spatial beams (validated): the lateral plane, slopes θ_z = ∂v/∂x conjugate
            // to mz, and the twist shared linearly by the element's nodes
            if let (Some((dofs, shape)), true) = (b.lateral.get(e), *fy != 0.0 || *mz != 0.0) {
                push(*dofs, shape.point_load(xi, *fy, *mz));
            }
            if let (Some((dofs, _)), true) = (b.twist.get(e), *mx != 0.0) {
                out.extend(
                    [(dofs[0], (1.0 - xi) * mx), (dofs[1], xi * mx)]
                        .map(|(dof, value)| NodalLoad { dof, value }),
                );
            }
            time
        }
        Load::Nodal { .. } => {
            let (node, values, time) = l.nodal().expect("a nodal load");
            let n = named[node];
            out.extend(
                (fe_core::ALL_DOFS.into_iter().zip(values))
                    .filter(|(_, v)| *v != 0.0)
                    .map(|(d, value)| NodalLoad {
                        dof: NodeDof::new(n, d),
                        value,
                    }),
            );
            time
        }
        Load::Distributed {
            beam_id,
            q,
            from,
            to,
            time,
            ..
        } => {
            let b = &beams[*beam_id];
            let m = &b.mesh;
            let (a, z) = (from.unwrap_or(m.x[0]), to.unwrap_or(m.x[m.x.len() - 1]));
            for e in 0..m.n_elements() {
                let (x0, x1) = (m.x[e], m.x[e + 1]);
                let (s0, s1) = (a.max(x0), z.min(x1));
                if s1 > s0 {
                    let len = x1 - x0;
                    let (dofs, shape) = &b.vertical[e];
                    push(
                        *dofs,
                        shape.segment_load(*q, (s0 - x0) / len, (s1 - x0) / len),
                    );
                }
            }
            time
        }
        Load::Moving { .. } => return None,
    };
    Some((out, time.clone()))
}
