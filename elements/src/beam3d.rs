//! 2-node beam element in space: axial, torsion and bending in the x–z and x–y planes,
//! for a straight beam along x; each bending plane Euler–Bernoulli or Timoshenko.
//!
//! DOF order per node [u, v, w, φ, θ_y, θ_z] = [Ux, Uy, Uz, Rx, Ry, Rz], node a then b,
//! with the rotations θ_y and θ_z in slope form (θ_y = ∂w/∂x, θ_z = ∂v/∂x for
//! Euler–Bernoulli; the section rotations for Timoshenko, as in the plane beam) and φ
//! the twist. With the section's principal axes along y and z the four actions
//! decouple (Przemieniecki 1968, Eq. 5.116, here in slope form):
//! axial EA/L [[1, −1], [−1, 1]], torsion (Saint-Venant) GJ/L [[1, −1], [−1, 1]], and
//! the bending matrices of each plane ([`Bending::stiffness`]) with EI_y (x–z,
//! vertical) and EI_z (x–y, lateral). Mass: per plane the bending mass of ρA
//! ([`Bending::mass`]), axial ρA L/6 [[2, 1], [1, 2]] and torsional ρI_p L/6 [[2, 1], [1, 2]]
//! (linear interpolation, Przemieniecki 1968, Eqs. 11.18, 11.21); lumped: ρAL/2 and
//! ρI_pL/2 on the diagonal with the HRZ bending diagonal (translational: with the
//! translational bending diagonal, [`Bending::mass`]).

use crate::line::{LineElement, LineShape, Plane};
use crate::{Bending, MassKind};
use faer::MatMut;
use fe_core::{Element, NodeDof, NodeId, RelativeDof, RigidMotion, ALL_DOFS};

/// Section and material constants of a spatial beam.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Section3d {
    /// Axial rigidity EA (N).
    pub ea: f64,
    /// Vertical bending (x–z): EI_y (N·m²) and, for Timoshenko, its shear.
    pub vertical: Bending,
    /// Lateral bending (x–y): EI_z (N·m²) and, for Timoshenko, its shear.
    pub lateral: Bending,
    /// Torsional rigidity GJ (N·m²/rad).
    pub gj: f64,
    /// Mass per length ρA (kg/m).
    pub mass_per_length: f64,
    /// Rotary (polar) mass inertia per length ρI_p (kg·m).
    pub polar_inertia: f64,
}

/// A spatial beam element along x.
#[derive(Clone, Debug)]
pub struct Beam3d {
    dofs: [NodeDof; 12],
    /// Length (m).
    pub length: f64,
    /// Section constants.
    pub section: Section3d,
    /// Mass formulation.
    pub mass_kind: MassKind,
}

/// Local indices of the x–z bending plane [w_a, θy_a, w_b, θy_b].
const VERTICAL: [usize; 4] = [2, 4, 8, 10];
/// Local indices of the x–y bending plane [v_a, θz_a, v_b, θz_b].
const LATERAL: [usize; 4] = [1, 5, 7, 11];
/// Local indices of the axial pair and the twist pair.
const AXIAL: [usize; 2] = [0, 6];
const TWIST: [usize; 2] = [3, 9];

impl Beam3d {
    /// A beam from node `a` to node `b` (a at the smaller x).
    pub fn new(a: NodeId, b: NodeId, length: f64, section: Section3d, mass_kind: MassKind) -> Self {
        let dofs =
            std::array::from_fn(|i| NodeDof::new(if i < 6 { a } else { b }, ALL_DOFS[i % 6]));
        Self {
            dofs,
            length,
            section,
            mass_kind,
        }
    }
}

/// Writes a 4×4 plane block at the given local indices.
fn put4(out: &mut MatMut<'_, f64>, at: [usize; 4], m: [[f64; 4]; 4]) {
    for i in 0..4 {
        for j in 0..4 {
            out[(at[i], at[j])] = m[i][j];
        }
    }
}

/// Writes the 2×2 block [[p, q], [q, p]] at the given local indices.
fn put2(out: &mut MatMut<'_, f64>, at: [usize; 2], p: f64, q: f64) {
    out[(at[0], at[0])] = p;
    out[(at[1], at[1])] = p;
    out[(at[0], at[1])] = q;
    out[(at[1], at[0])] = q;
}

impl Element for Beam3d {
    fn kind(&self) -> &'static str {
        "beam"
    }

    fn dofs(&self) -> &[NodeDof] {
        &self.dofs
    }

    fn stiffness(&self, mut out: MatMut<'_, f64>) {
        let (l, s) = (self.length, &self.section);
        put4(&mut out, VERTICAL, s.vertical.stiffness(l));
        put4(&mut out, LATERAL, s.lateral.stiffness(l));
        put2(&mut out, AXIAL, s.ea / l, -s.ea / l);
        put2(&mut out, TWIST, s.gj / l, -s.gj / l);
    }

    /// The rigid motion of a beam along x, action by action: each bending plane's
    /// ([`Bending::rigid_motion`]), node b's axial displacement and twist relative to
    /// node a's.
    fn rigid_motion(&self) -> Option<RigidMotion> {
        let planes = [VERTICAL, LATERAL].map(|at| Bending::rigid_motion(at, self.length));
        let pairs = [AXIAL, TWIST].map(|[a, b]| RelativeDof {
            dof: b,
            reference: a,
            arm: None,
        });
        let relative = planes.into_iter().flatten().chain(pairs).collect();
        Some(RigidMotion { relative })
    }

    fn mass(&self, mut out: MatMut<'_, f64>) {
        let (l, s) = (self.length, &self.section);
        let m = s.mass_per_length;
        put4(&mut out, VERTICAL, s.vertical.mass(m, l, self.mass_kind));
        put4(&mut out, LATERAL, s.lateral.mass(m, l, self.mass_kind));
        for (at, mu) in [(AXIAL, m), (TWIST, s.polar_inertia)] {
            match self.mass_kind {
                MassKind::Consistent => put2(&mut out, at, mu * l / 3.0, mu * l / 6.0),
                MassKind::Lumped | MassKind::Translational => put2(&mut out, at, mu * l / 2.0, 0.0),
            }
        }
    }
}

