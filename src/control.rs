//! Controllers of a layer in a transient analysis (seed Chs. 4, 5 and 7), built from the
//! FE modes of the nominal model: a modal filter for the sensors (T_n = φ_nᵀM u,
//! Ṫ_n = φ_nᵀM v with M-normalised modes, seed Eqs. 4-27, 4-28), an LQR per mode
//! ([`solvers::control::modal_gains`]), and either an actuator force along the layer or
//! a change of the layer's K and C through a current.
//!
//! The unit layer operator L (the layer's matrix for k = 1; its damping matrix for
//! c = 1 is the same) gives everything: a force distribution q(x) = −a(φ₁ − φ₂) on the
//! upper beam (and its opposite on the lower) has the load vector −aLφ and the modal
//! force −a φᵀLφ on its mode; a layer change (ΔK, ΔC) has the internal force
//! L(ΔK u + ΔC v), applied as a load at the predicted state.

use crate::deck::{ControllerKind, ControllerSpec, ModelView, PointSpec};
use crate::stream::{CsvStream, StreamSpec};
use crate::transient::Probe;
use elements::{LayerHandle, LayerOverlap};
use fe_core::{Dof, NodeDof, SpMat};
use fe_core::{StateReader, StateWriter};
use solvers::transient::Controller;
use std::collections::VecDeque;
use std::fmt::Write as _;

/// One controlled mode.
struct Mode {
    /// M φ (for the modal filter).
    m_phi: Vec<f64>,
    /// L φ.
    l_phi: Vec<f64>,
    /// LQR gains.
    g: (f64, f64),
    /// d = φᵀ L φ = ∫(φ₁ − φ₂)² dx.
    d: f64,
    /// φ₁ − φ₂ at the reference point.
    dphi_ref: f64,
}

/// A layer element: equations of its 8 DOFs and the element's overlap blocks.
type LayerElement = ([Option<usize>; 8], LayerOverlap);

/// What the controller decided at an update.
#[derive(Copy, Clone, Debug)]
enum Command {
    /// Modal forces of the first (at most 8) controlled modes.
    Active([f64; 8]),
    /// The commanded current (A); the layer's K and C follow the current in the coil.
    Layer(f64),
}

/// Extremes over a run and the output file.
#[derive(Clone, Debug, PartialEq)]
pub struct ControlResult {
    /// The control history CSV (file name).
    pub csv: String,
    /// Strategy ("active_modal_lqr", "semi_active", "on_off").
    pub kind: &'static str,
    /// Smallest and largest layer K (N/m²) in force.
    pub k_range: (f64, f64),
    /// Smallest and largest layer C (N·s/m²) in force.
    pub c_range: (f64, f64),
    /// Smallest and largest current (A).
    pub current_range: (f64, f64),
    /// Largest |actuator force per length| at the reference point (N/m).
    pub q_abs_max: f64,
    /// Controlled modes: number (1-based), ω (rad/s), gains g₁ (1/s²), g₂ (1/s).
    pub modes: Vec<(usize, f64, f64, f64)>,
    /// Nominal K, C and the default current I₀ (A).
    pub nominal: (f64, f64, f64),
    /// Net work of the control forces on the structure (J; > 0: energy fed in) and the
    /// structure's largest energy at an evaluation (J), [`solvers::control::EnergyBalance`].
    pub energy: (f64, f64),
}

