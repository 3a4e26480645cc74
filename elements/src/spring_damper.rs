//! Discrete spring–dashpot on one DOF: node–node or node–ground.
//!
//! Node–node: f = k (u_a − u_b) + c (u̇_a − u̇_b) on a, the opposite on b, so
//! K = k [[1, −1], [−1, 1]], C = c [[1, −1], [−1, 1]]. Node–ground: K = [k], C = [c].
//! On `Uz`/`Ux` k is in N/m and c in N·s/m; on `Ry` k is in N·m/rad and c in N·m·s/rad.
//! An elastic support (the seed's spring-supported end, Eq. 2-5d) is a node–ground spring.

use faer::MatMut;
use fe_core::{Element, NodeDof};

/// A linear spring–dashpot.
#[derive(Clone, Debug)]
pub struct SpringDamper {
    dofs: Vec<NodeDof>,
    /// Stiffness (N/m or N·m/rad).
    pub k: f64,
    /// Viscous damping (N·s/m or N·m·s/rad).
    pub c: f64,
}

impl SpringDamper {
    /// Between two nodal DOFs (usually of the same kind).
    pub fn between(a: NodeDof, b: NodeDof, k: f64, c: f64) -> Self {
        Self {
            dofs: vec![a, b],
            k,
            c,
        }
    }

    /// From a nodal DOF to the fixed ground.
    pub fn to_ground(a: NodeDof, k: f64, c: f64) -> Self {
        Self {
            dofs: vec![a],
            k,
            c,
        }
    }

    fn write(&self, v: f64, mut out: MatMut<'_, f64>) {
        out[(0, 0)] = v;
        if self.dofs.len() == 2 {
            out[(1, 1)] = v;
            out[(0, 1)] = -v;
            out[(1, 0)] = -v;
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
}
