//! Newton iterations within a step, for models with nonlinear elements (and the
//! subsystem on moving contacts tried again on each tangent).

use super::contacts::Contacts;
use super::{axpy, norm, InternalForces, Nonlinear};
use crate::coupled::PointCoupling;
use crate::{SolveError, SymmetricFactor};
use faer::MatMut;
use fe_core::{AlphaParams, SpMat};

/// What one step's Newton iterations read: the mass and the linear internal forces in
/// force, the settings, the step and its time t (s), the last state (u, v, a), the
/// loads (f_{n+1}, f_n) and the linear effective matrix.
pub(super) struct StepData<'a> {
    pub(super) m: &'a SpMat,
    pub(super) internal: InternalForces<'a>,
    pub(super) nl: Nonlinear<'a>,
    pub(super) p: AlphaParams,
    pub(super) dt: f64,
    pub(super) step: usize,
    pub(super) t: f64,
    pub(super) last: (&'a [f64], &'a [f64], &'a [f64]),
    pub(super) loads: (&'a [f64], &'a [f64]),
    /// The predictor ũ_f at the balance point (u_f = ũ_f + (1 − αf)βΔt² a_{n+1}).
    pub(super) u_tilde: &'a [f64],
    pub(super) h_lin: &'a SpMat,
}

/// Why a step's Newton iterations failed.
pub(super) enum NewtonFailure {
    /// No convergence: the last relative residual and the iterations made.
    Residual(f64, usize),
    /// The coupled subsystem failed in a try.
    Coupling(String),
}

/// Buffers of the Newton iterations (allocated once per run).
pub(super) struct Newton {
    h: SpMat,
    fac: SymmetricFactor,
    uf: Vec<f64>,
    vf: Vec<f64>,
    r: Vec<f64>,
    tmp: Vec<f64>,
    /// With moving contacts: the contacts on the tangent.
    contacts: Option<Contacts>,
}

impl Newton {
    pub(super) fn new(h: &SpMat, contacts: Option<Contacts>) -> Result<Self, SolveError> {
        let n = h.nrows();
        Ok(Self {
            h: h.clone(),
            fac: SymmetricFactor::analyze(h.symbolic())?,
            uf: vec![0.0; n],
            vf: vec![0.0; n],
            r: vec![0.0; n],
            tmp: vec![0.0; n],
            contacts,
        })
    }

    /// Newton on a_{n+1} (in `a1`): R(a) = f_f − M a_m − C v_f − K u_f − Δf_nl(u_f, v_f)
    /// − Nᵀ P with the tangent H = H_lin + (1 − αf)βΔt²(K_t − K_e). Without contacts the
    /// correction is H Δa = R. With a subsystem on moving contacts (`coupled`: it and the
    /// contacts of the linear step) each iteration is the coupled step on the
    /// linearised structure, H a = R + H a − Nᵀ P with P from a new try of the
    /// subsystem against H's flexibility (its influence columns recomputed). Returns the
    /// corrections made and the converged relative residual.
    pub(super) fn iterate(
        &mut self,
        d: &StepData,
        mut coupled: Option<(&mut (dyn PointCoupling + '_), &Contacts)>,
        a1: &mut [f64],
    ) -> Result<(usize, f64), NewtonFailure> {
        let (nl, p, dt) = (d.nl, d.p, d.dt);
        let ck = (1.0 - p.alpha_f) * p.beta * dt * dt;
        let tf = d.t - p.alpha_f * dt;
        if let (Some(own), Some((_, linear))) = (self.contacts.as_mut(), coupled.as_ref()) {
            own.sites.copy_from_slice(&linear.sites);
            own.p.copy_from_slice(&linear.p);
        }
        let mut rel = f64::INFINITY;
        for iter in 0..=nl.max_iter {
            rel = self.residual(d, a1);
            if rel <= nl.tol {
                return Ok((iter, rel));
            }
            if iter == nl.max_iter || !rel.is_finite() {
                break;
            }
            self.h.val_mut().copy_from_slice(d.h_lin.val());
            nl.asm
                .add_nonlinear_tangent_change(nl.model, tf, &self.uf, &self.vf, ck, &mut self.h);
            if self.fac.factor(self.h.as_ref()).is_err() {
                break;
            }
            let n = self.r.len();
            match (coupled.as_mut(), self.contacts.as_mut()) {
                (Some((cp, _)), Some(own)) => {
                    // R + H a + Nᵀ P: the structure's rhs without the contact loads
                    axpy(&mut self.r, &self.h, a1, 1.0);
                    own.add_loads(&mut self.r, 1.0);
                    own.influence.clear();
                    own.step(
                        &mut **cp,
                        &mut self.fac,
                        (&mut self.r, d.u_tilde),
                        ck,
                        (d.step, tf),
                    )
                    .map_err(NewtonFailure::Coupling)?;
                    self.fac
                        .solve_in_place(MatMut::from_column_major_slice_mut(&mut self.r, n, 1));
                    a1.copy_from_slice(&self.r);
                }
                _ => {
                    self.fac
                        .solve_in_place(MatMut::from_column_major_slice_mut(&mut self.r, n, 1));
                    for (x, dx) in a1.iter_mut().zip(&self.r) {
                        *x += dx;
                    }
                }
            }
        }
        Err(NewtonFailure::Residual(rel, nl.max_iter))
    }

    /// The residual R(a1) into `r` (u_f, v_f into their buffers), contact loads of the
    /// last try included; returns ‖R‖ / (‖f_f‖ + ‖M a_m‖ + ‖f_int‖).
    fn residual(&mut self, d: &StepData, a1: &[f64]) -> f64 {
        let (af, am) = (d.p.alpha_f, d.p.alpha_m);
        let (f_new, f_old) = d.loads;
        let a = d.last.2;
        for i in 0..a1.len() {
            let (u, v, _) = d.last_at(i);
            let (du, dv) = d.p.increments(d.dt, (v, a[i], a1[i]));
            self.uf[i] = (1.0 - af) * (u + du) + af * u;
            self.vf[i] = (1.0 - af) * (v + dv) + af * v;
            self.tmp[i] = (1.0 - am) * a1[i] + am * a[i];
            self.r[i] = (1.0 - af) * f_new[i] + af * f_old[i];
        }
        if let Some(own) = &self.contacts {
            own.add_loads(&mut self.r, -1.0);
        }
        let scale = norm(&self.r);
        axpy(&mut self.r, d.m, &self.tmp, -1.0);
        let inertia = norm(&self.tmp);
        d.internal.add_damping(&self.vf, -1.0, &mut self.r);
        // full elastic internal force K u_f + Δf_nl(u_f, v_f)
        self.tmp.fill(0.0);
        d.internal.add_stiffness(&self.uf, 1.0, &mut self.tmp);
        let tf = d.t - af * d.dt;
        d.nl.asm
            .add_nonlinear_force_change(d.nl.model, tf, &self.uf, &self.vf, &mut self.tmp);
        let elastic = norm(&self.tmp);
        for (r, f) in self.r.iter_mut().zip(&self.tmp) {
            *r -= f;
        }
        norm(&self.r) / (scale + inertia + elastic).max(f64::MIN_POSITIVE)
    }
}

impl StepData<'_> {
    /// (u, v, a) of the last step at equation i.
    fn last_at(&self, i: usize) -> (f64, f64, f64) {
        (self.last.0[i], self.last.1[i], self.last.2[i])
    }
}
