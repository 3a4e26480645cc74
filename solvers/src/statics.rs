//! Linear statics: K u = f.

use crate::transient::InternalForces;
use crate::{SolveError, SymmetricFactor};
use faer::MatMut;
use fe_core::SpMat;

/// Solves K u = f for a symmetric positive definite K. A mechanism (singular K) is
/// reported with the equation of the zero pivot; an indefinite K is an error.
pub fn solve(k: &SpMat, f: &[f64]) -> Result<Vec<f64>, SolveError> {
    solve_refined(k, f, None)
}

/// [`solve`], refined against K u as `internal` forms it (the beams element by element,
/// [`InternalForces::refine_static`]): the answer to the ε κ(K) ∝ (L/h)⁴ round-off of a
/// finely meshed beam.
pub fn solve_refined(
    k: &SpMat,
    f: &[f64],
    internal: Option<&InternalForces>,
) -> Result<Vec<f64>, SolveError> {
    let mut fac = SymmetricFactor::analyze(k.symbolic())?;
    fac.factor(k.as_ref())?;
    let inertia = fac.inertia();
    if inertia.negative > 0 {
        return Err(SolveError::NotPositiveDefinite(format!(
            "the stiffness matrix has {} negative pivots (negative stiffness in the model)",
            inertia.negative
        )));
    }
    let mut u = f.to_vec();
    let n = u.len();
    fac.solve_in_place(MatMut::from_column_major_slice_mut(&mut u, n, 1));
    if let Some(internal) = internal {
        internal.refine_static(&mut fac, f, &mut u, &mut vec![0.0; n]);
    }
    Ok(u)
}
