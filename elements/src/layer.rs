//! Distributed elastic / viscoelastic (Kelvin–Voigt) layer joining two beam segments.
//!
//! The layer acts on the upper beam with the force per length
//! −[k (w₁ − w₂) + c (ẇ₁ − ẇ₂)] and on the lower beam with the opposite force
//! (seed Eq. 2-3 for c = 0, Eq. 3-1 for c > 0). With both beams' deflections
//! interpolated by the same Hermite functions N over a segment of length L
//! (matching nodes), the virtual work gives
//! K = k [[S, −S], [−S, S]], C = c [[S, −S], [−S, S]], S = ∫₀ᴸ NᵀN dx
//! ([`crate::hermite::overlap`]): the layer is integrated with the beams' shape
//! functions, not lumped into nodal springs.
//!
//! DOF order: [w₁a, θ₁a, w₁b, θ₁b, w₂a, θ₂a, w₂b, θ₂b] (upper beam first).

use crate::hermite;
use faer::MatMut;
use fe_core::{Dof, Element, NodeDof, NodeId};

/// One segment of a distributed layer between an upper and a lower beam.
#[derive(Clone, Debug)]
pub struct ElasticLayer {
    dofs: [NodeDof; 8],
    /// Segment length (m).
    pub length: f64,
    /// Stiffness per unit length (N/m²).
    pub k: f64,
    /// Viscous damping per unit length (N·s/m²).
    pub c: f64,
}

impl ElasticLayer {
    /// A layer segment between upper nodes (a1, b1) and lower nodes (a2, b2).
    pub fn new(upper: [NodeId; 2], lower: [NodeId; 2], length: f64, k: f64, c: f64) -> Self {
        let d = |n, dof| NodeDof::new(n, dof);
        Self {
            dofs: [
                d(upper[0], Dof::Uz),
                d(upper[0], Dof::Ry),
                d(upper[1], Dof::Uz),
                d(upper[1], Dof::Ry),
                d(lower[0], Dof::Uz),
                d(lower[0], Dof::Ry),
                d(lower[1], Dof::Uz),
                d(lower[1], Dof::Ry),
            ],
            length,
            k,
            c,
        }
    }

    fn write(&self, coef: f64, mut out: MatMut<'_, f64>) {
        let s = hermite::overlap(self.length);
        for i in 0..4 {
            for j in 0..4 {
                let v = coef * s[i][j];
                out[(i, j)] = v;
                out[(i + 4, j + 4)] = v;
                out[(i, j + 4)] = -v;
                out[(i + 4, j)] = -v;
            }
        }
    }
}

impl Element for ElasticLayer {
    fn kind(&self) -> &'static str {
        "layer"
    }

    fn dofs(&self) -> &[NodeDof] {
        &self.dofs
    }

    fn stiffness(&self, out: MatMut<'_, f64>) {
        self.write(self.k, out);
    }

    fn damping(&self, out: MatMut<'_, f64>) {
        if self.c != 0.0 {
            self.write(self.c, out);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_util::{asymmetry, matrices};

    fn layer() -> ElasticLayer {
        ElasticLayer::new(
            [NodeId(0), NodeId(2)],
            [NodeId(1), NodeId(3)],
            0.5,
            1e5,
            300.0,
        )
    }

    #[test]
    fn common_motion_of_both_beams_strains_nothing() {
        let (k, _, c) = matrices(&layer());
        assert!(asymmetry(&k) < 1e-15 && asymmetry(&c) < 1e-15);
        // both beams translating or rotating together: zero layer force
        let l = 0.5;
        for r in [
            [1.0, 0.0, 1.0, 0.0],
            [0.0, 1.0, l, 1.0],
            [0.3, -0.2, 0.7, 0.1],
        ] {
            let u: Vec<f64> = r.iter().chain(r.iter()).copied().collect();
            for i in 0..8 {
                let f: f64 = (0..8).map(|j| k[(i, j)] * u[j]).sum();
                assert!(f.abs() < 1e-10 * k[(0, 0)]);
            }
        }
    }

    #[test]
    fn uniform_separation_gives_k_times_length() {
        // upper beam lifted by δ everywhere: total force on the upper beam = −k δ L
        let (k, _, c) = matrices(&layer());
        let delta = 2e-3;
        let u = [delta, 0.0, delta, 0.0, 0.0, 0.0, 0.0, 0.0];
        let fz_upper: f64 = [0, 2]
            .iter()
            .map(|&i| (0..8).map(|j| k[(i, j)] * u[j]).sum::<f64>())
            .sum();
        assert!((fz_upper - 1e5 * delta * 0.5).abs() < 1e-9);
        let cz: f64 = [0, 2]
            .iter()
            .map(|&i| (0..8).map(|j| c[(i, j)] * u[j]).sum::<f64>())
            .sum();
        assert!((cz - 300.0 * delta * 0.5).abs() < 1e-12);
    }
}
