//! The energy bound of a time history: a run that grows without the work that would feed
//! it is stopped as diverged, long before its numbers overflow.
//!
//! For M ü + C u̇ + K u = f with C positive semi-definite, dE/dt = f·u̇ − u̇ᵀCu̇ ≤ f·u̇
//! for E = ½u̇ᵀMu̇ + ½uᵀKu, so E(t) ≤ E(0) + W(t) with W the work of the applied forces.
//! The average-acceleration Newmark rule keeps this exactly in discrete form (E_{n+1} − E_n
//! = Δu·(f_n + f_{n+1})/2 − Δt v̄ᵀCv̄, v̄ = (v_n + v_{n+1})/2: Hughes 1987, §9.3.2), γ > ½,
//! HHT-α and generalized-α dissipate on top of it. A member outside its stability range
//! (γ < ½, or β < γ/2 with Ω = ω_max Δt beyond 1/√(γ/2 − β)) makes E grow geometrically
//! while the work of bounded forces grows only with the amplitude.

use crate::transient::{axpy, InternalForces};
use fe_core::SpMat;

/// Steps between evaluations of E (two sparse products each).
pub const ENERGY_EVERY: usize = 100;

/// E beyond this multiple of the largest energy the initial state and the forces have
/// supplied is divergence (10 in energy, about 3.2 in amplitude; the discrete energy of a
/// stable scheme stays within a few per cent of the supplied one).
pub const WORK_FACTOR: f64 = 10.0;

/// E = ½uᵀKu + ½vᵀMv (J), with `ku` and `mv` as work buffers (nothing allocated).
pub fn energy(
    (k, m): (&SpMat, &SpMat),
    (u, v): (&[f64], &[f64]),
    (ku, mv): (&mut [f64], &mut [f64]),
) -> f64 {
    ku.fill(0.0);
    axpy(ku, k, u, 1.0);
    energy_of(ku, m, (u, v), mv)
}

/// E with K u given in `ku`.
fn energy_of(ku: &[f64], m: &SpMat, (u, v): (&[f64], &[f64]), mv: &mut [f64]) -> f64 {
    mv.fill(0.0);
    axpy(mv, m, v, 1.0);
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    0.5 * (dot(u, ku) + dot(v, mv))
}

/// The bound E(t) ≤ [`WORK_FACTOR`] · max_{τ ≤ t} [E(0) + W(τ)] of a linear structure,
/// evaluated every [`ENERGY_EVERY`] steps and at the last.
pub struct EnergyBound<'a> {
    /// K u as the time loop forms it.
    k: InternalForces<'a>,
    m: &'a SpMat,
    /// E(0) + W(t) (J).
    supplied: f64,
    /// Its largest value at an evaluation (J).
    budget: f64,
    ku: Vec<f64>,
    mv: Vec<f64>,
}

impl<'a> EnergyBound<'a> {
    /// The bound of the structure (K u as `k` forms it, M) from the state (u, v).
    pub fn new(k: InternalForces<'a>, m: &'a SpMat, u: &[f64], v: &[f64]) -> Self {
        let n = u.len();
        let mut b = Self {
            k,
            m,
            supplied: 0.0,
            budget: 0.0,
            ku: vec![0.0; n],
            mv: vec![0.0; n],
        };
        b.supplied = b.energy(u, v);
        b.budget = b.supplied;
        b
    }

    /// Adds the work of the applied forces over one step (J).
    pub fn add_work(&mut self, w: f64) {
        self.supplied += w;
    }

    /// At step `step` (every [`ENERGY_EVERY`] steps, and when `last`): an error naming the
    /// energies when E exceeds the bound.
    pub fn check(
        &mut self,
        step: usize,
        (u, v): (&[f64], &[f64]),
        last: bool,
    ) -> Result<(), String> {
        if !(last || step.is_multiple_of(ENERGY_EVERY)) {
            return Ok(());
        }
        self.budget = self.budget.max(self.supplied);
        let e = self.energy(u, v);
        if e > 0.0 && e > WORK_FACTOR * self.budget {
            return Err(format!(
                "the structure's energy grew to {e:.3e} J, {:.1e} times the {:.3e} J that its initial state and the work of the forces on it (loads, contacts, control) have supplied: the time integration is unstable (Newmark γ < ½, or a time step beyond the stability limit ω_max Δt ≤ 1/√(γ/2 − β) of β < γ/2)",
                e / self.budget.max(f64::MIN_POSITIVE),
                self.budget
            ));
        }
        Ok(())
    }

    /// E of the state (u, v).
    fn energy(&mut self, u: &[f64], v: &[f64]) -> f64 {
        self.ku.fill(0.0);
        self.k.add_stiffness(u, 1.0, &mut self.ku);
        energy_of(&self.ku, self.m, (u, v), &mut self.mv)
    }

    /// The bound's state for a checkpoint: (supplied, budget).
    pub fn state(&self) -> [f64; 2] {
        [self.supplied, self.budget]
    }

    /// Restores [`EnergyBound::state`].
    pub fn restore(&mut self, s: [f64; 2]) {
        [self.supplied, self.budget] = s;
    }
}
