//! Direct time integration of M ü + C u̇ + K u = f(t) by the generalized-α family.
//!
//! Generalized-α (Chung and Hulbert 1993) balances the equation at intermediate times:
//! M a_{n+1−αm} + C v_{n+1−αf} + K u_{n+1−αf} = f_{n+1−αf}, with x_{n+1−α} =
//! (1 − α) x_{n+1} + α x_n and the Newmark updates u_{n+1} = u_n + Δt v_n +
//! Δt²[(½ − β) a_n + β a_{n+1}], v_{n+1} = v_n + Δt[(1 − γ) a_n + γ a_{n+1}]. Newmark-β is
//! αm = αf = 0 (average acceleration β = ¼, γ = ½; linear acceleration β = ⅙); HHT-α
//! (Hilber, Hughes and Taylor 1977) is αm = 0, αf = −α with α ∈ [−⅓, 0].
//!
//! The effective matrix H = (1 − αm) M + (1 − αf) γΔt C + (1 − αf) βΔt² K is constant
//! for a linear system and a fixed Δt: it is factored once. A step is then one
//! forward/back substitution and three sparse matrix–vector products into preallocated
//! buffers: nothing is allocated per step.

use crate::coupled::{static_state, Influence, PointCoupling, Site};
use crate::energy::EnergyBound;
use crate::{SolveError, SymmetricFactor};
use faer::sparse::linalg::matmul::sparse_dense_matmul;
use faer::{Accum, MatMut, MatRef, Par};
use fe_core::{SpMat, StateReader, StateWriter};

pub use fe_core::AlphaParams;

/// The load vector over the equations at a time.
pub trait LoadHistory {
    /// Writes f(t) (N, N·m) into `f` (every entry).
    fn load_into(&mut self, t: f64, f: &mut [f64]);
}

/// Receives the state after each step (for output).
pub trait StepObserver {
    /// Called at t = 0 (step 0) and after every step; an error stops the run.
    fn observe(
        &mut self,
        step: usize,
        t: f64,
        u: &[f64],
        v: &[f64],
        a: &[f64],
    ) -> Result<(), String>;

    /// Appends the observer's state to a checkpoint (flushing its files); by default an
    /// observer cannot be checkpointed.
    fn save_state(&mut self, _: &mut StateWriter) -> Result<(), String> {
        Err(NO_CHECKPOINT.into())
    }

    /// Restores the state of [`StepObserver::save_state`] (its files cut back to it).
    fn restore_state(&mut self, _: &mut StateReader<'_>) -> Result<(), String> {
        Err(NO_CHECKPOINT.into())
    }
}

/// The error of a part of a run that cannot be checkpointed.
pub const NO_CHECKPOINT: &str = "a part of this analysis cannot be checkpointed";

/// Why a transient run stopped.
#[derive(Debug, thiserror::Error)]
pub enum TransientError {
    /// Setting up (factorisation, parameters) failed.
    #[error(transparent)]
    Setup(#[from] SolveError),
    /// The solution stopped being finite.
    #[error("the solution is not finite at step {step} (t = {time} s): the run diverged (time step beyond the stability limit, or an unstable model)")]
    NotFinite {
        /// Step number.
        step: usize,
        /// Time (s).
        time: f64,
    },
    /// Newton iterations did not converge within a step.
    #[error("Newton iterations did not converge at step {step} (t = {time} s): relative residual {residual:.2e} after {iterations} iterations")]
    NewtonFailed {
        /// Step number.
        step: usize,
        /// Time (s).
        time: f64,
        /// Last relative residual.
        residual: f64,
        /// Iterations made.
        iterations: usize,
    },
    /// The coupled subsystem (vehicles) failed.
    #[error("the vehicles failed at step {step} (t = {time} s): {message}")]
    Coupling {
        /// Step number.
        step: usize,
        /// Time (s).
        time: f64,
        /// The cause.
        message: String,
    },
    /// The observer (output) failed.
    #[error("output failed at step {step} (t = {time} s): {message}")]
    Output {
        /// Step number.
        step: usize,
        /// Time (s).
        time: f64,
        /// The cause.
        message: String,
    },
    /// The response grew beyond a physical bound (the structure's energy against the work
    /// that fed it, [`crate::energy::EnergyBound`], or a controller's energy balance).
    #[error("the run diverged at step {step} (t = {time} s): {message}")]
    Diverged {
        /// Step number.
        step: usize,
        /// Time (s).
        time: f64,
        /// The cause.
        message: String,
    },
}

/// The system: assembled M, C, K (for nonlinear elements K holds their initial
/// stiffness) and, when the model has nonlinear elements, how to evaluate them.
#[derive(Copy, Clone, Debug)]
pub struct System<'a> {
    /// Stiffness K.
    pub k: &'a SpMat,
    /// Mass M (positive definite).
    pub m: &'a SpMat,
    /// Damping C (same pattern).
    pub c: &'a SpMat,
    /// Nonlinear elements, solved by Newton iterations within each step.
    pub nonlinear: Option<Nonlinear<'a>>,
}

/// The nonlinear elements of a model and the Newton settings.
#[derive(Copy, Clone, Debug)]
pub struct Nonlinear<'a> {
    /// The model (its nonlinear elements are evaluated).
    pub model: &'a fe_core::Model,
    /// Its assembler (pattern slots and equation numbers).
    pub asm: &'a fe_core::Assembler,
    /// Convergence: ‖R‖ ≤ tol·(‖f‖ + ‖M a‖ + ‖K u‖) at the balance point.
    pub tol: f64,
    /// Largest number of Newton iterations per step.
    pub max_iter: usize,
}

/// y ← y + s·A x (sparse), allocation-free.
pub(crate) fn axpy(y: &mut [f64], a: &SpMat, x: &[f64], s: f64) {
    let n = y.len();
    sparse_dense_matmul(
        MatMut::from_column_major_slice_mut(y, n, 1),
        Accum::Add,
        a.as_ref(),
        MatRef::from_column_major_slice(x, x.len(), 1),
        s,
        Par::Seq,
    );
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

/// A uniform time grid: `steps` steps of `dt` (s) from t = 0.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct TimeGrid {
    /// Time step Δt (s).
    pub dt: f64,
    /// Number of steps.
    pub steps: usize,
}

