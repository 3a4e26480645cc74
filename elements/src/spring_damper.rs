//! Discrete spring–dashpot on one DOF: node–node or node–ground, or on a linear
//! combination of DOFs (a spring reaching a beam through a rigid offset).
//!
//! The spring's stretch is δ = Σ wᵢ uᵢ over its DOFs, its force f = k δ + c δ̇, so
//! K = k w wᵀ and C = c w wᵀ (virtual work of f δ). Node–node: w = [1, −1],
//! f = k (u_a − u_b) + c (u̇_a − u̇_b) on a, the opposite on b. Node–ground: w = [1].
//! On `Uz`/`Ux` k is in N/m and c in N·s/m; on `Ry` k is in N·m/rad and c in N·m·s/rad.
//! An elastic support (the seed's spring-supported end, Eq. 2-5d) is a node–ground spring.

use faer::MatMut;
use fe_core::{Element, NodeDof};

/// A linear spring–dashpot.
#[derive(Clone, Debug)]
pub struct SpringDamper {
    dofs: Vec<NodeDof>,
    weights: Vec<f64>,
    /// Stiffness (N/m or N·m/rad).
    pub k: f64,
    /// Viscous damping (N·s/m or N·m·s/rad).
    pub c: f64,
}

impl SpringDamper {
    /// Between two nodal DOFs (usually of the same kind).
    pub fn between(a: NodeDof, b: NodeDof, k: f64, c: f64) -> Self {
        Self::combination(vec![(a, 1.0), (b, -1.0)], k, c)
    }

    /// From a nodal DOF to the fixed ground.
    pub fn to_ground(a: NodeDof, k: f64, c: f64) -> Self {
        Self::combination(vec![(a, 1.0)], k, c)
    }

    /// On the stretch δ = Σ wᵢ uᵢ of the given (DOF, weight) pairs.
    pub fn combination(terms: Vec<(NodeDof, f64)>, k: f64, c: f64) -> Self {
        let (dofs, weights) = terms.into_iter().unzip();
        Self {
            dofs,
            weights,
            k,
            c,
        }
    }

    fn write(&self, v: f64, mut out: MatMut<'_, f64>) {
        for (i, wi) in self.weights.iter().enumerate() {
            for (j, wj) in self.weights.iter().enumerate() {
                out[(i, j)] = v * wi * wj;
            }
        }
    }
}

impl Element for SpringDamper {
    fn kind(&self) -> &'static str {
        "spring"
    }

    fn dofs(&self) -> &[NodeDof] {
        &self.dofs
    }

    fn stiffness(&self, out: MatMut<'_, f64>) {
        self.write(self.k, out);
    }

    fn damping(&self, out: MatMut<'_, f64>) {
        self.write(self.c, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_util::matrices;
    use fe_core::{Dof, ElementState, NodeId};

    #[test]
    fn internal_force_is_k_stretch_plus_c_rate() {
        let s = SpringDamper::between(
            NodeDof::new(NodeId(0), Dof::Uz),
            NodeDof::new(NodeId(1), Dof::Uz),
            10.0,
            2.0,
        );
        let mut f = [0.0; 2];
        s.internal_force(
            &ElementState {
                u: &[0.3, 0.1],
                v: &[1.0, 0.0],
                t: 0.0,
            },
            &mut f,
        );
        assert!((f[0] - (10.0 * 0.2 + 2.0)).abs() < 1e-15 && (f[0] + f[1]).abs() < 1e-15);
        let g = SpringDamper::to_ground(NodeDof::new(NodeId(0), Dof::Ry), 5.0, 0.0);
        let (k, _, c) = matrices(&g);
        assert_eq!((k[(0, 0)], c[(0, 0)]), (5.0, 0.0));
    }

    #[test]
    fn offset_spring_twists_the_beam_it_reaches() {
        // a vertical pad at lateral offset e from a beam axis: δ = w_rail − (w + e φ);
        // the force f = kδ on the rail gives −f and the torque −e f on the beam (statics)
        let (n, e, k) = (|i| NodeId(i), 0.75, 2e8);
        let s = SpringDamper::combination(
            vec![
                (NodeDof::new(n(0), Dof::Uz), 1.0),
                (NodeDof::new(n(1), Dof::Uz), -1.0),
                (NodeDof::new(n(1), Dof::Rx), -e),
            ],
            k,
            0.0,
        );
        let mut f = [0.0; 3];
        s.internal_force(
            &ElementState {
                u: &[1e-3, 0.0, 0.0],
                v: &[0.0; 3],
                t: 0.0,
            },
            &mut f,
        );
        let fr = k * 1e-3;
        assert!((f[0] - fr).abs() < 1e-9 && (f[1] + fr).abs() < 1e-9);
        assert!((f[2] + e * fr).abs() < 1e-9);
        // a rigid twist of the beam carrying the rail point along strains nothing
        let mut g = [0.0; 3];
        s.internal_force(
            &ElementState {
                u: &[e * 0.01, 0.0, 0.01],
                v: &[0.0; 3],
                t: 0.0,
            },
            &mut g,
        );
        assert!(g.iter().all(|v| v.abs() < 1e-6));
    }
}
