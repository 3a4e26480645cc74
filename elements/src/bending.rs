//! One bending plane of a beam section, Euler–Bernoulli or Timoshenko, and its element
//! matrices in the DOF order [w_a, ψ_a, w_b, ψ_b] ([`crate::line`]).
//!
//! Euler–Bernoulli (ψ = dw/dx): K = EI/L³ [[12, 6L, −12, 6L], [6L, 4L², −6L, 2L²],
//! [−12, −6L, 12, −6L], [6L, 2L², −6L, 4L²]] (Przemieniecki 1968, Eq. 5.110); mass m·S
//! with S the Hermite overlap ([`crate::hermite::overlap`]) or the HRZ diagonal (Hinton,
//! Rock and Zienkiewicz 1976) diag(mL/2, mL³/78, mL/2, mL³/78). No rotary inertia.
//!
//! Timoshenko (shear rigidity κGA, rotary inertia ρI per length), with
//! Φ = 12EI/(κGA L²): the interdependent-interpolation element of Friedman and
//! Kosmatka (1993), exact in statics,
//! K = EI/((1+Φ)L³) [[12, 6L, −12, 6L], [6L, (4+Φ)L², −6L, (2−Φ)L²], [−12, −6L, 12, −6L],
//! [6L, (2−Φ)L², −6L, (4+Φ)L²]] (Przemieniecki 1968, Eq. 5.116),
//! and the consistent mass M = ∫ (m N_wᵀN_w + ρI N_ψᵀN_ψ) dx of the same functions
//! (4-point Gauss–Legendre, exact); lumped: its HRZ diagonal, scaled so the
//! translations carry mL.
//!
//! Translational lumping (either theory): diag(mL/2, ρIL/2, mL/2, ρIL/2), ρI = 0 for
//! Euler–Bernoulli (the lumped mass of most codes, e.g. Cook et al. 2002, §11.3).

use crate::line::{gauss4, LineShape};
use crate::{hermite, MassKind};
use fe_core::RelativeDof;

/// The shear flexibility and rotary inertia of a Timoshenko section plane.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Shear {
    /// Shear rigidity κGA (N): shear coefficient × shear modulus × area.
    pub gas: f64,
    /// Rotary mass inertia per length ρI (kg·m) about the bending axis.
    pub rotary_inertia: f64,
}

/// One bending plane of a section.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Bending {
    /// Flexural rigidity EI (N·m²).
    pub ei: f64,
    /// `None`: Euler–Bernoulli (plane sections stay normal, no rotary inertia);
    /// `Some`: Timoshenko.
    pub shear: Option<Shear>,
}

impl Bending {
    /// An Euler–Bernoulli plane.
    pub fn euler_bernoulli(ei: f64) -> Self {
        Self { ei, shear: None }
    }

    /// The interpolation of an element of length `l` (m).
    pub fn shape(&self, l: f64) -> LineShape {
        match self.shear {
            None => LineShape::euler_bernoulli(l, self.ei),
            Some(s) => LineShape::timoshenko(l, self.ei, s.gas),
        }
    }

    /// The deformations of a plane [w_a, ψ_a, w_b, ψ_b] at the local indices `at`,
    /// relative to the rigid motion w = w_a + ψ_a (x − x_a), ψ = ψ_a of an element of
    /// length `l`: d_wb = (w_b − w_a) − ψ_a l, d_ψb = ψ_b − ψ_a (the plane stiffness
    /// annihilates the motion, Euler–Bernoulli and Timoshenko alike: ψ − w′ = 0).
    pub fn rigid_motion(at: [usize; 4], l: f64) -> [RelativeDof; 2] {
        [
            RelativeDof {
                dof: at[2],
                reference: at[0],
                arm: Some((at[1], l)),
            },
            RelativeDof {
                dof: at[3],
                reference: at[1],
                arm: None,
            },
        ]
    }

