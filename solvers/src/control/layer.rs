//! A controller of a layer between two beams (seed Chs. 4, 5 and 7), built from the FE
//! modes of the nominal model: a modal filter for the sensors (T_n = φ_nᵀM u,
//! Ṫ_n = φ_nᵀM v with M-normalised modes, seed Eqs. 4-27, 4-28), an LQR per mode
//! ([`super::modal_gains`]), and either an actuator force along the layer or a change of
//! the layer's K and C through a current.
//!
//! The unit layer operator L (the layer's matrix for k = 1; its damping matrix for
//! c = 1 is the same) gives everything: a force distribution q(x) = −a(φ₁ − φ₂) on the
//! upper beam (and its opposite on the lower) has the load vector −aLφ and the modal
//! force −a φᵀLφ on its mode; a layer change (ΔK, ΔC) has the internal force
//! L(ΔK u + ΔC v), applied as a load at the predicted state (the integrator's predictor
//! splitting).

use super::{lqr_force, on_off_current, semi_active_current, EnergyBalance, LayerRange};
use crate::energy::ENERGY_EVERY;
use fe_core::{SpMat, StateReader, StateWriter};
use std::collections::VecDeque;

/// The unit layer operator L of a layer: out += s · L x.
pub trait LayerOperator {
    /// Adds s · L x into `out`.
    fn apply(&self, x: &[f64], out: &mut [f64], s: f64);
}

/// The control law.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Law {
    /// Actuator forces along the layer from a modal LQR (seed Ch. 4).
    ActiveModalLqr,
    /// The seed's semi-active current (Eqs. 5-26 to 5-28).
    SemiActive,
    /// Full current while the mode moves away from equilibrium (seed §5.3).
    OnOff,
}

/// One controlled mode: M φ (the modal filter), L φ, the LQR gains, d = φᵀLφ =
/// ∫(φ₁ − φ₂)² dx and φ₁ − φ₂ at the reference point.
pub struct ControlledMode {
    m_phi: Vec<f64>,
    l_phi: Vec<f64>,
    /// LQR gains (g₁ in 1/s², g₂ in 1/s).
    pub gains: (f64, f64),
    d: f64,
    dphi_ref: f64,
}

impl ControlledMode {
    /// The mode of M-normalised shape φ and frequency ω (rad/s) with the LQR weights
    /// (α, β) of [`super::modal_gains`], controlled through the layer `op`; `dphi_ref`
    /// is φ₁ − φ₂ at the reference point. Err when it does not deform the layer.
    pub fn new(
        (phi, omega): (&[f64], f64),
        weights: (f64, f64),
        (m, op): (&SpMat, &dyn LayerOperator),
        dphi_ref: f64,
    ) -> Result<Self, String> {
        let n = phi.len();
        let mut m_phi = vec![0.0; n];
        super::product(m, phi, &mut m_phi);
        let mut l_phi = vec![0.0; n];
        op.apply(phi, &mut l_phi, 1.0);
        let d = dot(phi, &l_phi);
        let gains = super::modal_gains(omega, weights.0, weights.1).map_err(|e| e.to_string())?;
        if d.is_nan() || d <= 0.0 {
            return Err("the mode does not deform the layer (∫(φ₁ − φ₂)² dx = 0)".into());
        }
        Ok(Self {
            m_phi,
            l_phi,
            gains,
            d,
            dphi_ref,
        })
    }
}

/// The settings of a layer controller: its law, the layer's nominal K (N/m²) and C
/// (N·s/m²), their limits over the current range, the largest current (A), the update
/// period and the delay (s), and the coil's time constant τ (s).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct LayerSettings {
    /// The law.
    pub law: Law,
    /// Nominal K and C.
    pub nominal: (f64, f64),
    /// (K_min, K_max).
    pub k_lim: (f64, f64),
    /// (C_min, C_max).
    pub c_lim: (f64, f64),
    /// I_m (A).
    pub i_max: f64,
    /// Time between decisions (s); `None`: every step.
    pub period: Option<f64>,
    /// Time between a decision and its action (s); `None`: none.
    pub delay: Option<f64>,
    /// The coil's time constant τ (s); `None` or τ ≤ 0: the current follows at once.
    pub response_time: Option<f64>,
}

