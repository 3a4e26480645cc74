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

mod contacts;
mod internal;
mod newton;
mod state;
mod stepper;

use crate::coupled::PointCoupling;
use crate::SolveError;
use faer::sparse::linalg::matmul::sparse_dense_matmul;
use faer::{Accum, MatMut, MatRef, Par};
use fe_core::{SpMat, StateReader, StateWriter};
use stepper::{Parts, Stepper};

pub use fe_core::AlphaParams;
pub use internal::{
    Elementwise, InternalForces, ProductRoundoff, SolveRoundoff, ASSEMBLED_UP_TO, MAX_REFINEMENTS,
    MAX_STATIC_REFINEMENTS, REFINED_TO, REFINE_ABOVE,
};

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

pub use fe_core::coupling::NO_CHECKPOINT;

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
    /// The stiffness of the elements with rigid modes formed element by element from
    /// their deformations (issue 26; [`Elementwise`]), or `None`: K u + C v as products
    /// with K and C. The effective matrix is formed from K and C either way.
    pub elementwise: Option<Elementwise<'a>>,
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
/// A controller's change of the structure's matrices in force over a step:
/// K(t) = K + Δk L and C(t) = C + Δc L, with L the unit matrix of the changed elements (a
/// layer's matrix for k = c = 1) as values on K's pattern. The stepper re-values its
/// effective matrix H on the fixed pattern and refactors it (the symbolic analysis
/// kept) whenever (Δk, Δc) changes: the alternative to adding the change as the load
/// −L(Δk ũ + Δc ṽ) at the predictors.
#[derive(Copy, Clone, Debug)]
pub struct MatrixChange<'a> {
    /// Δk (the unit of L's stiffness factor, N/m² for a layer).
    pub dk: f64,
    /// Δc (N·s/m² for a layer).
    pub dc: f64,
    /// L's values on K's pattern.
    pub unit: &'a [f64],
}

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

    /// Fixes the time step Δt (s) of the run before its first step (the loop's own).
    fn prepare(&mut self, dt: f64) -> Result<(), String> {
        let _ = dt;
        Ok(())
    }

    /// A controller that changes element values through the matrices instead of loads:
    /// the change in force at this step (read after [`Controller::control`]).
    fn matrix_change(&self) -> Option<MatrixChange<'_>> {
        None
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
    pub(super) fn record(&mut self, iterations: usize, residual: f64) {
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
    start: (&[f64], &[f64]),
    loads: &mut dyn LoadHistory,
    obs: &mut dyn StepObserver,
    hooks: Hooks<'_>,
) -> Result<usize, TransientError> {
    let Hooks {
        coupling,
        controller,
        mut checkpoints,
        resume,
        newton: mut stats,
    } = hooks;
    let (dt, steps) = (grid.dt, grid.steps);
    if !(dt.is_finite() && dt > 0.0) {
        return Err(
            SolveError::BadRequest(format!("time step must be positive, found {dt}")).into(),
        );
    }
    let mut parts = Parts {
        coupling,
        controller,
        obs,
    };
    let mut run = Stepper::new(sys, (p, dt), start, &parts)?;
    let first = run.start(loads, &mut parts, (resume, stats.as_deref_mut()))?;
    if first == 1 {
        let at0 = stepper::At { step: 0, time: 0.0 };
        (parts.obs)
            .observe(0, 0.0, &run.u, &run.v, &run.a)
            .map_err(|m| at0.output(m))?;
    }
    let mut record = StateWriter::default();
    for step in first..=steps {
        run.step(
            step,
            loads,
            &mut parts,
            (stats.as_deref_mut(), step == steps),
        )?;
        let at = stepper::At {
            step,
            time: step as f64 * dt,
        };
        (parts.obs)
            .observe(step, at.time, &run.u, &run.v, &run.a)
            .map_err(|m| at.output(m))?;
        if let Some(ck) = checkpoints
            .as_mut()
            .filter(|c| step % c.every == 0 && step < steps)
        {
            run.checkpoint((ck, &mut record), step, &mut parts, stats.as_deref())?;
        }
    }
    Ok(steps)
}

pub(crate) fn norm(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

#[cfg(test)]
mod tests;

#[cfg(test)]
mod newton_restart;

#[cfg(test)]
mod tests_support;
