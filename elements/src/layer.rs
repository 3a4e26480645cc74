//! Distributed elastic / viscoelastic (Kelvin–Voigt) layer joining two beam segments.
//!
//! The layer acts on the upper beam with the force per length
//! −[k (w₁ − w₂) + c (ẇ₁ − ẇ₂)] and on the lower beam with the opposite force
//! (seed Eq. 2-3 for c = 0, Eq. 3-1 for c > 0). With the beams' deflections
//! interpolated by their own functions N₁, N₂ over a segment of length L (matching
//! nodes, [`crate::LineShape::deflection`]), the virtual work gives
//! K = k [[S₁₁, −S₁₂], [−S₁₂ᵀ, S₂₂]], C = c [[S₁₁, −S₁₂], [−S₁₂ᵀ, S₂₂]],
//! S_ij = ∫₀ᴸ N_iᵀN_j dx ([`LayerOverlap`]): the layer is integrated with the beams' shape
//! functions, not lumped into nodal springs. Two Euler–Bernoulli beams share the
//! Hermite functions, S₁₁ = S₁₂ = S₂₂ = S ([`crate::hermite::overlap`]), and the layer
//! force depends on the relative motion only.
//!
//! DOF order: [w₁a, θ₁a, w₁b, θ₁b, w₂a, θ₂a, w₂b, θ₂b] (upper beam first).
//!
//! Spatial beams: the same layer acts laterally on [v, θ_z] ([`LayerAction::Lateral`],
//! a shear layer with k per length in N/m²), and in rocking on the twists
//! ([`LayerAction::Rocking`], k in N·m/rad per m): the moment per length
//! −k (φ₁ − φ₂) with linear interpolation of φ, K = k [[R, −R], [−R, R]],
//! R = L/6 [[2, 1], [1, 2]]. A vertical layer of width b has the rocking stiffness
//! k b²/12 (∫ k/b · y² dy over the width).
//!
//! A controlled layer (a semi-active MRN layer) changes its k and c in time. Its
//! elements share one [`LayerHandle`]: the values in force, which the controller sets
//! each step and every output (histories, VTK cells, extremes) reads. The matrices stay
//! those of the nominal k and c: the time integrator's predictor splitting adds the
//! difference as a load (`solvers::transient::Controller`).

use crate::{hermite, LineShape};
use faer::MatMut;
use fe_core::{Dof, Element, NodeDof, NodeId};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

/// The k (N/m²) and c (N·s/m²) in force in a layer, shared by its elements, the
/// controller that sets them and the outputs that read them.
#[derive(Clone, Debug)]
pub struct LayerHandle(Arc<[AtomicU64; 2]>);

impl LayerHandle {
    /// A handle holding k and c.
    pub fn new(k: f64, c: f64) -> Self {
        Self(Arc::new([
            AtomicU64::new(k.to_bits()),
            AtomicU64::new(c.to_bits()),
        ]))
    }

    /// The values in force: (k, c).
    pub fn get(&self) -> (f64, f64) {
        let [k, c] = &*self.0;
        (
            f64::from_bits(k.load(Ordering::Relaxed)),
            f64::from_bits(c.load(Ordering::Relaxed)),
        )
    }

    /// Sets the values in force.
    pub fn set(&self, k: f64, c: f64) {
        let [a, b] = &*self.0;
        a.store(k.to_bits(), Ordering::Relaxed);
        b.store(c.to_bits(), Ordering::Relaxed);
    }

    /// The force per length q = k Δw + c Δẇ (N/m) for the relative displacement and
    /// velocity of the two beams, with the values in force.
    pub fn force(&self, dw: f64, dv: f64) -> f64 {
        let (k, c) = self.get();
        k * dw + c * dv
    }
}

/// Which relative motion of the two beams a layer resists.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum LayerAction {
    /// Vertical separation w₁ − w₂ (Hermite, [Uz, Ry]).
    Vertical,
    /// Lateral shear v₁ − v₂ (Hermite, [Uy, Rz]).
    Lateral,
    /// Relative twist φ₁ − φ₂ (linear, `[Rx]`).
    Rocking,
}

/// The overlap blocks of a layer segment between an upper beam (1) and a lower beam (2):
/// S₁₁ = ∫N₁ᵀN₁ dx, S₁₂ = ∫N₁ᵀN₂ dx, S₂₂ = ∫N₂ᵀN₂ dx (m).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct LayerOverlap {
    /// S₁₁.
    pub upper: [[f64; 4]; 4],
    /// S₁₂.
    pub cross: [[f64; 4]; 4],
    /// S₂₂.
    pub lower: [[f64; 4]; 4],
    /// Whether the three blocks are equal (the layer force depends on x₁ − x₂ only).
    shared: bool,
}

impl LayerOverlap {
    /// The blocks of two facing elements with the given deflection functions.
    pub fn of(upper: &LineShape, lower: &LineShape) -> Self {
        let (a, b, c) = (
            upper.overlap(upper),
            upper.overlap(lower),
            lower.overlap(lower),
        );
        Self {
            upper: a,
            cross: b,
            lower: c,
            shared: a == b && b == c,
        }
    }

    /// All three blocks equal to `s` (the two beams share their interpolation).
    pub fn shared(s: [[f64; 4]; 4]) -> Self {
        Self {
            upper: s,
            cross: s,
            lower: s,
            shared: true,
        }
    }

