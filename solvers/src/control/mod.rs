//! Linear quadratic regulators for modal control.
//!
//! [`lqr`] solves the continuous algebraic Riccati equation AᵀP + PA − PBR⁻¹BᵀP + Q = 0 by
//! Kleinman's Newton iteration (Kleinman 1968, IEEE TAC 13(1):114–115): from a
//! stabilising gain K₀, solve the Lyapunov equation (A − BKᵢ)ᵀPᵢ + Pᵢ(A − BKᵢ) + Q +
//! KᵢᵀRKᵢ = 0 (Kronecker form, dense) and set Kᵢ₊₁ = R⁻¹BᵀPᵢ; convergence is quadratic.
//! [`modal_gains`] is the seed's per-mode design (Eqs. 4-12 to 4-17). [`LayerControl`]
//! runs the laws on a layer in the time loop.

mod layer;

pub use layer::{ControlledMode, InForce, Law, LayerControl, LayerOperator, LayerSettings};

use crate::SolveError;
use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef};
use fe_core::SpMat;

/// Growth of the structure's energy, over the largest it held while the loads dominated,
/// beyond which a response fed by the control is called divergent (10³ in energy, about
/// 32 in amplitude).
pub const ENERGY_GROWTH_LIMIT: f64 = 1e3;

/// Share of the structure's energy the control must have fed in for a growth to be its.
pub const CONTROL_SHARE: f64 = 0.9;

/// The energy balance of a controlled structure: the net work of the control forces on
/// it, W_c = Σ Δt f_c·ṽ (the rectangle rule at the step's predicted velocity; W_c > 0 is
/// energy fed in), against its mechanical energy E = ½vᵀMv + ½uᵀKu (K of the nominal
/// layer), evaluated every `every` steps. For a passive structure dE/dt = f·v − vᵀCv, so
/// energy beyond what the loads bring must come from the control: a switching stiffness
/// does the work ½ΔK∫(w₁ − w₂)² dx at each switch, positive when it stiffens a deformed
/// layer (parametric excitation).
pub struct EnergyBalance {
    k: SpMat,
    m: SpMat,
    dt: f64,
    every: usize,
    /// Net work of the control forces so far (J).
    pub work: f64,
    /// Largest energy of the structure at an evaluation (J).
    pub energy_max: f64,
    /// Largest energy at an evaluation where the control had fed in less than half of it.
    reference: f64,
    ku: Vec<f64>,
    mv: Vec<f64>,
}

impl EnergyBalance {
    /// The balance of the structure (K, M), evaluated every `every` steps; its step
    /// Δt is set by [`EnergyBalance::set_dt`] before the first.
    pub fn new(k: &SpMat, m: &SpMat, every: usize) -> Self {
        let n = k.nrows();
        Self {
            k: k.clone(),
            m: m.clone(),
            dt: 0.0,
            every: every.max(1),
            work: 0.0,
            energy_max: 0.0,
            reference: 0.0,
            ku: vec![0.0; n],
            mv: vec![0.0; n],
        }
    }

    /// The time step Δt (s) the structure is stepped by.
    pub fn set_dt(&mut self, dt: f64) {
        self.dt = dt;
    }

    /// Adds the control power p = f_c·ṽ (W) over one step.
    pub fn add_power(&mut self, p: f64) {
        self.work += p * self.dt;
    }

