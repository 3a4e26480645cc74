//! Sparse symmetric LDLᵀ on faer with symbolic reuse and inertia (Sturm count).

use crate::SolveError;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::ldlt::factor::{LdltError, LdltRegularization};
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, simplicial, supernodal, CholeskySymbolicParams, LdltRef,
    SymbolicCholesky, SymbolicCholeskyRaw,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side};

/// Inertia of a symmetric matrix: the numbers of negative, zero and positive eigenvalues
/// (Sylvester's law: those of D in A = L D Lᵀ).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Inertia {
    /// Negative eigenvalues. For A = K − σM this is the number of ω² below σ (Sturm count).
    pub negative: usize,
    /// Zero pivots.
    pub zero: usize,
    /// Positive eigenvalues.
    pub positive: usize,
}

/// A sparse symmetric LDLᵀ factorisation (no pivoting) with a fill-reducing AMD ordering
/// computed once by [`SymmetricFactor::analyze`]; [`SymmetricFactor::factor`] recomputes
/// only the numeric values for a matrix of the same pattern, reusing all buffers.
pub struct SymmetricFactor {
    symbolic: SymbolicCholesky<usize>,
    values: Vec<f64>,
    mem: MemBuffer,
    /// Right-hand sides per solve that `mem` has room for.
    rhs_room: usize,
    par: Par,
    factored: bool,
}

impl std::fmt::Debug for SymmetricFactor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SymmetricFactor")
            .field("n", &self.symbolic.nrows())
            .field("nnz_factor", &self.values.len())
            .field("factored", &self.factored)
            .finish()
    }
}

/// Workspace for the numeric factorisation and for solves with `rhs` right-hand sides.
fn scratch(
    symbolic: &SymbolicCholesky<usize>,
    par: Par,
    rhs: usize,
) -> Result<MemBuffer, SolveError> {
    let req = symbolic
        .factorize_numeric_ldlt_scratch::<f64>(par, Default::default())
        .or(symbolic.solve_in_place_scratch::<f64>(rhs, par));
    MemBuffer::try_new(req).map_err(|_| SolveError::LinAlg("out of memory".into()))
}

impl SymmetricFactor {
    /// Symbolic analysis of a symmetric pattern (both triangles stored).
    pub fn analyze(pattern: SymbolicSparseColMatRef<'_, usize>) -> Result<Self, SolveError> {
        Self::analyze_with(pattern, SupernodalThreshold::AUTO)
    }

    /// As [`Self::analyze`], choosing the simplicial or supernodal kernel by `threshold`.
    fn analyze_with(
        pattern: SymbolicSparseColMatRef<'_, usize>,
        threshold: SupernodalThreshold,
    ) -> Result<Self, SolveError> {
        let params = CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: threshold,
            ..Default::default()
        };
        let symbolic =
            factorize_symbolic_cholesky(pattern, Side::Lower, Default::default(), params)
                .map_err(|e| SolveError::LinAlg(format!("{e:?}")))?;
        let par = crate::factor_parallelism();
        let mem = scratch(&symbolic, par, 1)?;
        Ok(Self {
            values: vec![0.0; symbolic.len_val()],
            symbolic,
            mem,
            rhs_room: 1,
            par,
            factored: false,
        })
    }

    /// Dimension.
    pub fn n(&self) -> usize {
        self.symbolic.nrows()
    }

    /// Non-zeros of the factor L.
    pub fn nnz_factor(&self) -> usize {
        self.values.len()
    }

    /// Numeric factorisation of `a` (same pattern as analysed). A zero pivot gives
    /// [`SolveError::Singular`] naming the equation in the original numbering.
    pub fn factor(&mut self, a: SparseColMatRef<'_, usize, f64>) -> Result<(), SolveError> {
        self.factored = false;
        let res = self.symbolic.factorize_numeric_ldlt(
            &mut self.values,
            a,
            Side::Lower,
            LdltRegularization::default(),
            self.par,
            MemStack::new(&mut self.mem),
            Default::default(),
        );
        match res {
            Ok(_) => {
                self.factored = true;
                if let Some(eq) = self.negligible_pivot(a) {
                    self.factored = false;
                    return Err(SolveError::Singular { equation: eq });
                }
                Ok(())
            }
            Err(e) => {
                // faer reports the pivot position 1-based
                let LdltError::ZeroPivot { index } = e;
                Err(SolveError::Singular {
                    equation: self.original_index(index.saturating_sub(1)),
                })
            }
        }
    }

    /// Solves A x = b in place for every column of `rhs` with the last factorisation.
    pub fn solve_in_place(&mut self, rhs: MatMut<'_, f64>) {
        assert!(self.factored, "solve before a successful factorisation");
        if rhs.ncols() > self.rhs_room {
            self.mem = scratch(&self.symbolic, self.par, rhs.ncols())
                .expect("memory for the right-hand sides");
            self.rhs_room = rhs.ncols();
        }
        LdltRef::new(&self.symbolic, &self.values).solve_in_place_with_conj(
            Conj::No,
            rhs,
            self.par,
            MemStack::new(&mut self.mem),
        );
    }

    fn original_index(&self, permuted: usize) -> usize {
        match self.symbolic.perm() {
            Some(p) => p.arrays().0[permuted],
            None => permuted,
        }
    }

    /// D of A = L D Lᵀ, in the factor's (permuted) order.
    fn pivots(&self) -> Vec<f64> {
        match self.symbolic.raw() {
            SymbolicCholeskyRaw::Simplicial(s) => {
                // diagonal entry first in each column of the unit-lower factor, holding D
                let l = simplicial::SimplicialLdltRef::new(s, &self.values);
                let cp = s.col_ptr();
                (0..s.nrows()).map(|j| l.values()[cp[j]]).collect()
            }
            SymbolicCholeskyRaw::Supernodal(s) => {
                let l = supernodal::SupernodalLdltRef::new(s, &self.values);
                let mut d = Vec::with_capacity(s.nrows());
                for k in 0..s.n_supernodes() {
                    let m = l.supernode(k).val();
                    d.extend((0..m.ncols()).map(|i| m[(i, i)]));
                }
                d
            }
        }
    }

    /// The first pivot that is zero to working precision relative to the matrix diagonal
    /// (|d_k| ≤ 1e-13 |a_kk|: what round-off leaves of an exactly singular pivot), in the
    /// original numbering.
    fn negligible_pivot(&self, a: SparseColMatRef<'_, usize, f64>) -> Option<usize> {
        let diag = |j: usize| {
            let rows = a.row_idx_of_col_raw(j);
            rows.iter()
                .position(|&r| r == j)
                .map_or(0.0, |p| a.val_of_col(j)[p].abs())
        };
        let scale = (0..a.ncols()).map(diag).fold(0.0f64, f64::max);
        self.pivots().iter().enumerate().find_map(|(k, &d)| {
            let j = self.original_index(k);
            let ajj = diag(j).max(1e-300 * scale);
            (d.abs() <= 1e-13 * ajj).then_some(j)
        })
    }

    /// Inertia of the factored matrix. For A = K − σM with M positive definite,
    /// `negative` counts the eigenvalues ω² < σ (Sturm sequence property).
    pub fn inertia(&self) -> Inertia {
        assert!(self.factored, "inertia before a successful factorisation");
        let mut i = Inertia {
            negative: 0,
            zero: 0,
            positive: 0,
        };
        for p in self.pivots() {
            if p < 0.0 {
                i.negative += 1;
            } else if p > 0.0 {
                i.positive += 1;
            } else {
                i.zero += 1;
            }
        }
        i
    }
}

