//! A run's state at its start — the state at t = 0, or a checkpoint to resume from —
//! and the checkpoints it writes.

use super::stepper::{At, Parts, Stepper};
use super::{norm, Checkpoints, LoadHistory, NewtonStats, TransientError};
use crate::coupled::static_state;
use crate::energy::EnergyBound;
use crate::{SolveError, SymmetricFactor};
use faer::MatMut;
use fe_core::{StateReader, StateWriter};

impl Stepper<'_> {
    /// Sets the state the run starts from: the checkpoint `resume` (the Newton statistics
    /// in `stats` restored with it) or the state at t = 0; arms the energy bound of a
    /// linear structure. Returns the first step to take.
    pub(super) fn start(
        &mut self,
        loads: &mut dyn LoadHistory,
        parts: &mut Parts,
        (resume, stats): (Option<&[u8]>, Option<&mut NewtonStats>),
    ) -> Result<usize, TransientError> {
        let (mut energy, mut newton) = ([0.0; 2], [0.0; 4]);
        if let Some(ctl) = parts.controller.as_deref_mut() {
            ctl.prepare(self.dt).map_err(SolveError::BadRequest)?;
        }
        let first = match resume {
            Some(record) => self.resume_from(record, (&mut energy, &mut newton), parts)? + 1,
            None => {
                self.initial_state(loads, parts.coupling.as_deref_mut())?;
                1
            }
        };
        // K holds only the initial stiffness of nonlinear elements: no bound for them
        if self.newton.is_none() {
            let internal = super::InternalForces::of(&self.sys);
            let mut bound = EnergyBound::new(internal, self.sys.m, &self.u, &self.v);
            if resume.is_some() {
                bound.restore(energy);
            }
            self.bound = Some(bound);
        }
        if let Some(st) = stats.filter(|_| resume.is_some()) {
            st.restore(newton);
        }
        Ok(first)
    }

    /// The state at t = 0: f(0) into f_old; with a coupling, u replaced by the static
    /// equilibrium of the structure and the subsystem under f(0) (the subsystem
    /// prepared for Δt); a0 = M⁻¹ (f0 − C v0 − f_int(u0)) ([`mass_solve`]).
    fn initial_state(
        &mut self,
        loads: &mut dyn LoadHistory,
        coupling: Option<&mut (dyn crate::coupled::PointCoupling + '_)>,
    ) -> Result<(), TransientError> {
        let (sys, n) = (self.sys, self.u.len());
        let (u, v, f0) = (&mut self.u, &self.v, &mut self.f_old);
        loads.load_into(0.0, f0);
        let rhs = &mut self.a;
        rhs.copy_from_slice(f0);
        let coupled = coupling.is_some();
        if let Some(cp) = coupling {
            let (us, p0) = static_state(sys.k, f0, cp)?;
            *u = us;
            for (j, pj) in p0.iter().enumerate() {
                for (e, w) in cp.site(j, 0.0).entries() {
                    rhs[e] -= w * pj;
                }
            }
            cp.prepare(self.p, self.dt)
                .map_err(SolveError::BadRequest)?;
        }
        let loads_norm = norm(rhs);
        let internal = super::InternalForces::of(&sys);
        internal.add_damping(v, -1.0, rhs);
        internal.add_stiffness(u, -1.0, rhs);
        if let Some(nl) = sys.nonlinear {
            // a0 balances the full internal force, nonlinear part included
            let mut tmp = vec![0.0; n];
            nl.asm
                .add_nonlinear_force_change(nl.model, 0.0, u, v, &mut tmp);
            if coupled {
                static_branches(&tmp, loads_norm)?;
            }
            rhs.iter_mut().zip(&tmp).for_each(|(r, d)| *r -= d);
        }
        mass_solve(sys.m, rhs)?;
        Ok(())
    }

    /// Restores a checkpoint record: the structure's state (u, v, a, f) with the energy
    /// bound's (supplied, budget) and the Newton statistics, then the coupling's
    /// (prepared for Δt again), the controller's and the observers'; returns the step it
    /// was written at.
    fn resume_from(
        &mut self,
        record: &[u8],
        (energy, newton): (&mut [f64; 2], &mut [f64; 4]),
        parts: &mut Parts,
    ) -> Result<usize, TransientError> {
        let setup = |e: String| At { step: 0, time: 0.0 }.output(e);
        let mut r = StateReader::new(record);
        let step = r.usize().map_err(setup)?;
        for x in [&mut self.u, &mut self.v, &mut self.a, &mut self.f_old] {
            r.f64s_into(x).map_err(setup)?;
        }
        r.f64s_into(energy).map_err(setup)?;
        r.f64s_into(newton).map_err(setup)?;
        if let Some(cp) = parts.coupling.as_deref_mut() {
            cp.restore_state(&mut r).map_err(setup)?;
            cp.prepare(self.p, self.dt)
                .map_err(SolveError::BadRequest)?;
        }
        if let Some(ctl) = parts.controller.as_deref_mut() {
            ctl.restore_state(&mut r).map_err(setup)?;
        }
        parts.obs.restore_state(&mut r).map_err(setup)?;
        if !r.is_empty() {
            return Err(setup(
                "the checkpoint holds more than this model reads: not from this deck".into(),
            ));
        }
        Ok(step)
    }

    /// Writes the checkpoint of step `step` into `record` and the sink: the structure's
    /// state (u, v, a, f) with the energy bound's and the Newton statistics, then the
    /// coupling's, the controller's and the observers'.
    pub(super) fn checkpoint(
        &self,
        (ck, record): (&mut Checkpoints, &mut StateWriter),
        step: usize,
        parts: &mut Parts,
        stats: Option<&NewtonStats>,
    ) -> Result<(), TransientError> {
        let at = At {
            step,
            time: step as f64 * self.dt,
        };
        let energy = self.bound.as_ref().map_or([0.0; 2], |b| b.state());
        let newton = stats.map_or([0.0; 4], |st| st.state());
        record.clear();
        record.usize(step);
        for x in [&self.u, &self.v, &self.a, &self.f_old] {
            record.f64s(x);
        }
        record.f64s(&energy);
        record.f64s(&newton);
        if let Some(cp) = parts.coupling.as_deref_mut() {
            cp.save_state(record).map_err(|m| at.output(m))?;
        }
        if let Some(ctl) = parts.controller.as_deref_mut() {
            ctl.save_state(record).map_err(|m| at.output(m))?;
        }
        parts.obs.save_state(record).map_err(|m| at.output(m))?;
        (ck.sink)(step, &record.bytes).map_err(|m| at.output(m))
    }
}

