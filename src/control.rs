//! The deck's layer controllers in a transient analysis: a controller of `[[controller]]`
//! built for the analysis' model — its modes, its layer's elements as the unit layer
//! operator L, its settings — around [`solvers::control::LayerControl`] (the laws, the
//! modal filter, the coil, the energy balance), which it runs in the time loop while it
//! writes the control history and keeps the layer's values in force for every output.

use crate::deck::{ControllerKind, ControllerSpec, ModelView};
use crate::stream::{CsvStream, StreamSpec};
use crate::transient::Probe;
use elements::{LayerHandle, LayerOverlap};
use fe_core::{Assembler, Coeffs, Dof, NodeDof, SpMat};
use fe_core::{StateReader, StateWriter};
use solvers::control::{ControlledMode, InForce, Law, LayerControl, LayerOperator, LayerSettings};
use solvers::transient::{Controller, MatrixChange};
use std::fmt::Write as _;

/// A layer element: equations of its 8 DOFs and the element's overlap blocks.
type LayerElement = ([Option<usize>; 8], LayerOverlap);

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

/// The elements of a layer, L applied element by element.
struct LayerElements(Vec<LayerElement>);

impl LayerOperator for LayerElements {
    fn apply(&self, x: &[f64], out: &mut [f64], s: f64) {
        for (eqs, ov) in &self.0 {
            let local = eqs.map(|e| e.map_or(0.0, |e| x[e]));
            for (e, f) in eqs.iter().zip(ov.apply(&local, s)) {
                if let Some(e) = e {
                    out[*e] += f;
                }
            }
        }
    }
}

/// A deck controller attached to one analysis.
pub struct LayerController {
    control: LayerControl<LayerElements>,
    /// The layer's values in force, set at every step for every output to read.
    in_force: LayerHandle,
    out: CsvStream,
    every: usize,
    result: ControlResult,
}

impl LayerController {
    /// The controller of deck index `id` (its layer changed through the matrices of
    /// `matrix` when given, else as a load) for the model (K, M) of the analysis,
    /// writing its history to `out`; the time loop gives it Δt (`Controller::prepare`).
    pub fn new(
        model: ModelView,
        id: usize,
        (k, m): (&SpMat, &SpMat),
        matrix: Option<&Assembler>,
        out: StreamSpec,
    ) -> Result<Self, String> {
        let spec: &ControllerSpec = &model.deck.controller[id];
        let li = spec.layer_id;
        let settings = settings(spec, model.built.layers[&spec.layer])?;
        let elements = layer_elements(model, li);
        let modes = controlled_modes(model, spec, (k, m), &elements)?;
        let result = ControlResult {
            csv: out.file.clone(),
            kind: match spec.kind {
                ControllerKind::ActiveModalLqr => "active_modal_lqr",
                ControllerKind::SemiActive => "semi_active",
                ControllerKind::OnOff => "on_off",
            },
            k_range: (f64::INFINITY, f64::NEG_INFINITY),
            c_range: (f64::INFINITY, f64::NEG_INFINITY),
            current_range: (f64::INFINITY, f64::NEG_INFINITY),
            q_abs_max: 0.0,
            modes: modes
                .iter()
                .map(|(j, w, mode)| (*j, *w, mode.gains.0, mode.gains.1))
                .collect(),
            nominal: (
                settings.nominal.0,
                settings.nominal.1,
                settings.default_current(),
            ),
            energy: (0.0, 0.0),
        };
        let modes = modes.into_iter().map(|(.., mode)| mode).collect();
        let nominal = settings.nominal;
        let mut control = LayerControl::new((elements, settings), modes, (k, m));
        if let Some(asm) = matrix {
            control = control.with_matrix(unit_matrix(model, asm, li, nominal)?);
        }
        let mut mk = Self {
            control,
            in_force: model.built.layer_values[li].clone(),
            out: CsvStream::empty(out.path)
                .map_err(|e| format!("cannot write {}: {e}", out.path.display()))?,
            every: out.every.max(1),
            result,
        };
        mk.out
            .row
            .push_str("t_s,layer_k_N_m2,layer_c_N_s_m2,current_A,actuator_q_N_m");
        for (j, ..) in &mk.result.modes {
            let _ = write!(mk.out.row, ",T{j},dT{j}");
        }
        mk.out.end_row().map_err(|e| e.to_string())?;
        Ok(mk)
    }