    /// The layer's nodal forces per unit k for the nodal values x = [x₁ (4), x₂ (4)] of
    /// the upper and lower beam: f₁ = S₁₁x₁ − S₁₂x₂, f₂ = S₂₂x₂ − S₁₂ᵀx₁, times `s`.
    /// With shared blocks it is S(x₁ − x₂), evaluated as such.
    #[inline]
    pub fn apply(&self, x: &[f64; 8], s: f64) -> [f64; 8] {
        let mut f = [0.0; 8];
        let dot = |m: &[[f64; 4]; 4], i: usize, v: &[f64]| -> f64 {
            (0..4).map(|j| m[i][j] * v[j]).sum()
        };
        if self.shared {
            let rel: [f64; 4] = std::array::from_fn(|i| x[i] - x[i + 4]);
            for i in 0..4 {
                f[i] = s * dot(&self.upper, i, &rel);
                f[i + 4] = -f[i];
            }
            return f;
        }
        let (x1, x2) = x.split_at(4);
        for i in 0..4 {
            let cross_t: f64 = (0..4).map(|j| self.cross[j][i] * x1[j]).sum();
            f[i] = s * (dot(&self.upper, i, x1) - dot(&self.cross, i, x2));
            f[i + 4] = s * (dot(&self.lower, i, x2) - cross_t);
        }
        f
    }
}

/// One segment of a distributed layer between an upper and a lower beam.
#[derive(Clone, Debug)]
pub struct ElasticLayer {
    dofs: Vec<NodeDof>,
    /// What it resists.
    pub action: LayerAction,
    /// The overlap of the two beams' functions (Hermite unless [`Self::with_shapes`]).
    pub overlap: LayerOverlap,
    /// The k and c in force (its own unless shared by [`Self::with_handle`]).
    pub in_force: LayerHandle,
    /// Segment length (m).
    pub length: f64,
    /// Nominal stiffness per unit length (N/m²), of the matrices.
    pub k: f64,
    /// Nominal viscous damping per unit length (N·s/m²), of the matrices.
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
            overlap: LayerOverlap::shared(hermite::overlap(length)),
            in_force: LayerHandle::new(k, c),
            length,
            k,
            c,
        }
    }

    /// The same segment with the values in force of a whole layer (set by a
    /// controller).
    pub fn with_handle(mut self, handle: &LayerHandle) -> Self {
        self.in_force = handle.clone();
        self
    }

    /// The same segment integrated with the upper and lower beams' own deflection
    /// functions (Timoshenko beams); no change for a rocking layer (linear twist).
    pub fn with_shapes(mut self, upper: &LineShape, lower: &LineShape) -> Self {
        if self.action != LayerAction::Rocking {
            self.overlap = LayerOverlap::of(upper, lower);
        }
        self
    }

    fn write(&self, coef: f64, mut out: MatMut<'_, f64>) {
        let l = self.length;
        let rocking;
        let (s, h) = match self.action {
            LayerAction::Rocking => {
                let r = [
                    [l / 3.0, l / 6.0, 0.0, 0.0],
                    [l / 6.0, l / 3.0, 0.0, 0.0],
                    [0.0; 4],
                    [0.0; 4],
                ];
                rocking = LayerOverlap::shared(r);
                (&rocking, 2)
            }
            _ => (&self.overlap, 4),
        };
        for i in 0..h {
            for j in 0..h {
                if s.shared {
                    // one block S: [[S, −S], [−Sᵀ, S]]
                    let v = coef * s.upper[i][j];
                    out[(i, j)] = v;
                    out[(i + h, j + h)] = v;
                    out[(i, j + h)] = -v;
                    out[(i + h, j)] = -(coef * s.upper[j][i]);
                    continue;
                }
                out[(i, j)] = coef * s.upper[i][j];
                out[(i + h, j + h)] = coef * s.lower[i][j];
                out[(i, j + h)] = -(coef * s.cross[i][j]);
                out[(i + h, j)] = -(coef * s.cross[j][i]);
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
    fn a_layer_between_timoshenko_beams_keeps_its_resultant_and_its_symmetry() {
        // different shear parameters above and below: K symmetric (1e-15), a uniform
        // separation δ gives the total force k δ L on each beam (partition of unity), and
        // the blocks' apply() equals K·u (1e-12)
        let (up, lo) = (
            LineShape::timoshenko(0.5, 2e7, 3e7),
            LineShape::timoshenko(0.5, 5e8, 2e8),
        );
        let el = layer().with_shapes(&up, &lo);
        let (k, _, _) = matrices(&el);
        assert!(asymmetry(&k) < 1e-15);
        let delta = 2e-3;
        let u = [delta, 0.0, delta, 0.0, 0.0, 0.0, 0.0, 0.0];
        let f: Vec<f64> = (0..8)
            .map(|i| (0..8).map(|j| k[(i, j)] * u[j]).sum())
            .collect();
        assert!((f[0] + f[2] - 1e5 * delta * 0.5).abs() < 1e-9);
        assert!((f[4] + f[6] + 1e5 * delta * 0.5).abs() < 1e-9);
        let x = [0.3, -0.2, 0.7, 0.1, -0.4, 0.5, 0.2, -0.3];
        let g = el.overlap.apply(&x, 1e5);
        for i in 0..8 {
            let ki: f64 = (0..8).map(|j| k[(i, j)] * x[j]).sum();
            assert!((g[i] - ki).abs() < 1e-12 * k[(0, 0)], "{i}");
        }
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
