//! A concentrated mass at a node: M = diag(m, J) on [Uz, Ry] (kg, kg·m²), or in space
//! diag(m, m, m, J_x, J_y, J_z) on [Ux, Uy, Uz, Rx, Ry, Rz] (rotations with a zero
//! inertia left out).

use faer::MatMut;
use fe_core::{Dof, Element, NodeDof, NodeId};

/// A point mass with optional rotary inertia.
#[derive(Clone, Debug)]
pub struct PointMass {
    dofs: Vec<NodeDof>,
    /// Mass (kg).
    pub mass: f64,
    /// Rotary inertia about y (kg·m²); 0 means the element does not touch `Ry`.
    pub inertia: f64,
    /// The diagonal of M in the order of the DOFs (kg, kg·m²).
    diagonal: Vec<f64>,
}

impl PointMass {
    /// A mass `mass` (kg) with rotary inertia `inertia` (kg·m²) at `node`.
    pub fn new(node: NodeId, mass: f64, inertia: f64) -> Self {
        let mut dofs = vec![NodeDof::new(node, Dof::Uz)];
        let mut diagonal = vec![mass];
        if inertia > 0.0 {
            dofs.push(NodeDof::new(node, Dof::Ry));
            diagonal.push(inertia);
        }
        Self {
            dofs,
            mass,
            inertia,
            diagonal,
        }
    }

    /// A mass in space: `mass` (kg) on the three translations and the rotary inertias
    /// `[J_x, J_y, J_z]` (kg·m²) on the rotations that have one.
    pub fn spatial(node: NodeId, mass: f64, inertia: [f64; 3]) -> Self {
        let translations = [Dof::Ux, Dof::Uy, Dof::Uz].map(|d| (d, mass));
        let rotations = [Dof::Rx, Dof::Ry, Dof::Rz].into_iter().zip(inertia);
        Self::on(node, mass, translations.into_iter().chain(rotations))
    }

    /// A mass of a plane frame: `mass` (kg) on u_x and u_z, the inertia J_y (kg·m²) on
    /// r_y when it has one.
    pub fn plane_frame(node: NodeId, mass: f64, inertia: f64) -> Self {
        let terms = [(Dof::Ux, mass), (Dof::Uz, mass), (Dof::Ry, inertia)];
        Self::on(node, mass, terms.into_iter())
    }

    /// The diagonal mass of the given (DOF, value) terms, those with a value > 0.
    fn on(node: NodeId, mass: f64, terms: impl Iterator<Item = (Dof, f64)>) -> Self {
        let terms: Vec<(Dof, f64)> = terms.filter(|(_, v)| *v > 0.0).collect();
        let inertia = terms.iter().find(|t| t.0 == Dof::Ry).map_or(0.0, |t| t.1);
        Self {
            dofs: terms.iter().map(|(d, _)| NodeDof::new(node, *d)).collect(),
            mass,
            inertia,
            diagonal: terms.iter().map(|(_, v)| *v).collect(),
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
        for (i, v) in self.diagonal.iter().enumerate() {
            out[(i, i)] = *v;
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
