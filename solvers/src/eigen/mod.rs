//! The generalized symmetric eigenproblem K φ = ω² M φ (undamped natural vibration).
//!
//! Two methods, one result type:
//! * [`dense`]: Cholesky reduction of the shift-inverted pencil, C = Lᵀ(K − σM)⁻¹L with
//!   M = LLᵀ, and a full symmetric eigen decomposition; every mode of the model.
//! * [`lanczos`]: block shift-invert Lanczos in the M-inner product on the sparse LDLᵀ of
//!   K − σM (Ericsson and Ruhe 1980; Grimes, Lewis and Simon 1994), with full
//!   re-orthogonalisation, locking of converged modes, and a Sturm-sequence check
//!   (inertia of K − σ_c M) that proves no mode below the cut was missed.
//!
//! Modes are M-normalised (φᵀ M φ = 1). ω is in rad/s, f = ω/2π in Hz. Eigenvalues that
//! come out slightly negative from round-off (rigid-body modes) are reported as ω = 0.

pub mod damped;
pub mod dense;
mod kernels;
pub mod lanczos;

use crate::SolveError;
use faer::Mat;
use fe_core::SpMat;

/// Which modes to compute.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum ModeRequest {
    /// The `n` lowest modes.
    Lowest(usize),
    /// Every mode with f_lo ≤ f ≤ f_hi (Hz).
    Band {
        /// Lower bound (Hz).
        f_lo: f64,
        /// Upper bound (Hz).
        f_hi: f64,
    },
}

/// Which algorithm.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum EigenMethod {
    /// Dense up to [`EigenOptions::dense_limit`] equations, Lanczos above.
    Auto,
    /// Dense Cholesky reduction.
    Dense,
    /// Sparse shift-invert Lanczos.
    Lanczos,
}

/// Solver settings.
#[derive(Copy, Clone, Debug)]
pub struct EigenOptions {
    /// Algorithm (default `Auto`).
    pub method: EigenMethod,
    /// Largest model (equations) solved densely by `Auto` (default 800).
    pub dense_limit: usize,
    /// Base shift σ₀ (rad²/s²) of both methods; default −1, which keeps K − σM positive
    /// definite even when the structure has rigid-body modes.
    pub shift: f64,
    /// Lanczos only: move the shift to just below the estimated ω₁² (default true); when
    /// false, `shift` is used as given.
    pub auto_shift: bool,
    /// Convergence tolerance on the relative Ritz residual (default 1e-10).
    pub tol: f64,
}

impl Default for EigenOptions {
    fn default() -> Self {
        Self {
            method: EigenMethod::Auto,
            dense_limit: 800,
            shift: -1.0,
            auto_shift: true,
            tol: 1e-10,
        }
    }
}

/// The Sturm-sequence check of a Lanczos solution.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct SturmCheck {
    /// The cut σ_c (rad²/s²) at which K − σ_c M was factored.
    pub shift: f64,
    /// Eigenvalues below σ_c by the inertia of the factor.
    pub count: usize,
    /// Eigenvalues below σ_c that the solver returned (equal to `count` when it passes).
    pub found: usize,
}

/// Natural modes of a model.
#[derive(Clone, Debug)]
pub struct Modes {
    /// Eigenvalues ω² (rad²/s²), ascending.
    pub omega2: Vec<f64>,
    /// Mode shapes, one M-normalised column per mode, over the model's equations.
    pub shapes: Mat<f64>,
    /// "dense" or "lanczos".
    pub method: &'static str,
    /// The Sturm check (Lanczos only; the dense solver returns the whole spectrum).
    pub sturm: Option<SturmCheck>,
    /// Largest normwise backward error η = ‖Kφ − ω²Mφ‖ / ((‖K‖ + ω²‖M‖)‖φ‖) over the
    /// returned modes (1-norms of the matrices; Higham and Higham 1998). A correctly
    /// computed pair has η near 1e-16; the solve fails above [`BACKWARD_ERROR_LIMIT`].
    pub max_backward_error: f64,
    /// Estimate of the spectral condition number ω²_max / ω²_min of the pencil, with
    /// ω²_max ≥ max_i K_ii / M_ii (a Rayleigh quotient) and ω²_min the lowest non-zero
    /// eigenvalue found. Round-off limits the relative accuracy of ω²_min to about
    /// this number times 1e-16.
    pub condition_estimate: f64,
    /// Total Lanczos vectors built, i.e. applications of (K − σM)⁻¹M (a block step
    /// builds several; 0 for dense).
    pub lanczos_steps: usize,
}

