//! Dense generalized symmetric eigen solver by Cholesky reduction.
//!
//! M = LLᵀ, C = L⁻¹ K L⁻ᵀ, C y = λ y, φ = L⁻ᵀ y, so φᵀ M φ = yᵀ y = 1
//! (Golub and Van Loan 2013, Algorithm 8.7.1).

use super::{ModeRequest, Modes};
use crate::SolveError;
use faer::{Mat, Side};
use fe_core::SpMat;

/// Every eigenpair of the dense pencil, then the requested subset.
pub fn solve(k: &SpMat, m: &SpMat, req: ModeRequest) -> Result<Modes, SolveError> {
    let n = k.nrows();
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
    let mut c = kd;
    l.solve_lower_triangular_in_place(c.as_mut());
    let mut c = c.transpose().to_owned();
    l.solve_lower_triangular_in_place(c.as_mut());
    // symmetrise against round-off before the symmetric solver reads one triangle
    let c = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (c[(i, j)] + c[(j, i)]));
    let e = c
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| SolveError::NoConvergence(format!("dense symmetric eigen: {e:?}")))?;
    let mut x = e.U().to_owned();
    l.transpose().solve_upper_triangular_in_place(x.as_mut());
    let lam: Vec<f64> = (0..n).map(|i| e.S()[i]).collect();
    let keep: Vec<usize> = match req {
        ModeRequest::Lowest(c) => (0..c.min(n)).collect(),
        ModeRequest::Band { f_lo, f_hi } => {
            let w = |f: f64| (2.0 * std::f64::consts::PI * f).powi(2);
            (0..n).filter(|&i| lam[i] >= w(f_lo) && lam[i] <= w(f_hi)).collect()
        }
    };
    Ok(Modes {
        omega2: keep.iter().map(|&i| lam[i]).collect(),
        shapes: Mat::from_fn(n, keep.len(), |r, j| x[(r, keep[j])]),
        method: "dense",
        sturm: None,
        max_residual: 0.0,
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
        // exact discrete eigenvalues to 1e-12 relative (round-off of a 60×60 reduction)
        let (k, m, exact) = bar(60);
        let modes = solve(&k, &m, ModeRequest::Lowest(60)).unwrap();
        for (l, e) in modes.omega2.iter().zip(&exact) {
            assert!((l - e).abs() < 1e-12 * e, "{l} vs {e}");
        }
        let x = modes.shapes.col(3);
        let mx = &m * x;
        assert!(((x.transpose() * &mx) - 1.0).abs() < 1e-12);
    }
}
