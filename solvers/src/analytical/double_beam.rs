//! Exact natural frequencies and modes of the elastically connected double-beam system
//! (seed Ch. 2, Eqs. 2-3, 2-6 to 2-17, Appendix 1), for any end conditions.
//!
//! e₁W₁'''' + K(W₁ − W₂) − m₁ω²W₁ = 0 and e₂W₂'''' − K(W₁ − W₂) − m₂ω²W₂ = 0. With
//! W = v X(x), X'''' = Q X, the 2×2 system (2-7) gives two real roots Q₁ > Q₂ of (2-8),
//! Q = [−b ± √Δ]/(2e₁e₂) with Δ = [(m₁e₂ − m₂e₁)ω² + K(e₁ − e₂)]² + 4e₁e₂K² > 0 (2-10), and
//! v_j = (K, e₁Q_j + K − m₁ω²) (the seed's `β_j = v_j[1]/v_j[0]`, Eq. 2-14).
//!
//! **Numerically stable basis (not the seed's e^{Px}).** For each root the four solutions
//! of X'''' = QX are taken as
//! * |Q|L⁴ ≤ 16: the Krylov–Duncan functions F_b(x) = Σₙ Qⁿ x^{4n+b}/(4n+b)!, b = 0…3,
//!   entire in Q, so the basis stays independent through Q = 0. (The seed's exponential
//!   basis collapses there: four P_j coincide at ω_Q0 = √(K(m₁+m₂)/(m₁m₂)) and |E| ≡ 0,
//!   which is why its tables miss, invent or perturb roots near ω_Q0.)
//! * Q = p⁴ > 0: cos px, sin px, e^{−px}, e^{p(x−L)};
//! * Q = −4s⁴ < 0: e^{−(1+i)sx} and e^{(1+i)s(x−L)}, real and imaginary parts;
//!
//! the exponentials decay away from the end they belong to, so nothing overflows and
//! nothing cancels for high modes or long beams. The 8×8 boundary matrix E (2-16) is
//! scaled by smooth positive factors, which keep det E continuous within one basis, and
//! its determinant changes sign at each simple root. Sign changes are bracketed on a grid
//! that never straddles a change of basis, and refined by bisection to round-off.

use faer::{c64, Mat};

/// Condition at one end of one beam.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum End {
    /// W = 0, W'' = 0.
    SimplySupported,
    /// W = 0, W' = 0.
    Clamped,
    /// W'' = 0, W''' = 0.
    Free,
    /// Springs to ground: shear e W''' = ∓kz W, moment e W'' = ±kr W' (upper sign at x = 0);
    /// the seed's spring-supported end (Eq. 2-5d) is kz = K, kr = 0.
    Elastic {
        /// Translational stiffness (N/m).
        kz: f64,
        /// Rotational stiffness (N·m/rad).
        kr: f64,
    },
}

/// One beam of the system.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Beam {
    /// Flexural rigidity e = EI (N·m²).
    pub ei: f64,
    /// Mass per unit length m = ρA (kg/m).
    pub m: f64,
    /// Condition at x = 0.
    pub start: End,
    /// Condition at x = L.
    pub end: End,
}

/// Two beams of equal length on a uniform elastic layer.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct DoubleBeam {
    /// Length (m).
    pub length: f64,
    /// Beam 1 (upper).
    pub upper: Beam,
    /// Beam 2 (lower).
    pub lower: Beam,
    /// Layer stiffness per unit length K (N/m²), > 0.
    pub k: f64,
}

/// Why an exact solution could not be given.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum AnalyticalError {
    /// Invalid parameters.
    #[error("{0}")]
    Invalid(String),
    /// A bracketed root failed the null-space check (an internal inconsistency).
    #[error("root at ω = {0} rad/s failed the null-space check (σ_min/σ_max = {1:.1e})")]
    Spurious(f64, f64),
}

/// Which basis a root Q uses.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
enum Basis {
    Series,
    Oscillatory,
    Decaying,
}

/// Terms of the Krylov–Duncan series (|Q|L⁴ ≤ 16: the 30th term is below 1e-40).
const SERIES_TERMS: usize = 30;
/// |Q|L⁴ below which the series basis is used.
const SERIES_LIMIT: f64 = 16.0;

