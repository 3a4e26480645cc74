//! Cubic Hermite shape functions of a 2-node beam element of length L.
//!
//! Local DOF order [w_a, θ_a, w_b, θ_b], ξ = x/L ∈ [0, 1]:
//! N1 = 1 − 3ξ² + 2ξ³, N2 = L(ξ − 2ξ² + ξ³), N3 = 3ξ² − 2ξ³, N4 = L(ξ³ − ξ²)
//! (Przemieniecki 1968, Eq. 11.25; Cook et al. 2002, §2.4).

/// N(ξ) for an element of length `l` (m): w(ξ) = Σ N_i d_i.
pub fn shape(xi: f64, l: f64) -> [f64; 4] {
    let (x2, x3) = (xi * xi, xi * xi * xi);
    [
        1.0 - 3.0 * x2 + 2.0 * x3,
        l * (xi - 2.0 * x2 + x3),
        3.0 * x2 - 2.0 * x3,
        l * (x3 - x2),
    ]
}

/// dN/dx (1/m): θ(ξ) = Σ N_i' d_i.
pub fn slope(xi: f64, l: f64) -> [f64; 4] {
    let x2 = xi * xi;
    [
        (-6.0 * xi + 6.0 * x2) / l,
        1.0 - 4.0 * xi + 3.0 * x2,
        (6.0 * xi - 6.0 * x2) / l,
        3.0 * x2 - 2.0 * xi,
    ]
}

/// d²N/dx² (1/m²): the curvature w'' = Σ N_i'' d_i (bending moment M = EI w'').
pub fn curvature(xi: f64, l: f64) -> [f64; 4] {
    [
        (-6.0 + 12.0 * xi) / (l * l),
        (-4.0 + 6.0 * xi) / l,
        (6.0 - 12.0 * xi) / (l * l),
        (-2.0 + 6.0 * xi) / l,
    ]
}

/// The overlap matrix S = ∫₀ᴸ Nᵀ N dx (m) in closed form:
/// S = L/420 · [[156, 22L, 54, −13L], [22L, 4L², 13L, −3L²], [54, 13L, 156, −22L],
/// [−13L, −3L², −22L, 4L²]] (Przemieniecki 1968, Eq. 11.30: the consistent mass matrix
/// divided by the mass per length).
pub fn overlap(l: f64) -> [[f64; 4]; 4] {
    let f = l / 420.0;
    [
        [156.0 * f, 22.0 * l * f, 54.0 * f, -13.0 * l * f],
        [
            22.0 * l * f,
            4.0 * l * l * f,
            13.0 * l * f,
            -3.0 * l * l * f,
        ],
        [54.0 * f, 13.0 * l * f, 156.0 * f, -22.0 * l * f],
        [
            -13.0 * l * f,
            -3.0 * l * l * f,
            -22.0 * l * f,
            4.0 * l * l * f,
        ],
    ]
}

/// Consistent nodal loads of a uniform load q (N/m) acting on ξ ∈ [ξ₀, ξ₁] of the
/// element: f = ∫ Nᵀ q dx, by 2-point Gauss–Legendre quadrature, which is exact for the
/// cubic N. Over the whole element this is qL [1/2, L/12, 1/2, −L/12].
pub fn segment_load(q: f64, l: f64, xi0: f64, xi1: f64) -> [f64; 4] {
    let g = 0.5 / 3f64.sqrt();
    let (mid, half) = (0.5 * (xi0 + xi1), xi1 - xi0);
    let mut f = [0.0; 4];
    for xi in [mid - g * half, mid + g * half] {
        let n = shape(xi, l);
        for i in 0..4 {
            f[i] += 0.5 * half * l * q * n[i];
        }
    }
    f
}

