//! Memory-bound kernels of the block Lanczos runs on tall blocks (n × b, b ≤ 8): each
//! streams the large operand once per block instead of once per column, in parallel over
//! fixed row chunks (the same sums on any number of threads).
//!
//! On a 10⁶-DOF model a basis column is 8 MB; the re-orthogonalisation reads the basis
//! twice per pass and M once per block, so memory traffic, not arithmetic, sets the cost.

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatMut, MatRef, Par};
use fe_core::SpMat;
use rayon::prelude::*;

/// Rows per parallel chunk: a chunk of an 8-column block (256 KiB) stays in cache while
/// the basis streams past it.
const CHUNK: usize = 4096;

fn col(a: MatRef<'_, f64>, j: usize, rows: std::ops::Range<usize>) -> &[f64] {
    &a.col(j)
        .try_as_col_major()
        .expect("contiguous column")
        .as_slice()[rows]
}

/// Aᵀ W (m × b) for A n × m, W n × b: per row chunk faer's (SIMD) product, the chunks'
/// sums added in chunk order.
pub fn gram(a: MatRef<'_, f64>, w: MatRef<'_, f64>) -> Mat<f64> {
    let (n, m, b) = (a.nrows(), a.ncols(), w.ncols());
    let parts: Vec<Mat<f64>> = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let (r0, len) = (c * CHUNK, CHUNK.min(n - c * CHUNK));
            let mut g = Mat::zeros(m, b);
            matmul(
                g.as_mut(),
                Accum::Replace,
                a.subrows(r0, len).transpose(),
                w.subrows(r0, len),
                1.0,
                Par::Seq,
            );
            g
        })
        .collect();
    let mut g = Mat::zeros(m, b);
    for p in &parts {
        g += p;
    }
    g
}

/// W ← W + α A C for A n × m, C m × b, W n × b: per row chunk of W faer's product.
pub fn add_product(w: MatMut<'_, f64>, alpha: f64, a: MatRef<'_, f64>, c: MatRef<'_, f64>) {
    let n = a.nrows();
    let mut chunks = Vec::with_capacity(n.div_ceil(CHUNK));
    let mut rest = w;
    while rest.nrows() > CHUNK {
        let (head, tail) = rest.split_at_row_mut(CHUNK);
        chunks.push(head);
        rest = tail;
    }
    chunks.push(rest);
    chunks.into_par_iter().enumerate().for_each(|(ch, wc)| {
        let len = wc.nrows();
        matmul(
            wc,
            Accum::Add,
            a.subrows(ch * CHUNK, len),
            c,
            alpha,
            Par::Seq,
        );
    });
}

/// Y ← M X for a symmetric M (both triangles stored, by columns: column j is row j), X and
/// Y n × b column-major; each output row is a dot product of a column of M with X, so
/// rows are computed in parallel and M is read once for all b columns. `work`: buffers
/// kept between calls.
pub fn symmetric_product(
    m: &SpMat,
    x: MatRef<'_, f64>,
    mut y: MatMut<'_, f64>,
    work: &mut Vec<f64>,
) {
    let (n, b) = (x.nrows(), x.ncols());
    // X and Y by rows (the b values of a row side by side) in `work`
    work.resize(2 * n * b, 0.0);
    let (xr, yr) = work.split_at_mut(n * b);
    for k in 0..b {
        for (i, v) in col(x, k, 0..n).iter().enumerate() {
            xr[i * b + k] = *v;
        }
    }
    yr.fill(0.0);
    let (cp, ri, val) = (m.symbolic().col_ptr(), m.symbolic().row_idx(), m.val());
    yr.par_chunks_mut(CHUNK * b)
        .enumerate()
        .for_each(|(c, out)| {
            for (r, yj) in out.chunks_mut(b).enumerate() {
                let j = c * CHUNK + r;
                for p in cp[j]..cp[j + 1] {
                    let (v, xi) = (val[p], &xr[ri[p] * b..ri[p] * b + b]);
                    for k in 0..b {
                        yj[k] += v * xi[k];
                    }
                }
            }
        });
    for k in 0..b {
        for i in 0..n {
            y[(i, k)] = yr[i * b + k];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kernels_match_the_dense_products() {
        // against faer's dense products, to round-off (sums of 10⁴ terms of size 1:
        // bound 1e4 ε ≈ 2e-12), across chunk boundaries (n not a multiple of CHUNK)
        let n = 2 * CHUNK + 123;
        let a = Mat::from_fn(n, 5, |i, j| ((i * 7 + j * 3) % 11) as f64 / 11.0 - 0.4);
        let w = Mat::from_fn(n, 3, |i, j| ((i * 5 + j) % 13) as f64 / 13.0 - 0.5);
        let g = gram(a.as_ref(), w.as_ref());
        let e = a.transpose() * &w;
        assert!(
            (&g - &e).norm_max() < 2e-12 * n as f64,
            "{}",
            (&g - &e).norm_max()
        );
        let c = Mat::from_fn(5, 3, |i, j| (i + 2 * j) as f64 / 7.0);
        let mut w2 = w.clone();
        add_product(w2.as_mut(), -1.0, a.as_ref(), c.as_ref());
        let e = &w - &a * &c;
        assert!((&w2 - &e).norm_max() < 1e-14, "{}", (&w2 - &e).norm_max());
        // a symmetric tridiagonal M
        let mut t = Vec::new();
        for i in 0..n {
            t.push(faer::sparse::Triplet::new(i, i, 2.0 + (i % 3) as f64));
            if i + 1 < n {
                let v = -0.5 - (i % 5) as f64 / 10.0;
                t.push(faer::sparse::Triplet::new(i, i + 1, v));
                t.push(faer::sparse::Triplet::new(i + 1, i, v));
            }
        }
        let m = SpMat::try_new_from_triplets(n, n, &t).unwrap();
        let mut y = Mat::zeros(n, 3);
        symmetric_product(&m, w.as_ref(), y.as_mut(), &mut Vec::new());
        let e = &m * &w;
        assert!((&y - &e).norm_max() < 1e-14, "{}", (&y - &e).norm_max());
    }
}