impl DoubleBeam {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), AnalyticalError> {
        let pos = |v: f64| v.is_finite() && v > 0.0;
        if !pos(self.length) {
            return Err(AnalyticalError::Invalid(format!(
                "length must be positive (m), found {}",
                self.length
            )));
        }
        if !pos(self.k) {
            return Err(AnalyticalError::Invalid(format!(
                "layer stiffness K must be positive (N/m²), found {} (K = 0 uncouples the beams)",
                self.k
            )));
        }
        for (name, b) in [("upper", &self.upper), ("lower", &self.lower)] {
            if !pos(b.ei) || !pos(b.m) {
                return Err(AnalyticalError::Invalid(format!(
                    "{name} beam: EI and m must be positive"
                )));
            }
            for e in [b.start, b.end] {
                if let End::Elastic { kz, kr } = e {
                    if !(kz.is_finite() && kr.is_finite() && kz >= 0.0 && kr >= 0.0) {
                        return Err(AnalyticalError::Invalid(format!(
                            "{name} beam: spring stiffness must be ≥ 0"
                        )));
                    }
                }
            }
        }
        Ok(())
    }

    /// ω_Q0 = √(K(m₁+m₂)/(m₁m₂)) (rad/s), where one root Q vanishes (seed basis degenerate).
    pub fn omega_q0(&self) -> f64 {
        let (m1, m2) = (self.upper.m, self.lower.m);
        (self.k * (m1 + m2) / (m1 * m2)).sqrt()
    }

    /// The roots Q₁ > Q₂ of Eq. 2-8 at ω.
    fn q_roots(&self, w: f64) -> [f64; 2] {
        let (e1, e2, m1, m2, k) = (
            self.upper.ei,
            self.lower.ei,
            self.upper.m,
            self.lower.m,
            self.k,
        );
        let w2 = w * w;
        let a = e1 * e2;
        let b = (e1 + e2) * k - w2 * (m1 * e2 + m2 * e1);
        let c = m1 * m2 * w2 * w2 - (m1 + m2) * k * w2;
        let sq =
            (((m1 * e2 - m2 * e1) * w2 + k * (e1 - e2)).powi(2) + 4.0 * e1 * e2 * k * k).sqrt();
        // stable quadratic: q = −(b + sign(b)√Δ)/2, roots q/a and c/q
        let q = -0.5 * (b + b.signum() * sq);
        let (r1, r2) = if q == 0.0 { (0.0, 0.0) } else { (q / a, c / q) };
        if r1 >= r2 {
            [r1, r2]
        } else {
            [r2, r1]
        }
    }

    fn basis_of(&self, q: f64) -> Basis {
        let r = q * self.length.powi(4);
        if r.abs() <= SERIES_LIMIT {
            Basis::Series
        } else if r > 0.0 {
            Basis::Oscillatory
        } else {
            Basis::Decaying
        }
    }

    fn bases(&self, w: f64) -> [Basis; 2] {
        self.q_roots(w).map(|q| self.basis_of(q))
    }

    /// k-th derivative (k ≤ 3) at x of the four basis functions of root q.
    fn basis_values(&self, q: f64, basis: Basis, x: f64, k: usize) -> [f64; 4] {
        let l = self.length;
        match basis {
            Basis::Series => std::array::from_fn(|b| {
                // d^k/dx^k Σₙ Qⁿ x^{t}/t!, t = 4n + b: Σ Qⁿ x^{t−k}/(t−k)! over t ≥ k
                let mut sum = 0.0;
                let mut qn = 1.0;
                for n in 0..SERIES_TERMS {
                    let t = 4 * n + b;
                    if t >= k {
                        let p = t - k;
                        sum += qn * x.powi(p as i32) / factorial(p);
                    }
                    qn *= q;
                }
                sum
            }),
            Basis::Oscillatory => {
                let p = q.powf(0.25);
                let osc = c64::new(0.0, p).powi(k as i32) * c64::new(0.0, p * x).exp();
                [
                    osc.re,
                    osc.im,
                    (-p).powi(k as i32) * (-p * x).exp(),
                    p.powi(k as i32) * (p * (x - l)).exp(),
                ]
            }
            Basis::Decaying => {
                let s = (-q / 4.0).powf(0.25);
                let mu = c64::new(s, s);
                let a = (-mu).powi(k as i32) * (-mu * x).exp();
                let b = mu.powi(k as i32) * (mu * (x - l)).exp();
                [a.re, a.im, b.re, b.im]
            }
        }
    }

    /// The 8×8 boundary matrix E(ω) (Eq. 2-16) in the given bases.
    ///
    /// Scaling uses only smooth positive factors (|v_j|, and p_ref^k per derivative order
    /// with p_ref = max(|Q₁|^¼, |Q₂|^¼, 1/L)), never the entries themselves: dividing a
    /// column by its largest entry would cancel the zero of det E when that column
    /// vanishes at a root (sin pL = 0 for simply supported beams).
    fn boundary_matrix(&self, w: f64, bases: [Basis; 2]) -> Mat<f64> {
        let q = self.q_roots(w);
        // v_j = (K, e₁Q_j + K − m₁ω²)/|·|: W₁ and W₂ amplitudes of root j
        let v = self.amplitudes(q, w);
        let p_ref = q
            .iter()
            .map(|x| x.abs().powf(0.25))
            .fold(1.0 / self.length, f64::max);
        let mut e = Mat::<f64>::zeros(8, 8);
        let mut row = 0;
        for (i, beam) in [self.upper, self.lower].iter().enumerate() {
            for (end, x) in [(beam.start, 0.0), (beam.end, self.length)] {
                for cond in conditions(end, beam.ei, x == 0.0) {
                    let terms = cond.iter().flatten();
                    let scale: f64 = terms
                        .clone()
                        .map(|&(d, c)| c.abs() * p_ref.powi(d as i32))
                        .sum();
                    for j in 0..2 {
                        for &(deriv, coef) in terms.clone() {
                            let f = self.basis_values(q[j], bases[j], x, deriv);
                            for b in 0..4 {
                                e[(row, 4 * j + b)] += coef / scale * v[j][i] * f[b];
                            }
                        }
                    }
                    row += 1;
                }
            }
        }
        e
    }

    /// The characteristic function det E(ω), in the bases natural at ω.
    pub fn characteristic(&self, w: f64) -> f64 {
        self.boundary_matrix(w, self.bases(w)).determinant()
    }

    /// Every natural frequency ω (rad/s) in [0, ω_max], ascending. Rigid-body modes are
    /// returned as ω = 0 (one per null vector of E(0)). `hints` (for example FE
    /// frequencies, which lie slightly above the exact ones) add grid points around each
    /// hint, so pairs closer than the uniform grid are still separated.
    pub fn natural_frequencies(
        &self,
        omega_max: f64,
        hints: &[f64],
    ) -> Result<Vec<f64>, AnalyticalError> {
        self.validate()?;
        if !(omega_max.is_finite() && omega_max > 0.0) {
            return Err(AnalyticalError::Invalid(format!(
                "empty band: ω_max must be positive, found {omega_max}"
            )));
        }
        let mut roots = vec![0.0; self.rigid_body_modes()];
        let mut grid: Vec<f64> = (1..=GRID)
            .map(|i| omega_max * i as f64 / GRID as f64)
            .collect();
        for &h in hints.iter().filter(|h| h.is_finite() && **h > 0.0) {
            for d in HINT_OFFSETS {
                let x = h * (1.0 - d);
                if x > 0.0 && x <= omega_max {
                    grid.push(x);
                }
            }
        }
        grid.sort_by(f64::total_cmp);
        grid.dedup();
        let mut found = Vec::new();
        for pair in grid.windows(2) {
            self.scan(pair[0], pair[1], &mut found);
        }
        // each sign change must be a genuine null vector; its multiplicity is the
        // null-space dimension
        for &w in &found {
            match self.null_dimension(w, NULL_TOL) {
                0 => {
                    let s = self
                        .boundary_matrix(w, self.bases(w))
                        .singular_values()
                        .unwrap_or_default();
                    return Err(AnalyticalError::Spurious(
                        w,
                        s.last().map_or(f64::NAN, |m| m / s[0]),
                    ));
                }
                d => roots.extend(std::iter::repeat_n(w, d)),
            }
        }
        // roots of even multiplicity touch zero without a sign change: refine every local
        // minimum of |det E| on the grid and keep it if E is singular there
        let f: Vec<f64> = grid.iter().map(|&w| self.characteristic(w)).collect();
        for i in 1..grid.len() - 1 {
            let same_sign =
                f[i - 1].signum() == f[i].signum() && f[i].signum() == f[i + 1].signum();
            if same_sign && f[i].abs() < f[i - 1].abs() && f[i].abs() < f[i + 1].abs() {
                let w = self.minimise_abs_det(grid[i - 1], grid[i + 1], self.bases(grid[i]));
                let d = self.null_dimension(w, TOUCH_TOL);
                if d > 0 && !found.iter().any(|&r| (r - w).abs() <= 1e-9 * w) {
                    roots.extend(std::iter::repeat_n(w, d));
                }
            }
        }
        // ω_Q0, where a root Q vanishes, carries double roots in symmetric systems (the
        // out-of-phase rigid translation and rotation of two free–free beams) that may sit
        // too close to a simple root for the grid to show a minimum
        let q0 = self.omega_q0();
        if q0 <= omega_max && !roots.iter().any(|&r| (r - q0).abs() <= 1e-9 * q0) {
            roots.extend(std::iter::repeat_n(q0, self.null_dimension(q0, NULL_TOL)));
        }
        roots.sort_by(f64::total_cmp);
        Ok(roots)
    }

    /// Golden-section search for the minimum of |det E| on [a, b] in fixed bases.
    fn minimise_abs_det(&self, mut a: f64, mut b: f64, bases: [Basis; 2]) -> f64 {
        let g = (5f64.sqrt() - 1.0) / 2.0;
        let f = |w: f64| self.boundary_matrix(w, bases).determinant().abs();
        let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
        let (mut fc, mut fd) = (f(c), f(d));
        while b - a > 4.0 * f64::EPSILON * b {
            if fc < fd {
                b = d;
                d = c;
                fd = fc;
                c = b - g * (b - a);
                fc = f(c);
            } else {
                a = c;
                c = d;
                fc = fd;
                d = a + g * (b - a);
                fd = f(d);
            }
        }
        0.5 * (a + b)
    }

    /// Number of singular values of E(ω) below `tol`·σ_max.
    fn null_dimension(&self, w: f64, tol: f64) -> usize {
        match self.boundary_matrix(w, self.bases(w)).singular_values() {
            Ok(s) => s.iter().filter(|&&v| v <= tol * s[0]).count(),
            Err(_) => 0,
        }
    }

    /// Roots in [a, b): splits the cell where the basis changes, then bisects sign changes.
    fn scan(&self, a: f64, b: f64, out: &mut Vec<f64>) {
        let ba = self.bases(a);
        let mut s = b;
        if self.bases(b) != ba {
            // bisect to the first change of basis inside [a, b]
            let (mut lo, mut hi) = (a, b);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                if self.bases(mid) == ba {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            s = hi;
        }
        let f = |w: f64| self.boundary_matrix(w, ba).determinant();
        let (fa, fs) = (f(a), f(s));
        if fa == 0.0 {
            out.push(a);
        } else if fa * fs < 0.0 {
            let (mut lo, mut hi, mut flo) = (a, s, fa);
            while hi - lo > 4.0 * f64::EPSILON * hi {
                let mid = 0.5 * (lo + hi);
                let fm = f(mid);
                if fm == 0.0 {
                    lo = mid;
                    hi = mid;
                    break;
                }
                if (fm < 0.0) == (flo < 0.0) {
                    lo = mid;
                    flo = fm;
                } else {
                    hi = mid;
                }
            }
            out.push(0.5 * (lo + hi));
        }
        if s < b {
            self.scan(s, b, out);
        }
    }

    /// W₁, W₂ amplitude vectors v_j/|v_j| of the two roots at ω (see [`Self::boundary_matrix`]).
    fn amplitudes(&self, q: [f64; 2], w: f64) -> [[f64; 2]; 2] {
        let (e1, k, m1) = (self.upper.ei, self.k, self.upper.m);
        std::array::from_fn(|j| {
            let g = e1 * q[j] + k - m1 * w * w;
            let n = k.hypot(g);
            [k / n, g / n]
        })
    }

    /// Mass-normalised modes at the given natural frequencies (as returned by
    /// [`Self::natural_frequencies`]); a frequency repeated d times gives d modes,
    /// mass-orthogonalised (Gram–Schmidt in the inner product of Eq. 2-26).
    pub fn modes(&self, omegas: &[f64]) -> Vec<ExactMode> {
        let mut out: Vec<ExactMode> = Vec::new();
        let mut i = 0;
        while i < omegas.len() {
            let w = omegas[i];
            let d = omegas[i..].iter().take_while(|&&x| x == w).count();
            let bases = self.bases(w);
            let q = self.q_roots(w);
            let svd = self.boundary_matrix(w, bases).svd().expect("8×8 SVD");
            let start = out.len();
            for c in 0..d {
                let col = svd.V().col(7 - c);
                let mut m = ExactMode {
                    omega: w,
                    beam: *self,
                    q,
                    bases,
                    v: self.amplitudes(q, w),
                    coef: std::array::from_fn(|r| col[r]),
                };
                for prev in &out[start..] {
                    let p = mass_product(&m, prev);
                    m.coef
                        .iter_mut()
                        .zip(prev.coef)
                        .for_each(|(a, b)| *a -= p * b);
                }
                let n = mass_product(&m, &m).sqrt();
                m.coef.iter_mut().for_each(|a| *a /= n);
                out.push(m);
            }
            i += d;
        }
        out
    }

    /// Dimension of the null space of E(0): the number of rigid-body modes.
    pub fn rigid_body_modes(&self) -> usize {
        self.null_dimension(0.0, NULL_TOL)
    }
}

