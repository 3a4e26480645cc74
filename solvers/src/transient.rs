//! Direct time integration of M ü + C u̇ + K u = f(t) by the generalized-α family.
//!
//! Generalized-α (Chung and Hulbert 1993) balances the equation at intermediate times:
//! M a_{n+1−αm} + C v_{n+1−αf} + K u_{n+1−αf} = f_{n+1−αf}, with x_{n+1−α} =
//! (1 − α) x_{n+1} + α x_n and the Newmark updates u_{n+1} = u_n + Δt v_n +
//! Δt²[(½ − β) a_n + β a_{n+1}], v_{n+1} = v_n + Δt[(1 − γ) a_n + γ a_{n+1}]. Newmark-β is
//! αm = αf = 0 (average acceleration β = ¼, γ = ½; linear acceleration β = ⅙); HHT-α
//! (Hilber, Hughes and Taylor 1977) is αm = 0, αf = −α with α ∈ [−⅓, 0].
//!
//! The effective matrix H = (1 − αm) M + (1 − αf) γΔt C + (1 − αf) βΔt² K is constant
//! for a linear system and a fixed Δt: it is factored once. A step is then one
//! forward/back substitution and three sparse matrix–vector products into preallocated
//! buffers: nothing is allocated per step.

use crate::{SolveError, SymmetricFactor};
use faer::sparse::linalg::matmul::sparse_dense_matmul;
use faer::{Accum, MatMut, MatRef, Par};
use fe_core::SpMat;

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
    pub fn hht(alpha: f64) -> Result<Self, SolveError> {
        if !(-1.0 / 3.0..=0.0).contains(&alpha) {
            return Err(SolveError::BadRequest(format!(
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

    /// Generalized-α with spectral radius ρ∞ ∈ [0, 1] at infinite frequency (Chung and
    /// Hulbert 1993, Eqs. 25 and 17): αm = (2ρ∞ − 1)/(ρ∞ + 1), αf = ρ∞/(ρ∞ + 1),
    /// γ = ½ − αm + αf, β = ¼(1 − αm + αf)².
    pub fn generalized_alpha(rho_inf: f64) -> Result<Self, SolveError> {
        if !(0.0..=1.0).contains(&rho_inf) {
            return Err(SolveError::BadRequest(format!(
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

/// The load vector over the equations at a time.
pub trait LoadHistory {
    /// Writes f(t) (N, N·m) into `f` (every entry).
    fn load_into(&mut self, t: f64, f: &mut [f64]);
}

/// Receives the state after each step (for output).
pub trait StepObserver {
    /// Called at t = 0 (step 0) and after every step; an error stops the run.
    fn observe(
        &mut self,
        step: usize,
        t: f64,
        u: &[f64],
        v: &[f64],
        a: &[f64],
    ) -> Result<(), String>;
}

/// Why a transient run stopped.
#[derive(Debug, thiserror::Error)]
pub enum TransientError {
    /// Setting up (factorisation, parameters) failed.
    #[error(transparent)]
    Setup(#[from] SolveError),
    /// The solution stopped being finite.
    #[error("the solution is not finite at step {step} (t = {time} s): the run diverged (time step beyond the stability limit, or an unstable model)")]
    NotFinite {
        /// Step number.
        step: usize,
        /// Time (s).
        time: f64,
    },
    /// The observer (output) failed.
    #[error("output failed at step {step} (t = {time} s): {message}")]
    Output {
        /// Step number.
        step: usize,
        /// Time (s).
        time: f64,
        /// The cause.
        message: String,
    },
}

/// Linear system matrices.
#[derive(Copy, Clone, Debug)]
pub struct LinearSystem<'a> {
    /// Stiffness K.
    pub k: &'a SpMat,
    /// Mass M (positive definite).
    pub m: &'a SpMat,
    /// Damping C (same pattern).
    pub c: &'a SpMat,
}

/// y ← y + s·A x (sparse), allocation-free.
fn axpy(y: &mut [f64], a: &SpMat, x: &[f64], s: f64) {
    let n = y.len();
    sparse_dense_matmul(
        MatMut::from_column_major_slice_mut(y, n, 1),
        Accum::Add,
        a.as_ref(),
        MatRef::from_column_major_slice(x, x.len(), 1),
        s,
        Par::Seq,
    );
}

/// A uniform time grid: `steps` steps of `dt` (s) from t = 0.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct TimeGrid {
    /// Time step Δt (s).
    pub dt: f64,
    /// Number of steps.
    pub steps: usize,
}

/// Integrates from (u0, v0) at t = 0 over `grid`; a0 from the equation of motion.
/// Returns the number of steps taken.
pub fn integrate(
    sys: LinearSystem,
    p: AlphaParams,
    grid: TimeGrid,
    u0: &[f64],
    v0: &[f64],
    loads: &mut dyn LoadHistory,
    obs: &mut dyn StepObserver,
) -> Result<usize, TransientError> {
    let (n, dt, steps) = (u0.len(), grid.dt, grid.steps);
    if !(dt.is_finite() && dt > 0.0) {
        return Err(
            SolveError::BadRequest(format!("time step must be positive, found {dt}")).into(),
        );
    }
    let (mut u, mut v) = (u0.to_vec(), v0.to_vec());
    let mut f_old = vec![0.0; n];
    let mut f_new = vec![0.0; n];
    let mut rhs = vec![0.0; n];
    let mut tmp = vec![0.0; n];
    // a0 = M⁻¹ (f0 − C v0 − K u0)
    loads.load_into(0.0, &mut f_old);
    rhs.copy_from_slice(&f_old);
    axpy(&mut rhs, sys.c, &v, -1.0);
    axpy(&mut rhs, sys.k, &u, -1.0);
    let mut mfac = SymmetricFactor::analyze(sys.m.symbolic())?;
    mfac.factor(sys.m.as_ref())?;
    mfac.solve_in_place(MatMut::from_column_major_slice_mut(&mut rhs, n, 1));
    let mut a = rhs.clone();
    drop(mfac);
    // H = (1 − αm) M + (1 − αf) γΔt C + (1 − αf) βΔt² K on the shared pattern
    let (cm, cc, ck) = (
        1.0 - p.alpha_m,
        (1.0 - p.alpha_f) * p.gamma * dt,
        (1.0 - p.alpha_f) * p.beta * dt * dt,
    );
    let mut h = sys.k.clone();
    for (((hv, kv), mv), cv) in h
        .val_mut()
        .iter_mut()
        .zip(sys.k.val())
        .zip(sys.m.val())
        .zip(sys.c.val())
    {
        *hv = cm * mv + cc * cv + ck * kv;
    }
    let mut fac = SymmetricFactor::analyze(h.symbolic())?;
    fac.factor(h.as_ref())?;
    obs.observe(0, 0.0, &u, &v, &a)
        .map_err(|message| TransientError::Output {
            step: 0,
            time: 0.0,
            message,
        })?;
    let af = p.alpha_f;
    for step in 1..=steps {
        let t = step as f64 * dt;
        loads.load_into(t, &mut f_new);
        // rhs = f_{n+1−αf} − αm M a_n − C[(1−αf) ṽ + αf v_n] − K[(1−αf) ũ + αf u_n]
        for i in 0..n {
            rhs[i] = (1.0 - af) * f_new[i] + af * f_old[i];
        }
        axpy(&mut rhs, sys.m, &a, -p.alpha_m);
        for i in 0..n {
            tmp[i] = v[i] + (1.0 - af) * (1.0 - p.gamma) * dt * a[i];
        }
        axpy(&mut rhs, sys.c, &tmp, -1.0);
        for i in 0..n {
            tmp[i] = u[i] + (1.0 - af) * (dt * v[i] + (0.5 - p.beta) * dt * dt * a[i]);
        }
        axpy(&mut rhs, sys.k, &tmp, -1.0);
        fac.solve_in_place(MatMut::from_column_major_slice_mut(&mut rhs, n, 1));
        // rhs now holds a_{n+1}
        let mut finite = true;
        for i in 0..n {
            let an = rhs[i];
            u[i] += dt * v[i] + dt * dt * ((0.5 - p.beta) * a[i] + p.beta * an);
            v[i] += dt * ((1.0 - p.gamma) * a[i] + p.gamma * an);
            a[i] = an;
            finite &= u[i].is_finite() && v[i].is_finite() && an.is_finite();
        }
        if !finite {
            return Err(TransientError::NotFinite { step, time: t });
        }
        std::mem::swap(&mut f_old, &mut f_new);
        obs.observe(step, t, &u, &v, &a)
            .map_err(|message| TransientError::Output {
                step,
                time: t,
                message,
            })?;
    }
    Ok(steps)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eigen::test_problems::bar;

    struct NoLoad;
    impl LoadHistory for NoLoad {
        fn load_into(&mut self, _t: f64, f: &mut [f64]) {
            f.fill(0.0);
        }
    }

    /// Records ½vᵀMv + ½uᵀKu, or u at one DOF.
    struct Energy<'a> {
        k: &'a SpMat,
        m: &'a SpMat,
        e: Vec<f64>,
    }
    impl StepObserver for Energy<'_> {
        fn observe(
            &mut self,
            _s: usize,
            _t: f64,
            u: &[f64],
            v: &[f64],
            _a: &[f64],
        ) -> Result<(), String> {
            let q = |a: &SpMat, x: &[f64]| {
                let mut y = vec![0.0; x.len()];
                axpy(&mut y, a, x, 1.0);
                0.5 * y.iter().zip(x).map(|(p, q)| p * q).sum::<f64>()
            };
            self.e.push(q(self.m, v) + q(self.k, u));
            Ok(())
        }
    }

    #[test]
    fn average_acceleration_conserves_energy_of_free_vibration() {
        // trapezoidal rule: discrete energy is an exact invariant of undamped linear
        // systems; round-off drift over 1e4 steps must stay below 1e-10 relative
        let (k, m, _) = bar(50);
        let c = k.clone() * faer::Scale(0.0);
        let n = 50;
        let u0: Vec<f64> = (0..n).map(|i| ((i + 1) as f64 * 0.37).sin()).collect();
        let v0 = vec![0.0; n];
        let mut obs = Energy {
            k: &k,
            m: &m,
            e: Vec::new(),
        };
        integrate(
            LinearSystem {
                k: &k,
                m: &m,
                c: &c,
            },
            AlphaParams::newmark(0.25, 0.5),
            TimeGrid {
                dt: 1e-3,
                steps: 10_000,
            },
            &u0,
            &v0,
            &mut NoLoad,
            &mut obs,
        )
        .unwrap();
        let e0 = obs.e[0];
        let drift = obs
            .e
            .iter()
            .map(|e| (e - e0).abs() / e0)
            .fold(0.0, f64::max);
        assert!(drift < 1e-10, "energy drift {drift:e}");
    }

    struct Tip(Vec<f64>, usize);
    impl StepObserver for Tip {
        fn observe(
            &mut self,
            _s: usize,
            _t: f64,
            u: &[f64],
            _v: &[f64],
            _a: &[f64],
        ) -> Result<(), String> {
            self.0.push(u[self.1]);
            Ok(())
        }
    }

    #[test]
    fn second_order_convergence_in_the_time_step() {
        // SDOF-like: the bar started in its first mode vibrates as u = φ cos ω₁t. Error at
        // t = 1.37 s for Δt = T/40, T/80, T/160: observed order in [1.9, 2.1] for Newmark
        // (average acceleration), HHT (α = −0.1) and generalized-α (ρ∞ = 0.6)
        let (k, m, exact) = bar(20);
        let c = k.clone() * faer::Scale(0.0);
        let n = 20;
        let w1 = exact[0].sqrt();
        let h = 1.0 / 21.0;
        let phi: Vec<f64> = (0..n)
            .map(|i| ((i + 1) as f64 * std::f64::consts::PI * h).sin())
            .collect();
        let t_end = 1.37; // not at an extremum of cos ω₁t, where the phase error would not show
        for params in [
            AlphaParams::newmark(0.25, 0.5),
            AlphaParams::hht(-0.1).unwrap(),
            AlphaParams::generalized_alpha(0.6).unwrap(),
        ] {
            let mut errs = Vec::new();
            for div in [40.0, 80.0, 160.0] {
                let dt0 = 2.0 * std::f64::consts::PI / w1 / div;
                let steps = (t_end / dt0).round() as usize;
                let dt = t_end / steps as f64;
                let mut obs = Tip(Vec::new(), n / 2);
                integrate(
                    LinearSystem {
                        k: &k,
                        m: &m,
                        c: &c,
                    },
                    params,
                    TimeGrid { dt, steps },
                    &phi,
                    &vec![0.0; n],
                    &mut NoLoad,
                    &mut obs,
                )
                .unwrap();
                let exact_u = phi[n / 2] * (w1 * t_end).cos();
                errs.push((obs.0.last().unwrap() - exact_u).abs());
            }
            for p in errs.windows(2) {
                let order = (p[0] / p[1]).log2();
                assert!(
                    (1.9..=2.1).contains(&order),
                    "{params:?}: order {order} ({errs:?})"
                );
            }
        }
    }

    #[test]
    fn divergence_is_reported_with_step_and_time() {
        // Newmark with γ = ½, β = 0 (explicit central difference in a) beyond Δt = 2/ω_max
        let (k, m, exact) = bar(30);
        let c = k.clone() * faer::Scale(0.0);
        let dt = 2.0 / exact.last().unwrap().sqrt() * 1.5;
        let u0: Vec<f64> = (0..30)
            .map(|i| if i % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let mut obs = Tip(Vec::new(), 3);
        let e = integrate(
            LinearSystem {
                k: &k,
                m: &m,
                c: &c,
            },
            AlphaParams::newmark(0.0, 0.5),
            TimeGrid { dt, steps: 100_000 },
            &u0,
            &vec![0.0; 30],
            &mut NoLoad,
            &mut obs,
        )
        .unwrap_err();
        match e {
            TransientError::NotFinite { step, time } => {
                assert!(step > 1 && (time - step as f64 * dt).abs() < 1e-12)
            }
            e => panic!("{e}"),
        }
    }
}