/// The static state with the vehicles standing is solved with the initial stiffness of
/// the nonlinear elements (a bilinear spring compressed): refused when it leaves that
/// branch somewhere, the nonlinear force change `misfit` beyond round-off of the loads
/// (N, ‖f(0) − Nᵀ P‖ with the vehicles' weight).
fn static_branches(misfit: &[f64], fref: f64) -> Result<(), SolveError> {
    let m = norm(misfit);
    if m > 1e-12 * fref.max(f64::MIN_POSITIVE) {
        return Err(SolveError::BadRequest(format!(
            "the static state with the vehicles standing stretches bilinear springs off their compression branch (internal-force misfit {m:.3e} N against loads of {fref:.3e} N): start the trains on the rigid track before the structure"
        )));
    }
    Ok(())
}

/// r ← M⁻¹ r, where a DOF without mass (a zero column of M: the bending rotations under
/// translational lumping) gets 0: its equation holds no inertia, its balance is a
/// static one that the first step's solve restores (the effective matrix K + a₀M +
/// a₁C is regular), so the initial acceleration is taken on the DOFs with mass only,
/// M_mm a_m = r_m.
fn mass_solve(m: &fe_core::SpMat, r: &mut [f64]) -> Result<(), SolveError> {
    let n = r.len();
    let (cp, ri) = (m.symbolic().col_ptr(), m.symbolic().row_idx());
    let massless = crate::linear::zero_columns(m);
    let mut held = m.clone();
    for &j in &massless {
        let diagonal = (cp[j]..cp[j + 1]).find(|&p| ri[p] == j).ok_or_else(|| {
            SolveError::BadRequest(format!(
                "equation {j} has no mass and no diagonal entry in the mass pattern"
            ))
        })?;
        held.val_mut()[diagonal] = 1.0;
        r[j] = 0.0;
    }
    let mut fac = SymmetricFactor::analyze(held.symbolic())?;
    fac.factor(held.as_ref())?;
    fac.solve_in_place(MatMut::from_column_major_slice_mut(r, n, 1));
    Ok(())
}
