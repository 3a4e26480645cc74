//! DOF numbering: which nodal DOFs are unknowns, and their equation numbers.

use crate::dof::ALL_DOFS;
use crate::{FeError, Model, NodeDof, NodeId};

const DOFS_PER_NODE: usize = ALL_DOFS.len();

/// Equation numbers of the free DOFs.
///
/// A DOF exists only if some element uses it; a fixed DOF is eliminated (homogeneous
/// Dirichlet condition). Equations are numbered node by node in model order, and within a
/// node in the order Ux, Uy, Uz, Rx, Ry, Rz, so a mesh numbered along the track gives a banded matrix.
#[derive(Clone, Debug)]
pub struct DofMap {
    /// eq[node * 6 + dof.index()] = equation number, or usize::MAX when absent/fixed.
    eq: Vec<usize>,
    /// Which DOFs are used by elements (before elimination).
    used: Vec<bool>,
    /// The DOF of each equation.
    dofs: Vec<NodeDof>,
}

impl DofMap {
    /// Numbers the DOFs used by the model's elements, eliminating `model.fixed`.
    pub fn build(model: &Model) -> Result<Self, FeError> {
        model.check_nodes()?;
        let nn = model.nodes.len();
        let mut used = vec![false; nn * DOFS_PER_NODE];
        for e in &model.elements {
            for d in e.dofs() {
                used[d.node.0 * DOFS_PER_NODE + d.dof.index()] = true;
            }
        }
        let mut free = used.clone();
        for d in &model.fixed {
            if d.node.0 >= nn {
                return Err(FeError::UnknownNode(d.node.0, nn));
            }
            free[d.node.0 * DOFS_PER_NODE + d.dof.index()] = false;
        }
        let mut eq = vec![usize::MAX; nn * DOFS_PER_NODE];
        let mut dofs = Vec::new();
        for node in 0..nn {
            for dof in ALL_DOFS {
                let slot = node * DOFS_PER_NODE + dof.index();
                if free[slot] {
                    eq[slot] = dofs.len();
                    dofs.push(NodeDof::new(NodeId(node), dof));
                }
            }
        }
        if dofs.is_empty() {
            return Err(FeError::NoFreeDof);
        }
        Ok(Self { eq, used, dofs })
    }

    /// Equation number of a DOF, `None` if it is fixed or unused.
    pub fn eq(&self, d: NodeDof) -> Option<usize> {
        match self.eq.get(d.node.0 * DOFS_PER_NODE + d.dof.index()) {
            Some(&e) if e != usize::MAX => Some(e),
            _ => None,
        }
    }

    /// Whether some element uses the DOF (fixed or not).
    pub fn is_used(&self, d: NodeDof) -> bool {
        self.used
            .get(d.node.0 * DOFS_PER_NODE + d.dof.index())
            .copied()
            .unwrap_or(false)
    }

    /// Number of equations (free DOFs).
    pub fn n_eq(&self) -> usize {
        self.dofs.len()
    }

    /// The DOF of each equation, in equation order.
    pub fn dofs(&self) -> &[NodeDof] {
        &self.dofs
    }

    /// Expands a vector over equations into a nodal value (0 for fixed or unused DOFs).
    pub fn value(&self, x: &[f64], d: NodeDof) -> f64 {
        self.eq(d).map_or(0.0, |e| x[e])
    }
}
