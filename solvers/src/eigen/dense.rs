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
    let _seq = super::Sequential::hold();
    let kd = k.to_dense();
    let md = m.to_dense();
    let l = md
        .llt(Side::Lower)
        .map_err(|_| {
            SolveError::NotPositiveDefinite(
                "the mass matrix is not positive definite (a DOF without mass); use the lanczos method".into(),
            )
        })?
        .L()
        .to_owned();
    let a = &kd - &md * faer::Scale(sigma);
    let a_llt = a.llt(Side::Lower).map_err(|_| {
        SolveError::NotPositiveDefinite(format!(
            "K − σM is not positive definite at σ = {sigma} rad²/s²: the shift must lie below the lowest eigenvalue, and the structure must not be a mechanism"
        ))
    })?;
    let x = a_llt.solve(&l);
    let c = l.transpose() * &x;
    // symmetrise against round-off before the symmetric solver reads one triangle
    let c = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (c[(i, j)] + c[(j, i)]));
    let e = c
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| SolveError::NoConvergence(format!("dense symmetric eigen: {e:?}")))?;
    let mut phi = e.U().to_owned();
    l.transpose().solve_upper_triangular_in_place(phi.as_mut());
    // θ ascending ⇒ λ descending: walk from the top
    let order: Vec<usize> = (0..n).rev().filter(|&i| e.S()[i] > 0.0).collect();
    let lam: Vec<f64> = order.iter().map(|&i| sigma + 1.0 / e.S()[i]).collect();
    let keep: Vec<usize> = match req {
        ModeRequest::Lowest(c) => (0..c.min(lam.len())).collect(),
        ModeRequest::Band { f_lo, f_hi } => {
            let w = |f: f64| (2.0 * std::f64::consts::PI * f).powi(2);
            (0..lam.len())
                .filter(|&i| lam[i] >= w(f_lo) && lam[i] <= w(f_hi))
                .collect()
        }
    };
    Ok(Modes {
        omega2: keep.iter().map(|&i| lam[i]).collect(),
        shapes: Mat::from_fn(n, keep.len(), |r, j| phi[(r, order[keep[j]])]),
        method: "dense",
        sturm: None,
        max_backward_error: 0.0,
        condition_estimate: 0.0,
        lanczos_steps: 0,
    })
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
