//! The generalized-α family of one-step time integrators (shared by the structure and
//! the vehicles that ride on it, so both advance with the same rule).

use crate::FeError;

/// Parameters of the generalized-α family.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct AlphaParams {
    /// α_m (weight of a_n in the inertia term).
    pub alpha_m: f64,
    /// α_f (weight of the old state in the elastic, damping and load terms).
    pub alpha_f: f64,
    /// Newmark β.
    pub beta: f64,
    /// Newmark γ.
    pub gamma: f64,
}

impl AlphaParams {
    /// Newmark-β with the given β and γ (average acceleration: ¼, ½).
    pub fn newmark(beta: f64, gamma: f64) -> Self {
        Self {
            alpha_m: 0.0,
            alpha_f: 0.0,
            beta,
            gamma,
        }
    }

    /// HHT-α, α ∈ [−⅓, 0]: γ = ½ − α, β = (1 − α)²/4.
    pub fn hht(alpha: f64) -> Result<Self, FeError> {
        if !(-1.0 / 3.0..=0.0).contains(&alpha) {
            return Err(FeError::BadParameter(format!(
                "HHT α must lie in [−1/3, 0], found {alpha}"
            )));
        }
        Ok(Self {
            alpha_m: 0.0,
            alpha_f: -alpha,
            beta: (1.0 - alpha).powi(2) / 4.0,
            gamma: 0.5 - alpha,
        })
    }

    /// The Newmark predictors at t_{n+1} (the state with a_{n+1} = 0):
    /// ũ = u + Δt v + (½ − β)Δt² a, ṽ = v + (1 − γ)Δt a, for one DOF's (u, v, a) at t_n.
    #[inline]
    pub fn predict(&self, dt: f64, (u, v, a): (f64, f64, f64)) -> (f64, f64) {
        (
            u + dt * v + (0.5 - self.beta) * dt * dt * a,
            v + (1.0 - self.gamma) * dt * a,
        )
    }

    /// The predictors at the balance point t_{n+1−αf}:
    /// ũ_f = u + (1 − αf)[Δt v + (½ − β)Δt² a], ṽ_f = v + (1 − αf)(1 − γ)Δt a; the state
    /// there is ũ_f + (1 − αf)βΔt² a_{n+1}, ṽ_f + (1 − αf)γΔt a_{n+1}.
    #[inline]
    pub fn predict_balance(&self, dt: f64, (u, v, a): (f64, f64, f64)) -> (f64, f64) {
        let af = self.alpha_f;
        (
            u + (1.0 - af) * (dt * v + (0.5 - self.beta) * dt * dt * a),
            v + (1.0 - af) * (1.0 - self.gamma) * dt * a,
        )
    }

    /// The Newmark increments of a step from (v_n, a_n) to a_{n+1}:
    /// Δu = Δt v_n + Δt²[(½ − β) a_n + β a_{n+1}], Δv = Δt[(1 − γ) a_n + γ a_{n+1}].
    #[inline]
    pub fn increments(&self, dt: f64, (v, a, a1): (f64, f64, f64)) -> (f64, f64) {
        (
            dt * v + dt * dt * ((0.5 - self.beta) * a + self.beta * a1),
            dt * ((1.0 - self.gamma) * a + self.gamma * a1),
        )
    }

    /// Generalized-α with spectral radius ρ∞ ∈ [0, 1] at infinite frequency (Chung and
    /// Hulbert 1993, Eqs. 25 and 17): αm = (2ρ∞ − 1)/(ρ∞ + 1), αf = ρ∞/(ρ∞ + 1),
    /// γ = ½ − αm + αf, β = ¼(1 − αm + αf)².
    pub fn generalized_alpha(rho_inf: f64) -> Result<Self, FeError> {
        if !(0.0..=1.0).contains(&rho_inf) {
            return Err(FeError::BadParameter(format!(
                "ρ∞ must lie in [0, 1], found {rho_inf}"
            )));
        }
        let am = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0);
        let af = rho_inf / (rho_inf + 1.0);
        Ok(Self {
            alpha_m: am,
            alpha_f: af,
            beta: 0.25 * (1.0 - am + af).powi(2),
            gamma: 0.5 - am + af,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rules_are_exact_for_constant_acceleration_and_agree_with_each_other() {
        // under a constant a every member gives the exact kinematics Δu = Δt v + ½Δt² a,
        // Δv = Δt a; the predictors plus the a_{n+1} terms give the same state (1e-15)
        let (dt, u, v, a) = (0.01, 0.3, -1.2, 9.81);
        for p in [
            AlphaParams::newmark(0.25, 0.5),
            AlphaParams::newmark(1.0 / 6.0, 0.5),
            AlphaParams::hht(-0.1).unwrap(),
            AlphaParams::generalized_alpha(0.6).unwrap(),
        ] {
            let (du, dv) = p.increments(dt, (v, a, a));
            assert!((du - (dt * v + 0.5 * dt * dt * a)).abs() < 1e-15);
            assert!((dv - dt * a).abs() < 1e-15);
            let (ut, vt) = p.predict(dt, (u, v, a));
            assert!((ut + p.beta * dt * dt * a - (u + du)).abs() < 1e-15);
            assert!((vt + p.gamma * dt * a - (v + dv)).abs() < 1e-15);
            let (uf, vf) = p.predict_balance(dt, (u, v, a));
            let w = 1.0 - p.alpha_f;
            assert!((uf + w * p.beta * dt * dt * a - (u + w * du)).abs() < 1e-15);
            assert!((vf + w * p.gamma * dt * a - (v + w * dv)).abs() < 1e-15);
        }
    }
}
