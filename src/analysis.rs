//! Runs a deck's analyses: build the model, number the DOFs, assemble once, solve.

use crate::deck::{self, Analysis, Built, Deck, IntegratorSpec, MethodSpec};
use fe_core::{Assembler, Coeffs, DofMap, FeError};
use solvers::eigen::{self, EigenMethod, EigenOptions, ModeRequest, Modes};
use solvers::transient::TransientError;
use solvers::SolveError;

/// Size of an assembled model.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct ModelSize {
    /// Nodes.
    pub nodes: usize,
    /// Elements.
    pub elements: usize,
    /// Free DOFs (equations).
    pub dofs: usize,
    /// Stored non-zeros of K (both triangles).
    pub nnz: usize,
}

/// What an analysis produced.
#[derive(Debug)]
pub enum Outcome {
    /// Natural modes.
    Modal(Modes),
    /// Static displacements over the equations.
    Static(Vec<f64>),
    /// A transient run: peaks at the output points and the history file.
    Transient(Box<TransientResult>),
    /// Complex modes of the damped system: the first oscillating ones and the over-damped
    /// (real) eigenvalues below them.
    DampedModal(Vec<solvers::eigen::damped::DampedMode>),
    /// A frequency response: amplitude peaks per point and the curve file.
    FrequencyResponse(FrequencyResult),
}

/// What a frequency-response analysis reports.
#[derive(Debug)]
pub struct FrequencyResult {
    /// The curve CSV (file name in the output folder).
    pub csv: String,
    /// Number of frequencies.
    pub count: usize,
    /// Per point: name, largest amplitude (m) and the Ω (rad/s) where it occurs.
    pub peaks: Vec<(String, f64, f64)>,
}

/// What a transient analysis reports.
#[derive(Debug)]
pub struct TransientResult {
    /// Steps taken.
    pub steps: usize,
    /// Time step (s).
    pub dt: f64,
    /// The history CSV (file name in the output folder).
    pub history_csv: String,
    /// Peaks per output point.
    pub peaks: Vec<crate::transient::Peaks>,
    /// Largest |q| (N/m) per layer output point.
    pub layer_peaks: Vec<(String, f64)>,
    /// Vehicle peaks and contact statistics, when trains ran.
    pub vehicle: Option<crate::train::VehicleResult>,
    /// The controller's extremes, when one acted.
    pub control: Option<crate::control::ControlResult>,
    /// The amplitude spectra CSV, when asked for.
    pub spectra: Option<String>,
}

/// One finished analysis with the model it ran on.
#[derive(Debug)]
pub struct AnalysisResult {
    /// The analysis name.
    pub name: String,
    /// The model (for mapping equations back to beams).
    pub built: Built,
    /// Its DOF numbering.
    pub dofs: DofMap,
    /// Model size.
    pub size: ModelSize,
    /// The result.
    pub outcome: Outcome,
    /// Warnings for the user (ill-conditioning, ...).
    pub warnings: Vec<String>,
}

/// The class of a failed analysis; `vbi run` exits with a status per class.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Failure {
    /// The model cannot be solved as asked: the structure is singular or not positive
    /// definite (a mechanism, a DOF without stiffness), or a request it cannot satisfy.
    Model,
    /// The solution stopped being finite (divergence).
    Diverged,
    /// Newton or wheel–rail contact iterations did not converge.
    NotConverged,
    /// The eigen solver did not converge.
    Eigen,
    /// Results could not be written.
    Output,
    /// Stopped by the user (Ctrl-C) at a step boundary.
    Interrupted,
}

/// A failed analysis: which one, and why, in the user's terms.
#[derive(Debug, thiserror::Error)]
#[error("analysis \"{analysis}\" failed: {message}")]
pub struct RunError {
    /// The analysis name.
    pub analysis: String,
    /// The class of the failure.
    pub kind: Failure,
    /// The cause, naming beams, positions and DOFs where possible.
    pub message: String,
}

