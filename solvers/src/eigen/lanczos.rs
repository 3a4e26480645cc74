//! Shift-invert Lanczos in the M-inner product for the lowest modes of K φ = λ M φ.
//!
//! The operator OP = (K − σM)⁻¹ M is self-adjoint in the M-inner product and has the
//! eigenvalues θ = 1/(λ − σ), so the lowest λ above σ become the dominant θ (Ericsson and
//! Ruhe 1980; ARPACK mode 3, Lehoucq, Sorensen and Yang 1998). Each run builds an
//! M-orthonormal Krylov basis Q with full re-orthogonalisation (two Gram–Schmidt passes),
//! the tridiagonal T = QᵀM OP Q, and accepts Ritz pairs whose residual estimate
//! |β_m s_{m,i}| ≤ tol·θ_i. Converged modes are locked: later runs are kept M-orthogonal
//! to them, so a run finds the next modes, including the second member of a repeated or
//! nearly coincident pair.
//!
//! Completeness is proved, not assumed: after convergence K − σ_c M is factored at a cut
//! σ_c just above the wanted modes and the number of negative pivots (Sturm sequence
//! property, Sylvester's law of inertia; Bathe 2014, §11.4.3) must equal the number of
//! modes found below σ_c. If it is larger, the missing modes are sought by further runs.

use super::{EigenOptions, ModeRequest, Modes, SturmCheck};
use crate::{SolveError, SymmetricFactor};
use faer::{Col, Mat, MatMut, Side};
use fe_core::SpMat;

/// Upper limit on the number of Lanczos runs (restarts with locking).
const MAX_RUNS: usize = 40;

/// A converged eigenpair with M x kept for cheap M-orthogonalisation.
struct Pair {
    lam: f64,
    x: Col<f64>,
    mx: Col<f64>,
}

/// Lowest modes (or a band) by shift-invert Lanczos with locking and a Sturm check.
pub fn solve(
    k: &SpMat,
    m: &SpMat,
    req: ModeRequest,
    opts: &EigenOptions,
) -> Result<Modes, SolveError> {
    let n = k.nrows();
    let mut a = shifted(k, m, opts.shift)?;
    let mut fac = SymmetricFactor::analyze(a.symbolic())?;
    let two_pi = 2.0 * std::f64::consts::PI;
    let (wanted, band) = match req {
        ModeRequest::Lowest(c) => (c, None),
        ModeRequest::Band { f_lo, f_hi } => {
            let (lo, hi) = ((two_pi * f_lo).powi(2), (two_pi * f_hi).powi(2));
            refill(&mut a, k, m, hi);
            fac.factor(a.as_ref())?;
            (fac.inertia().negative, Some((lo, hi)))
        }
    };
    if wanted == 0 {
        return Ok(empty(n));
    }
    let mut total_steps = 0;
    let sigma = match opts.auto_shift {
        true => auto_shift(&mut a, &mut fac, k, m, opts, &mut total_steps)?,
        false => {
            factor_below_spectrum(&mut a, &mut fac, k, m, opts.shift)?;
            opts.shift
        }
    };
    let mut found: Vec<Pair> = Vec::new();
    let mut target = (wanted + wanted.clamp(1, 5)).min(n);
    let mut growth = 1;
    let mut sturm = None;
    for run in 0..MAX_RUNS {
        let need = target.saturating_sub(found.len());
        if need > 0 {
            let room = n - found.len();
            if room == 0 {
                break;
            }
            let steps = ((2 * need + 20) * growth).min(room);
            let (pairs, done) =
                lanczos_run(&mut fac, m, &found, steps, opts.tol, run as u64, sigma);
            total_steps += done;
            if pairs.is_empty() {
                if steps == room {
                    return Err(SolveError::NoConvergence(format!(
                        "no Ritz pair converged in a full {steps}-step Lanczos run (tolerance {})",
                        opts.tol
                    )));
                }
                growth *= 2;
                continue;
            }
            found.extend(pairs);
            found.sort_by(|p, q| p.lam.total_cmp(&q.lam));
            if found.len() < target {
                continue;
            }
        }
        // Sturm check at a cut above the wanted modes
        let cut = match band {
            Some((_, hi)) => hi,
            None => cut_above(&found, wanted),
        };
        refill(&mut a, k, m, cut);
        fac.factor(a.as_ref())?;
        let count = fac.inertia().negative;
        let below = found.iter().filter(|p| p.lam < cut).count();
        sturm = Some(SturmCheck {
            shift: cut,
            count,
            found: below,
        });
        if count == below {
            break;
        }
        if count < below {
            return Err(SolveError::NoConvergence(format!(
                "Sturm count {count} below σ_c = {cut:.6e} but {below} modes found (duplicated modes)"
            )));
        }
        target = found.len() + (count - below) + 1;
        refill(&mut a, k, m, sigma);
        fac.factor(a.as_ref())?;
    }
    let sturm = sturm.filter(|s| s.count == s.found).ok_or_else(|| {
        SolveError::NoConvergence(format!(
            "Sturm check not satisfied after {MAX_RUNS} Lanczos runs"
        ))
    })?;
    let keep: Vec<&Pair> = match band {
        Some((lo, hi)) => found
            .iter()
            .filter(|p| p.lam >= lo && p.lam <= hi)
            .collect(),
        None => found.iter().take(wanted).collect(),
    };
    Ok(Modes {
        omega2: keep.iter().map(|p| p.lam).collect(),
        shapes: Mat::from_fn(n, keep.len(), |i, j| keep[j].x[i]),
        method: "lanczos",
        sturm: Some(sturm),
        max_backward_error: 0.0,
        condition_estimate: 0.0,
        lanczos_steps: total_steps,
    })
}

