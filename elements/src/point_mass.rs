//! A concentrated mass at a node: M = diag(m, J) on [Uz, Ry] (kg, kg·m²).

use faer::MatMut;
use fe_core::{Dof, Element, NodeDof, NodeId};

/// A point mass with optional rotary inertia about y.
#[derive(Clone, Debug)]
pub struct PointMass {
    dofs: Vec<NodeDof>,
    /// Mass (kg).
    pub mass: f64,
    /// Rotary inertia about y (kg·m²); 0 means the element does not touch `Ry`.
    pub inertia: f64,
}

impl PointMass {
    /// A mass `mass` (kg) with rotary inertia `inertia` (kg·m²) at `node`.
    pub fn new(node: NodeId, mass: f64, inertia: f64) -> Self {
        let mut dofs = vec![NodeDof::new(node, Dof::Uz)];
        if inertia > 0.0 {
            dofs.push(NodeDof::new(node, Dof::Ry));
        }
        Self {
            dofs,
            mass,
            inertia,
        }
    }
}

impl Element for PointMass {
    fn kind(&self) -> &'static str {
        "mass"
    }

    fn dofs(&self) -> &[NodeDof] {
        &self.dofs
    }

    fn stiffness(&self, _out: MatMut<'_, f64>) {}

    fn mass(&self, mut out: MatMut<'_, f64>) {
        out[(0, 0)] = self.mass;
        if self.dofs.len() == 2 {
            out[(1, 1)] = self.inertia;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_util::matrices;

    #[test]
    fn mass_and_inertia_on_the_diagonal() {
        let (k, m, _) = matrices(&PointMass::new(NodeId(3), 500.0, 20.0));
        assert_eq!((m[(0, 0)], m[(1, 1)], m[(0, 1)]), (500.0, 20.0, 0.0));
        assert_eq!(k[(0, 0)], 0.0);
        assert_eq!(PointMass::new(NodeId(0), 1.0, 0.0).dofs().len(), 1);
    }
}