/// Describes equation `eq` as "beam \"b\" at x = … m, uz".
pub fn describe_equation(built: &Built, dofs: &DofMap, eq: usize) -> String {
    let Some(d) = dofs.dofs().get(eq) else {
        return format!("equation {eq}");
    };
    let node = d.node;
    let place = built
        .beams
        .iter()
        .find_map(|b| {
            b.nodes
                .iter()
                .position(|&n| n == node)
                .map(|s| format!("beam \"{}\" at x = {} m", b.name, b.mesh.x[s]))
        })
        .unwrap_or_else(|| format!("node {}", node.0));
    format!("{place}, DOF {}", d.dof.name())
}

/// The class and the user's description of a solver failure.
fn solve_failure(built: &Built, dofs: &DofMap, e: SolveError) -> (Failure, String) {
    match e {
        SolveError::Singular { equation } => (
            Failure::Model,
            format!(
                "the structure is singular (a mechanism: missing supports or a DOF without stiffness) at {}{}",
                describe_equation(built, dofs, equation),
                stiffness_spread(built)
            ),
        ),
        SolveError::NoConvergence(_) => (Failure::Eigen, e.to_string()),
        SolveError::NotPositiveDefinite(_) => (
            Failure::Model,
            format!("{e}{}", stiffness_spread(built)),
        ),
        e => (Failure::Model, e.to_string()),
    }
}

/// Largest ratio of stiffness diagonals that double precision resolves in a factor.
const STIFFNESS_SPREAD_LIMIT: f64 = 1e14;