impl Modes {
    /// Number of modes.
    pub fn len(&self) -> usize {
        self.omega2.len()
    }

    /// Whether no mode was returned.
    pub fn is_empty(&self) -> bool {
        self.omega2.is_empty()
    }

    /// Circular frequencies ω (rad/s); round-off negatives are reported as 0.
    pub fn omega(&self) -> Vec<f64> {
        self.omega2.iter().map(|&l| l.max(0.0).sqrt()).collect()
    }

    /// Frequencies f = ω/2π (Hz).
    pub fn freq_hz(&self) -> Vec<f64> {
        self.omega()
            .iter()
            .map(|w| w / (2.0 * std::f64::consts::PI))
            .collect()
    }
}

/// Threshold of [`Modes::condition_estimate`] above which results should be flagged.
pub const ILL_CONDITIONED: f64 = 1e12;

/// Solves K φ = ω² M φ for the requested modes. K and M must share one sparsity pattern
/// (as matrices from one [`fe_core::Assembler`] do).
pub fn solve(
    k: &SpMat,
    m: &SpMat,
    req: ModeRequest,
    opts: &EigenOptions,
) -> Result<Modes, SolveError> {
    let n = k.nrows();
    if let ModeRequest::Lowest(c) = req {
        if c == 0 {
            return Err(SolveError::BadRequest("zero modes requested".into()));
        }
        if c > n {
            return Err(SolveError::BadRequest(format!(
                "{c} modes requested but the model has {n} free DOFs"
            )));
        }
    }
    if let ModeRequest::Band { f_lo, f_hi } = req {
        if !(f_lo.is_finite() && f_hi.is_finite() && 0.0 <= f_lo && f_lo < f_hi) {
            return Err(SolveError::BadRequest(format!(
                "invalid band [{f_lo}, {f_hi}] Hz"
            )));
        }
    }
    let use_dense = match opts.method {
        EigenMethod::Dense => true,
        EigenMethod::Lanczos => false,
        EigenMethod::Auto => n <= opts.dense_limit,
    };
    // solved as K/c_k φ' = λ' M/c_m φ' (λ = λ' c_k/c_m, φ = φ'/√c_m): the same problem
    // whatever the units or the scale of the data
    let (ck, cm) = (even_power_of_two(k), even_power_of_two(m));
    let r = ck / cm;
    let (ks, ms) = (scaled(k, 1.0 / ck), scaled(m, 1.0 / cm));
    let req_s = match req {
        ModeRequest::Band { f_lo, f_hi } => ModeRequest::Band {
            f_lo: f_lo / r.sqrt(),
            f_hi: f_hi / r.sqrt(),
        },
        lowest => lowest,
    };
    let opts_s = EigenOptions {
        shift: opts.shift / r,
        ..*opts
    };
    let mut modes = if use_dense {
        dense::solve(&ks, &ms, req_s, opts_s.shift)?
    } else {
        lanczos::solve(&ks, &ms, req_s, &opts_s)?
    };
    modes.omega2.iter_mut().for_each(|l| *l *= r);
    if let Some(st) = &mut modes.sturm {
        st.shift *= r;
    }
    let s = 1.0 / cm.sqrt();
    modes
        .shapes
        .col_iter_mut()
        .for_each(|c| c.iter_mut().for_each(|v| *v *= s));
    if !(modes.omega2.iter().all(|l| l.is_finite())) {
        return Err(SolveError::BadRequest(format!(
            "the eigenvalues overflow: K and M differ by a factor {r:.1e}, beyond the range of numbers (check the units of the stiffness and mass data)"
        )));
    }
    finish(k, m, &mut modes);
    if modes.max_backward_error.is_nan() || modes.max_backward_error > BACKWARD_ERROR_LIMIT {
        return Err(SolveError::NoConvergence(format!(
            "{} solver returned modes with backward error {:.1e} > {BACKWARD_ERROR_LIMIT:.0e}",
            modes.method, modes.max_backward_error
        )));
    }
    Ok(modes)
}

/// Largest accepted backward error of a returned mode. Stable solvers give about 1e-16
/// whatever the conditioning; the faer eigenvector defect described in [`dense`] gave
/// 3.5e-4. Above this limit the modes are wrong and the solve fails.
pub const BACKWARD_ERROR_LIMIT: f64 = 1e-8;

