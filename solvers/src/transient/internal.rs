//! The linear internal forces K u + C v of a time step, as the loop forms them: with
//! the assembled K and C, or with the stiffness of the elements with rigid modes
//! formed element by element from their deformations ([`fe_core::DeformationForces`],
//! issue 26) and K, C less that stiffness for the rest.

use super::{axpy, System};
use fe_core::{DeformationForces, SpMat};

/// The members' share of the internal forces formed element by element: K = K_r + Σ_e
/// A_e K_e A_eᵀ over the members of `forces`, C = C_r + a₁ Σ_e A_e K_e A_eᵀ (their share
/// of stiffness-proportional Rayleigh damping).
#[derive(Copy, Clone, Debug)]
pub struct Elementwise<'a> {
    /// The members and their K_e.
    pub forces: &'a DeformationForces,
    /// K_r: K without the members' stiffness (K's pattern).
    pub k_rest: &'a SpMat,
    /// C_r: C without the members' a₁ K_e (K's pattern).
    pub c_rest: &'a SpMat,
    /// The stiffness-proportional damping factor a₁ (s).
    pub a1: f64,
}

impl<'a> Elementwise<'a> {
    /// Their internal forces.
    pub fn internal(&self) -> InternalForces<'a> {
        InternalForces {
            k: self.k_rest,
            c: self.c_rest,
            members: Some((self.forces, self.a1)),
        }
    }
}

/// K u + C v as the loop forms them: products with `k` and `c` (the system's, or K_r
/// and C_r, changed by a controller) and the members' deformation forces.
#[derive(Copy, Clone, Debug)]
pub struct InternalForces<'a> {
    /// The stiffness of the products.
    pub k: &'a SpMat,
    /// The damping of the products.
    pub c: &'a SpMat,
    /// The members formed element by element, with a₁.
    pub members: Option<(&'a DeformationForces, f64)>,
}

impl<'a> InternalForces<'a> {
    /// The system's internal forces.
    pub fn of(sys: &System<'a>) -> Self {
        match sys.elementwise {
            Some(e) => e.internal(),
            None => Self {
                k: sys.k,
                c: sys.c,
                members: None,
            },
        }
    }

    /// y += s K u.
    pub fn add_stiffness(&self, u: &[f64], s: f64, y: &mut [f64]) {
        axpy(y, self.k, u, s);
        if let Some((f, _)) = self.members {
            f.add((u, u, 0.0), s, y);
        }
    }

    /// y += s C v.
    pub fn add_damping(&self, v: &[f64], s: f64, y: &mut [f64]) {
        axpy(y, self.c, v, s);
        if let Some((f, a1)) = self.members.filter(|m| m.1 != 0.0) {
            f.add((v, v, 0.0), s * a1, y);
        }
    }

    /// Refines a solution u of K u = f (`fac`: the factor of K) against K u as formed
    /// here, u ← u + K⁻¹(f − K u), until the correction falls below 2ε max|u| or stops
    /// shrinking (at most [`MAX_STATIC_REFINEMENTS`] times); `r` is a work buffer.
    /// The factor's backward error leaves u wrong by about ε κ(K) ∝ (L/h)⁴ on a fine beam
    /// (2.6e-3 at 4 000 elements on 10 m); each correction cuts that by ε κ while the
    /// residual, formed element by element, is exact to the deformations' round-off.
    /// Returns the first correction's max|δu| / max|u| (0 for u = 0).
    pub fn refine_static(
        &self,
        fac: &mut crate::SymmetricFactor,
        f: &[f64],
        u: &mut [f64],
        r: &mut [f64],
    ) -> f64 {
        let size = |x: &[f64]| x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let (mut first, mut last) = (None, f64::INFINITY);
        for _ in 0..MAX_STATIC_REFINEMENTS {
            r.copy_from_slice(f);
            self.add_stiffness(u, -1.0, r);
            let n = r.len();
            fac.solve_in_place(faer::MatMut::from_column_major_slice_mut(r, n, 1));
            u.iter_mut().zip(r.iter()).for_each(|(u, d)| *u += d);
            let (du, scale) = (size(r), size(u));
            if scale == 0.0 {
                return 0.0;
            }
            first.get_or_insert(du / scale);
            if du <= 2.0 * f64::EPSILON * scale || du >= last {
                break;
            }
            last = du;
        }
        first.unwrap_or(0.0)
    }