    /// At step `step` (every `every` steps): E of the state (u, v); an error naming the
    /// energies when the control has fed in at least [`CONTROL_SHARE`] of an energy grown
    /// [`ENERGY_GROWTH_LIMIT`] times beyond its reference.
    pub fn check(&mut self, step: usize, u: &[f64], v: &[f64]) -> Result<(), String> {
        if !step.is_multiple_of(self.every) {
            return Ok(());
        }
        let e = crate::energy::energy((&self.k, &self.m), (u, v), (&mut self.ku, &mut self.mv));
        self.energy_max = self.energy_max.max(e);
        if self.work < 0.5 * e {
            self.reference = self.reference.max(e);
        }
        if self.reference > 0.0
            && e > ENERGY_GROWTH_LIMIT * self.reference
            && self.work >= CONTROL_SHARE * e
        {
            return Err(format!(
                "the structure's energy grew to {e:.3e} J, {:.1e} times the {:.3e} J it held while the loads dominated, and the control fed in {:.3e} J of it: the control law pumps energy into the structure (a switching layer stiffness does work ½ΔK∫(w₁ − w₂)²dx at each switch), with too little damping to remove it",
                e / self.reference,
                self.reference,
                self.work
            ));
        }
        Ok(())
    }

    /// The balance's state for a checkpoint: (work, largest energy, reference).
    pub fn state(&self) -> [f64; 3] {
        [self.work, self.energy_max, self.reference]
    }

    /// Restores [`EnergyBalance::state`].
    pub fn restore(&mut self, s: [f64; 3]) {
        [self.work, self.energy_max, self.reference] = s;
    }
}

/// The modal LQR force of the seed's per-mode design (Eq. 4-12): F = −g₁ T − g₂ Ṫ for the
/// modal coordinate and its rate (T, Ṫ) and the gains (g₁, g₂) of [`modal_gains`].
pub fn lqr_force((g1, g2): (f64, f64), (t, dt): (f64, f64)) -> f64 {
    -g1 * t - g2 * dt
}

/// The limits of a semi-active layer: the change of K and C over the current range,
/// ΔK_r = K_max − K_min (N/m²), ΔC_r = C_max − C_min (N·s/m²), the default current I₀ and
/// the largest I_m (A).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct LayerRange {
    /// ΔK_r (N/m²).
    pub dk: f64,
    /// ΔC_r (N·s/m²).
    pub dc: f64,
    /// I₀ (A).
    pub i0: f64,
    /// I_m (A).
    pub i_max: f64,
}

/// The seed's semi-active law (Eqs. 5-26 to 5-28): the layer change's modal force is
/// F_nc = H ΔK + J ΔC with H = −φᵀL u, J = −φᵀL v, and ΔK, ΔC grow linearly with the
/// current, so the current that makes it equal the LQR force F is
/// I = I₀ + I_m F/(H ΔK_r + J ΔC_r), clipped to [0, I_m]; I₀ when it is not finite
/// (digest §10 item 28).
pub fn semi_active_current(f: f64, (h, j): (f64, f64), r: LayerRange) -> f64 {
    let denom = h * r.dk + j * r.dc;
    let i = r.i0 + r.i_max * f / denom;
    if i.is_finite() {
        i.clamp(0.0, r.i_max)
    } else {
        r.i0
    }
}

/// The on–off law (seed §5.3): the full current I_m while the mode moves away from its
/// equilibrium (T Ṫ > 0), none otherwise.
pub fn on_off_current((t, dt): (f64, f64), i_max: f64) -> f64 {
    if t * dt > 0.0 {
        i_max
    } else {
        0.0
    }
}

/// y = A x (sparse, sequential), allocating nothing.
pub fn product(a: &SpMat, x: &[f64], y: &mut [f64]) {
    y.fill(0.0);
    crate::transient::axpy(y, a, x, 1.0);
}

