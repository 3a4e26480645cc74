//! The exact modal solution of the discrete equations of a uniform simply supported
//! Euler–Bernoulli beam of N equal cubic Hermite elements with consistent mass, and of
//! two such beams joined by a layer integrated with the Hermite functions (the seed's
//! Chapter 2 double beam as vbi discretises it), stepped by Newmark's average
//! acceleration rule mode by mode: a reference free of the round-off that the assembled
//! stiffness carries on fine meshes (issue 26).
//!
//! On a uniform mesh with w = 0 at both ends the vectors w_j = W sin jθ, ψ_j = Ψ cos jθ
//! (θ = nπ/N, n = 1…N−1, node j = 0…N) are invariant under the element stencils: the
//! simply supported ends act as mirrors (w odd, ψ even about them), the end rows being
//! half the periodic ones on both sides of K φ = λ M φ. Summing the element matrices
//! EI/h³[[12, 6h, −12, 6h], …] and ρAh/420[[156, 22h, 54, −13h], …] around a node gives
//! the 2×2 pencils
//! K̂ = EI/h³ [[48 s², −12h sin θ], [−12h sin θ, (8 + 4 cos θ)h²]],
//! M̂ = ρAh/420 [[312 + 108 cos θ, 26h sin θ], [26h sin θ, (8 − 6 cos θ)h²]],
//! s = sin(θ/2), with det K̂ = 192 (EI/h³)² h² s⁴ in closed form: the low root
//! λ = 2 det K̂ / (T + √(T² − 4 det M̂ det K̂)), T = K̂₁₁M̂₂₂ + K̂₂₂M̂₁₁ − 2K̂₁₂M̂₁₂ > 0, has
//! no cancellation. The two ψ-only vectors (n = 0, N) carry no deflection at the nodes.
//! The layer k ∫NᵀN adds (k/ρA) M̂ to the relative motion: the double beam's in-phase
//! modes are the beam's, the anti-phase ones have λ + 2k/ρA with the same vectors.

/// A uniform simply supported Hermite beam: N elements over `length` (m), EI (N·m²), ρA
/// (kg/m).
#[derive(Copy, Clone, Debug)]
pub struct HermiteBeam {
    pub elements: usize,
    pub length: f64,
    pub ei: f64,
    pub rho_a: f64,
}

/// One mode of the discrete beam: λ = ω² (rad²/s²), the amplitudes (W, Ψ) of
/// w_j = W sin jθ, ψ_j = Ψ cos jθ, θ, and the modal mass φᵀMφ (kg).
#[derive(Copy, Clone, Debug)]
pub struct DiscreteMode {
    pub lambda: f64,
    pub w: f64,
    pub psi: f64,
    pub theta: f64,
    pub mass: f64,
}

impl HermiteBeam {
    fn h(&self) -> f64 {
        self.length / self.elements as f64
    }

    /// K̂ and M̂ of the wave number θ (see the module text).
    fn pencil(&self, theta: f64) -> ([[f64; 2]; 2], [[f64; 2]; 2]) {
        let h = self.h();
        let (s, c, sn) = ((theta / 2.0).sin(), theta.cos(), theta.sin());
        let k = self.ei / h.powi(3);
        let m = self.rho_a * h / 420.0;
        (
            [
                [k * 48.0 * s * s, -k * 12.0 * h * sn],
                [-k * 12.0 * h * sn, k * (8.0 + 4.0 * c) * h * h],
            ],
            [
                [m * (312.0 + 108.0 * c), m * 26.0 * h * sn],
                [m * 26.0 * h * sn, m * (8.0 - 6.0 * c) * h * h],
            ],
        )
    }

    /// The 2(N − 1) modes with nodal deflection, low and high branch of each n.
    pub fn modes(&self) -> Vec<DiscreteMode> {
        let n = self.elements;
        let h = self.h();
        let mut out = Vec::with_capacity(2 * n);
        for j in 1..n {
            let theta = j as f64 * std::f64::consts::PI / n as f64;
            let (k, m) = self.pencil(theta);
            let s = (theta / 2.0).sin();
            let det_k = 192.0 * (self.ei / h.powi(3)).powi(2) * h * h * s.powi(4);
            let det_m = m[0][0] * m[1][1] - m[0][1] * m[0][1];
            let t = k[0][0] * m[1][1] + k[1][1] * m[0][0] - 2.0 * k[0][1] * m[0][1];
            let root = (t * t - 4.0 * det_m * det_k).max(0.0).sqrt();
            for lambda in [2.0 * det_k / (t + root), (t + root) / (2.0 * det_m)] {
                // the better-conditioned row of (K̂ − λM̂)φ = 0
                let r0 = [k[0][0] - lambda * m[0][0], k[0][1] - lambda * m[0][1]];
                let r1 = [k[1][0] - lambda * m[1][0], k[1][1] - lambda * m[1][1]];
                let (w, psi) = if r1[1].abs() >= r0[0].abs() * h * h {
                    (1.0, -r1[0] / r1[1])
                } else {
                    (-r0[1] / r0[0], 1.0)
                };
                let quad = w * w * m[0][0] + 2.0 * w * psi * m[0][1] + psi * psi * m[1][1];
                out.push(DiscreteMode {
                    lambda,
                    w,
                    psi,
                    theta,
                    mass: quad * n as f64 / 2.0,
                });
            }
        }
        out
    }

    /// The mode's deflection at x (m), interpolated by the Hermite functions of the
    /// element holding x.
    pub fn deflection(&self, mode: &DiscreteMode, x: f64) -> f64 {
        let h = self.h();
        let a = ((x / h).floor() as usize).min(self.elements - 1);
        let xi = x / h - a as f64;
        let (a, b) = (a as f64 * mode.theta, (a + 1) as f64 * mode.theta);
        let n1 = 1.0 - 3.0 * xi * xi + 2.0 * xi.powi(3);
        let n2 = h * xi * (1.0 - xi).powi(2);
        let n3 = 3.0 * xi * xi - 2.0 * xi.powi(3);
        let n4 = h * (xi.powi(3) - xi * xi);
        mode.w * (n1 * a.sin() + n3 * b.sin()) + mode.psi * (n2 * a.cos() + n4 * b.cos())
    }
}

/// Newmark's average acceleration (β = ¼, γ = ½) on q̈ + λq = g_i from rest with
/// q̈₀ = g₀, Δt = `dt` (s): adds `scale`·q_i into `out[i]` for i = 0…steps.
pub fn newmark_mode(lambda: f64, dt: f64, g: impl Fn(usize) -> f64, scale: f64, out: &mut [f64]) {
    let (mut q, mut v, mut a) = (0.0f64, 0.0f64, g(0));
    let b = 0.25 * dt * dt;
    for (i, o) in out.iter_mut().enumerate().skip(1) {
        let ut = q + dt * v + b * a;
        let an = (g(i) - lambda * ut) / (1.0 + lambda * b);
        q = ut + b * an;
        v += 0.5 * dt * (a + an);
        a = an;
        *o += scale * q;
    }
}
