//! One run's time loop, step by step: the structure's state and workspace (allocated
//! once) and the phases of a step — loads and control, the balance of the linear part
//! with the coupled subsystem, Newton's corrections, the Newmark updates and the checks.

use super::contacts::Contacts;
use super::newton::{Newton, NewtonFailure, StepData};
use super::{
    axpy, ControlFailure, LoadHistory, NewtonStats, Nonlinear, StepObserver, System, TransientError,
};
use crate::coupled::PointCoupling;
use crate::energy::EnergyBound;
use crate::SymmetricFactor;
use faer::MatMut;
use fe_core::{AlphaParams, SpMat};

/// The parts of a run besides the structure: the subsystem on moving contacts, the
/// controller and the observer.
pub(super) struct Parts<'p, 'h> {
    pub(super) coupling: Option<&'p mut (dyn PointCoupling + 'h)>,
    pub(super) controller: Option<&'p mut (dyn super::Controller + 'h)>,
    pub(super) obs: &'p mut dyn StepObserver,
}

/// Where a step failed: turns a cause into the [`TransientError`] that names it.
#[derive(Copy, Clone)]
pub(super) struct At {
    pub(super) step: usize,
    pub(super) time: f64,
}

impl At {
    pub(super) fn output(self, message: String) -> TransientError {
        TransientError::Output {
            step: self.step,
            time: self.time,
            message,
        }
    }

    pub(super) fn coupling(self, message: String) -> TransientError {
        TransientError::Coupling {
            step: self.step,
            time: self.time,
            message,
        }
    }

    pub(super) fn diverged(self, message: String) -> TransientError {
        TransientError::Diverged {
            step: self.step,
            time: self.time,
            message,
        }
    }
}

/// The structure's state (u, v, a, the last loads f_old) and every buffer of the loop.
pub(super) struct Stepper<'s> {
    pub(super) sys: System<'s>,
    pub(super) p: AlphaParams,
    pub(super) dt: f64,
    pub(super) u: Vec<f64>,
    pub(super) v: Vec<f64>,
    pub(super) a: Vec<f64>,
    pub(super) f_old: Vec<f64>,
    f_new: Vec<f64>,
    rhs: Vec<f64>,
    tmp: Vec<f64>,
    vt: Vec<f64>,
    u_pred: Vec<f64>,
    v_pred: Vec<f64>,
    fused: bool,
    h: SpMat,
    ck: f64,
    fac: SymmetricFactor,
    pub(super) newton: Option<(Nonlinear<'s>, Newton)>,
    pub(super) bound: Option<EnergyBound<'s>>,
    contact: Contacts,
}

impl<'s> Stepper<'s> {
    /// The workspace of a run from (u0, v0) with Δt = `dt` (s): H factored and the
    /// Newton workspace for nonlinear elements (the state is set by `start`).
    pub(super) fn new(
        sys: System<'s>,
        (p, dt): (AlphaParams, f64),
        (u0, v0): (&[f64], &[f64]),
        parts: &Parts,
    ) -> Result<Self, TransientError> {
        let n = u0.len();
        let (h, ck) = effective_matrix(sys, p, dt);
        let mut fac = SymmetricFactor::analyze(h.symbolic())?;
        fac.factor(h.as_ref())?;
        let coupled = parts.coupling.is_some();
        let nc = parts.coupling.as_deref().map_or(0, |c| c.contacts());
        // Newton workspace (only with nonlinear elements): its own factor of the tangent
        let newton = match sys.nonlinear {
            Some(nl) if nl.asm.has_nonlinear() => {
                let contacts = coupled.then(|| Contacts::new(n, nc, true));
                Some((nl, Newton::new(&h, contacts)?))
            }
            _ => None,
        };
        let predictors = if parts.controller.is_some() { n } else { 0 };
        Ok(Self {
            sys,
            p,
            dt,
            u: u0.to_vec(),
            v: v0.to_vec(),
            a: vec![0.0; n],
            f_old: vec![0.0; n],
            f_new: vec![0.0; n],
            rhs: vec![0.0; n],
            tmp: vec![0.0; n],
            vt: vec![0.0; n],
            u_pred: vec![0.0; predictors],
            v_pred: vec![0.0; predictors],
            fused: one_pattern(&sys),
            h,
            ck,
            fac,
            newton,
            bound: None,
            contact: Contacts::new(n, nc, coupled),
        })
    }