/// A natural mode: W₁(x), W₂(x) with ∫(m₁W₁² + m₂W₂²)dx = 1 (seed Eqs. 2-20, 2-26).
#[derive(Clone, Debug)]
pub struct ExactMode {
    /// Natural frequency ω (rad/s).
    pub omega: f64,
    beam: DoubleBeam,
    q: [f64; 2],
    bases: [Basis; 2],
    v: [[f64; 2]; 2],
    coef: [f64; 8],
}

impl ExactMode {
    /// The k-th x-derivative (k ≤ 3) of [W₁, W₂] at x (m).
    pub fn eval(&self, x: f64, k: usize) -> [f64; 2] {
        let mut w = [0.0; 2];
        for j in 0..2 {
            let f = self.beam.basis_values(self.q[j], self.bases[j], x, k);
            let s: f64 = (0..4).map(|b| self.coef[4 * j + b] * f[b]).sum();
            w[0] += self.v[j][0] * s;
            w[1] += self.v[j][1] * s;
        }
        w
    }

    /// Strain energy form a(φ, ψ) = ∫ e₁φ₁''ψ₁'' + e₂φ₂''ψ₂'' + K(φ₁ − φ₂)(ψ₁ − ψ₂) dx plus
    /// the end springs; a(φ_n, φ_m) = ω_n² δ_nm for mass-normalised modes.
    pub fn stiffness_product(&self, other: &ExactMode) -> f64 {
        let db = &self.beam;
        let mut s = integrate(db.length, |x| {
            let (a, b) = (self.eval(x, 2), other.eval(x, 2));
            let (u, v) = (self.eval(x, 0), other.eval(x, 0));
            db.upper.ei * a[0] * b[0]
                + db.lower.ei * a[1] * b[1]
                + db.k * (u[0] - u[1]) * (v[0] - v[1])
        });
        for (i, beam) in [db.upper, db.lower].iter().enumerate() {
            for (end, x) in [(beam.start, 0.0), (beam.end, db.length)] {
                if let End::Elastic { kz, kr } = end {
                    s += kz * self.eval(x, 0)[i] * other.eval(x, 0)[i]
                        + kr * self.eval(x, 1)[i] * other.eval(x, 1)[i];
                }
            }
        }
        s
    }
}