/// The LQR of ż = Az + Bu with cost ∫ zᵀQz + uᵀRu: gain K (u = −Kz) and P.
pub fn lqr(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    k0: MatRef<'_, f64>,
) -> Result<(Mat<f64>, Mat<f64>), SolveError> {
    let n = a.nrows();
    let r_inv_bt = r.partial_piv_lu().solve(b.transpose());
    let mut k = k0.to_owned();
    let mut p = Mat::<f64>::zeros(n, n);
    for _ in 0..100 {
        let acl = a - b * &k;
        let rhs = -(q + k.transpose() * r * &k);
        // vec(AclᵀP + P Acl) = (I ⊗ Aclᵀ + Aclᵀ ⊗ I) vec(P)
        let mut big = Mat::<f64>::zeros(n * n, n * n);
        for i in 0..n {
            for j in 0..n {
                for l in 0..n {
                    big[(i + j * n, l + j * n)] += acl[(l, i)];
                    big[(i + j * n, i + l * n)] += acl[(l, j)];
                }
            }
        }
        let vec_rhs = Mat::<f64>::from_fn(n * n, 1, |i, _| rhs[(i % n, i / n)]);
        let x = big.partial_piv_lu().solve(&vec_rhs);
        let p_new = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (x[(i + j * n, 0)] + x[(j + i * n, 0)]));
        let k_new = &r_inv_bt * &p_new;
        let change = (&p_new - &p).norm_max() / p_new.norm_max().max(f64::MIN_POSITIVE);
        p = p_new;
        k = k_new;
        if !change.is_finite() {
            break;
        }
        if change < 1e-15 {
            return Ok((k, p));
        }
    }
    Err(SolveError::BadRequest(
        "the Riccati iteration did not converge (is the initial gain stabilising?)".into(),
    ))
}

