//! The structure in space: named nodes, frame lines between them, supports on any DOF,
//! bearings and constraints (docs/deck.md, "Frames, supports, bearings").

use super::{DofSpec, MassSpec, Theory};
use schemars::JsonSchema;
use serde::Deserialize;

/// A named point of the structure (m): frames run between nodes; supports, bearings and
/// constraints act on them.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NodeSpec {
    /// Unique name.
    pub name: String,
    /// Position along the track (m), default 0.
    #[serde(default)]
    pub x: f64,
    /// Lateral position (m, to the left), default 0.
    #[serde(default)]
    pub y: f64,
    /// Elevation (m, up), default 0.
    #[serde(default)]
    pub z: f64,
    /// A mass lumped at the node (kg, on its translations), default none.
    #[serde(default)]
    pub mass: f64,
    /// Its rotary inertias [J_x, J_y, J_z] (kg·m²) about the global axes (plane decks:
    /// J_y only), default none.
    #[serde(default)]
    pub inertia: [f64; 3],
}

/// A local action a frame may release at an end (a hinge or a slot): the section force
/// that becomes zero there.
#[derive(Copy, Clone, Debug, Deserialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ReleaseSpec {
    /// Axial force N (along local x).
    N,
    /// Shear along local y.
    Vy,
    /// Shear along local z.
    Vz,
    /// Torque T about local x.
    T,
    /// Bending moment about local y (a hinge of the local x–z plane).
    My,
    /// Bending moment about local z (a hinge of the local x–y plane).
    Mz,
}

impl ReleaseSpec {
    /// The local DOF it frees, in the member's order [u, v, w, φ, ψ_y, ψ_z].
    pub fn local_index(self) -> usize {
        self as usize
    }
}

/// A line of frame members through named nodes: each segment between two consecutive
/// nodes is divided into equal elements (`elements` per segment, or at most
/// `element_size` long). Members join rigidly at shared nodes.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Frame {
    /// Unique name.
    pub name: String,
    /// Section name (EA, EI, EI_z, GJ, mass per length, as for beams).
    pub section: String,
    /// The section's index in the deck, resolved when the deck is valid (deck::parts).
    #[serde(skip)]
    pub section_id: usize,
    /// The names of the nodes the line passes through, at least two.
    #[serde(default)]
    pub nodes: Vec<String>,
    /// Instead of `nodes`: a line group of the deck's `[mesh]`, each of its elements a
    /// member (divided into `elements`, default 1).
    pub group: Option<String>,
    /// The nodes' indices in the deck, resolved when the deck is valid (deck::parts).
    #[serde(skip)]
    pub node_ids: Vec<usize>,
    /// Elements per segment; or `element_size`.
    pub elements: Option<i64>,
    /// The largest element length (m) instead of `elements`.
    pub element_size: Option<f64>,
    /// A vector in the members' local x–z plane (global components): local z is its part
    /// normal to the member. Default +z (up), or +x for a vertical member. The section's
    /// `I` (EI) bends in the local x–z plane, `Iz` (EI_z) in the local x–y plane.
    pub orientation: Option<[f64; 3]>,
    /// Beam theory, default `"euler_bernoulli"`.
    #[serde(default)]
    pub theory: Theory,
    /// Mass formulation, default consistent.
    #[serde(default)]
    pub mass: MassSpec,
    /// Section forces released at the line's first node (a hinge: `["my"]`).
    #[serde(default)]
    pub release_start: Vec<ReleaseSpec>,
    /// Section forces released at the line's last node.
    #[serde(default)]
    pub release_end: Vec<ReleaseSpec>,
}

impl Frame {
    /// The elements of a segment of length `l` (m): `elements`, or ⌈l / element_size⌉.
    pub fn element_count(&self, l: f64) -> f64 {
        match (self.elements, self.element_size) {
            (Some(n), None) => n as f64,
            (None, Some(h)) => (l / h - 1e-9).ceil().max(1.0),
            _ => f64::NAN,
        }
    }
}

/// Values per DOF (each default 0): stiffnesses N/m on translations and N·m/rad on
/// rotations, or dashpots N·s/m and N·m·s/rad, along the support's or bearing's axes.
#[derive(Copy, Clone, Debug, Default, Deserialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DofValues {
    /// Along the first horizontal axis (x, turned by `angle_deg`).
    #[serde(default)]
    pub ux: f64,
    /// Along the second horizontal axis.
    #[serde(default)]
    pub uy: f64,
    /// Vertical.
    #[serde(default)]
    pub uz: f64,
    /// Rotation about the first axis.
    #[serde(default)]
    pub rx: f64,
    /// Rotation about the second axis (vbi's r_y, the slope of the x–z plane).
    #[serde(default)]
    pub ry: f64,
    /// Rotation about the vertical.
    #[serde(default)]
    pub rz: f64,
}

impl DofValues {
    /// The six values in the order ux, uy, uz, rx, ry, rz.
    pub fn values(&self) -> [(DofSpec, f64); 6] {
        [
            (DofSpec::Ux, self.ux),
            (DofSpec::Uy, self.uy),
            (DofSpec::Uz, self.uz),
            (DofSpec::Rx, self.rx),
            (DofSpec::Ry, self.ry),
            (DofSpec::Rz, self.rz),
        ]
    }
}

