//! Runs a deck's analyses: build the model, number the DOFs, assemble once, solve.

use crate::deck::{self, Analysis, Built, Deck, MethodSpec};
use fe_core::{Assembler, Coeffs, DofMap, FeError};
use solvers::eigen::{self, EigenMethod, EigenOptions, ModeRequest, Modes};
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

/// A failed analysis: which one, and why, in the user's terms.
#[derive(Debug, thiserror::Error)]
#[error("analysis \"{analysis}\" failed: {message}")]
pub struct RunError {
    /// The analysis name.
    pub analysis: String,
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

fn solve_error(built: &Built, dofs: &DofMap, e: SolveError) -> String {
    match e {
        SolveError::Singular { equation } => format!(
            "the structure is singular (a mechanism: missing supports or a DOF without stiffness) at {}",
            describe_equation(built, dofs, equation)
        ),
        e => e.to_string(),
    }
}

/// Runs one analysis of a validated deck.
pub fn run_one(d: &Deck, a: &Analysis) -> Result<AnalysisResult, RunError> {
    let name = a.name().to_string();
    let fail = |message: String| RunError {
        analysis: name.clone(),
        message,
    };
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
                .map_err(|e| fail(solve_error(&built, &dofs, e)))?;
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
            Outcome::Modal(modes)
        }
        Analysis::Static { .. } => {
            let f = asm.load_vector(&built.model, &dofs).map_err(fe)?;
            if f.iter().all(|&v| v == 0.0) {
                warnings
                    .push("the deck has no load on a free DOF: the displacements are zero".into());
            }
            let u =
                solvers::statics::solve(&k, &f).map_err(|e| fail(solve_error(&built, &dofs, e)))?;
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