/// The even power of two 4^j nearest the largest |a_ii| (1 when the diagonal is zero or
/// not finite): scaling by it is exact, and so is its square root.
fn even_power_of_two(a: &SpMat) -> f64 {
    let d = (0..a.ncols())
        .map(|j| {
            let rows = a.row_idx_of_col_raw(j);
            let vals = a.val_of_col(j);
            rows.iter()
                .zip(vals)
                .find(|(i, _)| **i == j)
                .map_or(0.0, |(_, v)| v.abs())
        })
        .fold(0.0, f64::max);
    if !(d.is_finite() && d > 0.0) {
        return 1.0;
    }
    let e = (d.log2() / 2.0).round() as i32;
    4f64.powi(e)
}

/// `a` times `s`, on its pattern.
fn scaled(a: &SpMat, s: f64) -> SpMat {
    let mut b = a.clone();
    b.val_mut().iter_mut().for_each(|v| *v *= s);
    b
}

/// Makes sure faer's global parallelism is `Par::Seq` ([`crate::factor_parallelism`]):
/// the dense decompositions (small models) then give the same bits on any number of
/// threads (issue 25, D15: the dense modes changed in their last digits between 1 and 2
/// threads) and beside any other run (a batch's bridges run side by side; a hold that
/// restored the setting when it ended raced with the others).
pub(crate) fn sequential() {
    let _ = crate::factor_parallelism();
}

/// 1-norm (largest absolute column sum) of a sparse matrix.
fn norm1(a: &SpMat) -> f64 {
    (0..a.ncols())
        .map(|j| a.val_of_col(j).iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// Backward errors and the conditioning estimate, shared by both methods.
fn finish(k: &SpMat, m: &SpMat, modes: &mut Modes) {
    let (nk, nm) = (norm1(k), norm1(m));
    let mut worst: f64 = 0.0;
    for (j, &lam) in modes.omega2.iter().enumerate() {
        let x = modes.shapes.col(j);
        let r = k * x - (m * x) * faer::Scale(lam);
        let denom = (nk + lam.abs() * nm) * x.norm_l1();
        worst = worst.max(if denom > 0.0 {
            r.norm_l1() / denom
        } else {
            f64::NAN
        });
    }
    modes.max_backward_error = worst;
    let lam_max = diag_ratio_max(k, m);
    let lam_min = modes
        .omega2
        .iter()
        .copied()
        .find(|&l| l > 1e-9 * lam_max * f64::EPSILON.sqrt())
        .unwrap_or(f64::NAN);
    modes.condition_estimate = lam_max / lam_min;
}

/// max_i K_ii / M_ii over DOFs with mass: a lower bound of ω²_max.
fn diag_ratio_max(k: &SpMat, m: &SpMat) -> f64 {
    let diag = |a: &SpMat, j: usize| {
        let r = a.row_idx_of_col_raw(j);
        r.iter()
            .position(|&i| i == j)
            .map_or(0.0, |p| a.val_of_col(j)[p])
    };
    (0..k.ncols())
        .filter_map(|j| {
            let mj = diag(m, j);
            (mj > 0.0).then(|| diag(k, j) / mj)
        })
        .fold(0.0, f64::max)
}

#[cfg(test)]
pub(crate) mod test_problems {
    use faer::sparse::{SparseColMat, Triplet};
    use fe_core::SpMat;

    /// Fixed–fixed bar of n interior nodes, linear elements, consistent mass on (0, 1):
    /// exact discrete eigenvalues λ_k = 6/h² · (1 − cos kπh)/(2 + cos kπh).
    pub fn bar(n: usize) -> (SpMat, SpMat, Vec<f64>) {
        let h = 1.0 / (n as f64 + 1.0);
        let (mut tk, mut tm) = (Vec::new(), Vec::new());
        for i in 0..n {
            tk.push(Triplet::new(i, i, 2.0 / h));
            tm.push(Triplet::new(i, i, 4.0 * h / 6.0));
            if i + 1 < n {
                for (a, b) in [(i, i + 1), (i + 1, i)] {
                    tk.push(Triplet::new(a, b, -1.0 / h));
                    tm.push(Triplet::new(a, b, h / 6.0));
                }
            }
        }
        let k = SparseColMat::try_new_from_triplets(n, n, &tk).unwrap();
        let m = SparseColMat::try_new_from_triplets(n, n, &tm).unwrap();
        let exact = (1..=n)
            .map(|j| {
                let th = j as f64 * std::f64::consts::PI * h;
                6.0 / (h * h) * 2.0 * (th / 2.0).sin().powi(2) / (2.0 + th.cos())
            })
            .collect();
        (k, m, exact)
    }
}