/// ∫(m₁φ₁ψ₁ + m₂φ₂ψ₂)dx (seed Eq. 2-26).
pub fn mass_product(a: &ExactMode, b: &ExactMode) -> f64 {
    let db = &a.beam;
    integrate(db.length, |x| {
        let (u, v) = (a.eval(x, 0), b.eval(x, 0));
        db.upper.m * u[0] * v[0] + db.lower.m * u[1] * v[1]
    })
}

/// Composite 4-point Gauss–Legendre rule over [0, L] on 128 panels (exact to round-off for
/// the modes of the seed's cases, which oscillate at most a few dozen times per length).
pub fn integrate(l: f64, f: impl Fn(f64) -> f64) -> f64 {
    const PANELS: usize = 128;
    let a = (3.0 / 7.0 - 2.0 / 7.0 * (6.0f64 / 5.0).sqrt()).sqrt();
    let b = (3.0 / 7.0 + 2.0 / 7.0 * (6.0f64 / 5.0).sqrt()).sqrt();
    let (wa, wb) = ((18.0 + 30f64.sqrt()) / 36.0, (18.0 - 30f64.sqrt()) / 36.0);
    let h = l / PANELS as f64;
    (0..PANELS)
        .map(|p| {
            let mid = (p as f64 + 0.5) * h;
            [(-b, wb), (-a, wa), (a, wa), (b, wb)]
                .iter()
                .map(|&(t, w)| w * f(mid + 0.5 * h * t))
                .sum::<f64>()
                * 0.5
                * h
        })
        .sum()
}