/// Integrates from (u0, v0) at t = 0 over `grid`; a0 from the equation of motion.
/// Returns the number of steps taken.
pub fn integrate(
    sys: System,
    p: AlphaParams,
    grid: TimeGrid,
    u0: &[f64],
    v0: &[f64],
    loads: &mut dyn LoadHistory,
    obs: &mut dyn StepObserver,
) -> Result<usize, TransientError> {
    integrate_coupled(sys, p, grid, (u0, v0), loads, obs, Hooks::default())
}

/// A controller in the time loop: at each step it reads the state and adds its forces
/// to the load vector (an actuator, or the change of a controllable element's force
/// from its nominal value).
/// Why a controller stops a run.
#[derive(Clone, Debug, PartialEq)]
pub enum ControlFailure {
    /// Its output could not be written (or the user stopped the run).
    Output(String),
    /// The controlled response grows without a physical bound: the cause, with the energy
    /// the control fed in.
    Diverged(String),
}

impl From<String> for ControlFailure {
    fn from(message: String) -> Self {
        ControlFailure::Output(message)
    }
}

pub trait Controller {
    /// Adds the control force for step `step` (time t, s) into `f`, from the state of the
    /// last step (u, v) and the Newmark predictors at t, ũ = u + Δt v + (½ − β)Δt² a and
    /// ṽ = v + (1 − γ)Δt a (an element change δK acting at t is −δK ũ, second-order
    /// accurate).
    fn control(
        &mut self,
        step: usize,
        t: f64,
        last: (&[f64], &[f64]),
        predicted: (&[f64], &[f64]),
        f: &mut [f64],
    ) -> Result<(), ControlFailure>;

    /// Whether `control` reads the predictors (else they are not computed).
    fn needs_predictors(&self) -> bool {
        true
    }

    /// Appends the controller's state to a checkpoint; by default it cannot be.
    fn save_state(&mut self, _: &mut StateWriter) -> Result<(), String> {
        Err(NO_CHECKPOINT.into())
    }

    /// Restores the state of [`Controller::save_state`].
    fn restore_state(&mut self, _: &mut StateReader<'_>) -> Result<(), String> {
        Err(NO_CHECKPOINT.into())
    }
}

/// Receives a checkpoint: the step and the state record; an error stops the run.
pub type CheckpointSink<'a> = dyn FnMut(usize, &[u8]) -> Result<(), String> + 'a;

/// Checkpoints of a run: every `every` steps the loop's state (step, u, v, a, f) and the
/// states of the coupling, the controller and the observers, in that order, go to `sink`.
pub struct Checkpoints<'a> {
    /// Steps between checkpoints (> 0).
    pub every: usize,
    /// Receives (step, record).
    pub sink: &'a mut CheckpointSink<'a>,
}

/// Optional parts of a run besides the structure: a subsystem on moving contacts and a
/// controller.
#[derive(Default)]
pub struct Hooks<'a> {
    /// Vehicles on the structure.
    pub coupling: Option<&'a mut dyn PointCoupling>,
    /// A controller.
    pub controller: Option<&'a mut dyn Controller>,
    /// Checkpoints to write.
    pub checkpoints: Option<Checkpoints<'a>>,
    /// A checkpoint record to resume from (written by [`Checkpoints`] of the same model):
    /// the run continues after its step, bit for bit as if never stopped.
    pub resume: Option<&'a [u8]>,
    /// Receives the Newton iterations of every step (models with nonlinear elements).
    pub newton: Option<&'a mut NewtonStats>,
}

/// The Newton iterations of a run with nonlinear elements: the steps solved, the largest
/// and the total number of corrections, and the largest converged relative residual.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct NewtonStats {
    /// Steps solved by Newton iterations.
    pub steps: usize,
    /// Most corrections in one step (0: the linear predictor already balanced it).
    pub iterations_max: usize,
    /// Corrections over the run.
    pub iterations_total: usize,
    /// Largest relative residual at convergence.
    pub residual_max: f64,
}

impl NewtonStats {
    fn record(&mut self, iterations: usize, residual: f64) {
        self.steps += 1;
        self.iterations_max = self.iterations_max.max(iterations);
        self.iterations_total += iterations;
        self.residual_max = self.residual_max.max(residual);
    }

    fn state(&self) -> [f64; 4] {
        [
            self.steps as f64,
            self.iterations_max as f64,
            self.iterations_total as f64,
            self.residual_max,
        ]
    }

    fn restore(&mut self, s: [f64; 4]) {
        (self.steps, self.iterations_max, self.iterations_total) =
            (s[0] as usize, s[1] as usize, s[2] as usize);
        self.residual_max = s[3];
    }
}

