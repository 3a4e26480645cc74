//! Node identifiers and degrees of freedom.

/// Index of a node in [`crate::Model::nodes`].
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeId(pub usize);

/// A nodal degree of freedom in the x–z plane.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Dof {
    /// Axial displacement along x (m).
    Ux,
    /// Transverse (vertical) displacement along z (m), positive up.
    Uz,
    /// Rotation about y (rad), θ = dw/dx for a beam.
    Ry,
}

impl Dof {
    /// Position of this DOF in a node's DOF block (Ux = 0, Uz = 1, Ry = 2).
    pub fn index(self) -> usize {
        match self {
            Dof::Ux => 0,
            Dof::Uz => 1,
            Dof::Ry => 2,
        }
    }

    /// Short name used in output files.
    pub fn name(self) -> &'static str {
        match self {
            Dof::Ux => "ux",
            Dof::Uz => "uz",
            Dof::Ry => "ry",
        }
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