/// Response W_out(x, t) (m) to a point force f sin Ωt (N) on beam `load.0` (0 upper, 1
/// lower) at x = `load.1`, from rest, by modal expansion over `modes` (seed Eqs. 2-35 to
/// 2-37 with mass-normalised modes): Σ f φ_n,in(x_f) /ω_n · [Ω sin ω_n t − ω_n sin Ωt] /
/// (Ω² − ω_n²) · φ_n,out(x). With `t = None`, the steady-state amplitude
/// |Σ f φ_n,in(x_f) φ_n,out(x) / (ω_n² − Ω²)|.
pub fn harmonic_point_response(
    modes: &[ExactMode],
    f: f64,
    load: (usize, f64),
    out: (usize, f64),
    big_omega: f64,
    t: Option<f64>,
) -> f64 {
    let sum: f64 = modes
        .iter()
        .filter(|m| m.omega > 0.0)
        .map(|m| {
            let g = f * m.eval(load.1, 0)[load.0] * m.eval(out.1, 0)[out.0];
            let wn = m.omega;
            match t {
                Some(t) => {
                    g / wn * (big_omega * (wn * t).sin() - wn * (big_omega * t).sin())
                        / (big_omega * big_omega - wn * wn)
                }
                None => g / (wn * wn - big_omega * big_omega),
            }
        })
        .sum();
    if t.is_some() {
        sum
    } else {
        sum.abs()
    }
}