/// When the elements' stiffnesses (the largest diagonal of each element's K_e) span more
/// than [`STIFFNESS_SPREAD_LIMIT`], the likelier cause of a "singular" factor (issue 25,
/// D21: a layer of k = 1e30 N/m² was called a mechanism): the spread and the element kinds
/// at its ends. Empty otherwise.
fn stiffness_spread(built: &Built) -> String {
    let scale = |e: &dyn fe_core::Element| {
        let n = e.dofs().len();
        let mut ke = faer::Mat::<f64>::zeros(n, n);
        e.stiffness(ke.as_mut());
        (0..n).map(|i| ke[(i, i)].abs()).fold(0.0, f64::max)
    };
    let sized: Vec<(&'static str, f64)> = built
        .model
        .elements
        .iter()
        .map(|e| (e.kind(), scale(e.as_ref())))
        .filter(|(_, v)| *v > 0.0 && v.is_finite())
        .collect();
    let max = sized.iter().copied().max_by(|a, b| a.1.total_cmp(&b.1));
    let min = sized.iter().copied().min_by(|a, b| a.1.total_cmp(&b.1));
    match (max, min) {
        (Some(hi), Some(lo)) if hi.1 > STIFFNESS_SPREAD_LIMIT * lo.1 => format!(
            "; but the element stiffnesses span a factor {:.1e} (a {} element's {:.3e} against a {} element's {:.3e}), beyond the {STIFFNESS_SPREAD_LIMIT:.0e} that double precision resolves: the factor is likely lost to this spread, not to a mechanism (check the units of the stiffest part)",
            hi.1 / lo.1,
            hi.0,
            hi.1,
            lo.0,
            lo.1
        ),
        _ => String::new(),
    }
}

/// The class of a time-integration failure.
fn transient_failure(built: &Built, dofs: &DofMap, e: TransientError) -> (Failure, String) {
    let kind = match &e {
        TransientError::Setup(_) => {
            let TransientError::Setup(e) = e else {
                unreachable!()
            };
            return solve_failure(built, dofs, e);
        }
        TransientError::NotFinite { .. } | TransientError::Diverged { .. } => Failure::Diverged,
        TransientError::NewtonFailed { .. } | TransientError::Coupling { .. } => {
            Failure::NotConverged
        }
        TransientError::Output { message, .. } if message == crate::interrupt::MESSAGE => {
            Failure::Interrupted
        }
        _ => Failure::Output,
    };
    (kind, e.to_string())
}

/// Fewest time steps per period of a harmonic load, or per crossing of a moving load,
/// below which a run is flagged: the load is then sampled too coarsely to mean anything.
const STEPS_PER_LOAD_CYCLE: f64 = 10.0;

/// Warnings for loads a time step of `dt` (s) cannot follow (issue 25, D22): a harmonic
/// load Ω with fewer than [`STEPS_PER_LOAD_CYCLE`] steps per period 2π/Ω (beyond the
/// Nyquist limit Ω Δt > π it is aliased), moving loads that cross in fewer steps.
fn sampling_warnings(d: &Deck, dt: f64, loads: &crate::transient::DeckLoads) -> Vec<String> {
    let mut w = Vec::new();
    for (i, l) in d.load.iter().enumerate() {
        let omega = match l {
            deck::Load::Point {
                time: deck::TimeFunction::Harmonic { omega, .. },
                ..
            }
            | deck::Load::Distributed {
                time: deck::TimeFunction::Harmonic { omega, .. },
                ..
            } => Some(*omega),
            deck::Load::Moving { omega, .. } => *omega,
            _ => None,
        };
        if let Some(om) =
            omega.filter(|om| om.abs() * dt * STEPS_PER_LOAD_CYCLE > std::f64::consts::TAU)
        {
            let steps = std::f64::consts::TAU / (om.abs() * dt);
            w.push(format!(
                "load[{i}]: the harmonic load of Ω = {om:.4e} rad/s gets {steps:.3e} steps of dt = {dt} s per period (fewer than {STEPS_PER_LOAD_CYCLE}{}): its response is not resolved; use dt ≤ {:.3e} s",
                if om.abs() * dt > std::f64::consts::PI { "; beyond the Nyquist limit it is aliased" } else { "" },
                std::f64::consts::TAU / (om.abs() * STEPS_PER_LOAD_CYCLE)
            ));
        }
    }
    let crossing = loads.crossing_time();
    if loads.has_moving() && crossing < STEPS_PER_LOAD_CYCLE * dt {
        w.push(format!(
            "the moving loads cross the structure in {crossing:.3e} s, {:.3e} steps of dt = {dt} s: they are hardly applied (check their speed)",
            crossing / dt
        ));
    }
    w
}

/// A warning when the wheels were without contact in most contact-steps of a run (a
/// train that flies over its track has no meaning as a crossing).
fn contact_warning(v: &crate::train::VehicleResult, steps: usize) -> Option<String> {
    let pairs = (steps * v.contacts.len()) as f64;
    let share = v.stats.separated as f64 / pairs.max(1.0);
    (share > 0.5).then(|| {
        format!(
            "the wheels were without contact in {:.1} % of the contact-steps ({} of {pairs}): the train is airborne most of the run, check the irregularity, the speed and the contact stiffness",
            100.0 * share,
            v.stats.separated
        )
    })
}

/// M and C = (element dashpots) + a₀M + a₁K, with the Rayleigh coefficients (a₀, a₁).
fn mass_and_damping(
    asm: &Assembler,
    built: &Built,
    rayleigh: Option<&deck::RayleighSpec>,
) -> (fe_core::SpMat, fe_core::SpMat, (f64, f64)) {
    let (a0, a1) = rayleigh.map_or((0.0, 0.0), |r| r.coefficients());
    let m = asm.assemble(&built.model, Coeffs::MASS);
    let c = asm.assemble(
        &built.model,
        Coeffs {
            m: a0,
            c: 1.0,
            k: a1,
        },
    );
    (m, c, (a0, a1))
}

/// How an analysis runs besides what the deck says: checkpoints and restarts.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Write a checkpoint of a direct-integration transient analysis every this many
    /// steps (`<out>/<analysis>.checkpoint`, removed when the analysis completes).
    pub checkpoint_every: Option<usize>,
    /// Resume a transient analysis from its checkpoint in `out`, when there is one.
    pub restart: bool,
    /// SHA-256 of the deck text (hex): checkpoints carry it and a restart checks it.
    pub deck_hash: String,
}