/// The settings' times on the time grid of Δt: the update period and the delay in
/// steps (rounded to the nearest), and the coil's response per step 1 − e^{−Δt/τ}
/// (exact for a command held over the step; 1: none).
#[derive(Copy, Clone, Debug)]
struct Timing {
    period: usize,
    delay: usize,
    lag: f64,
}

impl Timing {
    fn new(s: &LayerSettings, dt: f64) -> Self {
        Self {
            period: s.period.map_or(1, |p| ((p / dt).round() as usize).max(1)),
            delay: s.delay.map_or(0, |p| (p / dt).round() as usize),
            lag: s
                .response_time
                .filter(|&tau| tau > 0.0)
                .map_or(1.0, |tau| 1.0 - (-dt / tau).exp()),
        }
    }
}

impl LayerSettings {
    /// The current I₀ (A) that gives the nominal layer: K (or C, when K has no range)
    /// linear in I between the limits.
    pub fn default_current(&self) -> f64 {
        let ((k, c), i_max) = (self.nominal, self.i_max);
        if self.k_lim.1 > self.k_lim.0 {
            i_max * (k - self.k_lim.0) / (self.k_lim.1 - self.k_lim.0)
        } else {
            i_max * (c - self.c_lim.0) / (self.c_lim.1 - self.c_lim.0).max(f64::MIN_POSITIVE)
        }
    }

    /// The layer's K (N/m²) and C (N·s/m²) at current I (A): linear between the limits
    /// (seed Eqs. 5-22, 5-23, 7-2, 7-3).
    fn layer_at(&self, i: f64) -> (f64, f64) {
        let s = i / self.i_max;
        (
            self.k_lim.0 + s * (self.k_lim.1 - self.k_lim.0),
            self.c_lim.0 + s * (self.c_lim.1 - self.c_lim.0),
        )
    }
}

/// What the controller decided at an update.
#[derive(Copy, Clone, Debug)]
enum Command {
    /// Modal forces of the first (at most 8) controlled modes.
    Active([f64; 8]),
    /// The commanded current (A); the layer's K and C follow the current in the coil.
    Layer(f64),
}

/// What a step of the controller put in force: the layer's K (N/m²) and C (N·s/m²), the
/// coil current (A) and the actuator force per length at the reference point (N/m).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct InForce {
    /// K.
    pub k: f64,
    /// C.
    pub c: f64,
    /// I.
    pub current: f64,
    /// q at the reference point.
    pub q: f64,
}

/// A layer controller in the time loop (allocation-free per step).
pub struct LayerControl<Op: LayerOperator> {
    op: Op,
    s: LayerSettings,
    /// The settings' times on the run's time grid, set by [`LayerControl::prepare`].
    timing: Option<Timing>,
    modes: Vec<ControlledMode>,
    i0: f64,
    queue: VecDeque<Command>,
    current: Command,
    /// The current in the coil (A), following the command with the response lag.
    coil: f64,
    work: Vec<f64>,
    /// −L(ΔK ũ + ΔC ṽ) of the step (work space).
    layer_force: Vec<f64>,
    /// The work of the control against the structure's energy.
    energy: EnergyBalance,
    /// (T_n, Ṫ_n) of the controlled modes at the last sensor reading.
    coords: Vec<(f64, f64)>,
    /// Through the matrices ([`LayerControl::with_matrix`]): L's values on K's pattern
    /// and the change (ΔK, ΔC) in force.
    matrix: Option<(Vec<f64>, (f64, f64))>,
}

