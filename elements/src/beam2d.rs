//! 2-node beam element in bending, x–z plane: Euler–Bernoulli or Timoshenko.
//!
//! DOF order [w_a, ψ_a, w_b, ψ_b] (m, rad) on `Uz`, `Ry`, with ψ the section rotation
//! (the slope dw/dx for Euler–Bernoulli). Stiffness and mass of the plane:
//! [`crate::Bending`]; interpolation, loads and section forces: [`crate::LineShape`].

use crate::line::{LineElement, LineShape, Plane};
use crate::Bending;
use faer::MatMut;
use fe_core::{Dof, Element, NodeDof, NodeId, RigidMotion};

/// How the beam's mass matrix is formed.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum MassKind {
    /// Consistent mass (of the element's own shape functions): frequency error O(h⁴),
    /// converges from above.
    Consistent,
    /// HRZ lumped (diagonal) mass, the consistent diagonal scaled so the translations
    /// carry mL (Hinton, Rock and Zienkiewicz 1976): rotary terms mL³/78, frequency
    /// error O(h²), from below.
    Lumped,
    /// Translational lumping: mL/2 on each node's translations, no bending rotary
    /// inertia (ρIL/2 on the rotations of a Timoshenko plane): frequency error O(h²),
    /// from below, with a smaller constant than HRZ; M is singular for Euler–Bernoulli
    /// beams (the rotations carry no mass).
    Translational,
}

/// A plane beam element.
#[derive(Clone, Debug)]
pub struct Beam2d {
    dofs: [NodeDof; 4],
    /// Length (m).
    pub length: f64,
    /// The bending plane: EI and, for Timoshenko, κGA and ρI.
    pub bending: Bending,
    /// Mass per unit length ρA (kg/m).
    pub mass_per_length: f64,
    /// Mass formulation.
    pub mass_kind: MassKind,
}

impl Beam2d {
    /// A beam from node `a` to node `b` (a at the smaller x).
    pub fn new(
        a: NodeId,
        b: NodeId,
        length: f64,
        bending: Bending,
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
            bending,
            mass_per_length,
            mass_kind,
        }
    }
}

impl Element for Beam2d {
    fn kind(&self) -> &'static str {
        "beam"
    }

    fn dofs(&self) -> &[NodeDof] {
        &self.dofs
    }

    fn stiffness(&self, mut out: MatMut<'_, f64>) {
        let k = self.bending.stiffness(self.length);
        for i in 0..4 {
            for j in 0..4 {
                out[(i, j)] = k[i][j];
            }
        }
    }

    /// The plane's rigid motion ([`Bending::rigid_motion`]).
    fn rigid_motion(&self) -> Option<RigidMotion> {
        let relative = Bending::rigid_motion([0, 1, 2, 3], self.length).to_vec();
        Some(RigidMotion { relative })
    }

    fn mass(&self, mut out: MatMut<'_, f64>) {
        let m = self
            .bending
            .mass(self.mass_per_length, self.length, self.mass_kind);
        for i in 0..4 {
            for j in 0..4 {
                out[(i, j)] = m[i][j];
            }
        }
    }
}

impl LineElement for Beam2d {
    fn bending(&self, plane: Plane) -> Option<([NodeDof; 4], LineShape)> {
        (plane == Plane::Vertical).then(|| (self.dofs, self.bending.shape(self.length)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_util::{asymmetry, matrices};

    fn beam(kind: MassKind) -> Beam2d {
        Beam2d::new(
            NodeId(0),
            NodeId(1),
            0.8,
            Bending::euler_bernoulli(4e6),
            100.0,
            kind,
        )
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
        let (l, ei) = (b.length, b.bending.ei);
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