/// Runs one analysis of a validated deck; transient histories are streamed into `out`.
pub fn run_one(
    d: &Deck,
    a: &Analysis,
    out: Option<&std::path::Path>,
) -> Result<AnalysisResult, RunError> {
    run_one_with(d, a, out, &RunOptions::default())
}

/// [`run_one`] with checkpoints and restarts.
pub fn run_one_with(
    d: &Deck,
    a: &Analysis,
    out: Option<&std::path::Path>,
    opts: &RunOptions,
) -> Result<AnalysisResult, RunError> {
    let name = a.name().to_string();
    let failed = |(kind, message): (Failure, String)| RunError {
        analysis: a.name().to_string(),
        kind,
        message,
    };
    let fail = |message: String| failed((Failure::Model, message));
    let built = deck::build(d, a.layers());
    let fe = |e: FeError| fail(e.to_string());
    let dofs = DofMap::build(&built.model).map_err(fe)?;
    let asm = Assembler::new(&built.model, &dofs).map_err(fe)?;
    let size = ModelSize {
        nodes: built.model.nodes.len(),
        elements: built.model.elements.len(),
        dofs: dofs.n_eq(),
        nnz: asm.nnz(),
    };
    let k = asm.assemble(&built.model, Coeffs::STIFFNESS);
    let mut warnings = Vec::new();
    let outcome = match a {
        Analysis::WheelsetOscillation { .. } | Analysis::Hunting { .. } => {
            return Err(fail(
                "wheelset analyses have no structure: `vbi run` runs them (vbi::lateral)".into(),
            ))
        }
        Analysis::Modal {
            modes: Some(n),
            damped: true,
            ..
        } => {
            let m = asm.assemble(&built.model, Coeffs::MASS);
            let c = asm.assemble(&built.model, Coeffs::DAMPING);
            let all = eigen::damped::damped_modes(&k, &m, &c)
                .map_err(|e| failed(solve_failure(&built, &dofs, e)))?;
            let n = *n as usize;
            let last = all
                .iter()
                .filter(|d| !d.over_damped())
                .nth(n.saturating_sub(1))
                .map_or(f64::INFINITY, |d| d.omega());
            let kept: Vec<_> = all.into_iter().filter(|d| d.omega() <= last).collect();
            if kept.iter().filter(|d| !d.over_damped()).count() < n {
                warnings.push(format!(
                    "fewer than {n} oscillating modes: the others are over-damped"
                ));
            }
            Outcome::DampedModal(kept)
        }
        Analysis::Modal {
            modes,
            band_hz,
            method,
            shift,
            ..
        } => {
            let m = asm.assemble(&built.model, Coeffs::MASS);
            let req = match (modes, band_hz) {
                (Some(n), _) => ModeRequest::Lowest(*n as usize),
                (None, Some(b)) => ModeRequest::Band {
                    f_lo: b[0],
                    f_hi: b[1],
                },
                (None, None) => unreachable!("validated: modes or band_hz"),
            };
            let mut opts = EigenOptions {
                method: match method {
                    MethodSpec::Auto => EigenMethod::Auto,
                    MethodSpec::Dense => EigenMethod::Dense,
                    MethodSpec::Lanczos => EigenMethod::Lanczos,
                },
                ..Default::default()
            };
            if let Some(s) = shift {
                opts.shift = *s;
                opts.auto_shift = false;
            }
            let modes = eigen::solve(&k, &m, req, &opts)
                .map_err(|e| failed(solve_failure(&built, &dofs, e)))?;
            if modes.is_empty() {
                return Err(fail(
                    "no natural frequency lies in the requested band".into(),
                ));
            }
            if modes.condition_estimate > eigen::ILL_CONDITIONED {
                warnings.push(format!(
                    "ill-conditioned model: ω²_max/ω²_min ≈ {:.2e}; the lowest frequencies carry a relative round-off error of about {:.0e}. Use longer elements (the condition number grows like N⁴).",
                    modes.condition_estimate,
                    modes.condition_estimate * f64::EPSILON
                ));
            }
            if let (Some(out), true) = (out, d.output.as_ref().is_some_and(|o| o.vtk)) {
                let shapes: Vec<(f64, Vec<f64>)> = modes
                    .omega()
                    .into_iter()
                    .enumerate()
                    .map(|(j, w)| (w, modes.shapes.col(j).iter().copied().collect()))
                    .collect();
                crate::vtk::write_modes(
                    &crate::vtk::Geometry::new(&built, &dofs),
                    out,
                    &name,
                    &shapes,
                )
                .map_err(|e| {
                    failed((
                        Failure::Output,
                        format!(
                            "cannot write the mode shapes' VTK in {}: {e}",
                            out.display()
                        ),
                    ))
                })?;
            }
            Outcome::Modal(modes)
        }
        Analysis::Transient {
            dt,
            duration,
            integrator,
            beta,
            gamma,
            alpha,
            rho_inf,
            rayleigh,
            output_every,
            points,
            speed,
            daf,
            modes,
            modal_damping,
            static_correction,
            layer_points,
            trains,
            contact,
            controller,
            moving_train,
            acceleration_cutoff_hz,
            spectra,
            ..
        } => {
            use crate::transient::{DeckLoads, HistoryWriter, Probe};
            use solvers::transient::{AlphaParams, LoadHistory, System, TimeGrid};
            let out =
                out.ok_or_else(|| fail("a transient analysis needs an output folder".into()))?;
            // a restart: the interrupted run's state, its files set aside for the writers
            let ckpt = crate::checkpoint::path(out, &name);
            let direct = *integrator != IntegratorSpec::Modal;
            let resume = match opts.restart && direct {
                true => crate::checkpoint::read(&ckpt, &opts.deck_hash, &name)
                    .map_err(|e| failed((Failure::Output, e)))?,
                false => None,
            };
            let streams = [
                format!("{name}_history.csv"),
                format!("{name}_vehicle.csv"),
                format!("{name}_control.csv"),
                format!("{name}.pvd"),
            ];
            if let Some((step, _)) = &resume {
                // on the terminal only: the results equal an uninterrupted run's
                eprintln!(
                    "analysis \"{name}\": resumed from its checkpoint at step {step} (t = {} s)",
                    *step as f64 * dt
                );
                for f in &streams {
                    crate::stream::set_aside(&out.join(f)).map_err(|e| {
                        failed((
                            Failure::Output,
                            format!("cannot restart in {}: {e}", out.display()),
                        ))
                    })?;
                }
            }
            let (m, c, (a0, a1)) = mass_and_damping(&asm, &built, rayleigh.as_ref());
            let params = match integrator {
                IntegratorSpec::Newmark | IntegratorSpec::Modal => Ok(AlphaParams::newmark(
                    beta.unwrap_or(0.25),
                    gamma.unwrap_or(0.5),
                )),
                IntegratorSpec::Hht => AlphaParams::hht(alpha.unwrap_or(-0.05)),
                IntegratorSpec::GeneralizedAlpha => {
                    AlphaParams::generalized_alpha(rho_inf.unwrap_or(0.8))
                }
            }
            .map_err(|e| fail(e.to_string()))?;
            // modal superposition needs proportional damping: no element dashpots
            if *integrator == IntegratorSpec::Modal
                && asm
                    .assemble(&built.model, Coeffs::DAMPING)
                    .val()
                    .iter()
                    .any(|&v| v != 0.0)
            {
                return Err(fail(
                    "the model has element dashpots (non-proportional damping): modal superposition covers modal and Rayleigh damping only; use a direct integrator".into(),
                ));
            }
            let steps = (duration / dt).round().max(1.0) as usize;
            let mut loads =
                DeckLoads::with_train(d, &built, &dofs, *speed, moving_train.as_deref());
            warnings.extend(sampling_warnings(d, *dt, &loads));
            if loads.has_moving() && loads.crossing_time() > duration + 0.5 * dt {
                warnings.push(format!(
                    "the moving loads leave the structure at t = {:.4} s, after the end of the run ({duration} s)",
                    loads.crossing_time()
                ));
            }
            let probes: Vec<Probe> = points
                .iter()
                .map(|p| Probe::new(&built, &dofs, p))
                .collect();
            let file = format!("{name}_history.csv");
            let io = |e: std::io::Error| {
                failed((
                    Failure::Output,
                    format!("cannot write {}: {e}", out.join(&file).display()),
                ))
            };
            let layer_probes = layer_points
                .iter()
                .map(|p| crate::transient::LayerProbe::new(d, &built, &dofs, p))
                .collect();
            let filter =
                acceleration_cutoff_hz.and_then(|fc| crate::transient::LowPass::new(fc, *dt));
            let mut writer = HistoryWriter::create(
                &out.join(&file),
                probes,
                layer_probes,
                *output_every as usize,
                filter,
            )
            .map_err(io)?;
            let zeros = vec![0.0; dofs.n_eq()];
            let sys = System {
                nonlinear: Some(solvers::transient::Nonlinear {
                    model: &built.model,
                    asm: &asm,
                    tol: 1e-10,
                    max_iter: 25,
                }),
                k: &k,
                m: &m,
                c: &c,
            };
            let grid = TimeGrid { dt: *dt, steps };
            let mut vehicle = None;
            let mut control = None;
            let vtk_every = d
                .output
                .as_ref()
                .filter(|o| o.vtk)
                .map(|o| o.vtk_every.unwrap_or(*output_every) as usize);
            let mut series = match vtk_every {
                Some(every) => Some(
                    crate::vtk::Series::create(
                        crate::vtk::Geometry::new(&built, &dofs),
                        out,
                        &name,
                        every,
                    )
                    .map_err(|e| {
                        failed((
                            Failure::Output,
                            format!("cannot write the VTK series in {}: {e}", out.display()),
                        ))
                    })?,
                ),
                None => None,
            };
            let frames = series.as_ref().zip(d.track.as_ref()).map(|(s, t)| {
                let z = built
                    .beams
                    .iter()
                    .find(|b| b.name == t.rail)
                    .map_or(0.0, |b| b.z);
                crate::vtk::VehicleFrames::new(s, z)
            });
            let mut progress = crate::transient::Progress::new(&name, steps);
            let mut stop = crate::interrupt::Check;
            let mut list: Vec<&mut dyn solvers::transient::StepObserver> =
                vec![&mut writer, &mut progress, &mut stop];
            if let Some(s) = series.as_mut() {
                list.push(s);
            }
            let mut obs = crate::transient::Observers(list);
            let res = match (integrator, modes) {
                (IntegratorSpec::Modal, Some(nm)) => {
                    let req = eigen::ModeRequest::Lowest((*nm as usize).min(dofs.n_eq()));
                    let md = eigen::solve(&k, &m, req, &EigenOptions::default())
                        .map_err(|e| failed(solve_failure(&built, &dofs, e)))?;
                    // ζ_j = ζ_modal + a₀/(2ω_j) + a₁ω_j/2 (Rayleigh, Chopra 2012, Eq. 11.4.6)
                    let zeta: Vec<f64> = md
                        .omega()
                        .iter()
                        .map(|&w| {
                            modal_damping.unwrap_or(0.0)
                                + if w > 0.0 {
                                    a0 / (2.0 * w) + a1 * w / 2.0
                                } else {
                                    0.0
                                }
                        })
                        .collect();
                    let corr = static_correction.then_some(&k);
                    solvers::modal_superposition::integrate_modal(
                        &md, &zeta, grid, &mut loads, corr, &mut obs,
                    )
                }
                _ => {
                    let mut tc = match trains.is_empty() {
                        true => None,
                        false => {
                            let vfile = format!("{name}_vehicle.csv");
                            Some(
                                crate::train::TrackCoupling::new(
                                    d,
                                    &built,
                                    &dofs,
                                    trains,
                                    *speed,
                                    *duration,
                                    *contact,
                                    &out.join(&vfile),
                                    vfile,
                                    *output_every as usize,
                                    frames,
                                )
                                .map_err(fail)?,
                            )
                        }
                    };
                    let mut ctl = match controller {
                        None => None,
                        Some(c) => {
                            let cfile = format!("{name}_control.csv");
                            Some(
                                crate::control::LayerController::new(
                                    d,
                                    c,
                                    &built,
                                    &dofs,
                                    &k,
                                    &m,
                                    *dt,
                                    &out.join(&cfile),
                                    cfile,
                                    *output_every as usize,
                                )
                                .map_err(fail)?,
                            )
                        }
                    };
                    let mut sink = |step: usize, record: &[u8]| {
                        crate::checkpoint::write(&ckpt, &opts.deck_hash, &name, step, record)
                    };
                    let r = solvers::transient::integrate_coupled(
                        sys,
                        params,
                        grid,
                        &zeros,
                        &zeros,
                        &mut loads,
                        &mut obs,
                        solvers::transient::Hooks {
                            coupling: tc
                                .as_mut()
                                .map(|t| t as &mut dyn solvers::coupled::PointCoupling),
                            controller: ctl
                                .as_mut()
                                .map(|c| c as &mut dyn solvers::transient::Controller),
                            checkpoints: opts.checkpoint_every.map(|every| {
                                solvers::transient::Checkpoints {
                                    every: every.max(1),
                                    sink: &mut sink,
                                }
                            }),
                            resume: resume.as_ref().map(|r| r.1.as_slice()),
                        },
                    );
                    if let Some(tc) = tc {
                        vehicle = Some(tc.finish().map_err(io)?);
                    }
                    if let Some(c) = ctl {
                        control = Some(c.finish().map_err(io)?);
                    }
                    r
                }
            };
            drop(obs);
            let res = res.map_err(|e| failed(transient_failure(&built, &dofs, e)));
            let (mut peaks, layer_peaks) = writer.finish().map_err(io)?;
            res?;
            // complete: no restart needed, nothing left aside
            let _ = std::fs::remove_file(&ckpt);
            for f in &streams {
                crate::stream::drop_aside(&out.join(f));
            }
            let spectra = match spectra {
                true => Some(crate::spectrum::write(out, &name, &out.join(&file)).map_err(fail)?),
                false => None,
            };
            if *daf {
                // quasi-static response K u = f(t) at every step: the reference of the DAF
                let mut fac = solvers::SymmetricFactor::analyze(k.symbolic())
                    .map_err(|e| fail(e.to_string()))?;
                fac.factor(k.as_ref())
                    .map_err(|e| failed(solve_failure(&built, &dofs, e)))?;
                let probes: Vec<Probe> = points
                    .iter()
                    .map(|p| Probe::new(&built, &dofs, p))
                    .collect();
                let mut f = vec![0.0; dofs.n_eq()];
                let mut max = vec![0.0f64; probes.len()];
                for step in 0..=steps {
                    loads.load_into(step as f64 * dt, &mut f);
                    let n = f.len();
                    fac.solve_in_place(faer::MatMut::from_column_major_slice_mut(&mut f, n, 1));
                    for (mx, p) in max.iter_mut().zip(&probes) {
                        *mx = mx.max(p.value(&f).abs());
                    }
                }
                for (pk, mx) in peaks.iter_mut().zip(max) {
                    pk.static_abs_max = Some(mx);
                }
            }
            if let Some(v) = &vehicle {
                warnings.extend(contact_warning(v, steps));
            }
            Outcome::Transient(Box::new(TransientResult {
                steps,
                dt: *dt,
                history_csv: file,
                peaks,
                layer_peaks,
                vehicle,
                control,
                spectra,
            }))
        }
        Analysis::FrequencyResponse {
            omega_rad_s,
            omega_range_rad_s,
            rayleigh,
            points,
            ..
        } => {
            use crate::transient::Probe;
            use faer::c64;
            use faer::linalg::solvers::Solve;
            use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
            use faer::sparse::SparseColMat;
            let out =
                out.ok_or_else(|| fail("a frequency response needs an output folder".into()))?;
            let (m, c, _) = mass_and_damping(&asm, &built, rayleigh.as_ref());
            let omegas: Vec<f64> = match (omega_rad_s, omega_range_rad_s) {
                (Some(list), _) => list.clone(),
                (None, Some([from, to, count])) => {
                    let n = *count as usize;
                    (0..n)
                        .map(|i| from + (to - from) * i as f64 / (n.max(2) - 1) as f64)
                        .collect()
                }
                (None, None) => unreachable!("validated: omega_rad_s or omega_range_rad_s"),
            };
            let f = asm.load_vector(&built.model, &dofs).map_err(fe)?;
            let rhs = faer::Mat::<c64>::from_fn(f.len(), 1, |i, _| c64::new(f[i], 0.0));
            let probes: Vec<Probe> = points
                .iter()
                .map(|p| Probe::new(&built, &dofs, p))
                .collect();
            let pattern = k
                .symbolic()
                .to_owned()
                .map_err(|e| fail(format!("{e:?}")))?;
            let symbolic = SymbolicLu::try_new(k.symbolic())
                .map_err(|e| fail(format!("sparse LU analysis: {e:?}")))?;
            let mut csv = String::from("omega_rad_s,freq_hz");
            for p in &probes {
                csv.push_str(&format!(",{0}_amp_m,{0}_phase_rad", p.name));
            }
            csv.push('\n');
            let mut peaks: Vec<(f64, f64)> = vec![(0.0, 0.0); probes.len()];
            let (mut re, mut im) = (vec![0.0; f.len()], vec![0.0; f.len()]);
            for &w in &omegas {
                // (K − Ω²M + iΩC) U = F on the shared pattern
                let vals: Vec<c64> = k
                    .val()
                    .iter()
                    .zip(m.val())
                    .zip(c.val())
                    .map(|((kv, mv), cv)| c64::new(kv - w * w * mv, w * cv))
                    .collect();
                let a = SparseColMat::new(pattern.clone(), vals);
                let lu = Lu::try_new_with_symbolic(symbolic.clone(), a.as_ref())
                    .map_err(|e| fail(format!("the dynamic stiffness is singular at Ω = {w} rad/s (an undamped resonance?): {e:?}")))?;
                let u = lu.solve(&rhs);
                for i in 0..f.len() {
                    (re[i], im[i]) = (u[(i, 0)].re, u[(i, 0)].im);
                }
                csv.push_str(&format!("{w:e},{:e}", w / std::f64::consts::TAU));
                for (p, pk) in probes.iter().zip(peaks.iter_mut()) {
                    let z = c64::new(p.value(&re), p.value(&im));
                    if !(z.re.is_finite() && z.im.is_finite()) {
                        return Err(fail(format!("the response is not finite at Ω = {w} rad/s")));
                    }
                    if z.norm() > pk.0 {
                        *pk = (z.norm(), w);
                    }
                    csv.push_str(&format!(",{:e},{:e}", z.norm(), z.arg()));
                }
                csv.push('\n');
            }
            let file = format!("{name}_frf.csv");
            crate::output::write_atomic(&out.join(&file), &csv).map_err(|e| {
                failed((
                    Failure::Output,
                    format!("cannot write {}: {e}", out.join(&file).display()),
                ))
            })?;
            Outcome::FrequencyResponse(FrequencyResult {
                csv: file,
                count: omegas.len(),
                peaks: probes
                    .iter()
                    .zip(peaks)
                    .map(|(p, (a, w))| (p.name.clone(), a, w))
                    .collect(),
            })
        }
        Analysis::Static { .. } => {
            let f = asm.load_vector(&built.model, &dofs).map_err(fe)?;
            if f.iter().all(|&v| v == 0.0) {
                warnings
                    .push("the deck has no load on a free DOF: the displacements are zero".into());
            }
            let u = solvers::statics::solve(&k, &f)
                .map_err(|e| failed(solve_failure(&built, &dofs, e)))?;
            Outcome::Static(u)
        }
    };
    Ok(AnalysisResult {
        name,
        built,
        dofs,
        size,
        outcome,
        warnings,
    })
}
