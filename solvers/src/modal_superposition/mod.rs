//! Linear transient response by modal superposition.
//!
//! With mass-normalised modes φ_j (ω_j, modal damping ratio ζ_j), u = Σ φ_j q_j and each
//! modal coordinate obeys q̈ + 2ζωq̇ + ω²q = p(t), p = φ_jᵀ f(t). Over a step the load is
//! taken linear between its end values and the modal equation is integrated exactly
//! (Nigam and Jennings 1969; Chopra 2012, §5.2, Table 5.2.1), so the only error is the
//! truncation to the retained modes. The static correction (mode-acceleration method,
//! Chopra 2012, §12.12) adds K⁻¹f − Σ φ_j p_j/ω_j², the quasi-static part of the
//! omitted modes.

mod coupled;

pub use coupled::{integrate_modal_coupled, ModalStructure, TruncationEstimate};

use crate::eigen::Modes;
use crate::transient::{LoadHistory, StepObserver, TimeGrid, TransientError};
use crate::{SolveError, SymmetricFactor};
use faer::MatMut;
use fe_core::SpMat;

/// Exact one-step recurrence of one mode: [q, q̇]_{i+1} from [q, q̇]_i and p_i, p_{i+1}.
#[derive(Copy, Clone, Debug)]
pub(crate) struct Recurrence {
    a: f64,
    b: f64,
    c: f64,
    d: f64,
    a1: f64,
    b1: f64,
    c1: f64,
    d1: f64,
}

impl Recurrence {
    /// One step: (q, q̇) at t_{i+1} from (q, q̇) at t_i and the loads p_i, p_{i+1}.
    pub(crate) fn step(&self, q: f64, qd: f64, p0: f64, p1: f64) -> (f64, f64) {
        (
            self.a * q + self.b * qd + self.c * p0 + self.d * p1,
            self.a1 * q + self.b1 * qd + self.c1 * p0 + self.d1 * p1,
        )
    }

    /// Chopra (2012) Table 5.2.1 for 0 ≤ ζ < 1 and ω > 0 (unit modal mass, k = ω²);
    /// for ω = 0 (rigid-body mode) the exact q̈ = p with linear p.
    pub(crate) fn new(w: f64, z: f64, h: f64) -> Self {
        if w == 0.0 {
            return Self {
                a: 1.0,
                b: h,
                c: h * h / 3.0,
                d: h * h / 6.0,
                a1: 0.0,
                b1: 1.0,
                c1: h / 2.0,
                d1: h / 2.0,
            };
        }
        let k = w * w;
        let r = (1.0 - z * z).sqrt();
        let wd = w * r;
        let e = (-z * w * h).exp();
        let (s, c) = ((wd * h).sin(), (wd * h).cos());
        Self {
            a: e * (z / r * s + c),
            b: e * s / wd,
            c: (2.0 * z / (w * h)
                + e * (((1.0 - 2.0 * z * z) / (wd * h) - z / r) * s
                    - (1.0 + 2.0 * z / (w * h)) * c))
                / k,
            d: (1.0 - 2.0 * z / (w * h)
                + e * ((2.0 * z * z - 1.0) / (wd * h) * s + 2.0 * z / (w * h) * c))
                / k,
            a1: -e * w / r * s,
            b1: e * (c - z / r * s),
            c1: (-1.0 / h + e * ((w / r + z / (h * r)) * s + c / h)) / k,
            d1: (1.0 - e * (z / r * s + c)) / (k * h),
        }
    }
}

/// Modal coordinates q_j of uncoupled modes q̈ + 2ζωq̇ + ω²q = p_j(t), stepped exactly
/// for loads linear over each step ([`Recurrence`]), from rest. The loads are given in
/// modal space (p_j = φ_jᵀ f): a caller that knows its loads' modal values (moving
/// forces along mode shapes) never forms f.
#[derive(Clone, Debug)]
pub struct ModalStepper {
    rec: Vec<Recurrence>,
    omega: Vec<f64>,
    zeta: Vec<f64>,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    p: Vec<f64>,
}

impl ModalStepper {
    /// Modes of circular frequencies `omega` (rad/s, ≥ 0) and damping ratios `zeta`
    /// (each in [0, 1)) at rest, stepped by `dt` (s), under the modal loads `p0` at t = 0.
    pub fn new(omega: &[f64], zeta: &[f64], dt: f64, p0: &[f64]) -> Result<Self, SolveError> {
        let nm = omega.len();
        if zeta.len() != nm || p0.len() != nm || zeta.iter().any(|z| !(0.0..1.0).contains(z)) {
            return Err(SolveError::BadRequest(
                "modal damping ratios must be given per mode, each in [0, 1)".into(),
            ));
        }
        let rec = omega
            .iter()
            .zip(zeta)
            .map(|(&w, &z)| Recurrence::new(w, z, dt))
            .collect();
        let mut s = Self {
            rec,
            omega: omega.to_vec(),
            zeta: zeta.to_vec(),
            q: vec![0.0; nm],
            qd: vec![0.0; nm],
            qdd: vec![0.0; nm],
            p: p0.to_vec(),
        };
        // at rest (q = q̇ = 0) the load alone gives q̈
        s.accelerations();
        Ok(s)
    }

