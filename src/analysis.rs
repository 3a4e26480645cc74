//! Runs a deck's analyses: build the model, number the DOFs, assemble once, solve.

use crate::deck::{self, Analysis, Built, Deck};
use fe_core::{Assembler, Coeffs, DofMap, FeError};
use solvers::eigen::Modes;
use solvers::transient::TransientError;
use solvers::SolveError;

mod frequency;
mod modal;
mod record;
mod statics;
mod transient;
mod vehicle_modes;

pub use record::{PointRecord, Record};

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
    /// The Newton iterations, when the model has nonlinear elements.
    pub newton: Option<solvers::transient::NewtonStats>,
    /// Each beam's extremes of uz, My, Vz along it over the run, and their CSV.
    pub envelopes: (Vec<crate::envelope::BeamExtremes>, String),
    /// The same of the quasi-static response K u = f(t), when the DAF was asked for.
    pub static_envelopes: Option<(Vec<crate::envelope::BeamExtremes>, String)>,
    /// The pads' and layers' force extremes (per deck spring row and layer) and their
    /// CSVs, when the model has any.
    pub part_forces: Option<PartForcesResult>,
    /// Each support reaction's place and extremes ((least, t), (greatest, t); N or
    /// N·m, the support's force on the beam along the DOF), and their CSV, when the
    /// beams have supports.
    pub reactions: Option<(Vec<crate::reactions::Extremes>, String)>,
    /// The modes of a run by modal superposition (`integrator = "modal"`).
    pub modal: Option<ModalUse>,
    /// The round-off of a direct integration's products and solves.
    pub roundoff: Option<Roundoff>,
}

/// How a direct integration answered round-off (issue 26; docs/time-integration.md):
/// the assembled products' estimate (the forces from their deformations of the members
/// whose share exceeds `solvers::transient::ASSEMBLED_UP_TO`, with their count) and the
/// solve's.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Roundoff {
    /// The products K u, C v.
    pub products: solvers::transient::ProductRoundoff,
    /// The members whose forces came from their deformations.
    pub members: usize,
    /// The step's solve and its refinements.
    pub solve: solvers::transient::SolveRoundoff,
}

/// The modes a transient by modal superposition used: their frequencies (Hz), whether
/// the static correction was added, and with trains the truncation's estimate from as
/// many modes again (`solvers::modal_superposition::TruncationEstimate`) with the count
/// of all the modes run.
#[derive(Clone, Debug, PartialEq)]
pub struct ModalUse {
    /// f_j (Hz) of the modes used.
    pub freq_hz: Vec<f64>,
    /// Whether the mode-acceleration static correction was added.
    pub static_correction: bool,
    /// The estimate and the number of modes run (used and estimating).
    pub estimate: Option<(solvers::modal_superposition::TruncationEstimate, usize)>,
}