/// The seed's modal LQR (Eqs. 4-12 to 4-17): mode state Z = (T, Ṫ), ż = [[0, 1], [−ω², 0]]Z
/// plus [0, 1]ᵀ F_c, weights Q = α diag(ω², 1) and R = β. The printed Riccati (4-15) with
/// its factor ½ is the standard one with R = 2β (digest §4.3), so the design uses 2β;
/// the gains (g₁, g₂) give F_c = −g₁T − g₂Ṫ.
pub fn modal_gains(omega: f64, alpha: f64, beta: f64) -> Result<(f64, f64), SolveError> {
    if !(omega > 0.0 && alpha > 0.0 && beta > 0.0) {
        return Err(SolveError::BadRequest(format!(
            "modal LQR needs ω > 0, α > 0 and β > 0, found {omega}, {alpha}, {beta}"
        )));
    }
    let a = faer::mat![[0.0, 1.0], [-omega * omega, 0.0]];
    let b = faer::mat![[0.0], [1.0]];
    let q = faer::mat![[alpha * omega * omega, 0.0], [0.0, alpha]];
    let r = faer::mat![[2.0 * beta]];
    let k0 = faer::mat![[0.0, omega]];
    let weight = alpha * omega.powi(4) / (2.0 * beta);
    if !weight.is_finite() {
        return Err(SolveError::BadRequest(format!(
            "modal LQR weights α = {alpha:e}, β = {beta:e} at ω = {omega:e} rad/s overflow (α ω⁴/(2β) = {weight:e}): no finite gains; choose α/β within the range of numbers"
        )));
    }
    let (k, _) = lqr(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), k0.as_ref())?;
    let g = (k[(0, 0)], k[(0, 1)]);
    if !(g.0.is_finite() && g.1.is_finite()) {
        return Err(SolveError::BadRequest(format!(
            "modal LQR weights α = {alpha:e}, β = {beta:e} at ω = {omega:e} rad/s give no finite gains"
        )));
    }
    Ok(g)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_semi_active_current_gives_the_lqr_force_unless_clipped() {
        // with ΔK = (I − I₀)/I_m ΔK_r and ΔC likewise, H ΔK + J ΔC at the law's current
        // equals F (1e-12), the current is clipped to [0, I_m] and is I₀ when undefined
        let r = LayerRange {
            dk: 1.5e7,
            dc: 6e4,
            i0: 0.5,
            i_max: 1.0,
        };
        let (h, j) = (2e-3, -1e-4);
        for f in [3.0, -7.5, 0.0] {
            let i = semi_active_current(f, (h, j), r);
            let force = (i - r.i0) / r.i_max * (h * r.dk + j * r.dc);
            assert!((force - f).abs() < 1e-12 * f.abs().max(1.0), "{f}: {force}");
        }
        assert_eq!(semi_active_current(1e9, (h, j), r), 1.0);
        assert_eq!(semi_active_current(-1e9, (h, j), r), 0.0);
        assert_eq!(semi_active_current(1.0, (0.0, 0.0), r), 0.5);
    }

    #[test]
    fn on_off_switches_on_while_the_mode_moves_away_and_lqr_opposes_the_motion() {
        assert_eq!(on_off_current((0.01, 0.2), 1.0), 1.0);
        assert_eq!(on_off_current((-0.01, -0.2), 1.0), 1.0);
        assert_eq!(on_off_current((0.01, -0.2), 1.0), 0.0);
        assert_eq!(on_off_current((0.0, 0.2), 1.0), 0.0);
        assert_eq!(lqr_force((4.0, 0.5), (0.1, 2.0)), -1.4);
    }

    /// Digest §4.3: g₁ = −ω² + √(ω⁴ + αω²/(2β)), g₂ = √(α/(2β) + 2g₁).
    fn closed_form(w: f64, alpha: f64, beta: f64) -> (f64, f64) {
        let g1 = -w * w + (w.powi(4) + alpha * w * w / (2.0 * beta)).sqrt();
        (g1, (alpha / (2.0 * beta) + 2.0 * g1).sqrt())
    }

    #[test]
    fn overflowing_weights_are_refused_not_zero_gains() {
        // issue 25, D16: α/β overflowing gave null gains, a controller doing nothing
        for (alpha, beta) in [(1e300, 1e-300), (1e3, 1e-308), (1.0, f64::MIN_POSITIVE)] {
            let e = modal_gains(62.22, alpha, beta).unwrap_err().to_string();
            assert!(e.contains("no finite gains"), "{e}");
        }
    }

    #[test]
    fn modal_gains_match_the_analytical_riccati_solution() {
        // digest example: ω = 62.22, α = 1e3, β = 1e-2 → g₁ = 10570.06, g₂ = 266.72
        let (g1, g2) = modal_gains(62.22, 1e3, 1e-2).unwrap();
        assert!(
            (g1 - 10570.06).abs() < 0.01 && (g2 - 266.72).abs() < 0.01,
            "{g1} {g2}"
        );
        for (w, a, b) in [
            (62.22, 1e3, 1e-2),
            (17.03, 1.0, 1.0),
            (300.0, 1e6, 1e-4),
            (5.0, 1e-2, 10.0),
        ] {
            let (g1, g2) = modal_gains(w, a, b).unwrap();
            let (c1, c2) = closed_form(w, a, b);
            assert!(
                (g1 - c1).abs() <= 1e-10 * c1.abs().max(w * w),
                "{w}: g1 {g1} vs {c1}"
            );
            assert!((g2 - c2).abs() <= 1e-10 * c2, "{w}: g2 {g2} vs {c2}");
            // closed-loop poles: s² + g₂s + (ω² + g₁) = 0, against the eigenvalues of A − BK
            let acl = faer::mat![[0.0, 1.0], [-w * w - g1, -g2]];
            let ev = acl.eigenvalues().unwrap();
            let disc = faer::c64::new(g2 * g2 - 4.0 * (w * w + c1), 0.0).sqrt();
            let exact = [(-c2 + disc) * 0.5, (-c2 - disc) * 0.5];
            for e in &ev {
                let d = exact
                    .iter()
                    .map(|x| (x - e).norm())
                    .fold(f64::INFINITY, f64::min);
                assert!(d <= 1e-10 * e.norm(), "{w}: pole {e:?} vs {exact:?}");
            }
        }
    }

    #[test]
    fn bad_weights_are_rejected() {
        assert!(modal_gains(10.0, 0.0, 1.0).is_err());
        assert!(modal_gains(10.0, 1.0, -1.0).is_err());
    }
}