#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl<Op: LayerOperator> LayerControl<Op> {
    /// The controller of the layer `op` with `settings` and its modes, on the structure
    /// (K, M); [`LayerControl::prepare`] fixes the time step before the first.
    pub fn new(
        (op, settings): (Op, LayerSettings),
        modes: Vec<ControlledMode>,
        (k, m): (&SpMat, &SpMat),
    ) -> Self {
        let (n, i0) = (k.nrows(), settings.default_current());
        Self {
            op,
            s: settings,
            timing: None,
            i0,
            queue: VecDeque::new(),
            current: Command::Layer(i0),
            coil: i0,
            work: vec![0.0; n],
            layer_force: vec![0.0; n],
            energy: EnergyBalance::new(k, m, ENERGY_EVERY),
            coords: vec![(0.0, 0.0); modes.len()],
            modes,
            matrix: None,
        }
    }

    /// Fixes the time step Δt (s) of the run: the update period, the delay and the coil's
    /// response per step, and the energy balance's step.
    pub fn prepare(&mut self, dt: f64) {
        self.timing = Some(Timing::new(&self.s, dt));
        self.energy.set_dt(dt);
    }

    /// The same controller changing the layer through the structure's matrices
    /// (K + ΔK L, C + ΔC L, [`crate::transient::MatrixChange`]) instead of the load
    /// −L(ΔK ũ + ΔC ṽ) at the predictors: `unit` is L's values on K's pattern.
    pub fn with_matrix(mut self, unit: Vec<f64>) -> Self {
        self.matrix = Some((unit, (0.0, 0.0)));
        self
    }

    /// The layer change in force through the matrices (after [`LayerControl::step`]);
    /// `None` when the change acts as a load.
    pub fn matrix_change(&self) -> Option<crate::transient::MatrixChange<'_>> {
        self.matrix
            .as_ref()
            .map(|(unit, (dk, dc))| crate::transient::MatrixChange {
                dk: *dk,
                dc: *dc,
                unit,
            })
    }

    /// The default current I₀ (A).
    pub fn default_current(&self) -> f64 {
        self.i0
    }

    /// (T_n, Ṫ_n) of the controlled modes at the last sensor reading.
    pub fn coords(&self) -> &[(f64, f64)] {
        &self.coords
    }

    /// The net work of the control (J) and the structure's largest energy (J).
    pub fn energy(&self) -> (f64, f64) {
        (self.energy.work, self.energy.energy_max)
    }

    /// Whether the law reads the Newmark predictors (a layer change as a load does).
    pub fn needs_predictors(&self) -> bool {
        self.s.law != Law::ActiveModalLqr && self.matrix.is_none()
    }

    /// Step `step`: the sensors read (on a decision step, or when `read`), the decision
    /// queued behind the delay, the control force added into `f` — the actuator's, or
    /// the layer change's −L(ΔK ũ + ΔC ṽ) at the predictors (ũ, ṽ) — and the energy
    /// balance checked. Err: the controlled response diverges.
    pub fn step(
        &mut self,
        (step, read): (usize, bool),
        (u, v): (&[f64], &[f64]),
        (up, vp): (&[f64], &[f64]),
        f: &mut [f64],
    ) -> Result<InForce, String> {
        let timing = self
            .timing
            .ok_or("the controller was not prepared for a time step")?;
        let update = (step - 1).is_multiple_of(timing.period);
        if update || read {
            for (c, m) in self.coords.iter_mut().zip(&self.modes) {
                *c = (dot(&m.m_phi, u), dot(&m.m_phi, v));
            }
        }
        if update {
            let c = self.decide(u, v);
            self.queue.push_back(c);
            if self.queue.len() > timing.delay / timing.period {
                self.current = self.queue.pop_front().unwrap_or(self.current);
            }
        }
        let (k, c) = self.s.nominal;
        let mut now = InForce {
            k,
            c,
            current: self.i0,
            q: 0.0,
        };
        match self.current {
            Command::Active(fm) => now.q = self.actuate(&fm, v, f),
            Command::Layer(target) => {
                // first-order response of the coil current: exact for a command held
                // over the step, I ← I + (I_cmd − I)(1 − e^{−Δt/τ})
                self.coil += timing.lag * (target - self.coil);
                now.current = self.coil;
                (now.k, now.c) = self.s.layer_at(self.coil);
                let change = (now.k - k, now.c - c);
                match self.matrix.as_mut() {
                    Some((_, in_force)) => {
                        *in_force = change;
                        // through the matrices: only the power, at the last state
                        self.change_force(change, (u, v), None);
                    }
                    None => self.change_force(change, (up, vp), Some(f)),
                }
            }
        }
        self.energy.check(step, u, v)?;
        Ok(now)
    }

    /// The actuator forces of the modal forces `fm` into `f`; returns q at the reference
    /// point. Seed Eqs. 4-18, 4-20: q = Σ c_n (φ_n1 − φ_n2) with c_n = F_n/∫(φ_n1 − φ_n2)²:
    /// mode n receives F_n; the shapes are not modally orthogonal, so the other modes
    /// receive part of it too (spillover, digest §4.4).
    fn actuate(&mut self, fm: &[f64; 8], v: &[f64], f: &mut [f64]) -> f64 {
        let mut q = 0.0;
        for (fn_, m) in fm.iter().zip(&self.modes) {
            let cn = fn_ / m.d;
            for (fi, l) in f.iter_mut().zip(&m.l_phi) {
                *fi += cn * l;
            }
            q += cn * m.dphi_ref;
            // no predictors for the active law: the power at the last velocity
            self.energy.add_power(cn * dot(&m.l_phi, v));
        }
        q
    }

    /// The forces −L(ΔK x + ΔC ẋ) of the layer change (ΔK, ΔC) at the state (x, ẋ),
    /// added into `f` when the change acts as a load (at the predictors), and their
    /// power at ẋ added to the energy balance.
    fn change_force(
        &mut self,
        (dk, dc): (f64, f64),
        (x, xdot): (&[f64], &[f64]),
        f: Option<&mut [f64]>,
    ) {
        if dk == 0.0 && dc == 0.0 {
            return;
        }
        for (w, (a, b)) in self.work.iter_mut().zip(x.iter().zip(xdot)) {
            *w = dk * a + dc * b;
        }
        self.layer_force.fill(0.0);
        self.op.apply(&self.work, &mut self.layer_force, -1.0);
        if let Some(f) = f {
            f.iter_mut()
                .zip(&self.layer_force)
                .for_each(|(fi, l)| *fi += l);
        }
        self.energy.add_power(dot(&self.layer_force, xdot));
    }

    /// The decision from the sensors (state u, v).
    fn decide(&self, u: &[f64], v: &[f64]) -> Command {
        let lqr = |n: usize| lqr_force(self.modes[n].gains, self.coords[n]);
        match self.s.law {
            Law::ActiveModalLqr => {
                let mut f = [0.0; 8];
                for (n, fi) in f.iter_mut().enumerate().take(self.modes.len()) {
                    *fi = lqr(n);
                }
                Command::Active(f)
            }
            Law::SemiActive => {
                let m = &self.modes[0];
                let hj = (-dot(&m.l_phi, u), -dot(&m.l_phi, v));
                let range = LayerRange {
                    dk: self.s.k_lim.1 - self.s.k_lim.0,
                    dc: self.s.c_lim.1 - self.s.c_lim.0,
                    i0: self.i0,
                    i_max: self.s.i_max,
                };
                Command::Layer(semi_active_current(lqr(0), hj, range))
            }
            Law::OnOff => Command::Layer(on_off_current(self.coords[0], self.s.i_max)),
        }
    }

    /// Appends the controller's state (queued decisions, the command, the coil current,
    /// the sensor readings, the energy balance) to a checkpoint.
    pub fn save_state(&self, w: &mut StateWriter) {
        w.usize(self.queue.len());
        for c in self.queue.iter().chain(std::iter::once(&self.current)) {
            match c {
                Command::Active(f) => {
                    w.bool(true);
                    w.f64s(f);
                }
                Command::Layer(i) => {
                    w.bool(false);
                    w.f64s(&[*i]);
                }
            }
        }
        w.f64(self.coil);
        for (t, dt) in &self.coords {
            w.f64s(&[*t, *dt]);
        }
        w.f64s(&self.energy.state());
    }

    /// Restores the state of [`LayerControl::save_state`].
    pub fn restore_state(&mut self, r: &mut StateReader<'_>) -> Result<(), String> {
        let queued = r.usize()?;
        let command = |r: &mut StateReader<'_>| -> Result<Command, String> {
            let active = r.bool()?;
            let x = r.f64s()?;
            Ok(match (active, x.len()) {
                (true, 8) => Command::Active(x.try_into().expect("8 values")),
                (false, 1) => Command::Layer(x[0]),
                _ => return Err("the checkpoint's controller is not this deck's".into()),
            })
        };
        self.queue.clear();
        for _ in 0..queued {
            let c = command(r)?;
            self.queue.push_back(c);
        }
        self.current = command(r)?;
        self.coil = r.f64()?;
        for c in &mut self.coords {
            let mut x = [0.0; 2];
            r.f64s_into(&mut x)?;
            *c = (x[0], x[1]);
        }
        let mut e = [0.0; 3];
        r.f64s_into(&mut e)?;
        self.energy.restore(e);
        Ok(())
    }
}