/// The state at t = 0: f(0) into `f0`; with a coupling, u replaced by the static
/// equilibrium of the structure and the subsystem under f(0) (the subsystem prepared for
/// Δt); a0 = M⁻¹ (f0 − C v0 − f_int(u0)) into `a`.
fn initial_state(
    sys: System,
    p: AlphaParams,
    dt: f64,
    (u, v, a): (&mut Vec<f64>, &[f64], &mut [f64]),
    f0: &mut [f64],
    loads: &mut dyn LoadHistory,
    coupling: Option<&mut (dyn PointCoupling + '_)>,
) -> Result<(), TransientError> {
    let n = u.len();
    loads.load_into(0.0, f0);
    let rhs = a;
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
        cp.prepare(p, dt).map_err(SolveError::BadRequest)?;
    }
    let loads_norm = norm(rhs);
    axpy(rhs, sys.c, v, -1.0);
    axpy(rhs, sys.k, u, -1.0);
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
    let mut mfac = SymmetricFactor::analyze(sys.m.symbolic())?;
    mfac.factor(sys.m.as_ref())?;
    mfac.solve_in_place(MatMut::from_column_major_slice_mut(rhs, n, 1));
    Ok(())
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

/// [`integrate`] with a subsystem riding on the structure through moving
/// contacts ([`crate::coupled`]). With a coupling, u0 is replaced by the static
/// equilibrium of the structure and the subsystem under f(0) (no start-up jolt), and
/// each step is solved monolithically at the balance point without refactoring H; with
/// nonlinear elements too, each Newton correction is such a coupled step on the tangent,
/// and the subsystem is committed when the step has converged.
/// It starts from (u0, v0) at t = 0.
pub fn integrate_coupled(
    sys: System,
    p: AlphaParams,
    grid: TimeGrid,
    (u0, v0): (&[f64], &[f64]),
    loads: &mut dyn LoadHistory,
    obs: &mut dyn StepObserver,
    hooks: Hooks<'_>,
) -> Result<usize, TransientError> {
    let Hooks {
        mut coupling,
        mut controller,
        mut checkpoints,
        resume,
        newton: mut newton_stats,
    } = hooks;
    let (n, dt, steps) = (u0.len(), grid.dt, grid.steps);
    if !(dt.is_finite() && dt > 0.0) {
        return Err(
            SolveError::BadRequest(format!("time step must be positive, found {dt}")).into(),
        );
    }
    let (mut u, mut v) = (u0.to_vec(), v0.to_vec());
    let mut f_old = vec![0.0; n];
    let mut f_new = vec![0.0; n];
    let mut rhs = vec![0.0; n];
    let mut tmp = vec![0.0; n];
    let mut vt = vec![0.0; n];
    let mut a = vec![0.0; n];
    let fused = one_pattern(&sys);
    let (mut energy_state, mut newton_state) = ([0.0; 2], [0.0; 4]);
    let first = match resume {
        Some(record) => {
            let parts = Parts {
                coupling: coupling.as_deref_mut(),
                controller: controller.as_deref_mut(),
                obs: &mut *obs,
            };
            resume_from(
                record,
                (
                    [&mut u, &mut v, &mut a, &mut f_old],
                    &mut energy_state,
                    &mut newton_state,
                ),
                parts,
                p,
                dt,
            )? + 1
        }
        None => {
            initial_state(
                sys,
                p,
                dt,
                (&mut u, &v, &mut a),
                &mut f_old,
                loads,
                coupling.as_deref_mut(),
            )?;
            1
        }
    };
    let (h, ck) = effective_matrix(sys, p, dt);
    let mut fac = SymmetricFactor::analyze(h.symbolic())?;
    fac.factor(h.as_ref())?;
    // Newton workspace (only with nonlinear elements): its own factor of the tangent
    let nc = coupling.as_deref().map_or(0, |c| c.contacts());
    let mut newton = match sys.nonlinear {
        Some(nl) if nl.asm.has_nonlinear() => {
            let contacts = coupling.is_some().then(|| Contacts::new(n, nc, true));
            Some((nl, Newton::new(&h, contacts)?))
        }
        _ => None,
    };
    // K holds only the initial stiffness of nonlinear elements: no bound for them
    let mut bound = newton
        .is_none()
        .then(|| EnergyBound::new(sys.k, sys.m, &u, &v));
    if resume.is_some() {
        if let Some(b) = bound.as_mut() {
            b.restore(energy_state);
        }
        if let Some(st) = newton_stats.as_deref_mut() {
            st.restore(newton_state);
        }
    }
    let mut contact = Contacts::new(n, nc, coupling.is_some());
    if first == 1 {
        obs.observe(0, 0.0, &u, &v, &a)
            .map_err(|message| TransientError::Output {
                step: 0,
                time: 0.0,
                message,
            })?;
    }
    let mut record = StateWriter::default();
    let af = p.alpha_f;
    let (mut u_pred, mut v_pred) = if controller.is_some() {
        (vec![0.0; n], vec![0.0; n])
    } else {
        (Vec::new(), Vec::new())
    };
    for step in first..=steps {
        let t = step as f64 * dt;
        loads.load_into(t, &mut f_new);
        if let Some(ctl) = controller.as_deref_mut() {
            if ctl.needs_predictors() {
                for i in 0..n {
                    (u_pred[i], v_pred[i]) = p.predict(dt, (u[i], v[i], a[i]));
                }
            }
            ctl.control(step, t, (&u, &v), (&u_pred, &v_pred), &mut f_new)
                .map_err(|e| match e {
                    ControlFailure::Output(message) => TransientError::Output {
                        step,
                        time: t,
                        message,
                    },
                    ControlFailure::Diverged(message) => TransientError::Diverged {
                        step,
                        time: t,
                        message,
                    },
                })?;
        }
        // rhs = f_{n+1−αf} − αm M a_n − C[(1−αf) ṽ + αf v_n] − K[(1−αf) ũ + αf u_n]
        for i in 0..n {
            rhs[i] = (1.0 - af) * f_new[i] + af * f_old[i];
        }
        for i in 0..n {
            (tmp[i], vt[i]) = p.predict_balance(dt, (u[i], v[i], a[i]));
        }
        subtract_mck(&mut rhs, sys, fused, (p.alpha_m, &a), &vt, &tmp);
        if let Some(cp) = coupling.as_deref_mut() {
            // tmp = ũ_f: u_f = ũ_f + (1 − αf)βΔt² a_{n+1}
            contact
                .step(cp, &mut fac, (&mut rhs, &tmp), ck, (step, t - af * dt))
                .map_err(|message| TransientError::Coupling {
                    step,
                    time: t,
                    message,
                })?;
        }
        fac.solve_in_place(MatMut::from_column_major_slice_mut(&mut rhs, n, 1));
        // rhs now holds a_{n+1} of the linear part; Newton corrects it
        if let Some((nl, ws)) = newton.as_mut() {
            let data = StepData {
                sys,
                nl: *nl,
                p,
                dt,
                step,
                t,
                last: (&u, &v, &a),
                loads: (&f_new, &f_old),
                h_lin: &h,
            };
            let coupled = coupling.as_deref_mut().map(|cp| (cp, &contact));
            let (iterations, residual) =
                ws.iterate(&data, coupled, &mut rhs).map_err(|e| match e {
                    NewtonFailure::Residual(residual, iterations) => TransientError::NewtonFailed {
                        step,
                        time: t,
                        residual,
                        iterations,
                    },
                    NewtonFailure::Coupling(message) => TransientError::Coupling {
                        step,
                        time: t,
                        message,
                    },
                })?;
            if let Some(st) = newton_stats.as_deref_mut() {
                st.record(iterations, residual);
            }
        }
        let mut finite = true;
        // the work of the loads over the step, Δu·(f_n + f_{n+1})/2; tmp keeps Δu
        let mut work = 0.0;
        for i in 0..n {
            let an = rhs[i];
            let (du, dv) = p.increments(dt, (v[i], a[i], an));
            u[i] += du;
            v[i] += dv;
            a[i] = an;
            finite &= u[i].is_finite() && v[i].is_finite() && an.is_finite();
            work += du * 0.5 * (f_new[i] + f_old[i]);
            tmp[i] = du;
        }
        if !finite {
            return Err(TransientError::NotFinite { step, time: t });
        }
        if let Some(cp) = coupling.as_deref_mut() {
            cp.commit(step)
                .map_err(|message| TransientError::Coupling {
                    step,
                    time: t,
                    message,
                })?;
        }
        if let Some(b) = bound.as_mut() {
            b.add_work(work - contact.work(&tmp));
            b.check(step, (&u, &v), step == steps)
                .map_err(|message| TransientError::Diverged {
                    step,
                    time: t,
                    message,
                })?;
        }
        std::mem::swap(&mut f_old, &mut f_new);
        obs.observe(step, t, &u, &v, &a)
            .map_err(|message| TransientError::Output {
                step,
                time: t,
                message,
            })?;
        if let Some(ck) = checkpoints
            .as_mut()
            .filter(|c| step % c.every == 0 && step < steps)
        {
            let parts = Parts {
                coupling: coupling.as_deref_mut(),
                controller: controller.as_deref_mut(),
                obs: &mut *obs,
            };
            let energy = bound.as_ref().map_or([0.0; 2], |b| b.state());
            let newton = newton_stats.as_deref().map_or([0.0; 4], |st| st.state());
            write_checkpoint(
                ck,
                &mut record,
                (step, t),
                ([&u, &v, &a, &f_old], &energy, &newton),
                parts,
            )?;
        }
    }
    Ok(steps)
}

/// The contact workspace of a coupled run (allocated once): the influence columns, the
/// sites, the free rail displacements w₀, the flexibility S, the contact forces P and
/// the free solution H⁻¹ r of a step.
struct Contacts {
    influence: Influence,
    sites: Vec<Site>,
    w0: Vec<f64>,
    s: faer::Mat<f64>,
    p: Vec<f64>,
    free: Vec<f64>,
}

impl Contacts {
    /// The workspace of `nc` contacts on n equations (empty without a coupling).
    fn new(n: usize, nc: usize, coupled: bool) -> Self {
        Self {
            influence: Influence::new(n, 1 << 30),
            sites: vec![Site::default(); nc],
            w0: vec![0.0; nc],
            s: faer::Mat::<f64>::zeros(nc, nc),
            p: vec![0.0; nc],
            free: vec![0.0; if coupled { n } else { 0 }],
        }
    }

    /// The coupled part of a step: the sites at the balance point t_f, the free rail
    /// displacements and the flexibility from the step's rhs and ũ_f (`u_tilde`), the
    /// subsystem's step giving P, and the contact loads −Nᵀ P into rhs.
    fn step(
        &mut self,
        cp: &mut dyn PointCoupling,
        fac: &mut SymmetricFactor,
        (rhs, u_tilde): (&mut [f64], &[f64]),
        ck: f64,
        (step, t_f): (usize, f64),
    ) -> Result<(), String> {
        let n = rhs.len();
        for (j, site) in self.sites.iter_mut().enumerate() {
            *site = cp.site(j, t_f);
        }
        self.influence.ensure(fac, &self.sites);
        self.free.copy_from_slice(rhs);
        fac.solve_in_place(MatMut::from_column_major_slice_mut(&mut self.free, n, 1));
        self.influence.flexibility(
            &self.sites,
            u_tilde,
            &self.free,
            ck,
            &mut self.w0,
            self.s.as_mut(),
        );
        cp.try_step(step, t_f, &self.w0, self.s.as_ref(), &mut self.p)?;
        self.apply(rhs);
        Ok(())
    }

    /// The contact loads on the structure, −Nᵀ P, added into `f`.
    fn apply(&self, f: &mut [f64]) {
        for (site, pj) in self.sites.iter().zip(self.p.iter()) {
            for (e, w) in site.entries() {
                f[e] -= w * pj;
            }
        }
    }

    /// The work of the contact forces on the structure over a step of displacement
    /// increments `du`: −Σ_j P_j N_j·Δu (J), 0 without contacts.
    fn work(&self, du: &[f64]) -> f64 {
        self.sites
            .iter()
            .zip(&self.p)
            .map(|(site, pj)| pj * site.entries().map(|(e, w)| w * du[e]).sum::<f64>())
            .sum::<f64>()
    }
}

/// The parts of a run that carry state besides the structure's u, v, a, f.
struct Parts<'p, 'h> {
    coupling: Option<&'p mut (dyn PointCoupling + 'h)>,
    controller: Option<&'p mut (dyn Controller + 'h)>,
    obs: &'p mut dyn StepObserver,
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

