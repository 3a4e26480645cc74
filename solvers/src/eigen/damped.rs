//! Complex eigenvalues of the damped system M ü + C u̇ + K u = 0 (state-space form).
//!
//! With u = φ e^{λt} and z = (u, u̇): S z = λ z, S = [[0, I], [−M⁻¹K, −M⁻¹C]] (Tisseur and
//! Meerbergen 2001, §3.4), solved densely in the inverted form S⁻¹. An oscillating mode is a conjugate pair
//! λ = −ξω ± iω_D with the undamped-like frequency ω = |λ|, the damped frequency
//! ω_D = Im λ and the damping ratio ξ = −Re λ/|λ|; an over-damped mode gives real λ.

use crate::SolveError;
use faer::linalg::solvers::Solve;
use faer::{Mat, Side};
use fe_core::SpMat;

/// One eigenvalue of the damped system, from the upper half plane.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct DampedMode {
    /// λ (1/s): Re λ ≤ 0 is minus the decay rate, Im λ ≥ 0 the damped frequency.
    pub lambda: faer::c64,
}

impl DampedMode {
    /// ω = |λ| (rad/s).
    pub fn omega(&self) -> f64 {
        self.lambda.norm()
    }

    /// Damped frequency ω_D = Im λ (rad/s), 0 when over-damped.
    pub fn damped_frequency(&self) -> f64 {
        if self.over_damped() {
            0.0
        } else {
            self.lambda.im
        }
    }

    /// ξ = −Re λ / |λ| (1 for a real λ < 0).
    pub fn damping_ratio(&self) -> f64 {
        -self.lambda.re / self.lambda.norm()
    }

    /// Whether λ is real (to 1e-9 relative).
    pub fn over_damped(&self) -> bool {
        self.lambda.im.abs() <= 1e-9 * self.lambda.norm()
    }
}

/// Largest model (equations) solved by the dense state-space method.
pub const DENSE_STATE_SPACE_LIMIT: usize = 2000;

/// Every eigenvalue of the state-space matrix with Im λ ≥ 0, sorted by |λ| (real λ of
/// over-damped modes included once each).
pub fn damped_modes(k: &SpMat, m: &SpMat, c: &SpMat) -> Result<Vec<DampedMode>, SolveError> {
    let n = k.nrows();
    if n > DENSE_STATE_SPACE_LIMIT {
        return Err(SolveError::BadRequest(format!(
            "damped (complex) modes are computed densely up to {DENSE_STATE_SPACE_LIMIT} DOFs; the model has {n}"
        )));
    }
    // one thread: the same bits on any thread count (issue 25, D15)
    super::sequential();
    // Inverted form T = S⁻¹ = [[−K⁻¹C, −K⁻¹M], [I, 0]], eigenvalues μ = 1/λ: the lowest
    // modes dominate, so their absolute error is ε‖T‖ ≈ ε/ω_min instead of ε·ω²_max
    // (the direct S carries M⁻¹K, whose norm ω²_max swamps the low modes: 2e-5 relative
    // error at 12.6 rad/s on a 100-element double beam). K must be invertible.
    let kl = k.to_dense().llt(Side::Lower).map_err(|_| {
        SolveError::NotPositiveDefinite(
            "damped modes need a positive definite K (no rigid-body modes)".into(),
        )
    })?;
    let kc = kl.solve(c.to_dense());
    let km = kl.solve(m.to_dense());
    let mut t = Mat::<f64>::zeros(2 * n, 2 * n);
    for i in 0..n {
        t[(n + i, i)] = 1.0;
        for j in 0..n {
            t[(i, j)] = -kc[(i, j)];
            t[(i, n + j)] = -km[(i, j)];
        }
    }
    let mu = t
        .eigenvalues()
        .map_err(|e| SolveError::NoConvergence(format!("state-space eigenvalues: {e:?}")))?;
    let ev: Vec<faer::c64> = mu
        .into_iter()
        .filter(|m| m.norm() > 0.0)
        .map(|m| faer::c64::new(1.0, 0.0) / m)
        .collect();
    let mut out: Vec<DampedMode> = ev
        .into_iter()
        // the upper half plane; a real λ (over-damped) has its round-off imaginary part dropped
        .filter(|l| l.im >= -1e-9 * l.norm())
        .map(|l| DampedMode {
            lambda: if l.im <= 1e-9 * l.norm() {
                faer::c64::new(l.re, 0.0)
            } else {
                l
            },
        })
        .collect();
    out.sort_by(|a, b| a.omega().total_cmp(&b.omega()));
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eigen::test_problems::bar;

    #[test]
    fn rayleigh_damped_poles_match_the_analytic_ones() {
        // C = a₀M + a₁K: λ = −ξω ± iω√(1 − ξ²), ξ = a₀/(2ω) + a₁ω/2 (Chopra 2012, Eq. 11.4.6)
        let (k, m, exact) = bar(30);
        let (a0, a1) = (0.3, 1e-4);
        let mut c = k.clone();
        for ((cv, kv), mv) in c.val_mut().iter_mut().zip(k.val()).zip(m.val()) {
            *cv = a0 * mv + a1 * kv;
        }
        let modes = damped_modes(&k, &m, &c).unwrap();
        for (dm, lam) in modes.iter().zip(&exact).take(10) {
            let w = lam.sqrt();
            let xi = a0 / (2.0 * w) + a1 * w / 2.0;
            assert!((dm.omega() - w).abs() < 1e-9 * w, "{dm:?} vs {w}");
            assert!(
                (dm.damping_ratio() - xi).abs() < 1e-9,
                "{} vs {xi}",
                dm.damping_ratio()
            );
            assert!((dm.damped_frequency() - w * (1.0 - xi * xi).sqrt()).abs() < 1e-9 * w);
        }
    }
}