/// The force extremes of the pads (per deck `[[spring]]`, compression positive, N) and
/// of the layers (q, N/m), and the CSV of each.
#[derive(Debug)]
pub struct PartForcesResult {
    /// Per spring row: name, (least, its x), (greatest, its x).
    pub pads: Vec<crate::envelope::PartExtremes>,
    /// Per layer: the same.
    pub layers: Vec<crate::envelope::PartExtremes>,
    /// The pads' and the layers' CSV.
    pub csv: (String, String),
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

/// Each element's kind and the largest diagonal of its K_e (finite and positive only).
fn element_scales(built: &Built) -> Vec<(&'static str, f64)> {
    let scale = |e: &dyn fe_core::Element| {
        let n = e.dofs().len();
        let mut ke = faer::Mat::<f64>::zeros(n, n);
        e.stiffness(ke.as_mut());
        (0..n).map(|i| ke[(i, i)].abs()).fold(0.0, f64::max)
    };
    built
        .model
        .elements
        .iter()
        .map(|e| (e.kind(), scale(e.as_ref())))
        .filter(|(_, v)| *v > 0.0 && v.is_finite())
        .collect()
}

/// When the elements' stiffnesses (the largest diagonal of each element's K_e) span more
/// than [`STIFFNESS_SPREAD_LIMIT`], the likelier cause of a "singular" factor (issue 25,
/// D21: a layer of k = 1e30 N/m² was called a mechanism): the spread and the element kinds
/// at its ends. Empty otherwise.
fn stiffness_spread(built: &Built) -> String {
    let sized = element_scales(built);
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

/// The advice for an ill-conditioned model (ω²_max/ω²_min beyond
/// `solvers::eigen::ILL_CONDITIONED`). Refined meshes raise ω²_max like N⁴, so the advice
/// is longer elements, unless a layer, spring or mass element is stiffer than every beam
/// element (the largest diagonal of K_e): that part then sets ω²_max, and longer elements
/// would not help (issue 25, D21: a layer of k = 1e20 N/m² was met with "use longer
/// elements").
pub(crate) fn conditioning_advice(built: &Built) -> String {
    let sized = element_scales(built);
    let stiffest = |beam: bool| {
        sized
            .iter()
            .copied()
            .filter(|(kind, _)| (*kind == "beam") == beam)
            .max_by(|a, b| a.1.total_cmp(&b.1))
    };
    match (stiffest(false), stiffest(true)) {
        (Some(part), Some(beam)) if part.1 > beam.1 => format!(
            "The stiffest part is a {} element (K_e diagonal {:.3e} against the beams' largest {:.3e}): it sets ω²_max, not the element count; check its stiffness and its units.",
            part.0, part.1, beam.1
        ),
        _ => "Use longer elements (the condition number grows like N⁴).".into(),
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
            }
            | deck::Load::Nodal {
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

/// The stiffness of the elements with rigid modes (the beams) formed element by element
/// from their deformations in the time loop (issue 26, `fe_core::DeformationForces`):
/// the members, and K and C = a₀M + C_e + a₁K without their stiffness.
pub(crate) struct MemberForces {
    forces: fe_core::DeformationForces,
    k_rest: fe_core::SpMat,
    c_rest: fe_core::SpMat,
    a1: f64,
}

impl MemberForces {
    /// The model's members with the Rayleigh coefficients (a₀, a₁).
    pub(crate) fn new(asm: &Assembler, built: &Built, a01: (f64, f64)) -> Self {
        Self::of(
            fe_core::DeformationForces::new(&built.model, asm),
            asm,
            built,
            a01,
        )
    }

    /// The members `forces` holds, with the Rayleigh coefficients (a₀, a₁).
    pub(crate) fn of(
        forces: fe_core::DeformationForces,
        asm: &Assembler,
        built: &Built,
        (a0, a1): (f64, f64),
    ) -> Self {
        let without =
            |coeffs| asm.assemble_without_stiffness_of(&built.model, coeffs, forces.members());
        let (k_rest, c_rest) = (
            without(Coeffs::STIFFNESS),
            without(Coeffs {
                m: a0,
                c: 1.0,
                k: a1,
            }),
        );
        Self {
            forces,
            k_rest,
            c_rest,
            a1,
        }
    }

    /// How many members form their forces from their deformations.
    pub(crate) fn count(&self) -> usize {
        self.forces.members().len()
    }

    /// The time loop's view of them.
    pub(crate) fn elementwise(&self) -> solvers::transient::Elementwise<'_> {
        solvers::transient::Elementwise {
            forces: &self.forces,
            k_rest: &self.k_rest,
            c_rest: &self.c_rest,
            a1: self.a1,
        }
    }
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
    /// Plausibility warnings are errors (`vbi run --strict`).
    pub strict: bool,
    /// No progress bars and no tables on stdout (`vbi run --quiet`; the cases of a sweep,
    /// which has one bar for all of them, run quiet); warnings and errors still go to
    /// stderr.
    pub quiet: bool,
    /// Tell the model size, steps and wall time of every analysis (`vbi run --verbose`).
    pub verbose: bool,
}

/// Runs one analysis of a validated deck; transient histories are streamed into `out`.
pub fn run_one(
    d: &Deck,
    a: &Analysis,
    out: Option<&std::path::Path>,
) -> Result<AnalysisResult, RunError> {
    run_one_with(d, a, out, &RunOptions::default())
}

/// What the analyses of one deck run share: the built model, its numbering, the
/// assembler and K, where outputs go and the run options.
pub(crate) struct Run<'a> {
    d: &'a Deck,
    a: &'a Analysis,
    name: String,
    built: Built,
    dofs: DofMap,
    asm: Assembler,
    k: fe_core::SpMat,
    out: Option<&'a std::path::Path>,
    opts: &'a RunOptions,
}

impl Run<'_> {
    /// A failure of kind `kind` of this analysis.
    fn failed(&self, (kind, message): (Failure, String)) -> RunError {
        RunError {
            analysis: self.a.name().to_string(),
            kind,
            message,
        }
    }

    /// A model failure of this analysis.
    fn fail(&self, message: String) -> RunError {
        self.failed((Failure::Model, message))
    }

    /// A failed solve of this analysis, with the equation it names described.
    fn solve_failed(&self, e: SolveError) -> RunError {
        self.failed(solve_failure(&self.built, &self.dofs, e))
    }
}

/// Where the analyses of one `vbi run` write and how they run.
#[derive(Copy, Clone)]
pub struct Context<'a> {
    /// The validated deck.
    pub deck: &'a Deck,
    /// The output folder.
    pub out: &'a std::path::Path,
    /// Checkpoints and restarts.
    pub opts: &'a RunOptions,
    /// The shard (i of n) of the speed sweeps this run takes, if any.
    pub shard: Option<(usize, usize)>,
}