/// A deck controller attached to one analysis.
pub struct LayerController {
    kind: ControllerKind,
    elems: Vec<LayerElement>,
    /// The layer's values in force, set at every step for every output to read.
    in_force: LayerHandle,
    modes: Vec<Mode>,
    k_nom: f64,
    c_nom: f64,
    k_lim: (f64, f64),
    c_lim: (f64, f64),
    i_max: f64,
    i0: f64,
    period: usize,
    queue: VecDeque<Command>,
    delay: usize,
    current: Command,
    /// The current in the coil (A), following the command with the response lag.
    coil: f64,
    /// Fraction 1 − e^{−Δt/τ} of the step toward the command per time step (1: none).
    lag: f64,
    work: Vec<f64>,
    /// −L(ΔK ũ + ΔC ṽ) of the step (work space).
    layer_force: Vec<f64>,
    /// The work of the control against the structure's energy.
    energy: solvers::control::EnergyBalance,
    /// (T_n, Ṫ_n) of the controlled modes at the last sensor reading.
    coords: Vec<(f64, f64)>,
    out: CsvStream,
    every: usize,
    result: ControlResult,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl LayerController {
    /// The controller `name` of a validated deck for the model (K, M) of the analysis
    /// with time step `dt` (s), writing its history to `out`.
    pub fn new(
        model: ModelView,
        name: &str,
        (k, m): (&SpMat, &SpMat),
        dt: f64,
        out: StreamSpec,
    ) -> Result<Self, String> {
        let ModelView {
            deck: d,
            built,
            dofs,
        } = model;
        let StreamSpec {
            path: csv,
            file,
            every,
        } = out;
        let spec: &ControllerSpec = d
            .controller
            .iter()
            .find(|c| c.name == name)
            .expect("validated controller");
        let li = d
            .layer
            .iter()
            .position(|l| l.name == spec.layer)
            .expect("validated layer");
        let (k_nom, c_nom) = built.layers[&spec.layer];
        let elems = built
            .layer_cells
            .iter()
            .filter(|c| c.layer == li)
            .map(|c| {
                let eq = |n, dof| dofs.eq(NodeDof::new(n, dof));
                let [u0, u1] = c.upper_nodes;
                let [l0, l1] = c.lower_nodes;
                (
                    [
                        eq(u0, Dof::Uz),
                        eq(u0, Dof::Ry),
                        eq(u1, Dof::Uz),
                        eq(u1, Dof::Ry),
                        eq(l0, Dof::Uz),
                        eq(l0, Dof::Ry),
                        eq(l1, Dof::Uz),
                        eq(l1, Dof::Ry),
                    ],
                    c.overlap,
                )
            })
            .collect();
        let n = dofs.n_eq();
        let wanted: Vec<usize> = match spec.kind {
            ControllerKind::ActiveModalLqr => spec.modes.iter().map(|&m| m as usize).collect(),
            _ => vec![spec.mode.expect("validated mode") as usize],
        };
        let highest = wanted.iter().copied().max().unwrap_or(1);
        // a few of the lowest modes: Lanczos (with its Sturm check) is cheaper than the
        // dense solver's whole spectrum from a few hundred DOFs up
        let opts = solvers::eigen::EigenOptions {
            method: match n {
                0..=100 => solvers::eigen::EigenMethod::Dense,
                _ => solvers::eigen::EigenMethod::Lanczos,
            },
            ..Default::default()
        };
        let fe_modes =
            solvers::eigen::solve(k, m, solvers::eigen::ModeRequest::Lowest(highest), &opts)
                .map_err(|e| format!("the controller's modes: {e}"))?;
        let omega = fe_modes.omega();
        let layer = &d.layer[li];
        let x_ref = spec.x_ref.unwrap_or_else(|| {
            let b = built
                .beams
                .iter()
                .find(|b| b.name == layer.upper)
                .expect("validated beam");
            0.5 * (b.mesh.x[0] + b.mesh.x[b.mesh.x.len() - 1])
        });
        let inside = |v: f64, (a, b): (f64, f64)| a <= v && v <= b;
        let (kl, cl) = (
            (spec.k_min.unwrap_or(k_nom), spec.k_max.unwrap_or(k_nom)),
            (spec.c_min.unwrap_or(c_nom), spec.c_max.unwrap_or(c_nom)),
        );
        if spec.kind != ControllerKind::ActiveModalLqr && !(inside(k_nom, kl) && inside(c_nom, cl))
        {
            return Err(format!("the layer's K = {k_nom} and C = {c_nom} (after this analysis' overrides) lie outside the controller's range K {kl:?}, C {cl:?}"));
        }
        let probe = |beam: &str| {
            Probe::new(
                built,
                dofs,
                &PointSpec {
                    name: String::new(),
                    beam: beam.into(),
                    x: x_ref,
                },
            )
        };
        let (pu, pl) = (probe(&layer.upper), probe(&layer.lower));
        let mut mk = Self {
            kind: spec.kind,
            elems,
            in_force: built.layer_values[li].clone(),
            modes: Vec::new(),
            k_nom,
            c_nom,
            k_lim: (spec.k_min.unwrap_or(k_nom), spec.k_max.unwrap_or(k_nom)),
            c_lim: (spec.c_min.unwrap_or(c_nom), spec.c_max.unwrap_or(c_nom)),
            i_max: spec.current_max.unwrap_or(1.0),
            i0: 0.0,
            period: spec
                .period
                .map_or(1, |p| ((p / dt).round() as usize).max(1)),
            queue: VecDeque::new(),
            delay: spec.delay.map_or(0, |p| (p / dt).round() as usize),
            current: Command::Layer(0.0),
            coil: 0.0,
            lag: spec
                .response_time
                .filter(|&tau| tau > 0.0)
                .map_or(1.0, |tau| 1.0 - (-dt / tau).exp()),
            work: vec![0.0; n],
            layer_force: vec![0.0; n],
            energy: solvers::control::EnergyBalance::new(k, m, dt, solvers::energy::ENERGY_EVERY),
            coords: vec![(0.0, 0.0); wanted.len()],
            out: CsvStream::empty(csv)
                .map_err(|e| format!("cannot write {}: {e}", csv.display()))?,
            every: every.max(1),
            result: ControlResult {
                csv: file,
                kind: match spec.kind {
                    ControllerKind::ActiveModalLqr => "active_modal_lqr",
                    ControllerKind::SemiActive => "semi_active",
                    ControllerKind::OnOff => "on_off",
                },
                k_range: (f64::INFINITY, f64::NEG_INFINITY),
                c_range: (f64::INFINITY, f64::NEG_INFINITY),
                current_range: (f64::INFINITY, f64::NEG_INFINITY),
                q_abs_max: 0.0,
                modes: Vec::new(),
                nominal: (k_nom, c_nom, 0.0),
                energy: (0.0, 0.0),
            },
        };
        mk.i0 = if mk.k_lim.1 > mk.k_lim.0 {
            mk.i_max * (k_nom - mk.k_lim.0) / (mk.k_lim.1 - mk.k_lim.0)
        } else {
            mk.i_max * (c_nom - mk.c_lim.0) / (mk.c_lim.1 - mk.c_lim.0).max(f64::MIN_POSITIVE)
        };
        mk.result.nominal.2 = mk.i0;
        mk.current = Command::Layer(mk.i0);
        mk.coil = mk.i0;
        for &j in &wanted {
            let phi: Vec<f64> = fe_modes.shapes.col(j - 1).iter().copied().collect();
            let mut m_phi = vec![0.0; n];
            solvers::control::product(m, &phi, &mut m_phi);
            let mut l_phi = vec![0.0; n];
            mk.apply_layer(&phi, &mut l_phi, 1.0);
            let d = dot(&phi, &l_phi);
            // on–off uses no gains; any positive weights will do
            let g = solvers::control::modal_gains(
                omega[j - 1],
                spec.alpha.unwrap_or(1.0),
                spec.beta.unwrap_or(1.0),
            )
            .map_err(|e| e.to_string())?;
            if d.is_nan() || d <= 0.0 {
                return Err(format!("mode {j} does not deform layer \"{}\" (∫(φ₁ − φ₂)² dx = 0): it cannot be controlled through it", spec.layer));
            }
            mk.result.modes.push((j, omega[j - 1], g.0, g.1));
            mk.modes.push(Mode {
                m_phi,
                l_phi,
                d,
                g,
                dphi_ref: pu.value(&phi) - pl.value(&phi),
            });
        }

        mk.out
            .row
            .push_str("t_s,layer_k_N_m2,layer_c_N_s_m2,current_A,actuator_q_N_m");
        for (j, ..) in &mk.result.modes {
            let _ = write!(mk.out.row, ",T{j},dT{j}");
        }
        mk.out.end_row().map_err(|e| e.to_string())?;
        Ok(mk)
    }

    /// out += s · L x (the unit layer operator).
    fn apply_layer(&self, x: &[f64], out: &mut [f64], s: f64) {
        for (eqs, ov) in &self.elems {
            let local = eqs.map(|e| e.map_or(0.0, |e| x[e]));
            for (e, f) in eqs.iter().zip(ov.apply(&local, s)) {
                if let Some(e) = e {
                    out[*e] += f;
                }
            }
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

    /// The decision from the sensors (state u, v).
    fn decide(&self, u: &[f64], v: &[f64]) -> Command {
        use solvers::control::{lqr_force, on_off_current, semi_active_current, LayerRange};
        let lqr = |n: usize| lqr_force(self.modes[n].g, self.coords[n]);
        match self.kind {
            ControllerKind::ActiveModalLqr => {
                let mut f = [0.0; 8];
                for (n, fi) in f.iter_mut().enumerate().take(self.modes.len()) {
                    *fi = lqr(n);
                }
                Command::Active(f)
            }
            ControllerKind::SemiActive => {
                let m = &self.modes[0];
                let hj = (-dot(&m.l_phi, u), -dot(&m.l_phi, v));
                let range = LayerRange {
                    dk: self.k_lim.1 - self.k_lim.0,
                    dc: self.c_lim.1 - self.c_lim.0,
                    i0: self.i0,
                    i_max: self.i_max,
                };
                Command::Layer(semi_active_current(lqr(0), hj, range))
            }
            ControllerKind::OnOff => Command::Layer(on_off_current(self.coords[0], self.i_max)),
        }
    }

    /// Flushes the CSV; the extremes.
    pub fn finish(mut self) -> std::io::Result<ControlResult> {
        self.out.flush()?;
        Ok(self.result)
    }
}

impl Controller for LayerController {
    fn needs_predictors(&self) -> bool {
        self.kind != ControllerKind::ActiveModalLqr
    }

    fn control(
        &mut self,
        step: usize,
        t: f64,
        (u, v): (&[f64], &[f64]),
        (up, vp): (&[f64], &[f64]),
        f: &mut [f64],
    ) -> Result<(), solvers::transient::ControlFailure> {
        let update = (step - 1).is_multiple_of(self.period);
        if update || step.is_multiple_of(self.every) {
            for (c, m) in self.coords.iter_mut().zip(&self.modes) {
                *c = (dot(&m.m_phi, u), dot(&m.m_phi, v));
            }
        }
        if update {
            let c = self.decide(u, v);
            self.queue.push_back(c);
            if self.queue.len() > self.delay / self.period {
                self.current = self.queue.pop_front().unwrap_or(self.current);
            }
        }
        let (mut k, mut c, mut i, mut q) = (self.k_nom, self.c_nom, self.i0, 0.0);
        match self.current {
            Command::Active(fm) => {
                // seed Eqs. 4-18, 4-20: q = Σ c_n (φ_n1 − φ_n2) with c_n = F_n/∫(φ_n1 − φ_n2)²:
                // mode n receives F_n; the shapes are not modally orthogonal, so the other
                // modes receive part of it too (spillover, digest §4.4)
                for (fn_, m) in fm.iter().zip(&self.modes) {
                    let cn = fn_ / m.d;
                    for (fi, l) in f.iter_mut().zip(&m.l_phi) {
                        *fi += cn * l;
                    }
                    q += cn * m.dphi_ref;
                    // no predictors for the active law: the power at the last velocity
                    self.energy.add_power(cn * dot(&m.l_phi, v));
                }
            }
            Command::Layer(target) => {
                // first-order response of the coil current: exact for a command held
                // over the step, I ← I + (I_cmd − I)(1 − e^{−Δt/τ})
                self.coil += self.lag * (target - self.coil);
                i = self.coil;
                (k, c) = self.layer_at(i);
                let (dk, dc) = (k - self.k_nom, c - self.c_nom);
                if dk != 0.0 || dc != 0.0 {
                    for (w, (a, b)) in self.work.iter_mut().zip(up.iter().zip(vp)) {
                        *w = dk * a + dc * b;
                    }
                    let (work, mut force) = (
                        std::mem::take(&mut self.work),
                        std::mem::take(&mut self.layer_force),
                    );
                    force.fill(0.0);
                    self.apply_layer(&work, &mut force, -1.0);
                    f.iter_mut().zip(&force).for_each(|(fi, l)| *fi += l);
                    self.energy.add_power(dot(&force, vp));
                    (self.work, self.layer_force) = (work, force);
                }
            }
        }
        self.in_force.set(k, c);
        self.energy
            .check(step, u, v)
            .map_err(solvers::transient::ControlFailure::Diverged)?;
        let r = &mut self.result;
        r.energy = (self.energy.work, self.energy.energy_max);
        r.k_range = (r.k_range.0.min(k), r.k_range.1.max(k));
        r.c_range = (r.c_range.0.min(c), r.c_range.1.max(c));
        r.current_range = (r.current_range.0.min(i), r.current_range.1.max(i));
        r.q_abs_max = r.q_abs_max.max(q.abs());
        if step.is_multiple_of(self.every) {
            let io = |e: std::io::Error| format!("cannot write the control history: {e}");
            let _ = write!(self.out.row, "{t:e},{k:e},{c:e},{i:e},{q:e}");
            for (t, dt) in &self.coords {
                let _ = write!(self.out.row, ",{t:e},{dt:e}");
            }
            self.out.end_row().map_err(io)?;
        }
        Ok(())
    }

    fn save_state(&mut self, w: &mut StateWriter) -> Result<(), String> {
        self.out.save_state(w)?;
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
        let r = &self.result;
        w.f64s(&[
            r.k_range.0,
            r.k_range.1,
            r.c_range.0,
            r.c_range.1,
            r.current_range.0,
            r.current_range.1,
            r.q_abs_max,
        ]);
        w.f64s(&self.energy.state());
        Ok(())
    }

    fn restore_state(&mut self, r: &mut StateReader<'_>) -> Result<(), String> {
        self.out.restore_state(r)?;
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
        let mut x = [0.0; 7];
        r.f64s_into(&mut x)?;
        let res = &mut self.result;
        res.k_range = (x[0], x[1]);
        res.c_range = (x[2], x[3]);
        res.current_range = (x[4], x[5]);
        res.q_abs_max = x[6];
        let mut e = [0.0; 3];
        r.f64s_into(&mut e)?;
        self.energy.restore(e);
        res.energy = (e[0], e[1]);
        Ok(())
    }
}
