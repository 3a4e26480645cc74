//! Discrete spring–dashpot on one DOF: node–node or node–ground, or on a linear
//! combination of DOFs (a spring reaching a beam through a rigid offset).
//!
//! The spring's stretch is δ = Σ wᵢ uᵢ over its DOFs, its force f = k δ + c δ̇, so
//! K = k w wᵀ and C = c w wᵀ (virtual work of f δ). Node–node: w = [1, −1],
//! f = k (u_a − u_b) + c (u̇_a − u̇_b) on a, the opposite on b. Node–ground: `w = [1]`.
//! On `Uz`/`Ux` k is in N/m and c in N·s/m; on `Ry` k is in N·m/rad and c in N·m·s/rad.
//! An elastic support (the seed's spring-supported end, Eq. 2-5d) is a node–ground spring.
//!
//! A bilinear spring ([`SpringDamper::with_tension`]) has k in compression (δ ≤ 0) and
//! k_t when stretched (δ > 0): f = k δ or k_t δ, the tangent k or k_t (k_t = 0: a
//! tensionless pad or support that lifts off). It is nonlinear, has no dashpot (a
//! dashpot in parallel is a separate linear element) and K is its compression branch.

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
    /// Stiffness when stretched (δ > 0) of a bilinear spring (N/m or N·m/rad).
    pub tension: Option<f64>,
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
            tension: None,
        }
    }

    /// The bilinear spring of this one (no dashpot): k in compression, `k_tension` when
    /// stretched.
    pub fn with_tension(mut self, k_tension: f64) -> Self {
        self.c = 0.0;
        self.tension = Some(k_tension);
        self
    }

    /// The stretch δ = Σ wᵢ uᵢ at the displacements `u` (element order).
    pub fn stretch(&self, u: &[f64]) -> f64 {
        self.weights.iter().zip(u).map(|(w, x)| w * x).sum()
    }

    /// The stiffness of the branch at stretch δ: k_t when stretched, else k.
    fn branch(&self, delta: f64) -> f64 {
        match self.tension {
            Some(kt) if delta > 0.0 => kt,
            _ => self.k,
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

    fn internal_force(&self, s: &fe_core::ElementState, out: &mut [f64]) {
        if self.is_linear() {
            return fe_core::linear_internal_force(self, s, out);
        }
        let delta = self.stretch(s.u);
        let f = self.branch(delta) * delta;
        for (o, w) in out.iter_mut().zip(&self.weights) {
            *o = w * f;
        }
    }

    fn tangent(&self, s: &fe_core::ElementState, out: MatMut<'_, f64>) {
        self.write(self.branch(self.stretch(s.u)), out);
    }

    fn is_linear(&self) -> bool {
        self.tension.is_none_or(|kt| kt == self.k)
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
    fn a_bilinear_spring_has_k_in_compression_and_k_tension_when_stretched() {
        let (a, b) = (
            NodeDof::new(NodeId(0), Dof::Uz),
            NodeDof::new(NodeId(1), Dof::Uz),
        );
        let s = SpringDamper::between(a, b, 10.0, 2.0).with_tension(0.0);
        assert!(!s.is_linear() && s.c == 0.0);
        let force = |u: [f64; 2]| {
            let mut f = [0.0; 2];
            let st = ElementState {
                u: &u,
                v: &[5.0, 0.0],
                t: 0.0,
            };
            s.internal_force(&st, &mut f);
            let mut k = faer::Mat::<f64>::zeros(2, 2);
            s.tangent(&st, k.as_mut());
            (f, k[(0, 0)])
        };
        // compressed (δ = −0.25): f = kδ, tangent k; stretched (δ = 0.25): no force, no
        // stiffness
        assert_eq!(force([0.25, 0.5]), ([-2.5, 2.5], 10.0));
        assert_eq!(force([0.5, 0.25]), ([0.0, 0.0], 0.0));
        let half = SpringDamper::to_ground(a, 10.0, 0.0).with_tension(4.0);
        let mut f = [0.0];
        half.internal_force(
            &ElementState {
                u: &[0.5],
                v: &[0.0],
                t: 0.0,
            },
            &mut f,
        );
        assert_eq!(f[0], 2.0);
        assert!(SpringDamper::to_ground(a, 10.0, 0.0)
            .with_tension(10.0)
            .is_linear());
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