/// What a finished analysis leaves for the run: its summary.json entry, the table
/// printed for it, its warnings and the typed record the study reads.
#[derive(Debug)]
pub struct Finished {
    /// The summary.json entry.
    pub entry: serde_json::Value,
    /// The text printed for it.
    pub table: String,
    /// Warnings for the user.
    pub warnings: Vec<String>,
    /// The results the study reads.
    pub record: Record,
}

/// One type of analysis: what `vbi run` does with an analysis of the deck. The
/// structure's analyses (modal, static, frequency response, transient) share one
/// implementation over [`run_one_with`]; speed sweeps and wheelset analyses have
/// their own.
pub trait AnalysisType: Sync {
    /// Runs `a`, writing its files into `ctx.out`.
    fn run(&self, ctx: &Context, a: &Analysis) -> Result<Finished, RunError>;

    /// Whether a shard of a sharded run takes its share of it (speed sweeps); the
    /// other analyses run in the first shard only.
    fn sharded(&self) -> bool {
        false
    }
}

/// The type of analysis `a`.
pub fn type_of(a: &Analysis) -> &'static dyn AnalysisType {
    match a {
        Analysis::Transient {
            speeds_kmh: Some(_),
            ..
        } => &crate::sweep::SpeedSweep,
        Analysis::WheelsetOscillation { .. } | Analysis::Hunting { .. } => {
            &crate::lateral::WheelsetAnalysis
        }
        Analysis::Modal {
            vehicle: Some(_), ..
        } => &vehicle_modes::VehicleModes,
        _ => &Structural,
    }
}

/// The analyses of the assembled structure.
struct Structural;

impl AnalysisType for Structural {
    fn run(&self, ctx: &Context, a: &Analysis) -> Result<Finished, RunError> {
        let r = run_one_with(ctx.deck, a, Some(ctx.out), ctx.opts)?;
        let entry = crate::output::write_analysis(ctx.out, &r).map_err(|e| RunError {
            analysis: r.name.clone(),
            kind: Failure::Output,
            message: format!("cannot write its results in {}: {e}", ctx.out.display()),
        })?;
        Ok(Finished {
            entry,
            table: crate::output::table(&r),
            record: Record::from(&r),
            warnings: r.warnings,
        })
    }
}

/// A structural analysis' solver: the outcome on the built model, with its warnings.
type Solver = fn(&Run, &mut Vec<String>) -> Result<Outcome, RunError>;

/// The solver of a structural analysis.
fn solver(a: &Analysis) -> Result<Solver, String> {
    Ok(match a {
        Analysis::WheelsetOscillation { .. } | Analysis::Hunting { .. } => {
            return Err(
                "wheelset analyses have no structure: `vbi run` runs them (vbi::lateral)".into(),
            )
        }
        Analysis::Modal {
            modes: Some(_),
            damped: true,
            ..
        } => modal::damped,
        Analysis::Modal { .. } => modal::undamped,
        Analysis::Transient { .. } => transient::run,
        Analysis::FrequencyResponse { .. } => frequency::run,
        Analysis::Static { .. } => statics::run,
    })
}

/// [`run_one`] with checkpoints and restarts.
pub fn run_one_with(
    d: &Deck,
    a: &Analysis,
    out: Option<&std::path::Path>,
    opts: &RunOptions,
) -> Result<AnalysisResult, RunError> {
    let fail = |message: String| RunError {
        analysis: a.name().to_string(),
        kind: Failure::Model,
        message,
    };
    let solve = solver(a).map_err(fail)?;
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
    let run = Run {
        d,
        a,
        name: a.name().to_string(),
        built,
        dofs,
        asm,
        k,
        out,
        opts,
    };
    let mut warnings = Vec::new();
    let outcome = solve(&run, &mut warnings)?;
    Ok(AnalysisResult {
        name: run.name,
        built: run.built,
        dofs: run.dofs,
        size,
        outcome,
        warnings,
    })
}
