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
//!
//! Spatial beams: the same layer acts laterally on [v, θ_z] ([`LayerAction::Lateral`],
//! a shear layer with k per length in N/m²), and in rocking on the twists
//! ([`LayerAction::Rocking`], k in N·m/rad per m): the moment per length
//! −k (φ₁ − φ₂) with linear interpolation of φ, K = k [[R, −R], [−R, R]],
//! R = L/6 [[2, 1], [1, 2]]. A vertical layer of width b has the rocking stiffness
//! k b²/12 (∫ k/b · y² dy over the width).

use crate::hermite;
use faer::MatMut;
use fe_core::{Dof, Element, NodeDof, NodeId};

/// Which relative motion of the two beams a layer resists.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum LayerAction {
    /// Vertical separation w₁ − w₂ (Hermite, [Uz, Ry]).
    Vertical,
    /// Lateral shear v₁ − v₂ (Hermite, [Uy, Rz]).
    Lateral,
    /// Relative twist φ₁ − φ₂ (linear, [Rx]).
    Rocking,
}

/// One segment of a distributed layer between an upper and a lower beam.
#[derive(Clone, Debug)]
pub struct ElasticLayer {
    dofs: Vec<NodeDof>,
    /// What it resists.
    pub action: LayerAction,
    /// Segment length (m).
    pub length: f64,
    /// Stiffness per unit length (N/m²).
    pub k: f64,
    /// Viscous damping per unit length (N·s/m²).
    pub c: f64,
}

impl ElasticLayer {
    /// A layer segment between upper nodes (a1, b1) and lower nodes (a2, b2).
    /// A vertical layer segment between upper nodes (a1, b1) and lower nodes (a2, b2).
    pub fn new(upper: [NodeId; 2], lower: [NodeId; 2], length: f64, k: f64, c: f64) -> Self {
        Self::acting(LayerAction::Vertical, upper, lower, length, k, c)
    }

    /// A layer segment resisting the given relative motion.
    pub fn acting(
        action: LayerAction,
        upper: [NodeId; 2],
        lower: [NodeId; 2],
        length: f64,
        k: f64,
        c: f64,
    ) -> Self {
        let per_node: &[Dof] = match action {
            LayerAction::Vertical => &[Dof::Uz, Dof::Ry],
            LayerAction::Lateral => &[Dof::Uy, Dof::Rz],
            LayerAction::Rocking => &[Dof::Rx],
        };
        let dofs = [upper[0], upper[1], lower[0], lower[1]]
            .into_iter()
            .flat_map(|n| per_node.iter().map(move |&d| NodeDof::new(n, d)))
            .collect();
        Self {
            dofs,
            action,
            length,
            k,
            c,
        }
    }

    fn write(&self, coef: f64, mut out: MatMut<'_, f64>) {
        let l = self.length;
        let (s, h): ([[f64; 4]; 4], usize) = match self.action {
            LayerAction::Rocking => {
                let r = [
                    [l / 3.0, l / 6.0, 0.0, 0.0],
                    [l / 6.0, l / 3.0, 0.0, 0.0],
                    [0.0; 4],
                    [0.0; 4],
                ];
                (r, 2)
            }
            _ => (hermite::overlap(l), 4),
        };
        for i in 0..h {
            for j in 0..h {
                let v = coef * s[i][j];
                out[(i, j)] = v;
                out[(i + h, j + h)] = v;
                out[(i, j + h)] = -v;
                out[(i + h, j)] = -v;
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

    #[test]
    fn lateral_and_rocking_layers_resist_their_own_relative_motion() {
        // uniform lateral offset δ: total force k δ L; uniform relative twist φ: moment k φ L
        let (n, l) = (|i| NodeId(i), 0.5);
        let lat = ElasticLayer::acting(
            LayerAction::Lateral,
            [n(0), n(2)],
            [n(1), n(3)],
            l,
            3e4,
            0.0,
        );
        assert_eq!(lat.dofs()[0], NodeDof::new(n(0), Dof::Uy));
        assert_eq!(lat.dofs()[1], NodeDof::new(n(0), Dof::Rz));
        let (k, _, _) = matrices(&lat);
        let u = [1e-3, 0.0, 1e-3, 0.0, 0.0, 0.0, 0.0, 0.0];
        let f: f64 = [0, 2]
            .iter()
            .map(|&i| (0..8).map(|j| k[(i, j)] * u[j]).sum::<f64>())
            .sum();
        assert!((f - 3e4 * 1e-3 * l).abs() < 1e-9);
        let rock = ElasticLayer::acting(
            LayerAction::Rocking,
            [n(0), n(2)],
            [n(1), n(3)],
            l,
            7e5,
            0.0,
        );
        let (k, _, _) = matrices(&rock);
        assert_eq!(k.nrows(), 4);
        assert!(asymmetry(&k) < 1e-15);
        let u = [0.01, 0.01, 0.0, 0.0];
        let m: f64 = (0..2)
            .map(|i| (0..4).map(|j| k[(i, j)] * u[j]).sum::<f64>())
            .sum();
        assert!((m - 7e5 * 0.01 * l).abs() < 1e-9);
        // common twist of both beams: no moment
        let u = [0.02, -0.01, 0.02, -0.01];
        assert!((0..4).all(|i| (0..4).map(|j| k[(i, j)] * u[j]).sum::<f64>().abs() < 1e-9));
    }
}
