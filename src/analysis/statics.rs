//! Linear statics.

use super::{Outcome, Run, RunError};
use crate::deck::Analysis;

/// Linear statics K u = f under the deck's loads.
pub(super) fn run(run: &Run, warnings: &mut Vec<String>) -> Result<Outcome, RunError> {
    let Analysis::Static { .. } = run.a else {
        return Err(run.fail("not a static analysis".into()));
    };
    let f = run
        .asm
        .load_vector(&run.built.model, &run.dofs)
        .map_err(|e| run.fail(e.to_string()))?;
    if f.iter().all(|&v| v == 0.0) {
        warnings.push("the deck has no load on a free DOF: the displacements are zero".into());
    }
    let members = super::MemberForces::new(&run.asm, &run.built, (0.0, 0.0));
    let internal = members.elementwise().internal();
    let u = solvers::statics::solve_refined(&run.k, &f, Some(&internal))
        .map_err(|e| run.solve_failed(e))?;
    nonlinear_branches(run, &u, &f)?;
    Ok(Outcome::Static(u))
}

/// Linear statics solves K u = f with the nonlinear elements on their initial branch (a
/// bilinear spring compressed). When the solution leaves that branch somewhere (a
/// stretched `k_tension` spring), the nonlinear internal force differs from K u by more
/// than round-off and the static answer would be wrong: refused, with the size of the
/// misfit (a transient with Newton iterations follows the branches).
fn nonlinear_branches(run: &Run, u: &[f64], f: &[f64]) -> Result<(), RunError> {
    if !run.asm.has_nonlinear() {
        return Ok(());
    }
    let mut misfit = vec![0.0; u.len()];
    let zeros = vec![0.0; u.len()];
    run.asm
        .add_nonlinear_force_change(&run.built.model, 0.0, u, &zeros, &mut misfit);
    let norm = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>().sqrt();
    let (m, fref) = (norm(&misfit), norm(f));
    if m > 1e-12 * fref.max(f64::MIN_POSITIVE) {
        return Err(run.fail(format!(
            "the static solution stretches bilinear springs (`k_tension`) off their compression branch (internal-force misfit {m:.3e} N against loads of {fref:.3e} N): linear statics cannot represent them; a transient analysis follows the branches by Newton iterations"
        )));
    }
    Ok(())
}