    /// y −= C v + K u, the members' share in one pass over them (x = u + a₁v).
    pub fn subtract_members(&self, (v, u): (&[f64], &[f64]), y: &mut [f64]) {
        if let Some((f, a1)) = self.members {
            f.add((u, v, a1), -1.0, y);
        }
    }
}

/// The round-off of the assembled products K u and C v on the modes that carry the
/// response: ε κ, κ = ω²_max/ω²_1 the pencil's spectral condition, with ω²_max estimated
/// by max_i K_ii/M_ii over the DOFs with mass (a Rayleigh quotient: a lower bound, within
/// a small factor on beams) and ω²_1 its lowest eigenvalue. (K u)_i = Σ_j K_ij u_j rounds
/// at ε Σ_j |K_ij||u_j|, a load error of relative size about ε κ on the low modes;
/// measured on the seed's double beam (docs/time-integration.md) the history's error with
/// the assembled products was 0.2–0.7 ε κ from 20 to 300 elements per beam. Up to
/// [`ASSEMBLED_UP_TO`] the loop forms the products with the assembled K and C (the
/// fastest form); beyond it, the members' forces from their deformations ([`Elementwise`]).
///
/// The same holds element by element: an element's share of the products rounds at
/// ε (K_e)_ii/M_ii / ω²_1 on the low modes ([`ProductRoundoff::element_loss`]), so only
/// the members above the limit (a stiff rail over a slab and a girder, say) need their
/// forces from deformations, and the rest stay in the assembled products.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ProductRoundoff {
    /// κ (infinite when ω²_1 is not known positive).
    pub condition: f64,
    /// ω²_1 (rad²/s²), when known positive.
    pub omega2_min: Option<f64>,
}

/// ε κ up to which K u and C v are formed with the assembled matrices: the history keeps
/// about 7 significant digits there (realistic meshes: 0.5 m elements on 32 m spans give
/// ε κ ≈ 2e-8); beyond it the forces from deformations keep 11 or more.
pub const ASSEMBLED_UP_TO: f64 = 1e-7;

impl ProductRoundoff {
    /// The estimate for stiffness `k` and mass `m` with the pencil's lowest eigenvalue
    /// `omega2_min` (rad²/s²; `None`: not known).
    pub fn of(k: &SpMat, m: &SpMat, omega2_min: Option<f64>) -> Self {
        let top = diagonal(k)
            .iter()
            .zip(diagonal(m))
            .filter(|(_, mi)| *mi > 0.0)
            .map(|(ki, mi)| ki / mi)
            .fold(0.0, f64::max);
        let omega2_min = omega2_min.filter(|w2| *w2 > 0.0);
        let condition = omega2_min.map_or(f64::INFINITY, |w2| (top / w2).max(1.0));
        Self {
            condition,
            omega2_min,
        }
    }

    /// ε r/ω²_1 for an element whose largest (K_e)_ii/M_ii is `ratio` (infinite when ω²_1
    /// is not known).
    pub fn element_loss(&self, ratio: f64) -> f64 {
        self.omega2_min
            .map_or(f64::INFINITY, |w2| f64::EPSILON * ratio / w2)
    }

    /// The members whose forces must come from their deformations, as a selection for
    /// `fe_core::DeformationForces::selected` (an element's equations and K_e): those
    /// whose largest (K_e)_ii/M_ii over their DOFs with mass (M the assembled mass) has an
    /// [`ProductRoundoff::element_loss`] above [`ASSEMBLED_UP_TO`].
    pub fn members_needing(self, m: &SpMat) -> impl FnMut(&[usize], faer::MatRef<'_, f64>) -> bool {
        let md = diagonal(m);
        move |eqs, ke| {
            let ratio = eqs
                .iter()
                .enumerate()
                .filter(|(_, &eq)| eq != usize::MAX && md[eq] > 0.0)
                .map(|(i, &eq)| ke[(i, i)] / md[eq])
                .fold(0.0, f64::max);
            self.element_loss(ratio) > ASSEMBLED_UP_TO
        }
    }