/// A support at a named node: DOFs held, and springs and dashpots to the ground, along
/// the support's axes (the global ones turned by `angle_deg` about z: a skewed support).
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Support {
    /// Node name.
    pub node: String,
    /// The node's index in the deck, resolved when the deck is valid (deck::parts).
    #[serde(skip)]
    pub node_id: usize,
    /// The DOFs held (displacement and rotation zero along the support's axes).
    #[serde(default)]
    pub fixed: Vec<DofSpec>,
    /// Springs to the ground (N/m, N·m/rad).
    #[serde(default)]
    pub k: DofValues,
    /// Dashpots to the ground (N·s/m, N·m·s/rad).
    #[serde(default)]
    pub c: DofValues,
    /// Plan angle of the support's axes from the global ones (degrees, counter-clockwise
    /// seen from above), default 0; spatial decks only.
    #[serde(default)]
    pub angle_deg: f64,
}

/// A bearing between two named nodes (a pier top `below`, the deck `above`): along its
/// axes (the global ones turned by `angle_deg` about z) each DOF is fixed (the two nodes
/// move together, exactly), elastic (springs `k` and dashpots `c` between them) or free.
/// `type` sets the fixed DOFs of the usual bearings: "fixed" (ux, uy, uz), "guided"
/// (uy, uz: sliding along its x) and "free" (uz); `fixed` adds to them.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Bearing {
    /// Unique name.
    pub name: String,
    /// The lower node (pier top, abutment).
    pub below: String,
    /// The upper node (the deck).
    pub above: String,
    /// The two nodes' indices in the deck (below, above), resolved when the deck is
    /// valid (deck::parts).
    #[serde(skip)]
    pub node_ids: (usize, usize),
    /// The kind of bearing, default "elastic" (nothing fixed but `fixed`).
    #[serde(default, rename = "type")]
    pub kind: BearingKind,
    /// DOFs fixed besides those of `type`.
    #[serde(default)]
    pub fixed: Vec<DofSpec>,
    /// Springs between the nodes (N/m, N·m/rad) on the DOFs not fixed.
    #[serde(default)]
    pub k: DofValues,
    /// Dashpots between the nodes (N·s/m, N·m·s/rad) on the DOFs not fixed.
    #[serde(default)]
    pub c: DofValues,
    /// Plan angle of the bearing's axes (degrees, counter-clockwise seen from above).
    #[serde(default)]
    pub angle_deg: f64,
}

/// The usual bearings by what they fix.
#[derive(Copy, Clone, Debug, Default, Deserialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum BearingKind {
    /// Only `fixed` and the springs.
    #[default]
    Elastic,
    /// ux, uy, uz fixed (a pot bearing held in plan).
    Fixed,
    /// uy, uz fixed (sliding along the bearing's x).
    Guided,
    /// uz fixed (sliding in plan).
    Free,
}

impl BearingKind {
    /// The DOFs this kind fixes.
    pub fn fixed(self) -> &'static [DofSpec] {
        match self {
            BearingKind::Elastic => &[],
            BearingKind::Fixed => &[DofSpec::Ux, DofSpec::Uy, DofSpec::Uz],
            BearingKind::Guided => &[DofSpec::Uy, DofSpec::Uz],
            BearingKind::Free => &[DofSpec::Uz],
        }
    }
}

/// A constraint between named nodes, applied by exact elimination: each slave DOF
/// becomes a combination of the master's.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, tag = "type", rename_all = "snake_case")]
pub enum ConstraintSpec {
    /// The slaves move with the master as one rigid body: u_s = u_m + θ_m × (x_s − x_m),
    /// θ_s = θ_m.
    RigidLink {
        /// Master node name.
        master: String,
        /// Slave node names.
        slaves: Vec<String>,
        /// The nodes' indices (master, slaves), resolved when the deck is valid.
        #[serde(skip)]
        node_ids: (usize, Vec<usize>),
    },
    /// The slaves' `dofs` equal the master's.
    EqualDof {
        /// Master node name.
        master: String,
        /// Slave node names.
        slaves: Vec<String>,
        /// The DOFs tied (global axes).
        dofs: Vec<DofSpec>,
        /// The nodes' indices (master, slaves), resolved when the deck is valid.
        #[serde(skip)]
        node_ids: (usize, Vec<usize>),
    },
}

impl ConstraintSpec {
    /// Master and slave names.
    pub fn nodes(&self) -> (&str, &[String]) {
        match self {
            ConstraintSpec::RigidLink { master, slaves, .. }
            | ConstraintSpec::EqualDof { master, slaves, .. } => (master, slaves),
        }
    }

    /// The resolved indices (master, slaves).
    pub fn node_ids(&self) -> &(usize, Vec<usize>) {
        match self {
            ConstraintSpec::RigidLink { node_ids, .. }
            | ConstraintSpec::EqualDof { node_ids, .. } => node_ids,
        }
    }

    /// The resolved indices, to be set.
    pub fn node_ids_mut(&mut self) -> &mut (usize, Vec<usize>) {
        match self {
            ConstraintSpec::RigidLink { node_ids, .. }
            | ConstraintSpec::EqualDof { node_ids, .. } => node_ids,
        }
    }
}

/// A Gmsh mesh (MSH 4.1, ASCII or binary) whose physical groups the deck maps by name:
/// a point group holding one node names that node (a `[[node]]`), a line group gives a
/// `[[frame]]`'s members (`group`).
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MeshSpec {
    /// The .msh file, relative to the deck's folder.
    pub file: String,
}