    /// The element stiffness of this plane (module docs).
    pub fn stiffness(&self, l: f64) -> [[f64; 4]; 4] {
        let p = self.shape(l).phi;
        let f = self.ei / ((1.0 + p) * l * l * l);
        let (d, o) = ((4.0 + p) * l * l, (2.0 - p) * l * l);
        scaled(
            f,
            [
                [12.0, 6.0 * l, -12.0, 6.0 * l],
                [6.0 * l, d, -6.0 * l, o],
                [-12.0, -6.0 * l, 12.0, -6.0 * l],
                [6.0 * l, o, -6.0 * l, d],
            ],
        )
    }

    /// The element mass of this plane for mass per length `m` (kg/m) (module docs).
    pub fn mass(&self, m: f64, l: f64, kind: MassKind) -> [[f64; 4]; 4] {
        let Some(shear) = self.shear else {
            return match kind {
                MassKind::Consistent => scaled(m, hermite::overlap(l)),
                MassKind::Lumped => diagonal([
                    m * l / 2.0,
                    m * l * l * l / 78.0,
                    m * l / 2.0,
                    m * l * l * l / 78.0,
                ]),
                MassKind::Translational => diagonal([m * l / 2.0, 0.0, m * l / 2.0, 0.0]),
            };
        };
        if kind == MassKind::Translational {
            let (t, r) = (m * l / 2.0, shear.rotary_inertia * l / 2.0);
            return diagonal([t, r, t, r]);
        }
        let s = self.shape(l);
        let (mut tr, mut rot) = ([[0.0; 4]; 4], [[0.0; 4]; 4]);
        for (xi, w) in gauss4() {
            let (nw, np) = (s.deflection(xi), s.rotation(xi));
            for i in 0..4 {
                for j in 0..4 {
                    tr[i][j] += w * l * m * nw[i] * nw[j];
                    rot[i][j] += w * l * shear.rotary_inertia * np[i] * np[j];
                }
            }
        }
        match kind {
            MassKind::Consistent => {
                std::array::from_fn(|i| std::array::from_fn(|j| tr[i][j] + rot[i][j]))
            }
            MassKind::Lumped | MassKind::Translational => {
                // HRZ: the consistent diagonal scaled so the translations carry mL
                let d: [f64; 4] = std::array::from_fn(|i| tr[i][i] + rot[i][i]);
                let f = m * l / (d[0] + d[2]);
                diagonal(d.map(|v| f * v))
            }
        }
    }
}

/// f·a entry by entry (a plain loop: the nested array maps were not inlined in the
/// assembly's hot path).
#[inline]
fn scaled(f: f64, mut a: [[f64; 4]; 4]) -> [[f64; 4]; 4] {
    for row in &mut a {
        for v in row {
            *v *= f;
        }
    }
    a
}

