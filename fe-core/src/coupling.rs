//! The interfaces of subsystems riding on the structure through moving point contacts
//! (trains on their rails): where a contact acts ([`Site`]), the track that says so for
//! a point along it ([`Track`]), and the subsystem as the time loop sees it
//! ([`PointCoupling`]). The vehicle crate implements a fleet on any track; the solvers
//! couple it with the structure.

use crate::{AlphaParams, StateReader, StateWriter};
use faer::MatRef;

/// The error of a part of a run that cannot be checkpointed.
pub const NO_CHECKPOINT: &str = "a part of this analysis cannot be checkpointed";

/// Where one contact acts on the structure: `w = Σ_i w_i u[eq_i]` over the first `len`
/// entries; `len` = 0 on rigid ground (off the modelled structure).
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct Site {
    /// Equation numbers.
    pub eqs: [usize; 4],
    /// Shape-function weights.
    pub w: [f64; 4],
    /// Entries used.
    pub len: usize,
}

impl Site {
    /// The (equation, weight) pairs.
    #[inline]
    pub fn entries(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.eqs[..self.len]
            .iter()
            .copied()
            .zip(self.w[..self.len].iter().copied())
    }
}

/// A subsystem linearised about its present state, for the modes of the coupled
/// system: its own mass and stiffness (dense, on its `m.nrows()` DOFs) and per contact
/// j its tangent stiffness k_j = dP_j/dδ_j (N/m) with its row r_j of subsystem DOFs
/// (the contact point's displacement Σ w q): the contact adds ½ k_j (r_jᵀq − s_jᵀu)²,
/// s_j the contact's site on the structure.
#[derive(Clone, Debug)]
pub struct Linearised {
    /// Mass matrix (kg, kg·m²).
    pub m: faer::Mat<f64>,
    /// Stiffness matrix of the subsystem alone (suspensions).
    pub k: faer::Mat<f64>,
    /// Per contact: tangent stiffness (N/m) and (DOF, weight) row.
    pub contacts: Vec<(f64, Vec<(usize, f64)>)>,
}

impl Linearised {
    /// The stiffness on rigid ground, K + Σⱼ kⱼ rⱼrⱼᵀ: every contact a spring of its
    /// tangent to an unmoving rail.
    pub fn on_rigid_ground(&self) -> faer::Mat<f64> {
        let mut kc = self.k.clone();
        for (k, row) in &self.contacts {
            for &(i, wi) in row {
                for &(j, wj) in row {
                    kc[(i, j)] += k * wi * wj;
                }
            }
        }
        kc
    }
}

/// A subsystem riding on the structure through point contacts. P_j is the force on the
/// subsystem (N, up); the structure receives −P_j at the site.
pub trait PointCoupling {
    /// Number of contacts.
    fn contacts(&self) -> usize;
    /// Where contact j acts at time t (s).
    fn site(&self, j: usize, t: f64) -> Site;
    /// Static equilibrium at t = 0 with the rail at w₀ − S P (S the static flexibility
    /// N K⁻¹ Nᵀ); writes P.
    fn equilibrate(&mut self, w0: &[f64], s: MatRef<'_, f64>, p: &mut [f64]) -> Result<(), String>;
    /// Fixes the integrator and Δt (s) before the first step.
    fn prepare(&mut self, p: AlphaParams, dt: f64) -> Result<(), String>;
    /// Tries step `step` of the subsystem, to the balance point t_f, given the free rail
    /// displacement w₀ and the flexibility S; writes P. It may be tried again with
    /// other w₀ and S (a nonlinear structure iterates), each try from the state of the
    /// last committed step.
    fn try_step(
        &mut self,
        step: usize,
        t_f: f64,
        w0: &[f64],
        s: MatRef<'_, f64>,
        p: &mut [f64],
    ) -> Result<(), String>;

    /// Accepts the last try of step `step` (s at its end, time t): the subsystem moves
    /// on (and writes its output).
    fn commit(&mut self, step: usize) -> Result<(), String>;

    /// Appends the subsystem's state to a checkpoint; by default it cannot be.
    fn save_state(&mut self, _: &mut StateWriter) -> Result<(), String> {
        Err(NO_CHECKPOINT.into())
    }

    /// Restores the state of [`PointCoupling::save_state`] (instead of `equilibrate`).
    fn restore_state(&mut self, _: &mut StateReader<'_>) -> Result<(), String> {
        Err(NO_CHECKPOINT.into())
    }

    /// The subsystem linearised about its present state, when it can be (by default it
    /// cannot): for the modes of the coupled system at rest.
    fn linearised(&self) -> Result<Linearised, String> {
        Err("this subsystem has no linearisation for coupled modes".into())
    }
}

/// The rails of a track on the structure: where a contact at x (m along the track) acts
/// on rail `rail` (0: the left or only one, 1: the right), in its vertical (`plane` 0) or
/// lateral (1) direction, as the element under it interpolates there; an empty site off
/// the modelled structure (rigid ground).
pub trait Track {
    /// Number of rails (1 or 2).
    fn rails(&self) -> usize;
    /// The site of a contact at x (m) on `rail` in `plane`.
    fn site(&self, rail: usize, plane: usize, x: f64) -> Site;
}