/// Factors K − σM and checks that σ lies below every eigenvalue.
fn factor_below_spectrum(
    a: &mut SpMat,
    fac: &mut SymmetricFactor,
    k: &SpMat,
    m: &SpMat,
    sigma: f64,
) -> Result<(), SolveError> {
    refill(a, k, m, sigma);
    fac.factor(a.as_ref()).map_err(|e| match e {
        SolveError::Singular { equation } => SolveError::NotPositiveDefinite(format!(
            "K − σM is singular at σ = {sigma} rad²/s² (equation {equation}): move the shift"
        )),
        e => e,
    })?;
    match fac.inertia().negative {
        0 => Ok(()),
        c => Err(SolveError::BadRequest(format!(
            "the shift σ = {sigma} rad²/s² lies above {c} eigenvalue(s); it must lie below the lowest one"
        ))),
    }
}

/// Steps of the short run that estimates ω₁² for the automatic shift.
const PROBE_STEPS: usize = 30;

/// Automatic shift: a short run at the base shift σ₀ (`opts.shift`) gives an upper bound
/// λ̂ ≥ λ₁ (the Ritz value of the dominant θ); σ is then the largest of
/// λ̂(1 − 10⁻ᵏ), k = 4, 3, 2, 1, and λ̂/2 at which K − σM is still positive definite
/// (Sturm count 0), else σ₀. A shift just below λ₁ separates a cluster of close modes, such as
/// the span modes of a long viaduct, that a shift far below it would leave bunched
/// (θ = 1/(λ − σ)). Leaves `fac` factored at the returned shift.
fn auto_shift(
    a: &mut SpMat,
    fac: &mut SymmetricFactor,
    k: &SpMat,
    m: &SpMat,
    opts: &EigenOptions,
    steps: &mut usize,
) -> Result<f64, SolveError> {
    let base = opts.shift;
    factor_below_spectrum(a, fac, k, m, base)?;
    let (theta, done) = dominant_ritz_value(fac, m, PROBE_STEPS.min(k.nrows()));
    *steps += done;
    let Some(theta) = theta.filter(|t| *t > 0.0) else {
        return Ok(base);
    };
    let est = base + 1.0 / theta;
    for frac in [1e-4, 1e-3, 1e-2, 1e-1, 0.5] {
        let sigma = est * (1.0 - frac);
        if sigma <= base {
            break;
        }
        refill(a, k, m, sigma);
        if fac.factor(a.as_ref()).is_ok() && fac.inertia().negative == 0 {
            return Ok(sigma);
        }
    }
    factor_below_spectrum(a, fac, k, m, base)?;
    Ok(base)
}

/// The largest Ritz value θ of a short Lanczos run (no locking, no convergence test).
fn dominant_ritz_value(fac: &mut SymmetricFactor, m: &SpMat, steps: usize) -> (Option<f64>, usize) {
    let basis = krylov(fac, m, &[], steps, u64::MAX);
    let done = basis.steps();
    let t = basis.tridiagonal();
    let top = t
        .self_adjoint_eigenvalues(Side::Lower)
        .ok()
        .and_then(|v| v.last().copied());
    (top, done)
}

fn empty(n: usize) -> Modes {
    Modes {
        omega2: Vec::new(),
        shapes: Mat::zeros(n, 0),
        method: "lanczos",
        sturm: None,
        max_backward_error: 0.0,
        condition_estimate: 0.0,
        lanczos_steps: 0,
    }
}