/// Consistent nodal loads of a point force P (N) and a point moment M (N·m) at ξ:
/// f = Nᵀ(ξ) P + N'ᵀ(ξ) M (virtual work of P on w and of M on θ = w').
pub fn point_load(xi: f64, l: f64, p: f64, moment: f64) -> [f64; 4] {
    let (n, s) = (shape(xi, l), slope(xi, l));
    std::array::from_fn(|i| n[i] * p + s[i] * moment)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 4-point Gauss–Legendre rule on [0, 1] (exact for degree 7 polynomials).
    fn gauss4() -> [(f64, f64); 4] {
        let a = (3.0 / 7.0 - 2.0 / 7.0 * (6.0f64 / 5.0).sqrt()).sqrt();
        let b = (3.0 / 7.0 + 2.0 / 7.0 * (6.0f64 / 5.0).sqrt()).sqrt();
        let wa = (18.0 + 30f64.sqrt()) / 36.0;
        let wb = (18.0 - 30f64.sqrt()) / 36.0;
        [(-b, wb), (-a, wa), (a, wa), (b, wb)].map(|(x, w)| ((x + 1.0) / 2.0, w / 2.0))
    }

    #[test]
    fn overlap_matches_gauss_quadrature() {
        // N_i N_j is degree 6: 4-point Gauss is exact, so agreement to round-off (1e-14).
        let l = 0.37;
        let s = overlap(l);
        let mut q = [[0.0; 4]; 4];
        for (xi, w) in gauss4() {
            let n = shape(xi, l);
            for i in 0..4 {
                for j in 0..4 {
                    q[i][j] += w * l * n[i] * n[j];
                }
            }
        }
        for i in 0..4 {
            for j in 0..4 {
                assert!((s[i][j] - q[i][j]).abs() < 1e-14 * l, "S[{i}][{j}]");
            }
        }
    }

    #[test]
    fn shape_functions_interpolate_nodal_values_and_slopes() {
        let l = 2.5;
        assert_eq!(shape(0.0, l), [1.0, 0.0, 0.0, 0.0]);
        assert_eq!(shape(1.0, l), [0.0, 0.0, 1.0, 0.0]);
        let s0 = slope(0.0, l);
        let s1 = slope(1.0, l);
        assert!((s0[1] - 1.0).abs() < 1e-15 && s0[0].abs() < 1e-15 && s0[3].abs() < 1e-15);
        assert!((s1[3] - 1.0).abs() < 1e-15 && s1[2].abs() < 1e-15 && s1[1].abs() < 1e-15);
        // rigid translation and rotation are reproduced exactly
        for xi in [0.1, 0.5, 0.77] {
            let n = shape(xi, l);
            assert!((n[0] + n[2] - 1.0).abs() < 1e-15);
            assert!((n[1] + n[3] + l * n[2] - xi * l).abs() < 1e-14);
        }
    }

    #[test]
    fn curvature_is_the_derivative_of_the_slope() {
        // central difference of slope() (error O(h²) ≈ 1e-9 at h = 1e-5)
        let (l, h) = (1.3, 1e-5);
        for xi in [0.1, 0.45, 0.9] {
            let (a, b, c) = (slope(xi + h, l), slope(xi - h, l), curvature(xi, l));
            for i in 0..4 {
                assert!(((a[i] - b[i]) / (2.0 * h * l) - c[i]).abs() < 1e-7, "{i}");
            }
        }
    }

    #[test]
    fn point_load_at_a_node_goes_to_that_node() {
        assert_eq!(point_load(1.0, 0.8, -5.0, 0.0), [0.0, 0.0, -5.0, 0.0]);
        let m = point_load(0.0, 0.8, 0.0, 7.0);
        assert!((m[1] - 7.0).abs() < 1e-15 && m[0].abs() < 1e-15 && m[3].abs() < 1e-15);
        // a force at midspan splits equally with end moments ±PL/8
        let f = point_load(0.5, 2.0, 8.0, 0.0);
        assert!(
            (f[0] - 4.0).abs() < 1e-14 && (f[1] - 2.0).abs() < 1e-14 && (f[3] + 2.0).abs() < 1e-14
        );
    }

    #[test]
    fn segment_load_matches_the_closed_form_and_adds_up() {
        // whole element: qL [1/2, L/12, 1/2, −L/12] (Przemieniecki 1968, Eq. 11.52), 1e-14
        let (q, l) = (-3.0, 1.7);
        let f = segment_load(q, l, 0.0, 1.0);
        let exact = [
            q * l / 2.0,
            q * l * l / 12.0,
            q * l / 2.0,
            -q * l * l / 12.0,
        ];
        for i in 0..4 {
            assert!((f[i] - exact[i]).abs() < 1e-14, "{i}");
        }
        // two halves sum to the whole
        let (a, b) = (segment_load(q, l, 0.0, 0.3), segment_load(q, l, 0.3, 1.0));
        for i in 0..4 {
            assert!((a[i] + b[i] - f[i]).abs() < 1e-14);
        }
        // 4-point Gauss on a part
        let mut g = [0.0; 4];
        for (t, w) in gauss4() {
            let xi = 0.2 + 0.5 * t;
            let n = shape(xi, l);
            for i in 0..4 {
                g[i] += 0.5 * w * l * q * n[i];
            }
        }
        let p = segment_load(q, l, 0.2, 0.7);
        for i in 0..4 {
            assert!((p[i] - g[i]).abs() < 1e-14);
        }
    }
}