/// A load on the double beam for [`duhamel_response`]: F·g(t) at a point, or q·g(t) over
/// [x_a, x_b], on beam 0 (upper) or 1 (lower).
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum SpatialLoad {
    /// Point force F (N) at x (m).
    Point {
        /// Beam (0 upper, 1 lower).
        beam: usize,
        /// Position (m).
        x: f64,
        /// Force (N).
        f: f64,
    },
    /// Uniform load q (N/m) over [from, to] (m).
    Distributed {
        /// Beam (0 upper, 1 lower).
        beam: usize,
        /// Start (m).
        from: f64,
        /// End (m).
        to: f64,
        /// Intensity (N/m).
        q: f64,
    },
}

/// The generalised force ∫φ_n L dx of a spatial load on a mass-normalised mode (per unit g).
pub fn generalised_load(m: &ExactMode, load: SpatialLoad) -> f64 {
    match load {
        SpatialLoad::Point { beam, x, f } => f * m.eval(x, 0)[beam],
        SpatialLoad::Distributed { beam, from, to, q } => {
            q * integrate(to - from, |s| m.eval(from + s, 0)[beam])
        }
    }
}

/// Response W_out(x, t_i) (m), t_i = i·dt, from rest, to a load L(x)·g(t) by modal
/// expansion over `modes` (seed Eqs. 2-31 to 2-36): T_n'' + ω_n² T_n = g(t)·∫φ_n L dx, the
/// Duhamel integral (2-36) evaluated exactly for g piecewise linear between the t_i
/// (Nigam and Jennings 1969), so the only errors are the modal truncation and the linear
/// interpolation of g.
pub fn duhamel_response(
    modes: &[ExactMode],
    load: SpatialLoad,
    g: impl Fn(f64) -> f64,
    out: (usize, f64),
    dt: f64,
    steps: usize,
) -> Vec<f64> {
    let gen: Vec<f64> = modes.iter().map(|m| generalised_load(m, load)).collect();
    let shape: Vec<f64> = modes.iter().map(|m| m.eval(out.1, 0)[out.0]).collect();
    let rec: Vec<crate::modal_superposition::Recurrence> = modes
        .iter()
        .map(|m| crate::modal_superposition::Recurrence::new(m.omega, 0.0, dt))
        .collect();
    let (mut q, mut qd) = (vec![0.0; modes.len()], vec![0.0; modes.len()]);
    let mut w = vec![0.0; steps + 1];
    for (i, wi) in w.iter_mut().enumerate().skip(1) {
        let (g0, g1) = (g((i - 1) as f64 * dt), g(i as f64 * dt));
        for j in 0..modes.len() {
            (q[j], qd[j]) = rec[j].step(q[j], qd[j], gen[j] * g0, gen[j] * g1);
        }
        *wi = q.iter().zip(&shape).map(|(a, b)| a * b).sum();
    }
    w
}

/// Uniform grid points of the root scan.
const GRID: usize = 4000;
/// Relative offsets of the extra grid points below each hint (FE converges from above).
const HINT_OFFSETS: [f64; 10] = [3e-3, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 0.0, -1e-6];
/// σ/σ_max below which a singular value of E counts as zero at a bisected root.
const NULL_TOL: f64 = 1e-8;
/// The same at a minimum of |det E| (a double root is located only to about √ε).
const TOUCH_TOL: f64 = 1e-6;