    /// One step to the modal loads `p_new` at its end.
    pub fn step(&mut self, p_new: &[f64]) {
        for (j, r) in self.rec.iter().enumerate() {
            (self.q[j], self.qd[j]) = r.step(self.q[j], self.qd[j], self.p[j], p_new[j]);
        }
        self.p.copy_from_slice(p_new);
        self.accelerations();
    }

    /// q̈ = p − 2ζωq̇ − ω²q at the current state.
    fn accelerations(&mut self) {
        for j in 0..self.q.len() {
            let (w, z) = (self.omega[j], self.zeta[j]);
            self.qdd[j] = self.p[j] - 2.0 * z * w * self.qd[j] - w * w * self.q[j];
        }
    }

    /// The modal displacements q, velocities q̇, accelerations q̈ and loads p now.
    pub fn state(&self) -> (&[f64], &[f64], &[f64], &[f64]) {
        (&self.q, &self.qd, &self.qdd, &self.p)
    }
}

/// Integrates from rest over `grid` with the given modes and modal damping ratios
/// (one per mode, each in [0, 1)). With `static_correction = Some(K)`, u includes the
/// mode-acceleration correction (one substitution with the factored K per step).
pub fn integrate_modal(
    modes: &Modes,
    zeta: &[f64],
    grid: TimeGrid,
    loads: &mut dyn LoadHistory,
    static_correction: Option<&SpMat>,
    obs: &mut dyn StepObserver,
) -> Result<usize, TransientError> {
    let (n, nm, h) = (modes.shapes.nrows(), modes.len(), grid.dt);
    let w = modes.omega();
    let mut kfac = match static_correction {
        Some(k) => {
            let mut f = SymmetricFactor::analyze(k.symbolic())?;
            f.factor(k.as_ref())?;
            Some(f)
        }
        None => None,
    };
    let phi = modes.shapes.as_ref();
    let mut p_new = vec![0.0; nm];
    let mut f = vec![0.0; n];
    let (mut u, mut v, mut a) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let project = |f: &[f64], p: &mut [f64]| {
        for (j, pj) in p.iter_mut().enumerate() {
            *pj = (0..n).map(|i| phi[(i, j)] * f[i]).sum();
        }
    };
    loads.load_into(0.0, &mut f);
    project(&f, &mut p_new);
    let mut modal = ModalStepper::new(&w, zeta, h, &p_new)?;
    for step in 0..=grid.steps {
        let t = step as f64 * h;
        if step > 0 {
            loads.load_into(t, &mut f);
            project(&f, &mut p_new);
            modal.step(&p_new);
        }
        let (q, qd, qdd, p) = modal.state();
        for i in 0..n {
            let (mut ui, mut vi, mut ai) = (0.0, 0.0, 0.0);
            for j in 0..nm {
                let pij = phi[(i, j)];
                ui += pij * q[j];
                vi += pij * qd[j];
                ai += pij * qdd[j];
            }
            (u[i], v[i], a[i]) = (ui, vi, ai);
        }
        if let Some(fac) = kfac.as_mut() {
            // u += K⁻¹f − Σ φ_j p_j/ω_j² (f still holds the load at t)
            fac.solve_in_place(MatMut::from_column_major_slice_mut(&mut f, n, 1));
            for i in 0..n {
                let quasi: f64 = (0..nm)
                    .filter(|&j| w[j] > 0.0)
                    .map(|j| phi[(i, j)] * p[j] / (w[j] * w[j]))
                    .sum();
                u[i] += f[i] - quasi;
            }
        }
        if !u.iter().chain(&v).chain(&a).all(|x| x.is_finite()) {
            return Err(TransientError::NotFinite { step, time: t });
        }
        obs.observe(step, t, &u, &v, &a)
            .map_err(|message| TransientError::Output {
                step,
                time: t,
                message,
            })?;
    }
    Ok(grid.steps)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recurrence_reproduces_the_damped_sdof_step_response() {
        // q̈ + 2ζωq̇ + ω²q = p₀ (constant) from rest: q = p₀/ω² [1 − e^{−ζωt}(cos ω_D t +
        // ζ/√(1−ζ²) sin ω_D t)] (Chopra 2012, Eq. 4.3.3); the recurrence is exact: 1e-12
        let (w, z, h, p0) = (12.0, 0.05, 0.013, 3.0);
        let r = Recurrence::new(w, z, h);
        let (mut q, mut v) = (0.0, 0.0);
        for i in 1..=500 {
            (q, v) = (
                r.a * q + r.b * v + (r.c + r.d) * p0,
                r.a1 * q + r.b1 * v + (r.c1 + r.d1) * p0,
            );
            let t = i as f64 * h;
            let wd = w * (1.0 - z * z).sqrt();
            let exact = p0 / (w * w)
                * (1.0
                    - (-z * w * t).exp()
                        * ((wd * t).cos() + z / (1.0 - z * z).sqrt() * (wd * t).sin()));
            assert!(
                (q - exact).abs() < 1e-12 * p0 / (w * w),
                "step {i}: {q} vs {exact}"
            );
        }
        let _ = v;
    }
}