/// The 4×4 diagonal matrix of `d`.
fn diagonal(d: [f64; 4]) -> [[f64; 4]; 4] {
    let mut out = [[0.0; 4]; 4];
    for (i, v) in d.into_iter().enumerate() {
        out[i][i] = v;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const L: f64 = 0.9;
    const EI: f64 = 3.0e7;

    fn timoshenko() -> Bending {
        Bending {
            ei: EI,
            shear: Some(Shear {
                gas: 8.0e7,
                rotary_inertia: 4.0,
            }),
        }
    }

    #[test]
    fn timoshenko_stiffness_is_the_strain_energy_of_its_functions() {
        // K = ∫ EI N_ψ′ᵀN_ψ′ + κGA γᵀγ dx with γ = N_w′ − N_ψ, by 4-point Gauss: 1e-12 relative
        let b = timoshenko();
        let s = b.shape(L);
        let (k, gas) = (b.stiffness(L), 8.0e7);
        let mut q = [[0.0; 4]; 4];
        for (xi, w) in gauss4() {
            let (m, sl, r) = (s.moment(xi), s.slope(xi), s.rotation(xi));
            let g: [f64; 4] = std::array::from_fn(|i| sl[i] - r[i]);
            for i in 0..4 {
                for j in 0..4 {
                    q[i][j] += w * L * (m[i] * m[j] / EI + gas * g[i] * g[j]);
                }
            }
        }
        for i in 0..4 {
            for j in 0..4 {
                assert!((k[i][j] - q[i][j]).abs() < 1e-12 * k[0][0], "K[{i}][{j}]");
            }
        }
    }

    #[test]
    fn timoshenko_cantilever_adds_the_shear_deflection() {
        // source: Timoshenko and Gere: tip load P on a cantilever,
        // δ = PL³/3EI + PL/κGA and ψ = PL²/2EI, exact for one element (1e-12)
        let k = timoshenko().stiffness(L);
        let (a, b, c, d) = (k[2][2], k[2][3], k[3][2], k[3][3]);
        let det = a * d - b * c;
        let p = 1.0e3;
        let (w, psi) = (d / det * p, -c / det * p);
        let w_exact = p * L.powi(3) / (3.0 * EI) + p * L / 8.0e7;
        assert!((w - w_exact).abs() < 1e-12 * w_exact);
        assert!((psi - p * L * L / (2.0 * EI)).abs() < 1e-12 * psi);
    }

    #[test]
    fn slender_timoshenko_matrices_approach_euler_bernoulli() {
        // κGA → ∞ and ρI → 0: the Euler–Bernoulli matrices (relative 1e-9 at Φ ≈ 4e-10)
        let eb = Bending::euler_bernoulli(EI);
        let t = Bending {
            ei: EI,
            shear: Some(Shear {
                gas: 1e18,
                rotary_inertia: 0.0,
            }),
        };
        for kind in [
            MassKind::Consistent,
            MassKind::Lumped,
            MassKind::Translational,
        ] {
            let (a, b) = (t.mass(50.0, L, kind), eb.mass(50.0, L, kind));
            let (ka, kb) = (t.stiffness(L), eb.stiffness(L));
            for i in 0..4 {
                for j in 0..4 {
                    assert!((a[i][j] - b[i][j]).abs() < 1e-9 * b[0][0], "M {kind:?}");
                    assert!((ka[i][j] - kb[i][j]).abs() < 1e-9 * kb[0][0], "K");
                }
            }
        }
    }

    #[test]
    fn timoshenko_mass_carries_the_mass_and_the_rotary_inertia() {
        // rigid translation [1, 0, 1, 0]: mL; consistent, rigid rotation about the
        // midpoint (w = (x − L/2)θ, ψ = θ): m L³/12 + ρI L; 1e-12
        let (m, ri) = (50.0, 4.0);
        for kind in [
            MassKind::Consistent,
            MassKind::Lumped,
            MassKind::Translational,
        ] {
            let mm = timoshenko().mass(m, L, kind);
            let energy = |r: [f64; 4]| -> f64 {
                (0..4)
                    .map(|i| (0..4).map(|j| r[i] * mm[i][j] * r[j]).sum::<f64>())
                    .sum()
            };
            assert!((energy([1.0, 0.0, 1.0, 0.0]) - m * L).abs() < 1e-12 * m * L);
            let rot = energy([-L / 2.0, 1.0, L / 2.0, 1.0]);
            let exact = m * L.powi(3) / 12.0 + ri * L;
            match kind {
                MassKind::Consistent => assert!((rot - exact).abs() < 1e-12 * exact),
                // the HRZ diagonal puts the translational mass at the nodes
                MassKind::Lumped => assert!(rot > m * L.powi(3) / 4.0),
                // the nodes' masses at ±L/2 and the lumped rotary inertia, exactly
                MassKind::Translational => {
                    let lumped = m * L.powi(3) / 4.0 + ri * L;
                    assert!((rot - lumped).abs() < 1e-12 * lumped)
                }
            }
        }
    }
}
