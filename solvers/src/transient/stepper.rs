//! One run's time loop, step by step: the structure's state and workspace (allocated
//! once) and the phases of a step — loads and control, the balance of the linear part
//! with the coupled subsystem, Newton's corrections, the Newmark updates and the checks.

use super::contacts::Contacts;
use super::newton::{Newton, NewtonFailure, StepData};
use super::{
    axpy, ControlFailure, InternalForces, LoadHistory, MatrixChange, NewtonStats, Nonlinear,
    StepObserver, System, TransientError,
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

/// The products' K(t) = K + Δk L and C(t) = C + Δc L for a controller's matrix change
/// (allocated at its first change; K and C those of [`InternalForces`]: less the
/// members' stiffness when it is formed element by element), the change in force, L's
/// values, and the change's forces −(Δk L u + Δc L v) at the start and the end of the
/// step (their work over the step feeds the energy bound).
struct Revalued {
    k: SpMat,
    c: SpMat,
    change: (f64, f64),
    unit: Vec<f64>,
    q_start: Vec<f64>,
    q_end: Vec<f64>,
}

/// The internal forces with the matrices in force: K(t), C(t) after a controller's
/// matrix change, else the system's.
fn current<'a>(sys: System<'a>, revalued: &'a Option<Revalued>) -> InternalForces<'a> {
    let own = InternalForces::of(&sys);
    match revalued {
        Some(r) => InternalForces {
            k: &r.k,
            c: &r.c,
            ..own
        },
        None => own,
    }
}

/// q = −(Δk L u + Δc L v) with L's values `unit` on the pattern of `pat`.
fn change_force(
    pat: &SpMat,
    unit: &[f64],
    (dk, dc): (f64, f64),
    (u, v): (&[f64], &[f64]),
    q: &mut [f64],
) {
    q.fill(0.0);
    let pat = pat.symbolic();
    let (cp, ri) = (pat.col_ptr(), pat.row_idx());
    for j in 0..pat.ncols() {
        let x = dk * u[j] + dc * v[j];
        for p in cp[j]..cp[j + 1] {
            q[ri[p]] -= unit[p] * x;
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
    revalued: Option<Revalued>,
    refine: Refinement,
}

/// The refinement of each step's solve (none on most meshes): `times` corrections
/// H δ = r − H a with H a formed from M and the internal forces, the balance r kept in
/// `saved` ([`super::SolveRoundoff`]).
struct Refinement {
    times: usize,
    saved: Vec<f64>,
    res: Vec<f64>,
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
        let times = super::SolveRoundoff::of(&sys, p, dt).refinements;
        let buffer = if times > 0 { n } else { 0 };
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
            fused: one_pattern(sys.m, &InternalForces::of(&sys)),
            h,
            ck,
            fac,
            newton,
            bound: None,
            contact: Contacts::new(n, nc, coupled),
            revalued: None,
            refine: Refinement {
                times,
                saved: vec![0.0; buffer],
                res: vec![0.0; buffer],
            },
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

    /// A controller's matrix change `ch` put in force: K(t), C(t) and H re-valued on the
    /// fixed pattern and H refactored (the symbolic analysis kept; the contacts'
    /// influence columns dropped) when (Δk, Δc) changed; the change's forces at the
    /// start of the step.
    #[inline(never)]
    fn revalue(&mut self, at: At, ch: MatrixChange) -> Result<(), TransientError> {
        if !self.fused || ch.unit.len() != self.sys.k.val().len() {
            return Err(
                at.diverged("a matrix change needs M, C, K and the change on one pattern".into())
            );
        }
        let n = self.u.len();
        let (sys, own) = (self.sys, InternalForces::of(&self.sys));
        let rv = self.revalued.get_or_insert_with(|| Revalued {
            k: own.k.clone(),
            c: own.c.clone(),
            change: (0.0, 0.0),
            unit: ch.unit.to_vec(),
            q_start: vec![0.0; n],
            q_end: vec![0.0; n],
        });
        if (ch.dk, ch.dc) != rv.change {
            let nominal = own.k.val().iter().zip(own.c.val());
            let now = rv.k.val_mut().iter_mut().zip(rv.c.val_mut().iter_mut());
            for (((k, c), (k0, c0)), l) in now.zip(nominal).zip(ch.unit) {
                (*k, *c) = (k0 + ch.dk * l, c0 + ch.dc * l);
            }
            rv.change = (ch.dk, ch.dc);
            let change = Some((ch.unit, rv.change));
            effective_values(
                &mut self.h,
                (sys.m, sys.c, sys.k),
                change,
                (self.p, self.dt),
            );
            self.fac.factor(self.h.as_ref()).map_err(|e| {
                at.diverged(format!("the effective matrix re-valued for the controller's change cannot be factored: {e}"))
            })?;
            self.contact.influence.clear();
        }
        change_force(
            sys.k,
            &rv.unit,
            rv.change,
            (&self.u, &self.v),
            &mut rv.q_start,
        );
        Ok(())
    }

    /// f_{n+1} from the loads and the controller (its predictors computed when it reads
    /// them); a controller's matrix change put in force.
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
            let state = self.u.iter().zip(&self.v).zip(&self.a);
            let pred = self.u_pred.iter_mut().zip(self.v_pred.iter_mut());
            for ((up, vp), ((u, v), a)) in pred.zip(state) {
                (*up, *vp) = p.predict(dt, (*u, *v, *a));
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
            })?;
        match ctl.matrix_change() {
            Some(ch) => self.revalue(at, ch),
            None => Ok(()),
        }
    }

    /// a_{n+1} of the linear part into `rhs`: the balance
    /// rhs = f_{n+1−αf} − αm M a_n − C[(1−αf) ṽ + αf v_n] − K[(1−αf) ũ + αf u_n], the
    /// subsystem's contact loads from its try against H's flexibility, one substitution.
    fn linear_part(&mut self, at: At, parts: &mut Parts) -> Result<(), TransientError> {
        let (p, dt, n) = (self.p, self.dt, self.u.len());
        let af = p.alpha_f;
        balance_loads(af, &mut self.rhs, (&self.f_new, &self.f_old));
        predict_balance(
            (p, dt),
            (&self.u, &self.v, &self.a),
            (&mut self.tmp, &mut self.vt),
        );
        let (a, vt, tmp) = (&self.a, &self.vt, &self.tmp);
        let internal = current(self.sys, &self.revalued);
        let inertia = (self.sys.m, p.alpha_m, &a[..]);
        subtract_mck(&mut self.rhs, inertia, (internal, self.fused), vt, tmp);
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
        if self.refine.times > 0 {
            self.refine.saved.copy_from_slice(&self.rhs);
        }
        self.fac
            .solve_in_place(MatMut::from_column_major_slice_mut(&mut self.rhs, n, 1));
        self.refine_solve();
        Ok(())
    }

    /// The refinement of a_{n+1} (in `rhs`) against the balance it solved (`saved`):
    /// a ← a + H⁻¹(r − H a), H a = (1 − αm) M a + (1 − αf)γΔt C a + (1 − αf)βΔt² K a
    /// with C a and K a formed as the balance forms them (the members element by
    /// element): the solve's backward error, of relative size ε ρ_H, is cut by that
    /// factor per correction.
    fn refine_solve(&mut self) {
        let (p, dt, n) = (self.p, self.dt, self.u.len());
        let (cm, cc) = (1.0 - p.alpha_m, (1.0 - p.alpha_f) * p.gamma * dt);
        let internal = current(self.sys, &self.revalued);
        for _ in 0..self.refine.times {
            let res = &mut self.refine.res;
            res.copy_from_slice(&self.refine.saved);
            axpy(res, self.sys.m, &self.rhs, -cm);
            internal.add_damping(&self.rhs, -cc, res);
            internal.add_stiffness(&self.rhs, -self.ck, res);
            self.fac
                .solve_in_place(MatMut::from_column_major_slice_mut(res, n, 1));
            for (a, d) in self.rhs.iter_mut().zip(res.iter()) {
                *a += d;
            }
        }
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
            m: self.sys.m,
            internal: current(self.sys, &self.revalued),
            nl: *nl,
            p: self.p,
            dt: self.dt,
            step: at.step,
            t: at.time,
            last: (&self.u, &self.v, &self.a),
            loads: (&self.f_new, &self.f_old),
            // linear_part left ũ_f in tmp
            u_tilde: &self.tmp,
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
        let (finite, work) = newmark_update(
            (self.p, self.dt),
            (&mut self.u, &mut self.v, &mut self.a),
            &self.rhs,
            (&self.f_new, &self.f_old),
            &mut self.tmp,
        );
        if !finite {
            return Err(TransientError::NotFinite {
                step: at.step,
                time: at.time,
            });
        }
        if let Some(cp) = parts.coupling.as_deref_mut() {
            cp.commit(at.step).map_err(|m| at.coupling(m))?;
        }
        let changed = self.revalued.as_mut().map_or(0.0, |r| {
            change_force(
                self.sys.k,
                &r.unit,
                r.change,
                (&self.u, &self.v),
                &mut r.q_end,
            );
            let q = r.q_start.iter().zip(&r.q_end);
            self.tmp
                .iter()
                .zip(q)
                .map(|(du, (a, b))| du * 0.5 * (a + b))
                .sum()
        });
        if let Some(b) = self.bound.as_mut() {
            b.add_work(work + changed - self.contact.work(&self.tmp));
            b.check(at.step, (&self.u, &self.v), last)
                .map_err(|m| at.diverged(m))?;
        }
        std::mem::swap(&mut self.f_old, &mut self.f_new);
        Ok(())
    }
}

/// rhs = (1 − αf) f_{n+1} + αf f_n (slices: the loop reads each once, unchecked).
fn balance_loads(af: f64, rhs: &mut [f64], (f_new, f_old): (&[f64], &[f64])) {
    for ((r, fnew), fold) in rhs.iter_mut().zip(f_new).zip(f_old) {
        *r = (1.0 - af) * fnew + af * fold;
    }
}

/// The predictors at the balance point, (ũ_f, ṽ_f), into (ut, vt).
fn predict_balance(
    (p, dt): (AlphaParams, f64),
    (u, v, a): (&[f64], &[f64], &[f64]),
    (ut, vt): (&mut [f64], &mut [f64]),
) {
    for ((((ut, vt), u), v), a) in ut.iter_mut().zip(vt.iter_mut()).zip(u).zip(v).zip(a) {
        (*ut, *vt) = p.predict_balance(dt, (*u, *v, *a));
    }
}

/// The Newmark updates of (u, v, a) with a_{n+1} = `a1`, Δu into `du`; returns whether
/// the new state is finite and the loads' work over the step, Δu·(f_n + f_{n+1})/2.
fn newmark_update(
    (p, dt): (AlphaParams, f64),
    (u, v, a): (&mut [f64], &mut [f64], &mut [f64]),
    a1: &[f64],
    (f_new, f_old): (&[f64], &[f64]),
    du: &mut [f64],
) -> (bool, f64) {
    let (mut finite, mut work) = (true, 0.0);
    let state = u.iter_mut().zip(v.iter_mut()).zip(a.iter_mut());
    let rest = a1.iter().zip(f_new.iter().zip(f_old)).zip(du.iter_mut());
    for (((u, v), a), ((&an, (fnew, fold)), d)) in state.zip(rest) {
        let (du, dv) = p.increments(dt, (*v, *a, an));
        *u += du;
        *v += dv;
        *a = an;
        finite &= u.is_finite() && v.is_finite() && an.is_finite();
        work += du * 0.5 * (fnew + fold);
        *d = du;
    }
    (finite, work)
}

/// Whether M and the products' C and K share one sparsity pattern (they do when one
/// assembler built them), so that [`subtract_mck`] can stream it once.
fn one_pattern(m: &SpMat, f: &InternalForces) -> bool {
    let (k, m, c) = (f.k.symbolic(), m.symbolic(), f.c.symbolic());
    [m, c]
        .iter()
        .all(|s| s.col_ptr() == k.col_ptr() && s.row_idx() == k.row_idx())
}

/// y −= s·M x + C v + K u: the products in one pass over the common pattern when
/// `fused` (the step's three products read the indices once, not three times), else
/// three products; then the members' deformation forces ([`InternalForces`]).
fn subtract_mck(
    y: &mut [f64],
    (m, s, x): (&SpMat, f64, &[f64]),
    (f, fused): (InternalForces, bool),
    v: &[f64],
    u: &[f64],
) {
    if fused {
        let pat = f.k.symbolic();
        let (cp, ri) = (pat.col_ptr(), pat.row_idx());
        let (mv, cv, kv) = (m.val(), f.c.val(), f.k.val());
        for j in 0..pat.ncols() {
            let (xj, vj, uj) = (s * x[j], v[j], u[j]);
            for p in cp[j]..cp[j + 1] {
                y[ri[p]] -= mv[p] * xj + cv[p] * vj + kv[p] * uj;
            }
        }
    } else {
        axpy(y, m, x, -s);
        axpy(y, f.c, v, -1.0);
        axpy(y, f.k, u, -1.0);
    }
    f.subtract_members((v, u), y);
}

/// The effective matrix H = (1 − αm) M + (1 − αf) γΔt C + (1 − αf) βΔt² K on the shared
/// pattern, with its stiffness coefficient (1 − αf) βΔt².
fn effective_matrix(sys: System, p: AlphaParams, dt: f64) -> (SpMat, f64) {
    let mut h = sys.k.clone();
    let ck = effective_values(&mut h, (sys.m, sys.c, sys.k), None, (p, dt));
    (h, ck)
}

/// H's values from M, C, K (on H's pattern), with a controller's change (L's values,
/// (Δk, Δc)) in C + Δc L and K + Δk L; returns the stiffness coefficient.
fn effective_values(
    h: &mut SpMat,
    (m, c, k): (&SpMat, &SpMat, &SpMat),
    change: Option<(&[f64], (f64, f64))>,
    (p, dt): (AlphaParams, f64),
) -> f64 {
    let (cm, cc, ck) = (
        1.0 - p.alpha_m,
        (1.0 - p.alpha_f) * p.gamma * dt,
        (1.0 - p.alpha_f) * p.beta * dt * dt,
    );
    let values = h
        .val_mut()
        .iter_mut()
        .zip(k.val())
        .zip(m.val())
        .zip(c.val());
    match change {
        None => values.for_each(|(((hv, kv), mv), cv)| *hv = cm * mv + cc * cv + ck * kv),
        Some((unit, (dk, dc))) => {
            for ((((hv, k0), mv), c0), l) in values.zip(unit) {
                *hv = cm * mv + cc * (c0 + dc * l) + ck * (k0 + dk * l);
            }
        }
    }
    ck
}
