//! Node identifiers and degrees of freedom.

/// Index of a node in [`crate::Model::nodes`].
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeId(pub usize);

/// A nodal degree of freedom. Axes: x along the track, y lateral (to the left looking
/// along +x), z up. Plane models use Ux, Uz and Ry only; spatial beams add Uy, Rx, Rz.
///
/// The bending rotations are the slopes of the beam axis, as in the plane beam:
/// Ry = ∂w/∂x (x–z plane) and Rz = ∂v/∂x (x–y plane); Rx is the twist, positive by the
/// right-hand rule about +x, so a point at lateral offset y moves up by y·Rx.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Dof {
    /// Axial displacement along x (m).
    Ux,
    /// Transverse (vertical) displacement along z (m), positive up.
    Uz,
    /// Slope of the x–z bending plane (rad), θ = dw/dx for a beam.
    Ry,
    /// Lateral displacement along y (m).
    Uy,
    /// Twist about x (rad).
    Rx,
    /// Slope of the x–y bending plane (rad), dv/dx for a beam.
    Rz,
}

/// All DOFs in their numbering order within a node.
pub const ALL_DOFS: [Dof; 6] = [Dof::Ux, Dof::Uy, Dof::Uz, Dof::Rx, Dof::Ry, Dof::Rz];

impl Dof {
    /// Slot of this DOF in a node's DOF block (Ux = 0, Uz = 1, Ry = 2, Uy = 3, Rx = 4,
    /// Rz = 5).
    pub fn index(self) -> usize {
        match self {
            Dof::Ux => 0,
            Dof::Uz => 1,
            Dof::Ry => 2,
            Dof::Uy => 3,
            Dof::Rx => 4,
            Dof::Rz => 5,
        }
    }

    /// Short name used in output files and deck keys.
    pub fn name(self) -> &'static str {
        match self {
            Dof::Ux => "ux",
            Dof::Uz => "uz",
            Dof::Ry => "ry",
            Dof::Uy => "uy",
            Dof::Rx => "rx",
            Dof::Rz => "rz",
        }
    }

    /// Whether the DOF is a rotation (loads in N·m, stiffness in N·m/rad).
    pub fn is_rotation(self) -> bool {
        matches!(self, Dof::Ry | Dof::Rx | Dof::Rz)
    }
}

/// One DOF of one node.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeDof {
    /// The node.
    pub node: NodeId,
    /// Which of its DOFs.
    pub dof: Dof,
}

impl NodeDof {
    /// Shorthand constructor.
    pub fn new(node: NodeId, dof: Dof) -> Self {
        Self { node, dof }
    }
}