/// Restores a checkpoint record: the structure's state (u, v, a, f) with the energy
/// bound's (supplied, budget) and the Newton statistics, then the
/// coupling's (prepared for Δt again), the controller's and the observers'; returns the
/// step it was written at.
fn resume_from(
    record: &[u8],
    (state, energy, newton): ([&mut Vec<f64>; 4], &mut [f64; 2], &mut [f64; 4]),
    parts: Parts,
    p: AlphaParams,
    dt: f64,
) -> Result<usize, TransientError> {
    let setup = |e: String| TransientError::Output {
        step: 0,
        time: 0.0,
        message: e,
    };
    let mut r = StateReader::new(record);
    let step = r.usize().map_err(setup)?;
    for x in state {
        r.f64s_into(x).map_err(setup)?;
    }
    r.f64s_into(energy).map_err(setup)?;
    r.f64s_into(newton).map_err(setup)?;
    if let Some(cp) = parts.coupling {
        cp.restore_state(&mut r).map_err(setup)?;
        cp.prepare(p, dt).map_err(SolveError::BadRequest)?;
    }
    if let Some(ctl) = parts.controller {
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

/// Writes the checkpoint of step `step` (time t): the structure's state (u, v, a, f)
/// with the energy bound's and the Newton statistics,
/// then the coupling's, the controller's and the observers', to the sink.
fn write_checkpoint(
    ck: &mut Checkpoints,
    record: &mut StateWriter,
    (step, t): (usize, f64),
    (state, energy, newton): ([&Vec<f64>; 4], &[f64; 2], &[f64; 4]),
    parts: Parts,
) -> Result<(), TransientError> {
    let out = |message: String| TransientError::Output {
        step,
        time: t,
        message,
    };
    record.clear();
    record.usize(step);
    for x in state {
        record.f64s(x);
    }
    record.f64s(energy);
    record.f64s(newton);
    if let Some(cp) = parts.coupling {
        cp.save_state(record).map_err(out)?;
    }
    if let Some(ctl) = parts.controller {
        ctl.save_state(record).map_err(out)?;
    }
    parts.obs.save_state(record).map_err(out)?;
    (ck.sink)(step, &record.bytes).map_err(out)
}

/// What one step's Newton iterations read: the system, the settings, the step and its
/// time t (s), the last state (u, v, a), the loads (f_{n+1}, f_n) and the linear
/// effective matrix.
struct StepData<'a> {
    sys: System<'a>,
    nl: Nonlinear<'a>,
    p: AlphaParams,
    dt: f64,
    step: usize,
    t: f64,
    last: (&'a [f64], &'a [f64], &'a [f64]),
    loads: (&'a [f64], &'a [f64]),
    h_lin: &'a SpMat,
}

/// Why a step's Newton iterations failed.
enum NewtonFailure {
    /// No convergence: the last relative residual and the iterations made.
    Residual(f64, usize),
    /// The coupled subsystem failed in a try.
    Coupling(String),
}

/// Buffers of the Newton iterations (allocated once per run).
struct Newton {
    h: SpMat,
    fac: SymmetricFactor,
    uf: Vec<f64>,
    vf: Vec<f64>,
    r: Vec<f64>,
    tmp: Vec<f64>,
    /// With moving contacts: the predictor ũ_f and the contacts on the tangent.
    ut: Vec<f64>,
    contacts: Option<Contacts>,
}

impl Newton {
    fn new(h: &SpMat, contacts: Option<Contacts>) -> Result<Self, SolveError> {
        let n = h.nrows();
        Ok(Self {
            h: h.clone(),
            fac: SymmetricFactor::analyze(h.symbolic())?,
            uf: vec![0.0; n],
            vf: vec![0.0; n],
            r: vec![0.0; n],
            tmp: vec![0.0; n],
            ut: vec![0.0; if contacts.is_some() { n } else { 0 }],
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
    fn iterate(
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
                    for (e, pj) in own.sites.iter().zip(&own.p) {
                        e.entries().for_each(|(q, w)| self.r[q] += w * pj);
                    }
                    for i in 0..n {
                        self.ut[i] = p.predict_balance(dt, d.last_at(i)).0;
                    }
                    own.influence.clear();
                    own.step(
                        &mut **cp,
                        &mut self.fac,
                        (&mut self.r, &self.ut),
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
            own.apply(&mut self.r);
        }
        let scale = norm(&self.r);
        axpy(&mut self.r, d.sys.m, &self.tmp, -1.0);
        let inertia = norm(&self.tmp);
        axpy(&mut self.r, d.sys.c, &self.vf, -1.0);
        // full elastic internal force K u_f + Δf_nl(u_f, v_f)
        self.tmp.fill(0.0);
        axpy(&mut self.tmp, d.sys.k, &self.uf, 1.0);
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

fn norm(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

#[cfg(test)]
mod tests {
    use super::tests_support::{NoLoad, States};
    use super::*;
    use crate::eigen::test_problems::bar;

    /// Records ½vᵀMv + ½uᵀKu, or u at one DOF.
    struct Energy<'a> {
        k: &'a SpMat,
        m: &'a SpMat,
        e: Vec<f64>,
    }
    impl StepObserver for Energy<'_> {
        fn observe(
            &mut self,
            _s: usize,
            _t: f64,
            u: &[f64],
            v: &[f64],
            _a: &[f64],
        ) -> Result<(), String> {
            let mut buf = (vec![0.0; u.len()], vec![0.0; u.len()]);
            let e = crate::energy::energy((self.k, self.m), (u, v), (&mut buf.0, &mut buf.1));
            self.e.push(e);
            Ok(())
        }
    }

    #[test]
    fn average_acceleration_conserves_energy_of_free_vibration() {
        // trapezoidal rule: discrete energy is an exact invariant of undamped linear
        // systems; round-off drift over 1e4 steps must stay below 1e-10 relative
        let (k, m, _) = bar(50);
        let c = k.clone() * faer::Scale(0.0);
        let n = 50;
        let u0: Vec<f64> = (0..n).map(|i| ((i + 1) as f64 * 0.37).sin()).collect();
        let v0 = vec![0.0; n];
        let mut obs = Energy {
            k: &k,
            m: &m,
            e: Vec::new(),
        };
        integrate(
            System {
                k: &k,
                m: &m,
                c: &c,
                nonlinear: None,
            },
            AlphaParams::newmark(0.25, 0.5),
            TimeGrid {
                dt: 1e-3,
                steps: 10_000,
            },
            &u0,
            &v0,
            &mut NoLoad,
            &mut obs,
        )
        .unwrap();
        let e0 = obs.e[0];
        let drift = obs
            .e
            .iter()
            .map(|e| (e - e0).abs() / e0)
            .fold(0.0, f64::max);
        assert!(drift < 1e-10, "energy drift {drift:e}");
    }

    /// A harmonic load on one DOF (the loop's f_old must come back from the checkpoint).
    struct Shake;
    impl LoadHistory for Shake {
        fn load_into(&mut self, t: f64, f: &mut [f64]) {
            f.fill(0.0);
            f[3] = (7.0 * t).sin();
        }
    }

    #[test]
    fn a_run_resumed_from_a_checkpoint_continues_bit_for_bit() {
        // HHT (αf ≠ 0 needs the previous load), 400 steps with checkpoints every 100:
        // resuming from the step-200 record gives the states of steps 201..400 of the
        // uninterrupted run exactly
        let (k, m, _) = bar(12);
        let c = m.clone() * faer::Scale(0.3);
        let sys = System {
            k: &k,
            m: &m,
            c: &c,
            nonlinear: None,
        };
        let p = AlphaParams::hht(-0.1).unwrap();
        let grid = TimeGrid {
            dt: 2e-3,
            steps: 400,
        };
        let zeros = vec![0.0; 12];
        let mut records: Vec<(usize, Vec<u8>)> = Vec::new();
        let mut sink = |step: usize, r: &[u8]| {
            records.push((step, r.to_vec()));
            Ok(())
        };
        let mut full = States(Vec::new());
        integrate_coupled(
            sys,
            p,
            grid,
            (&zeros, &zeros),
            &mut Shake,
            &mut full,
            Hooks {
                checkpoints: Some(Checkpoints {
                    every: 100,
                    sink: &mut sink,
                }),
                ..Default::default()
            },
        )
        .unwrap();
        assert_eq!(
            records.iter().map(|r| r.0).collect::<Vec<_>>(),
            [100, 200, 300],
            "no checkpoint at the last step"
        );
        let mut resumed = States(full.0.clone());
        integrate_coupled(
            sys,
            p,
            grid,
            (&zeros, &zeros),
            &mut Shake,
            &mut resumed,
            Hooks {
                resume: Some(&records[1].1),
                ..Default::default()
            },
        )
        .unwrap();
        assert_eq!(resumed.0.len(), full.0.len());
        for (a, b) in resumed.0.iter().zip(&full.0) {
            assert!(a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()));
        }
        // a record of another model is refused
        let (k2, m2, _) = bar(10);
        let c2 = m2.clone() * faer::Scale(0.3);
        let err = integrate_coupled(
            System {
                k: &k2,
                m: &m2,
                c: &c2,
                nonlinear: None,
            },
            p,
            grid,
            (&zeros[..10], &zeros[..10]),
            &mut NoLoad,
            &mut States(Vec::new()),
            Hooks {
                resume: Some(&records[1].1),
                ..Default::default()
            },
        )
        .unwrap_err();
        assert!(err.to_string().contains("not from this deck"), "{err}");
    }

    struct Tip(Vec<f64>, usize);
    impl StepObserver for Tip {
        fn observe(
            &mut self,
            _s: usize,
            _t: f64,
            u: &[f64],
            _v: &[f64],
            _a: &[f64],
        ) -> Result<(), String> {
            self.0.push(u[self.1]);
            Ok(())
        }
    }

    #[test]
    fn second_order_convergence_in_the_time_step() {
        // SDOF-like: the bar started in its first mode vibrates as u = φ cos ω₁t. Error at
        // t = 1.37 s for Δt = T/40, T/80, T/160: observed order in [1.9, 2.1] for Newmark
        // (average acceleration), HHT (α = −0.1) and generalized-α (ρ∞ = 0.6)
        let (k, m, exact) = bar(20);
        let c = k.clone() * faer::Scale(0.0);
        let n = 20;
        let w1 = exact[0].sqrt();
        let h = 1.0 / 21.0;
        let phi: Vec<f64> = (0..n)
            .map(|i| ((i + 1) as f64 * std::f64::consts::PI * h).sin())
            .collect();
        let t_end = 1.37; // not at an extremum of cos ω₁t, where the phase error would not show
        for params in [
            AlphaParams::newmark(0.25, 0.5),
            AlphaParams::hht(-0.1).unwrap(),
            AlphaParams::generalized_alpha(0.6).unwrap(),
        ] {
            let mut errs = Vec::new();
            for div in [40.0, 80.0, 160.0] {
                let dt0 = 2.0 * std::f64::consts::PI / w1 / div;
                let steps = (t_end / dt0).round() as usize;
                let dt = t_end / steps as f64;
                let mut obs = Tip(Vec::new(), n / 2);
                integrate(
                    System {
                        k: &k,
                        m: &m,
                        c: &c,
                        nonlinear: None,
                    },
                    params,
                    TimeGrid { dt, steps },
                    &phi,
                    &vec![0.0; n],
                    &mut NoLoad,
                    &mut obs,
                )
                .unwrap();
                let exact_u = phi[n / 2] * (w1 * t_end).cos();
                errs.push((obs.0.last().unwrap() - exact_u).abs());
            }
            for p in errs.windows(2) {
                let order = (p[0] / p[1]).log2();
                assert!(
                    (1.9..=2.1).contains(&order),
                    "{params:?}: order {order} ({errs:?})"
                );
            }
        }
    }

    #[test]
    fn divergence_is_reported_with_step_and_time() {
        // Newmark with γ = ½, β = 0 (explicit central difference in a) beyond Δt = 2/ω_max
        let (k, m, exact) = bar(30);
        let c = k.clone() * faer::Scale(0.0);
        let dt = 2.0 / exact.last().unwrap().sqrt() * 1.5;
        let u0: Vec<f64> = (0..30)
            .map(|i| if i % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let mut obs = Tip(Vec::new(), 3);
        let e = integrate(
            System {
                k: &k,
                m: &m,
                c: &c,
                nonlinear: None,
            },
            AlphaParams::newmark(0.0, 0.5),
            TimeGrid { dt, steps: 100_000 },
            &u0,
            &vec![0.0; 30],
            &mut NoLoad,
            &mut obs,
        )
        .unwrap_err();
        match e {
            TransientError::NotFinite { step, time }
            | TransientError::Diverged { step, time, .. } => {
                assert!(step > 1 && (time - step as f64 * dt).abs() < 1e-12)
            }
            e => panic!("{e}"),
        }
    }

    /// A harmonic load at the lowest mode of the 30-node bar, on every DOF.
    struct Resonant(f64);
    impl LoadHistory for Resonant {
        fn load_into(&mut self, t: f64, f: &mut [f64]) {
            f.fill((self.0 * t).sin());
        }
    }

    fn run_bar(p: AlphaParams, dt: f64, steps: usize) -> (Result<usize, TransientError>, Vec<f64>) {
        let (k, m, exact) = bar(30);
        let c = k.clone() * faer::Scale(0.0);
        let mut obs = Energy {
            k: &k,
            m: &m,
            e: Vec::new(),
        };
        let sys = System {
            k: &k,
            m: &m,
            c: &c,
            nonlinear: None,
        };
        let grid = TimeGrid { dt, steps };
        let zero = vec![0.0; 30];
        let mut load = Resonant(exact[0].sqrt());
        let r = integrate(sys, p, grid, &zero, &zero, &mut load, &mut obs);
        (r, obs.e)
    }

    #[test]
    fn a_resonant_run_stays_within_the_energy_its_load_supplies() {
        // undamped resonance: E grows like t² (40 cycles of ω₁ = 3.14 rad/s, 8000 steps),
        // and the trapezoidal rule keeps E = W exactly, so the bound never fires
        let (r, e) = run_bar(AlphaParams::newmark(0.25, 0.5), 0.01, 8000);
        assert_eq!(r.unwrap(), 8000);
        assert!(
            e.last().unwrap() > &(1e3 * e[100]),
            "{} {}",
            e[100],
            e.last().unwrap()
        );
        for p in [
            AlphaParams::hht(-0.3).unwrap(),
            AlphaParams::generalized_alpha(0.0).unwrap(),
        ] {
            assert_eq!(run_bar(p, 0.01, 8000).0.unwrap(), 8000);
        }
    }

    #[test]
    fn an_unstable_member_is_stopped_by_its_energy_long_before_overflow() {
        // issue 25: Newmark γ = 0.45 (negative numerical damping) ran 2 s of a forced
        // double beam to |u| = 1e65 m with exit 0. Here E exceeds 10× the supplied energy
        // and the run stops at an evaluation while E is still finite and moderate.
        let (r, e) = run_bar(AlphaParams::newmark(0.25, 0.45), 0.01, 8000);
        match r.unwrap_err() {
            TransientError::Diverged { step, message, .. } => {
                assert!(
                    step % crate::energy::ENERGY_EVERY == 0 && step < 8000,
                    "{step}"
                );
                assert!(message.contains("unstable"), "{message}");
                let last = e[step - 1];
                assert!(last.is_finite() && last < 1e30, "{last}");
            }
            e => panic!("{e}"),
        }
    }

    /// u'' + (k u + k₃u³)/m = 0 by RK4 (the reference).
    fn duffing_rk4(k: f64, k3: f64, m: f64, u0: f64, t: f64, steps: usize) -> f64 {
        let h = t / steps as f64;
        let f = |u: f64, v: f64| (v, -(k * u + k3 * u * u * u) / m);
        let (mut u, mut v) = (u0, 0.0);
        for _ in 0..steps {
            let (a1, b1) = f(u, v);
            let (a2, b2) = f(u + 0.5 * h * a1, v + 0.5 * h * b1);
            let (a3, b3) = f(u + 0.5 * h * a2, v + 0.5 * h * b2);
            let (a4, b4) = f(u + h * a3, v + h * b3);
            u += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
            v += h / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4);
        }
        u
    }

    fn duffing(
        k3: f64,
        dt: f64,
        steps: usize,
        max_iter: usize,
    ) -> Result<Vec<f64>, TransientError> {
        let mut states = States(Vec::new());
        let grid = TimeGrid { dt, steps };
        super::tests_support::Duffing::new(k3).run(
            (grid, max_iter),
            &mut states,
            Hooks::default(),
        )?;
        Ok(states.0.iter().map(|s| s[0]).collect())
    }

    #[test]
    fn newton_solves_a_duffing_oscillator_at_second_order() {
        // m = 2, k = 50, k₃ = 2000 (the cubic force is 3.6× the linear one at u = 0.3):
        // Newmark with Newton against RK4 (1e5 steps) at t = 1.37 s; order in Δt over
        // Δt = 2e-3, 1e-3, 5e-4 in [1.9, 2.1]
        let (t_end, k3) = (1.37, 2000.0);
        let reference = duffing_rk4(50.0, k3, 2.0, 0.3, t_end, 100_000);
        let errs: Vec<f64> = [2e-3, 1e-3, 5e-4]
            .iter()
            .map(|&dt| {
                let steps = (t_end / dt).round() as usize;
                (duffing(k3, dt, steps, 25).unwrap().last().unwrap() - reference).abs()
            })
            .collect();
        for p in errs.windows(2) {
            let order = (p[0] / p[1]).log2();
            assert!((1.9..=2.1).contains(&order), "order {order} ({errs:?})");
        }
    }

    #[test]
    fn newton_failure_names_step_time_and_residual() {
        match duffing(2000.0, 1e-3, 100, 0) {
            Err(TransientError::NewtonFailed {
                step,
                time,
                residual,
                ..
            }) => {
                assert_eq!(step, 1);
                assert!((time - 1e-3).abs() < 1e-15 && residual > 1e-12);
            }
            other => panic!("{other:?}"),
        }
    }
}

#[cfg(test)]
mod newton_restart {
    use super::tests_support::*;
    use super::*;

    #[test]
    fn a_newton_run_resumed_from_a_checkpoint_continues_bit_for_bit() {
        // the Duffing oscillator (Newton every step), 300 steps with checkpoints every
        // 100: resumed from the step-100 record, the states of steps 101..300 and the
        // Newton statistics equal the uninterrupted run's
        let duffing = Duffing::new(2000.0);
        let grid = TimeGrid {
            dt: 1e-3,
            steps: 300,
        };
        let mut records: Vec<Vec<u8>> = Vec::new();
        let mut sink = |_: usize, r: &[u8]| {
            records.push(r.to_vec());
            Ok(())
        };
        let (mut full, mut full_stats) = (States(Vec::new()), NewtonStats::default());
        duffing
            .run(
                (grid, 25),
                &mut full,
                Hooks {
                    checkpoints: Some(Checkpoints {
                        every: 100,
                        sink: &mut sink,
                    }),
                    newton: Some(&mut full_stats),
                    ..Default::default()
                },
            )
            .unwrap();
        assert_eq!(full_stats.steps, 300);
        assert!(full_stats.iterations_total >= 300, "{full_stats:?}");
        let mut resumed = States(full.0[..=100].to_vec());
        let mut stats = NewtonStats::default();
        duffing
            .run(
                (grid, 25),
                &mut resumed,
                Hooks {
                    resume: Some(&records[0]),
                    newton: Some(&mut stats),
                    ..Default::default()
                },
            )
            .unwrap();
        assert_eq!(resumed.0.len(), full.0.len());
        for (a, b) in resumed.0.iter().zip(&full.0) {
            assert!(a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()));
        }
        assert_eq!(stats, full_stats);
    }
}

#[cfg(test)]
mod tests_support {
    use super::*;

    /// A point mass of 2 kg on a cubic spring f = 50u + k₃u³ from u = 0.3 m at rest.
    pub struct Duffing {
        model: fe_core::Model,
        dofs: fe_core::DofMap,
    }

    #[derive(Debug)]
    struct Mass(fe_core::NodeDof, f64);
    impl fe_core::Element for Mass {
        fn kind(&self) -> &'static str {
            "mass"
        }
        fn dofs(&self) -> &[fe_core::NodeDof] {
            std::slice::from_ref(&self.0)
        }
        fn stiffness(&self, _: MatMut<'_, f64>) {}
        fn mass(&self, mut out: MatMut<'_, f64>) {
            out[(0, 0)] = self.1;
        }
    }

    #[derive(Debug)]
    struct Cubic(fe_core::NodeDof, f64, f64);
    impl fe_core::Element for Cubic {
        fn kind(&self) -> &'static str {
            "cubic spring"
        }
        fn dofs(&self) -> &[fe_core::NodeDof] {
            std::slice::from_ref(&self.0)
        }
        fn stiffness(&self, mut out: MatMut<'_, f64>) {
            out[(0, 0)] = self.1;
        }
        fn internal_force(&self, s: &fe_core::ElementState, out: &mut [f64]) {
            out[0] = self.1 * s.u[0] + self.2 * s.u[0].powi(3);
        }
        fn tangent(&self, s: &fe_core::ElementState, mut out: MatMut<'_, f64>) {
            out[(0, 0)] = self.1 + 3.0 * self.2 * s.u[0] * s.u[0];
        }
        fn is_linear(&self) -> bool {
            false
        }
    }

    /// Records every state; its only state for a checkpoint is the count of steps seen.
    pub struct States(pub Vec<Vec<f64>>);
    impl StepObserver for States {
        fn observe(
            &mut self,
            _s: usize,
            _t: f64,
            u: &[f64],
            v: &[f64],
            a: &[f64],
        ) -> Result<(), String> {
            self.0.push([u, v, a].concat());
            Ok(())
        }
        fn save_state(&mut self, w: &mut StateWriter) -> Result<(), String> {
            w.usize(self.0.len());
            Ok(())
        }
        fn restore_state(&mut self, r: &mut StateReader<'_>) -> Result<(), String> {
            let n = r.usize()?;
            self.0.truncate(n);
            Ok(())
        }
    }

    /// No load.
    pub struct NoLoad;
    impl LoadHistory for NoLoad {
        fn load_into(&mut self, _t: f64, f: &mut [f64]) {
            f.fill(0.0);
        }
    }

    impl Duffing {
        pub fn new(k3: f64) -> Self {
            let mut model = fe_core::Model::default();
            let node = model.add_node(0.0, 0.0);
            let d = fe_core::NodeDof::new(node, fe_core::Dof::Uz);
            model.add_element(Box::new(Mass(d, 2.0)));
            model.add_element(Box::new(Cubic(d, 50.0, k3)));
            let dofs = fe_core::DofMap::build(&model).unwrap();
            Self { model, dofs }
        }

        /// Newmark (¼, ½) with Newton (1e-12, at most `max_iter` iterations), the states
        /// (u, v, a) recorded into `states`.
        pub fn run(
            &self,
            (grid, max_iter): (TimeGrid, usize),
            states: &mut States,
            hooks: Hooks,
        ) -> Result<usize, TransientError> {
            let asm = fe_core::Assembler::new(&self.model, &self.dofs).unwrap();
            let k = asm.assemble(&self.model, fe_core::Coeffs::STIFFNESS);
            let m = asm.assemble(&self.model, fe_core::Coeffs::MASS);
            let c = asm.assemble(&self.model, fe_core::Coeffs::DAMPING);
            let nl = Nonlinear {
                model: &self.model,
                asm: &asm,
                tol: 1e-12,
                max_iter,
            };
            let sys = System {
                k: &k,
                m: &m,
                c: &c,
                nonlinear: Some(nl),
            };
            let p = AlphaParams::newmark(0.25, 0.5);
            integrate_coupled(sys, p, grid, (&[0.3], &[0.0]), &mut NoLoad, states, hooks)
        }
    }
}