    /// Step `step`: loads and control, the balanced linear part with the subsystem,
    /// Newton's corrections, the updates and the checks; `last` says whether it ends
    /// the run (the energy bound's final check).
    pub(super) fn step(
        &mut self,
        step: usize,
        loads: &mut dyn LoadHistory,
        parts: &mut Parts,
        (stats, last): (Option<&mut NewtonStats>, bool),
    ) -> Result<(), TransientError> {
        let at = At {
            step,
            time: step as f64 * self.dt,
        };
        self.loads_and_control(at, loads, parts)?;
        self.linear_part(at, parts)?;
        self.correct(at, parts, stats)?;
        self.update(at, parts, last)
    }

    /// f_{n+1} from the loads and the controller (its predictors computed when it reads
    /// them).
    fn loads_and_control(
        &mut self,
        at: At,
        loads: &mut dyn LoadHistory,
        parts: &mut Parts,
    ) -> Result<(), TransientError> {
        let (p, dt, t) = (self.p, self.dt, at.time);
        loads.load_into(t, &mut self.f_new);
        let Some(ctl) = parts.controller.as_deref_mut() else {
            return Ok(());
        };
        if ctl.needs_predictors() {
            for i in 0..self.u.len() {
                (self.u_pred[i], self.v_pred[i]) = p.predict(dt, (self.u[i], self.v[i], self.a[i]));
            }
        }
        let (last, pred) = (
            (&self.u[..], &self.v[..]),
            (&self.u_pred[..], &self.v_pred[..]),
        );
        ctl.control(at.step, t, last, pred, &mut self.f_new)
            .map_err(|e| match e {
                ControlFailure::Output(message) => at.output(message),
                ControlFailure::Diverged(message) => at.diverged(message),
            })
    }

    /// a_{n+1} of the linear part into `rhs`: the balance
    /// rhs = f_{n+1−αf} − αm M a_n − C[(1−αf) ṽ + αf v_n] − K[(1−αf) ũ + αf u_n], the
    /// subsystem's contact loads from its try against H's flexibility, one substitution.
    fn linear_part(&mut self, at: At, parts: &mut Parts) -> Result<(), TransientError> {
        let (p, dt, n) = (self.p, self.dt, self.u.len());
        let af = p.alpha_f;
        for i in 0..n {
            self.rhs[i] = (1.0 - af) * self.f_new[i] + af * self.f_old[i];
        }
        for i in 0..n {
            (self.tmp[i], self.vt[i]) = p.predict_balance(dt, (self.u[i], self.v[i], self.a[i]));
        }
        let (a, vt, tmp) = (&self.a, &self.vt, &self.tmp);
        subtract_mck(&mut self.rhs, self.sys, self.fused, (p.alpha_m, a), vt, tmp);
        if let Some(cp) = parts.coupling.as_deref_mut() {
            // tmp = ũ_f: u_f = ũ_f + (1 − αf)βΔt² a_{n+1}
            let t_f = at.time - af * dt;
            self.contact
                .step(
                    cp,
                    &mut self.fac,
                    (&mut self.rhs, &self.tmp),
                    self.ck,
                    (at.step, t_f),
                )
                .map_err(|m| at.coupling(m))?;
        }
        self.fac
            .solve_in_place(MatMut::from_column_major_slice_mut(&mut self.rhs, n, 1));
        Ok(())
    }

    /// Newton's corrections of a_{n+1} (in `rhs`) for the nonlinear elements, counted in
    /// `stats`.
    fn correct(
        &mut self,
        at: At,
        parts: &mut Parts,
        stats: Option<&mut NewtonStats>,
    ) -> Result<(), TransientError> {
        let Some((nl, ws)) = self.newton.as_mut() else {
            return Ok(());
        };
        let data = StepData {
            sys: self.sys,
            nl: *nl,
            p: self.p,
            dt: self.dt,
            step: at.step,
            t: at.time,
            last: (&self.u, &self.v, &self.a),
            loads: (&self.f_new, &self.f_old),
            h_lin: &self.h,
        };
        let coupled = parts.coupling.as_deref_mut().map(|cp| (cp, &self.contact));
        let (iterations, residual) =
            ws.iterate(&data, coupled, &mut self.rhs)
                .map_err(|e| match e {
                    NewtonFailure::Residual(residual, iterations) => TransientError::NewtonFailed {
                        step: at.step,
                        time: at.time,
                        residual,
                        iterations,
                    },
                    NewtonFailure::Coupling(message) => at.coupling(message),
                })?;
        if let Some(st) = stats {
            st.record(iterations, residual);
        }
        Ok(())
    }