/// A cut between the wanted-th mode and the next distinct one found (a cluster of
/// coincident modes is kept on one side), or just above the last mode found.
fn cut_above(found: &[Pair], wanted: usize) -> f64 {
    let lw = found[wanted - 1].lam;
    let tol = 1e-8 * lw.abs().max(1e-300);
    match found[wanted..].iter().find(|p| p.lam > lw + tol) {
        Some(p) => 0.5 * (lw + p.lam),
        None => lw + 1e-6 * lw.abs().max(1.0),
    }
}

/// K − σM, assuming K and M share one pattern (checked).
fn shifted(k: &SpMat, m: &SpMat, sigma: f64) -> Result<SpMat, SolveError> {
    if k.symbolic().col_ptr() != m.symbolic().col_ptr()
        || k.symbolic().row_idx() != m.symbolic().row_idx()
    {
        return Err(SolveError::BadRequest(
            "K and M must share one sparsity pattern".into(),
        ));
    }
    let mut a = k.clone();
    refill(&mut a, k, m, sigma);
    Ok(a)
}

fn refill(a: &mut SpMat, k: &SpMat, m: &SpMat, sigma: f64) {
    for ((v, kv), mv) in a.val_mut().iter_mut().zip(k.val()).zip(m.val()) {
        *v = kv - sigma * mv;
    }
}

/// Deterministic start vector with entries in (−1, 1) (splitmix64).
fn start_vector(n: usize, seed: u64) -> Col<f64> {
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0xD1B5_4A32_D192_ED03;
    Col::from_fn(n, |_| {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    })
}

/// w ← w − X (MXᵀ w) over the locked pairs.
fn deflate(w: &mut Col<f64>, locked: &[Pair]) {
    for p in locked {
        let c = p.mx.transpose() * &*w;
        *w -= &p.x * faer::Scale(c);
    }
}

fn apply_op(fac: &mut SymmetricFactor, w: &mut Col<f64>) {
    let n = w.nrows();
    let s = w
        .as_mut()
        .try_as_col_major_mut()
        .expect("contiguous column")
        .as_slice_mut();
    fac.solve_in_place(MatMut::from_column_major_slice_mut(s, n, 1));
}

/// An M-orthonormal Krylov basis of OP and its tridiagonal projection.
struct Basis {
    q: Mat<f64>,
    mq: Mat<f64>,
    alpha: Vec<f64>,
    beta: Vec<f64>,
    /// Whether the last β vanished (an invariant subspace: every Ritz pair is exact).
    invariant: bool,
}

impl Basis {
    fn steps(&self) -> usize {
        self.alpha.len()
    }

    /// T = QᵀM OP Q (symmetric tridiagonal).
    fn tridiagonal(&self) -> Mat<f64> {
        let (a, b) = (&self.alpha, &self.beta);
        Mat::from_fn(a.len(), a.len(), |i, j| match i.abs_diff(j) {
            0 => a[i],
            1 => b[i.min(j)],
            _ => 0.0,
        })
    }
}

/// At most `steps` Lanczos steps from a deterministic start vector, M-orthogonal to the
/// locked pairs (fewer when an invariant subspace is reached; none for a zero start).
fn krylov(fac: &mut SymmetricFactor, m: &SpMat, locked: &[Pair], steps: usize, seed: u64) -> Basis {
    let n = m.nrows();
    // start in the range of OP (purges components of massless DOFs), deflated
    let mut r = m * start_vector(n, seed);
    apply_op(fac, &mut r);
    deflate(&mut r, locked);
    let mut basis = Basis {
        q: Mat::zeros(n, steps + 1),
        mq: Mat::zeros(n, steps + 1),
        alpha: Vec::with_capacity(steps),
        beta: Vec::with_capacity(steps),
        invariant: false,
    };
    let mr = m * &r;
    let nrm = (r.transpose() * &mr).max(0.0).sqrt();
    if nrm == 0.0 {
        return basis;
    }
    basis.q.col_mut(0).copy_from(&r * faer::Scale(1.0 / nrm));
    basis.mq.col_mut(0).copy_from(&mr * faer::Scale(1.0 / nrm));
    for j in 0..steps {
        let (q, mq) = (&mut basis.q, &mut basis.mq);
        let mut w = mq.col(j).to_owned();
        apply_op(fac, &mut w);
        deflate(&mut w, locked);
        let mut a_j = 0.0;
        for _ in 0..2 {
            let c = mq.subcols(0, j + 1).transpose() * &w;
            w -= q.subcols(0, j + 1) * &c;
            a_j += c[j];
        }
        let mw = m * &w;
        let b = (w.transpose() * &mw).max(0.0).sqrt();
        basis.alpha.push(a_j);
        basis.beta.push(b);
        if b <= 1e-13 * a_j.abs() {
            basis.invariant = true;
            break;
        }
        q.col_mut(j + 1).copy_from(&w * faer::Scale(1.0 / b));
        mq.col_mut(j + 1).copy_from(&mw * faer::Scale(1.0 / b));
    }
    basis
}