    /// ε κ: the relative error the assembled products would carry.
    pub fn loss(&self) -> f64 {
        f64::EPSILON * self.condition
    }

    /// Whether the members' forces must come from their deformations.
    pub fn needs_elementwise(&self) -> bool {
        self.loss() > ASSEMBLED_UP_TO
    }
}

/// The round-off of a step's solve with the effective matrix H and how the loop
/// answers it. The factor's backward error δH ~ ε|H| perturbs the accelerations by
/// H⁻¹δH a; on an element whose stiffness βΔt²K_e dwarfs its mass that is a relative
/// error of about ε ρ_H, ρ_H = max_i H_ii / ((1 − αm) M_ii) over the DOFs with mass
/// (1 + βΔt²ω²_max: it grows like Δt²/h⁴ on a beam). Measured on the seed's double beam
/// (Δt = 1e-4 s; docs/time-integration.md) the worst error of the history over its peak
/// was 0.5–5 ε ρ_H from 100 to 3 000 elements per beam. Each refinement of the solve
/// multiplies the error by about ε ρ_H.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct SolveRoundoff {
    /// ρ_H.
    pub ratio: f64,
    /// The equation where ρ_H is largest.
    pub equation: usize,
    /// The refinements of each step: none while ε ρ_H ≤ [`REFINE_ABOVE`], else the
    /// fewest that bring (ε ρ_H)^(k+1) to [`REFINED_TO`], at most [`MAX_REFINEMENTS`]
    /// (none either where they cannot converge, ε ρ_H ≥ ½).
    pub refinements: usize,
}

/// ε ρ_H above which each step's solve is refined.
pub const REFINE_ABOVE: f64 = 1e-9;
/// The relative error the refinements aim at.
pub const REFINED_TO: f64 = 1e-13;
/// The most refinements of a step.
pub const MAX_REFINEMENTS: usize = 4;
/// The most refinements of a static solve.
pub const MAX_STATIC_REFINEMENTS: usize = 6;

impl SolveRoundoff {
    /// The round-off of the system's steps with Δt = `dt` (s).
    pub fn of(sys: &System, p: fe_core::AlphaParams, dt: f64) -> Self {
        let (cm, cc, ck) = (
            1.0 - p.alpha_m,
            (1.0 - p.alpha_f) * p.gamma * dt,
            (1.0 - p.alpha_f) * p.beta * dt * dt,
        );
        let (m, c, k) = (diagonal(sys.m), diagonal(sys.c), diagonal(sys.k));
        let (mut ratio, mut equation) = (1.0, 0);
        for (i, ((m, c), k)) in m.iter().zip(&c).zip(&k).enumerate() {
            let r = (cm * m + cc * c + ck * k) / (cm * m);
            if *m > 0.0 && r > ratio {
                (ratio, equation) = (r, i);
            }
        }
        let loss = f64::EPSILON * ratio;
        let refinements = match loss {
            l if l <= REFINE_ABOVE => 0,
            // corrections that cannot converge (ε ρ_H ≥ ½) would amplify the error
            l if l >= 0.5 => 0,
            l => ((REFINED_TO.ln() / l.ln()).ceil() as usize - 1).clamp(1, MAX_REFINEMENTS),
        };
        Self {
            ratio,
            equation,
            refinements,
        }
    }

    /// The relative error left after the refinements, (ε ρ_H)^(k+1) (ε ρ_H itself when
    /// the corrections cannot converge, ε ρ_H ≥ ½).
    pub fn remaining(&self) -> f64 {
        let loss = f64::EPSILON * self.ratio;
        if loss >= 0.5 {
            loss
        } else {
            loss.powi(self.refinements as i32 + 1)
        }
    }
}

/// The diagonal of a matrix.
fn diagonal(a: &SpMat) -> Vec<f64> {
    let pat = a.symbolic();
    let (cp, ri) = (pat.col_ptr(), pat.row_idx());
    (0..pat.ncols())
        .map(|j| {
            (cp[j]..cp[j + 1])
                .find(|&p| ri[p] == j)
                .map_or(0.0, |p| a.val()[p])
        })
        .collect()
}