impl LineElement for Beam3d {
    fn bending(&self, plane: Plane) -> Option<([NodeDof; 4], LineShape)> {
        let (at, b) = match plane {
            Plane::Vertical => (VERTICAL, &self.section.vertical),
            Plane::Lateral => (LATERAL, &self.section.lateral),
        };
        Some((at.map(|i| self.dofs[i]), b.shape(self.length)))
    }

    fn twist(&self) -> Option<([NodeDof; 2], f64)> {
        Some((TWIST.map(|i| self.dofs[i]), self.section.gj / self.length))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_util::{asymmetry, matrices};
    use faer::Mat;

    const SEC: Section3d = crate::test_util::SECTION_3D;

    fn beam(kind: MassKind) -> Beam3d {
        Beam3d::new(NodeId(0), NodeId(1), 0.6, SEC, kind)
    }

    /// Solves the clamped-at-a system K_bb u_b = f_b (6×6) by Gaussian elimination.
    fn tip_response(k: &Mat<f64>, f: [f64; 6]) -> [f64; 6] {
        let kb = Mat::<f64>::from_fn(6, 6, |i, j| k[(i + 6, j + 6)]);
        let lu = kb.partial_piv_lu();
        let rhs = Mat::<f64>::from_fn(6, 1, |i, _| f[i]);
        let x = faer::linalg::solvers::Solve::solve(&lu, &rhs);
        std::array::from_fn(|i| x[(i, 0)])
    }

    #[test]
    fn stiffness_annihilates_the_six_rigid_body_motions() {
        // source: a free element stores no energy in rigid motion (6 zero modes)
        let (k, _, _) = matrices(&beam(MassKind::Consistent));
        assert!(asymmetry(&k) < 1e-15);
        let l = 0.6;
        // translations x, y, z; twist; rotation about y (w = xθ, slope θ); about z (v = xθ)
        let mut modes = vec![];
        for d in 0..4 {
            let mut r = [0.0; 12];
            r[d] = 1.0;
            r[d + 6] = 1.0;
            modes.push(r);
        }
        let mut ry = [0.0; 12];
        (ry[4], ry[8], ry[10]) = (1.0, l, 1.0);
        let mut rz = [0.0; 12];
        (rz[5], rz[7], rz[11]) = (1.0, l, 1.0);
        modes.extend([ry, rz]);
        for r in modes {
            for i in 0..12 {
                let f: f64 = (0..12).map(|j| k[(i, j)] * r[j]).sum();
                assert!(f.abs() < 1e-9 * SEC.ea, "K·r = {f}");
            }
        }
    }

    #[test]
    fn cantilever_tip_gives_the_exact_deflections_twist_and_stretch() {
        // source: Timoshenko & Gere, cantilever with a tip load P: δ = PL³/3EI, slope PL²/2EI;
        // tip torque T: φ = TL/GJ; axial P: u = PL/EA (exact for cubic/linear elements)
        let b = beam(MassKind::Consistent);
        let (k, _, _) = matrices(&b);
        let (l, p) = (b.length, 1.0e3);
        let u = tip_response(&k, [p, p, p, p, 0.0, 0.0]);
        let rel = |a: f64, e: f64| ((a - e) / e).abs();
        assert!(rel(u[0], p * l / SEC.ea) < 1e-12);
        assert!(rel(u[1], p * l.powi(3) / (3.0 * SEC.lateral.ei)) < 1e-12);
        assert!(rel(u[2], p * l.powi(3) / (3.0 * SEC.vertical.ei)) < 1e-12);
        assert!(rel(u[3], p * l / SEC.gj) < 1e-12);
        assert!(rel(u[4], p * l * l / (2.0 * SEC.vertical.ei)) < 1e-12);
        assert!(rel(u[5], p * l * l / (2.0 * SEC.lateral.ei)) < 1e-12);
    }

    #[test]
    fn mass_carries_the_element_mass_and_rotary_inertia() {
        // rigid translation in x, y, z: rᵀMr = ρAL; rigid twist: ρI_p L
        for kind in [MassKind::Consistent, MassKind::Lumped] {
            let (_, m, _) = matrices(&beam(kind));
            assert!(asymmetry(&m) < 1e-15);
            for (d, expect) in [(0, 60.0 * 0.6), (1, 36.0), (2, 36.0), (3, 0.05 * 0.6)] {
                let mut r = [0.0; 12];
                r[d] = 1.0;
                r[d + 6] = 1.0;
                let mt: f64 = (0..12)
                    .map(|i| (0..12).map(|j| r[i] * m[(i, j)] * r[j]).sum::<f64>())
                    .sum();
                assert!(
                    (mt - expect).abs() < 1e-12 * expect,
                    "{kind:?} dof {d}: {mt}"
                );
            }
        }
    }
}