fn factorial(n: usize) -> f64 {
    (1..=n).map(|i| i as f64).product()
}

/// Boundary conditions at one end as rows Σ coef·W^{(deriv)} = 0 (at most 2 terms each).
fn conditions(end: End, ei: f64, at_start: bool) -> [[Option<(usize, f64)>; 2]; 2] {
    let sign = if at_start { 1.0 } else { -1.0 };
    match end {
        End::SimplySupported => [[Some((0, 1.0)), None], [Some((2, 1.0)), None]],
        End::Clamped => [[Some((0, 1.0)), None], [Some((1, 1.0)), None]],
        End::Free => [[Some((2, 1.0)), None], [Some((3, 1.0)), None]],
        // shear: e W''' ± kz W = 0; moment: e W'' ∓ kr W' = 0 (upper sign at x = 0)
        End::Elastic { kz, kr } => [
            [Some((3, ei)), Some((0, sign * kz))],
            [Some((2, ei)), Some((1, -sign * kr))],
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn standard(k: f64, upper: (f64, f64, End, End), lower: (f64, f64, End, End)) -> DoubleBeam {
        let b = |t: (f64, f64, End, End)| Beam {
            ei: t.0 * 4e6,
            m: t.1 * 100.0,
            start: t.2,
            end: t.3,
        };
        DoubleBeam {
            length: 10.0,
            upper: b(upper),
            lower: b(lower),
            k,
        }
    }

    #[test]
    fn ss_ss_identical_beams_match_the_closed_form_to_1e_10() {
        // digest §2.6: ω_I = λ²√(e/m), ω_II = √(λ⁴e/m + 2K/m), λ = nπ/L
        use End::SimplySupported as S;
        for kk in 1..=5 {
            let k = kk as f64 * 1e5;
            let db = standard(k, (1.0, 1.0, S, S), (1.0, 1.0, S, S));
            let w = db.natural_frequencies(400.0, &[]).unwrap();
            let mut exact: Vec<f64> = (1..=6)
                .flat_map(|n| {
                    let l4 = (n as f64 * std::f64::consts::PI / 10.0).powi(4);
                    [
                        (l4 * 4e6 / 100.0).sqrt(),
                        (l4 * 4e6 / 100.0 + 2.0 * k / 100.0).sqrt(),
                    ]
                })
                .filter(|&x| x <= 400.0)
                .collect();
            exact.sort_by(f64::total_cmp);
            assert_eq!(w.len(), exact.len(), "K = {k}: {w:?}");
            for (a, b) in w.iter().zip(&exact) {
                assert!((a - b).abs() < 1e-10 * b, "K = {k}: {a} vs {b}");
            }
        }
    }

    #[test]
    fn a_root_at_omega_q0_is_found() {
        // Case 2, K = 5e5: a mode at 100.0013 rad/s, 1.3e-5 above ω_Q0 = 100 (the seed misses it)
        use End::SimplySupported as S;
        let sp = End::Elastic { kz: 5e5, kr: 0.0 };
        let db = standard(5e5, (1.0, 1.0, sp, sp), (1.0, 1.0, S, S));
        let w = db.natural_frequencies(160.0, &[]).unwrap();
        assert!((db.omega_q0() - 100.0).abs() < 1e-12);
        assert!(w.iter().any(|&x| (x - 100.0013).abs() < 1e-4), "{w:?}");
    }

    #[test]
    fn free_free_system_has_two_rigid_body_modes_at_zero() {
        use End::Free as F;
        let db = standard(1e5, (1.0, 1.0, F, F), (1.0, 1.0, F, F));
        // rigid in-phase translation and rotation at 0; out-of-phase translation and
        // rotation (W₁ = −W₂ linear in x) together at √(2K/m) = ω_Q0 = 44.72, a double root
        // without a sign change; then in-phase bending (4.7300/L)²√(e/m) = 44.75
        let w = db.natural_frequencies(60.0, &[]).unwrap();
        assert_eq!(&w[..2], &[0.0, 0.0], "{w:?}");
        let q0 = db.omega_q0();
        assert!(
            (w[2] - q0).abs() < 1e-6 * q0 && (w[3] - q0).abs() < 1e-6 * q0,
            "{w:?}"
        );
        let ff = (4.730040745f64 / 10.0).powi(2) * 200f64;
        assert!((w[4] - ff).abs() < 1e-9 * ff, "{w:?}");
        assert_eq!(w.len(), 5);
    }

    #[test]
    fn modes_are_mass_and_stiffness_orthogonal() {
        // seed Eq. 2-26: ∫(m₁φ_n1φ_m1 + m₂φ_n2φ_m2) = δ_nm, and the strain energy form gives
        // ω_n² δ_nm (Rayleigh quotient): both to 1e-9, for every end condition kind
        use End::*;
        let sp = Elastic { kz: 1e5, kr: 0.0 };
        let systems = [
            standard(
                1e5,
                (0.8, 0.2, sp, sp),
                (1.0, 1.0, SimplySupported, SimplySupported),
            ),
            standard(2e5, (1.0, 1.0, Clamped, Free), (1.0, 1.0, Clamped, Free)),
            standard(3e5, (1.0, 1.0, Clamped, Clamped), (0.8, 0.2, Free, Free)),
            standard(1e5, (1.0, 1.0, Free, Free), (1.0, 1.0, Free, Free)),
        ];
        for db in systems {
            let w = db.natural_frequencies(250.0, &[]).unwrap();
            let modes = db.modes(&w);
            for (i, a) in modes.iter().enumerate() {
                for (j, b) in modes.iter().enumerate() {
                    let m = mass_product(a, b);
                    let k = a.stiffness_product(b);
                    let (em, ek) = if i == j {
                        (1.0, a.omega * a.omega)
                    } else {
                        (0.0, 0.0)
                    };
                    let scale = (a.omega * b.omega).max(1.0);
                    assert!((m - em).abs() < 1e-9, "{db:?} modes {i},{j}: mass {m}");
                    assert!(
                        (k - ek).abs() < 1e-9 * scale.max(ek),
                        "{db:?} modes {i},{j}: stiffness {k} vs {ek}"
                    );
                }
            }
        }
    }

    #[test]
    fn harmonic_response_tends_to_the_static_deflection() {
        // SS–SS identical beams, P at midspan of the upper beam. Static: s = w₁ + w₂ has
        // s(L/2) = PL³/(48e); d = w₁ − w₂ solves e d'''' + 2K d = Pδ(x − L/2), so
        // d(L/2) = Σ_n (2P/L) sin²(nπ/2) / (e(nπ/L)⁴ + 2K). The modal expansion at Ω → 0
        // over the modes below 6000 rad/s (n ≤ 17) truncates at ≈ 1/(3·17³) of d: 1e-4.
        use End::SimplySupported as S;
        let (k, p, l, e, m) = (1e5, -1e4, 10.0, 4e6, 100.0);
        let db = standard(k, (1.0, 1.0, S, S), (1.0, 1.0, S, S));
        // closed-form frequencies as hints: they only add grid points, so that the pairs
        // ω_I, ω_II (0.2 rad/s apart at 5000 rad/s) are separated; the roots come from E
        let hints: Vec<f64> = (1..40)
            .flat_map(|n| {
                let l4 = (n as f64 * std::f64::consts::PI / l).powi(4);
                [(l4 * e / m).sqrt(), (l4 * e / m + 2.0 * k / m).sqrt()]
            })
            .collect();
        let w = db.natural_frequencies(6000.0, &hints).unwrap();
        assert_eq!(
            w.len(),
            hints.iter().filter(|&&h| h <= 6000.0).count(),
            "root count"
        );
        let modes = db.modes(&w);
        let s = p * l.powi(3) / (48.0 * e);
        let d: f64 = (0..2000)
            .map(|i| 2 * i + 1)
            .map(|n| 2.0 * p / l / (e * (n as f64 * std::f64::consts::PI / l).powi(4) + 2.0 * k))
            .sum();
        let w1 = 0.5 * (s + d);
        let modal = -harmonic_point_response(&modes, p, (0, 5.0), (0, 5.0), 1e-9, None);
        assert!((modal - w1).abs() < 1e-4 * w1.abs(), "{modal} vs {w1}");
        assert!(
            harmonic_point_response(&modes, p, (0, 5.0), (0, 5.0), 1e-9, Some(0.0)).abs() < 1e-300
        );
    }

    #[test]
    fn bad_input_is_an_error() {
        use End::SimplySupported as S;
        let db = standard(-1.0, (1.0, 1.0, S, S), (1.0, 1.0, S, S));
        assert!(matches!(
            db.natural_frequencies(100.0, &[]),
            Err(AnalyticalError::Invalid(_))
        ));
        let db = standard(1e5, (1.0, 1.0, S, S), (1.0, 1.0, S, S));
        assert!(matches!(
            db.natural_frequencies(0.0, &[]),
            Err(AnalyticalError::Invalid(_))
        ));
    }
}