    /// The Newmark updates with a_{n+1} (in `rhs`), the finiteness check, the
    /// subsystem's commit and the energy bound (with the work of the loads over the step,
    /// Δu·(f_n + f_{n+1})/2, less the contacts'); f_{n+1} becomes f_old.
    fn update(&mut self, at: At, parts: &mut Parts, last: bool) -> Result<(), TransientError> {
        let (p, dt) = (self.p, self.dt);
        let mut finite = true;
        let mut work = 0.0;
        for i in 0..self.u.len() {
            let an = self.rhs[i];
            let (du, dv) = p.increments(dt, (self.v[i], self.a[i], an));
            self.u[i] += du;
            self.v[i] += dv;
            self.a[i] = an;
            finite &= self.u[i].is_finite() && self.v[i].is_finite() && an.is_finite();
            work += du * 0.5 * (self.f_new[i] + self.f_old[i]);
            // tmp keeps Δu
            self.tmp[i] = du;
        }
        if !finite {
            return Err(TransientError::NotFinite {
                step: at.step,
                time: at.time,
            });
        }
        if let Some(cp) = parts.coupling.as_deref_mut() {
            cp.commit(at.step).map_err(|m| at.coupling(m))?;
        }
        if let Some(b) = self.bound.as_mut() {
            b.add_work(work - self.contact.work(&self.tmp));
            b.check(at.step, (&self.u, &self.v), last)
                .map_err(|m| at.diverged(m))?;
        }
        std::mem::swap(&mut self.f_old, &mut self.f_new);
        Ok(())
    }
}

/// Whether M, C and K share one sparsity pattern (they do when one assembler built
/// them), so that [`subtract_mck`] can stream it once.
fn one_pattern(sys: &System) -> bool {
    let (k, m, c) = (sys.k.symbolic(), sys.m.symbolic(), sys.c.symbolic());
    [m, c]
        .iter()
        .all(|s| s.col_ptr() == k.col_ptr() && s.row_idx() == k.row_idx())
}

/// y −= s·M x + C v + K u: in one pass over the common pattern when `fused` (the step's
/// three products read the indices once, not three times), else three products.
fn subtract_mck(
    y: &mut [f64],
    sys: System,
    fused: bool,
    (s, x): (f64, &[f64]),
    v: &[f64],
    u: &[f64],
) {
    if !fused {
        axpy(y, sys.m, x, -s);
        axpy(y, sys.c, v, -1.0);
        axpy(y, sys.k, u, -1.0);
        return;
    }
    let pat = sys.k.symbolic();
    let (cp, ri) = (pat.col_ptr(), pat.row_idx());
    let (mv, cv, kv) = (sys.m.val(), sys.c.val(), sys.k.val());
    for j in 0..pat.ncols() {
        let (xj, vj, uj) = (s * x[j], v[j], u[j]);
        for p in cp[j]..cp[j + 1] {
            y[ri[p]] -= mv[p] * xj + cv[p] * vj + kv[p] * uj;
        }
    }
}

/// The effective matrix H = (1 − αm) M + (1 − αf) γΔt C + (1 − αf) βΔt² K on the shared
/// pattern, with its stiffness coefficient (1 − αf) βΔt².
fn effective_matrix(sys: System, p: AlphaParams, dt: f64) -> (SpMat, f64) {
    let (cm, cc, ck) = (
        1.0 - p.alpha_m,
        (1.0 - p.alpha_f) * p.gamma * dt,
        (1.0 - p.alpha_f) * p.beta * dt * dt,
    );
    let mut h = sys.k.clone();
    for (((hv, kv), mv), cv) in h
        .val_mut()
        .iter_mut()
        .zip(sys.k.val())
        .zip(sys.m.val())
        .zip(sys.c.val())
    {
        *hv = cm * mv + cc * cv + ck * kv;
    }
    (h, ck)
}
