//! Dense generalized symmetric eigen solver in shift-inverted form.
//!
//! With M = LLᵀ and A = K − σM (positive definite for σ below the spectrum), the pencil
//! K φ = λ M φ becomes the standard symmetric problem C y = θ y with
//! C = Lᵀ A⁻¹ L, θ = 1/(λ − σ), φ = L⁻ᵀ y, so φᵀ M φ = yᵀ y = 1 (Golub and Van Loan 2013,
//! §8.7.2, applied to the inverted pencil). The lowest modes are the largest θ, so their
//! accuracy is governed by ε·θ_max and not by the stiffest mode. (The direct reduction
//! L⁻¹ K L⁻ᵀ was tried first: on the 400-DOF double beam of seed Case 1, whose ω² span
//! 1e9, faer 0.24.4's `self_adjoint_eigen` returned eigenvectors with a relative residual
//! of 3.5e-4 and a wrong ω₁; `solvers/tests` keeps that model as a regression test.)

use super::{ModeRequest, Modes};
use crate::SolveError;
use faer::linalg::solvers::Solve;
use faer::{Mat, Side};
use fe_core::SpMat;

/// Every eigenpair of the dense pencil, then the requested subset.
pub fn solve(k: &SpMat, m: &SpMat, req: ModeRequest, sigma: f64) -> Result<Modes, SolveError> {
    let n = k.nrows();
    super::sequential();
    let kd = k.to_dense();
    let md = m.to_dense();
    let Ok(m_llt) = md.llt(Side::Lower) else {
        return singular_mass(&kd, &md, req, sigma);
    };
    let l = m_llt.L().to_owned();
    let a = &kd - &md * faer::Scale(sigma);
    let a_llt = a.llt(Side::Lower).map_err(|_| shift_error(sigma))?;
    let x = a_llt.solve(&l);
    let c = l.transpose() * &x;
    let e = symmetric_eigen(&c)?;
    let mut phi = e.U().to_owned();
    l.transpose().solve_upper_triangular_in_place(phi.as_mut());
    // θ ascending ⇒ λ descending: walk from the top
    let order: Vec<usize> = (0..n).rev().filter(|&i| e.S()[i] > 0.0).collect();
    let lam: Vec<f64> = order.iter().map(|&i| sigma + 1.0 / e.S()[i]).collect();
    Ok(chosen(req, &lam, n, |r, j| phi[(r, order[j])]))
}

/// The pencil with a singular (positive semi-definite) M, DOFs without mass: with
/// K − σM = LLᵀ, M φ = θ (K − σM) φ becomes C y = θ y, C = L⁻¹ M L⁻ᵀ, φ = L⁻ᵀ y /√θ
/// (so φᵀMφ = 1), λ = σ + 1/θ. Only rank M eigenvalues are finite; the others are
/// θ = 0 up to round-off (ε θ_max), so the rank M largest θ are kept, the rank counted
/// from M's eigenvalues above n ε ‖M‖.
fn singular_mass(
    kd: &Mat<f64>,
    md: &Mat<f64>,
    req: ModeRequest,
    sigma: f64,
) -> Result<Modes, SolveError> {
    let n = kd.nrows();
    let a = kd - md * faer::Scale(sigma);
    let l = a
        .llt(Side::Lower)
        .map_err(|_| shift_error(sigma))?
        .L()
        .to_owned();
    // C = L⁻¹ M L⁻ᵀ: two triangular solves
    let mut x = md.clone();
    l.solve_lower_triangular_in_place(x.as_mut());
    let mut c = x.transpose().to_owned();
    l.solve_lower_triangular_in_place(c.as_mut());
    let e = symmetric_eigen(&c)?;
    let mass = symmetric_eigen(md)?;
    let top = (0..n).map(|i| mass.S()[i].abs()).fold(0.0, f64::max);
    let rank = (0..n)
        .filter(|&i| mass.S()[i] > n as f64 * f64::EPSILON * top)
        .count();
    let order: Vec<usize> = (0..n)
        .rev()
        .take(rank)
        .filter(|&i| e.S()[i] > 0.0)
        .collect();
    let lam: Vec<f64> = order.iter().map(|&i| sigma + 1.0 / e.S()[i]).collect();
    if let ModeRequest::Lowest(c) = req {
        if c > lam.len() {
            return Err(SolveError::BadRequest(format!(
            "{c} modes requested but the model has {} finite ones: rank M = {rank} of {n} DOFs (DOFs without mass, as the rotations under translational lumping, have none)",
            lam.len()
        )));
        }
    }
    let mut phi = e.U().to_owned();
    l.transpose().solve_upper_triangular_in_place(phi.as_mut());
    Ok(chosen(req, &lam, n, |r, j| {
        let i = order[j];
        phi[(r, i)] / e.S()[i].sqrt()
    }))
}

/// The eigen decomposition of a symmetric matrix, symmetrised against round-off before
/// the solver reads one triangle.
fn symmetric_eigen(
    c: &Mat<f64>,
) -> Result<faer::linalg::solvers::SelfAdjointEigen<f64>, SolveError> {
    let n = c.nrows();
    let c = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (c[(i, j)] + c[(j, i)]));
    c.self_adjoint_eigen(Side::Lower)
        .map_err(|e| SolveError::NoConvergence(format!("dense symmetric eigen: {e:?}")))
}

/// K − σM not positive definite at the shift.
fn shift_error(sigma: f64) -> SolveError {
    SolveError::NotPositiveDefinite(format!(
        "K − σM is not positive definite at σ = {sigma} rad²/s²: the shift must lie below the lowest eigenvalue, and the structure must not be a mechanism"
    ))
}

/// The requested modes of the eigenvalues `lam` (ascending) of an n-DOF model, mode j's
/// shape entry r given by `shape(r, j)`.
fn chosen(req: ModeRequest, lam: &[f64], n: usize, shape: impl Fn(usize, usize) -> f64) -> Modes {
    let keep: Vec<usize> = match req {
        ModeRequest::Lowest(c) => (0..c.min(lam.len())).collect(),
        ModeRequest::Band { f_lo, f_hi } => {
            let w = |f: f64| (2.0 * std::f64::consts::PI * f).powi(2);
            (0..lam.len())
                .filter(|&i| lam[i] >= w(f_lo) && lam[i] <= w(f_hi))
                .collect()
        }
    };
    Modes {
        omega2: keep.iter().map(|&i| lam[i]).collect(),
        shapes: Mat::from_fn(n, keep.len(), |r, j| shape(r, keep[j])),
        method: "dense",
        sturm: None,
        max_backward_error: 0.0,
        condition_estimate: 0.0,
        lanczos_steps: 0,
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_problems::bar;
    use super::*;

    #[test]
    fn dense_reproduces_the_discrete_bar_spectrum() {
        // exact discrete eigenvalues to 1e-11 relative (round-off of a 60×60 reduction)
        let (k, m, exact) = bar(60);
        let modes = solve(&k, &m, ModeRequest::Lowest(60), -1.0).unwrap();
        for (l, e) in modes.omega2.iter().zip(&exact) {
            assert!((l - e).abs() < 1e-11 * e, "{l} vs {e}");
        }
        let x = modes.shapes.col(3);
        let mx = &m * x;
        assert!(((x.transpose() * &mx) - 1.0).abs() < 1e-12);
    }
}
