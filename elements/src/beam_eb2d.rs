//! 2-node Euler–Bernoulli beam element in bending, x–z plane.
//!
//! DOF order [w_a, θ_a, w_b, θ_b] (m, rad), θ = dw/dx. Stiffness
//! K = EI/L³ [[12, 6L, −12, 6L], [6L, 4L², −6L, 2L²], [−12, −6L, 12, −6L], [6L, 2L², −6L, 4L²]]
//! (Przemieniecki 1968, Eq. 5.110). Mass: consistent M = m S with S the Hermite overlap
//! matrix ([`crate::hermite::overlap`]), or lumped by the HRZ rule (Hinton, Rock and
//! Zienkiewicz 1976): the diagonal of the consistent matrix scaled so the translational
//! masses sum to mL, giving diag(mL/2, mL³/78, mL/2, mL³/78).

use crate::hermite;
use faer::MatMut;
use fe_core::{Dof, Element, NodeDof, NodeId};

/// How the beam's mass matrix is formed.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum MassKind {
    /// Consistent (Hermite) mass: frequency error O(h⁴), converges from above.
    Consistent,
    /// HRZ lumped (diagonal) mass: frequency error O(h²).
    Lumped,
}

/// An Euler–Bernoulli beam element.
#[derive(Clone, Debug)]
pub struct BeamEB2d {
    dofs: [NodeDof; 4],
    /// Length (m).
    pub length: f64,
    /// Flexural rigidity EI (N·m²).
    pub ei: f64,
    /// Mass per unit length ρA (kg/m).
    pub mass_per_length: f64,
    /// Mass formulation.
    pub mass_kind: MassKind,
}

impl BeamEB2d {
    /// A beam from node `a` to node `b` (a at the smaller x).
    pub fn new(
        a: NodeId,
        b: NodeId,
        length: f64,
        ei: f64,
        mass_per_length: f64,
        mass_kind: MassKind,
    ) -> Self {
        Self {
            dofs: [
                NodeDof::new(a, Dof::Uz),
                NodeDof::new(a, Dof::Ry),
                NodeDof::new(b, Dof::Uz),
                NodeDof::new(b, Dof::Ry),
            ],
            length,
            ei,
            mass_per_length,
            mass_kind,
        }
    }
}

impl Element for BeamEB2d {
    fn kind(&self) -> &'static str {
        "beam"
    }

    fn dofs(&self) -> &[NodeDof] {
        &self.dofs
    }

    fn stiffness(&self, mut out: MatMut<'_, f64>) {
        let k = bending_stiffness(self.ei, self.length);
        for i in 0..4 {
            for j in 0..4 {
                out[(i, j)] = k[i][j];
            }
        }
    }

    fn mass(&self, mut out: MatMut<'_, f64>) {
        let m = bending_mass(self.mass_per_length, self.length, self.mass_kind);
        for i in 0..4 {
            for j in 0..4 {
                out[(i, j)] = m[i][j];
            }
        }
    }
}

/// Bending stiffness of one plane, DOF order [w_a, θ_a, w_b, θ_b] with θ the slope:
/// EI/L³ [[12, 6L, −12, 6L], [6L, 4L², −6L, 2L²], [−12, −6L, 12, −6L], [6L, 2L², −6L, 4L²]]
/// (Przemieniecki 1968, Eq. 5.110).
pub fn bending_stiffness(ei: f64, l: f64) -> [[f64; 4]; 4] {
    let f = ei / (l * l * l);
    [
        [12.0, 6.0 * l, -12.0, 6.0 * l],
        [6.0 * l, 4.0 * l * l, -6.0 * l, 2.0 * l * l],
        [-12.0, -6.0 * l, 12.0, -6.0 * l],
        [6.0 * l, 2.0 * l * l, -6.0 * l, 4.0 * l * l],
    ]
    .map(|r| r.map(|v| f * v))
}

/// Bending mass of one plane for mass per length m (kg/m), same DOF order: m·S
/// (consistent, [`hermite::overlap`]) or the HRZ diagonal diag(mL/2, mL³/78, mL/2, mL³/78).
pub fn bending_mass(m: f64, l: f64, kind: MassKind) -> [[f64; 4]; 4] {
    match kind {
        MassKind::Consistent => hermite::overlap(l).map(|r| r.map(|v| m * v)),
        MassKind::Lumped => {
            let d = [
                m * l / 2.0,
                m * l * l * l / 78.0,
                m * l / 2.0,
                m * l * l * l / 78.0,
            ];
            let mut out = [[0.0; 4]; 4];
            for (i, v) in d.into_iter().enumerate() {
                out[i][i] = v;
            }
            out
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_util::{asymmetry, matrices};

    fn beam(kind: MassKind) -> BeamEB2d {
        BeamEB2d::new(NodeId(0), NodeId(1), 0.8, 4e6, 100.0, kind)
    }

    #[test]
    fn stiffness_is_symmetric_and_annihilates_rigid_body_modes() {
        let (k, _, _) = matrices(&beam(MassKind::Consistent));
        assert!(asymmetry(&k) < 1e-15);
        let l = 0.8;
        // rigid translation [1, 0, 1, 0] and rigid rotation [0, 1, L, 1]
        for r in [[1.0, 0.0, 1.0, 0.0], [0.0, 1.0, l, 1.0]] {
            for i in 0..4 {
                let f: f64 = (0..4).map(|j| k[(i, j)] * r[j]).sum();
                assert!(f.abs() < 1e-9 * k[(0, 0)], "K·r = {f}");
            }
        }
    }

    #[test]
    fn cantilever_element_gives_the_exact_tip_deflection() {
        // one element clamped at a: the reduced 2×2 K inverse gives PL³/3EI and PL²/2EI exactly
        let b = beam(MassKind::Consistent);
        let (k, _, _) = matrices(&b);
        let (a, bb, c, d) = (k[(2, 2)], k[(2, 3)], k[(3, 2)], k[(3, 3)]);
        let det = a * d - bb * c;
        let p = 1000.0;
        let w = d / det * p;
        let th = -c / det * p;
        let (l, ei) = (b.length, b.ei);
        assert!((w - p * l.powi(3) / (3.0 * ei)).abs() < 1e-12 * w.abs());
        assert!((th - p * l * l / (2.0 * ei)).abs() < 1e-12 * th.abs());
    }

    #[test]
    fn mass_matrices_carry_the_element_mass() {
        for kind in [MassKind::Consistent, MassKind::Lumped] {
            let b = beam(kind);
            let (_, m, _) = matrices(&b);
            assert!(asymmetry(&m) < 1e-15);
            // translational mass: rᵀ M r with r the rigid translation = mL
            let r = [1.0, 0.0, 1.0, 0.0];
            let mt: f64 = (0..4)
                .map(|i| (0..4).map(|j| r[i] * m[(i, j)] * r[j]).sum::<f64>())
                .sum();
            assert!((mt - 100.0 * 0.8).abs() < 1e-12, "{kind:?}: {mt}");
        }
        let (_, m, _) = matrices(&beam(MassKind::Lumped));
        assert!((m[(1, 1)] - 100.0 * 0.8f64.powi(3) / 78.0).abs() < 1e-15);
        assert_eq!(m[(0, 1)], 0.0);
    }
}