/// One Lanczos run of at most `steps` steps; returns the converged Ritz pairs (as
/// eigenpairs λ = σ + 1/θ, M-normalised) and the number of steps taken.
fn lanczos_run(
    fac: &mut SymmetricFactor,
    m: &SpMat,
    locked: &[Pair],
    steps: usize,
    tol: f64,
    seed: u64,
    sigma: f64,
) -> (Vec<Pair>, usize) {
    let basis = krylov(fac, m, locked, steps, seed);
    let done = basis.steps();
    if done == 0 {
        return (Vec::new(), 0);
    }
    let Ok(e) = basis.tridiagonal().self_adjoint_eigen(Side::Lower) else {
        return (Vec::new(), done);
    };
    let b_last = if basis.invariant {
        0.0
    } else {
        basis.beta[done - 1]
    };
    let mut out = Vec::new();
    for i in (0..done).rev() {
        let theta = e.S()[i];
        if theta <= 0.0 {
            continue;
        }
        let est = (b_last * e.U()[(done - 1, i)]).abs();
        if est > tol * theta {
            continue;
        }
        let mut x = basis.q.subcols(0, done) * e.U().col(i);
        let mut mx = basis.mq.subcols(0, done) * e.U().col(i);
        let nrm = (x.transpose() * &mx).max(0.0).sqrt();
        if nrm == 0.0 {
            continue;
        }
        x *= faer::Scale(1.0 / nrm);
        mx *= faer::Scale(1.0 / nrm);
        out.push(Pair {
            lam: sigma + 1.0 / theta,
            x,
            mx,
        });
    }
    (out, done)
}

#[cfg(test)]
mod tests {
    use super::super::test_problems::bar;
    use super::super::{EigenMethod, EigenOptions};
    use super::*;

    fn opts() -> EigenOptions {
        EigenOptions {
            method: EigenMethod::Lanczos,
            ..Default::default()
        }
    }

    #[test]
    fn lanczos_finds_the_lowest_bar_modes_and_passes_the_sturm_check() {
        // exact discrete eigenvalues (closed form), to the round-off bound κε with
        // κ = λ_max/λ_1 ≈ 1.2e7 for n = 3000, i.e. 2.7e-9 relative (observed 1.2e-10)
        let (k, m, exact) = bar(3000);
        let tol = f64::EPSILON * exact[exact.len() - 1] / exact[0];
        let modes = super::super::solve(&k, &m, ModeRequest::Lowest(12), &opts()).unwrap();
        for (l, e) in modes.omega2.iter().zip(&exact) {
            assert!((l - e).abs() < tol * e, "{l} vs {e} (tol {tol:.1e})");
        }
        let s = modes.sturm.unwrap();
        assert_eq!(s.count, s.found);
        assert!(
            modes.max_backward_error < 1e-14,
            "{}",
            modes.max_backward_error
        );
    }

    #[test]
    fn repeated_eigenvalues_are_all_found() {
        // two identical uncoupled bars: every eigenvalue is double; a single-vector Lanczos
        // run sees each once, the Sturm check and locking must recover the twins
        let (k1, m1, exact) = bar(400);
        let n = 400;
        let dup = |a: &SpMat| {
            let mut t = Vec::new();
            for j in 0..n {
                for (i, &v) in a.row_idx_of_col(j).zip(a.val_of_col(j)) {
                    t.push(faer::sparse::Triplet::new(i, j, v));
                    t.push(faer::sparse::Triplet::new(i + n, j + n, v));
                }
            }
            SpMat::try_new_from_triplets(2 * n, 2 * n, &t).unwrap()
        };
        let (k, m) = (dup(&k1), dup(&m1));
        let modes = super::super::solve(&k, &m, ModeRequest::Lowest(8), &opts()).unwrap();
        for i in 0..8 {
            let e = exact[i / 2];
            assert!(
                (modes.omega2[i] - e).abs() < 1e-9 * e,
                "mode {i}: {} vs {e}",
                modes.omega2[i]
            );
        }
    }

    #[test]
    fn band_request_returns_exactly_the_modes_in_the_band() {
        let (k, m, exact) = bar(2000);
        let f = |l: f64| l.sqrt() / (2.0 * std::f64::consts::PI);
        let (f_lo, f_hi) = (f(exact[3]) * 0.999, f(exact[9]) * 1.001);
        let modes = super::super::solve(&k, &m, ModeRequest::Band { f_lo, f_hi }, &opts()).unwrap();
        assert_eq!(modes.len(), 7);
        assert!((modes.omega2[0] - exact[3]).abs() < 1e-9 * exact[3]);
    }
}