    /// Flushes the CSV; the extremes.
    pub fn finish(mut self) -> std::io::Result<ControlResult> {
        self.out.flush()?;
        Ok(self.result)
    }

    /// Records the step's values in force: the extremes, and a CSV row every `every`
    /// steps.
    fn record(&mut self, (step, t): (usize, f64), now: InForce) -> Result<(), String> {
        let InForce { k, c, current, q } = now;
        let r = &mut self.result;
        r.energy = self.control.energy();
        r.k_range = (r.k_range.0.min(k), r.k_range.1.max(k));
        r.c_range = (r.c_range.0.min(c), r.c_range.1.max(c));
        r.current_range = (
            r.current_range.0.min(current),
            r.current_range.1.max(current),
        );
        r.q_abs_max = r.q_abs_max.max(q.abs());
        if step.is_multiple_of(self.every) {
            let io = |e: std::io::Error| format!("cannot write the control history: {e}");
            let _ = write!(self.out.row, "{t:e},{k:e},{c:e},{current:e},{q:e}");
            for (t, dt) in self.control.coords() {
                let _ = write!(self.out.row, ",{t:e},{dt:e}");
            }
            self.out.end_row().map_err(io)?;
        }
        Ok(())
    }
}

/// The controller's settings from its deck spec, the layer's nominal (K, C) after the
/// analysis' overrides; Err when the nominal layer lies outside the range.
fn settings(spec: &ControllerSpec, (k_nom, c_nom): (f64, f64)) -> Result<LayerSettings, String> {
    let (k_lim, c_lim) = (
        (spec.k_min.unwrap_or(k_nom), spec.k_max.unwrap_or(k_nom)),
        (spec.c_min.unwrap_or(c_nom), spec.c_max.unwrap_or(c_nom)),
    );
    let inside = |v: f64, (a, b): (f64, f64)| a <= v && v <= b;
    if spec.kind != ControllerKind::ActiveModalLqr
        && !(inside(k_nom, k_lim) && inside(c_nom, c_lim))
    {
        return Err(format!("the layer's K = {k_nom} and C = {c_nom} (after this analysis' overrides) lie outside the controller's range K {k_lim:?}, C {c_lim:?}"));
    }
    Ok(LayerSettings {
        law: match spec.kind {
            ControllerKind::ActiveModalLqr => Law::ActiveModalLqr,
            ControllerKind::SemiActive => Law::SemiActive,
            ControllerKind::OnOff => Law::OnOff,
        },
        nominal: (k_nom, c_nom),
        k_lim,
        c_lim,
        i_max: spec.current_max.unwrap_or(1.0),
        period: spec.period,
        delay: spec.delay,
        response_time: spec.response_time,
    })
}

/// L's values on the pattern of `asm`, for a layer changed through the matrices: the
/// layer's assembled stiffness over its nominal k (its damping over c where k = 0).
fn unit_matrix(
    model: ModelView,
    asm: &Assembler,
    li: usize,
    (k_nom, c_nom): (f64, f64),
) -> Result<Vec<f64>, String> {
    let (coeffs, scale) = match (k_nom > 0.0, c_nom > 0.0) {
        (true, _) => (Coeffs::STIFFNESS, k_nom),
        (false, true) => (Coeffs::DAMPING, c_nom),
        _ => return Err("the layer has k = c = 0: no matrix to change".into()),
    };
    let cells = model.built.layer_cells.iter().filter(|c| c.layer == li);
    let mut l = asm.new_matrix();
    asm.assemble_elements_into(&model.built.model, cells.map(|c| c.element), coeffs, &mut l);
    Ok(l.val().iter().map(|v| v / scale).collect())
}

/// The elements of layer `li`: the equations of their 8 DOFs and their overlap blocks.
fn layer_elements(model: ModelView, li: usize) -> LayerElements {
    let ModelView { built, dofs, .. } = model;
    let cells = built.layer_cells.iter().filter(|c| c.layer == li);
    LayerElements(
        cells
            .map(|c| {
                let eq = |n, dof| dofs.eq(NodeDof::new(n, dof));
                let [u0, u1] = c.upper_nodes;
                let [l0, l1] = c.lower_nodes;
                let eqs = [(u0, Dof::Uz), (u0, Dof::Ry), (u1, Dof::Uz), (u1, Dof::Ry)]
                    .into_iter()
                    .chain([(l0, Dof::Uz), (l0, Dof::Ry), (l1, Dof::Uz), (l1, Dof::Ry)])
                    .map(|(n, dof)| eq(n, dof));
                let mut e = [None; 8];
                e.iter_mut().zip(eqs).for_each(|(x, q)| *x = q);
                (e, c.overlap)
            })
            .collect(),
    )
}