/// The columns of a sparse matrix whose stored values are all zero: of a mass matrix,
/// the DOFs without mass (the bending rotations under translational lumping).
pub(crate) fn zero_columns(a: &fe_core::SpMat) -> Vec<usize> {
    let cp = a.symbolic().col_ptr();
    (0..a.ncols())
        .filter(|&j| a.val()[cp[j]..cp[j + 1]].iter().all(|v| *v == 0.0))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::sparse::{SparseColMat, Triplet};
    use faer::Mat;

    /// 1D Laplacian tridiag(−1, 2, −1) − σ I; eigenvalues 2 − 2cos(kπ/(n+1)).
    fn laplacian(n: usize, sigma: f64) -> SparseColMat<usize, f64> {
        let mut t = Vec::new();
        for i in 0..n {
            t.push(Triplet::new(i, i, 2.0 - sigma));
            if i + 1 < n {
                t.push(Triplet::new(i, i + 1, -1.0));
                t.push(Triplet::new(i + 1, i, -1.0));
            }
        }
        SparseColMat::try_new_from_triplets(n, n, &t).unwrap()
    }

    #[test]
    fn solves_and_refactors_on_the_same_symbolic_analysis() {
        let n = 50;
        let a = laplacian(n, -0.5);
        let mut f = SymmetricFactor::analyze(a.symbolic()).unwrap();
        for sigma in [-0.5, -1.0, 0.3] {
            let a = laplacian(n, sigma);
            f.factor(a.as_ref()).unwrap();
            let b = Mat::<f64>::from_fn(n, 1, |i, _| (i as f64).sin());
            let mut x = b.clone();
            f.solve_in_place(x.as_mut());
            let r = &a * &x - &b;
            assert!(
                r.norm_l2() < 1e-12 * b.norm_l2() * 1e2,
                "σ={sigma}: residual {}",
                r.norm_l2()
            );
        }
    }

    #[test]
    fn inertia_counts_eigenvalues_below_the_shift() {
        // exact count of 2 − 2cos(kπ/(n+1)) < σ, for several σ
        let n = 40;
        for sigma in [0.05, 0.5, 1.3, 2.0 + 1e-3, 3.9] {
            let expect = (1..=n)
                .filter(|&k| {
                    2.0 - 2.0 * (k as f64 * std::f64::consts::PI / (n as f64 + 1.0)).cos() < sigma
                })
                .count();
            let a = laplacian(n, sigma);
            for kernel in [
                SupernodalThreshold::FORCE_SIMPLICIAL,
                SupernodalThreshold::FORCE_SUPERNODAL,
            ] {
                let mut f = SymmetricFactor::analyze_with(a.symbolic(), kernel).unwrap();
                f.factor(a.as_ref()).unwrap();
                let i = f.inertia();
                assert_eq!(i.negative, expect, "σ = {sigma}, {kernel:?}");
                assert_eq!(i.negative + i.positive, n);
            }
        }
    }

    #[test]
    fn singular_matrix_is_reported_not_solved() {
        // free–free chain: tridiag with 1 at both ends is singular (rigid translation)
        let n = 5;
        let mut t = Vec::new();
        for e in 0..n - 1 {
            for (r, c, v) in [
                (e, e, 1.0),
                (e + 1, e + 1, 1.0),
                (e, e + 1, -1.0),
                (e + 1, e, -1.0),
            ] {
                t.push(Triplet::new(r, c, v));
            }
        }
        let a = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &t).unwrap();
        let mut f = SymmetricFactor::analyze(a.symbolic()).unwrap();
        assert!(matches!(
            f.factor(a.as_ref()),
            Err(SolveError::Singular { .. })
        ));
    }
}