/// The controlled modes of `spec` from the model's lowest FE modes: (number, ω (rad/s),
/// the mode) each.
fn controlled_modes(
    model: ModelView,
    spec: &ControllerSpec,
    (k, m): (&SpMat, &SpMat),
    op: &LayerElements,
) -> Result<Vec<(usize, f64, ControlledMode)>, String> {
    let ModelView {
        deck: d,
        built,
        dofs,
    } = model;
    let wanted = &spec.controlled;
    let highest = wanted.iter().copied().max().unwrap_or(1);
    // a few of the lowest modes: Lanczos (with its Sturm check) is cheaper than the
    // dense solver's whole spectrum from a few hundred DOFs up
    let opts = solvers::eigen::EigenOptions {
        method: match dofs.n_eq() {
            0..=100 => solvers::eigen::EigenMethod::Dense,
            _ => solvers::eigen::EigenMethod::Lanczos,
        },
        ..Default::default()
    };
    let fe_modes = solvers::eigen::solve(k, m, solvers::eigen::ModeRequest::Lowest(highest), &opts)
        .map_err(|e| format!("the controller's modes: {e}"))?;
    let omega = fe_modes.omega();
    let layer = &d.layer[spec.layer_id];
    let upper = layer.beam_ids.0;
    let x_ref = spec.x_ref.unwrap_or_else(|| {
        let x = &built.beams[upper].mesh.x;
        0.5 * (x[0] + x[x.len() - 1])
    });
    let pu = Probe::at(built, dofs, "", (upper, x_ref));
    let pl = Probe::lower_of(built, dofs, "", (layer, x_ref));
    // on–off uses no gains; any positive weights will do
    let weights = (spec.alpha.unwrap_or(1.0), spec.beta.unwrap_or(1.0));
    wanted
        .iter()
        .map(|&j| {
            let phi: Vec<f64> = fe_modes.shapes.col(j - 1).iter().copied().collect();
            let dphi_ref = pu.value(&phi) - pl.value(&phi);
            let mode = ControlledMode::new((&phi, omega[j - 1]), weights, (m, op), dphi_ref)
                .map_err(|e| {
                    format!(
                        "mode {j} of layer \"{}\": {e}: it cannot be controlled through it",
                        spec.layer
                    )
                })?;
            Ok((j, omega[j - 1], mode))
        })
        .collect()
}

impl Controller for LayerController {
    fn needs_predictors(&self) -> bool {
        self.control.needs_predictors()
    }

    fn matrix_change(&self) -> Option<MatrixChange<'_>> {
        self.control.matrix_change()
    }

    fn prepare(&mut self, dt: f64) -> Result<(), String> {
        self.control.prepare(dt);
        Ok(())
    }

    fn control(
        &mut self,
        step: usize,
        t: f64,
        last: (&[f64], &[f64]),
        predicted: (&[f64], &[f64]),
        f: &mut [f64],
    ) -> Result<(), solvers::transient::ControlFailure> {
        let read = step.is_multiple_of(self.every);
        let now = self
            .control
            .step((step, read), last, predicted, f)
            .map_err(solvers::transient::ControlFailure::Diverged)?;
        self.in_force.set(now.k, now.c);
        Ok(self.record((step, t), now)?)
    }

    fn save_state(&mut self, w: &mut StateWriter) -> Result<(), String> {
        self.out.save_state(w)?;
        self.control.save_state(w);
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
        Ok(())
    }

    fn restore_state(&mut self, r: &mut StateReader<'_>) -> Result<(), String> {
        self.out.restore_state(r)?;
        self.control.restore_state(r)?;
        let mut x = [0.0; 7];
        r.f64s_into(&mut x)?;
        let res = &mut self.result;
        res.k_range = (x[0], x[1]);
        res.c_range = (x[2], x[3]);
        res.current_range = (x[4], x[5]);
        res.q_abs_max = x[6];
        res.energy = self.control.energy();
        Ok(())
    }
}
