//! Tangential wheel–rail forces (seed §6.4.2): the Hertz contact ellipse from the
//! curvatures (Eqs. 6-19 to 6-22, Table 6-1), Kalker's linear creep coefficients (Eq.
//! 6-23, Table 6-2), the linear creep forces and spin moment (Eq. 6-26) and the
//! Shen–Hedrick–Elkins saturation (Eqs. 6-27 to 6-29). Steel on steel: E = 200 GPa,
//! ν = 0.3.

/// Young's modulus of wheel and rail steel (Pa), seed Eq. 6-21.
pub const STEEL_E: f64 = 2.0e11;

/// The seed's friction coefficient (Eq. 6-29).
pub const FRICTION: f64 = 0.25;

/// Seed Table 6-1: β (deg) and the Hertz coefficients [m, n].
const HERTZ_MN: [(f64, [f64; 2]); 15] = [
    (10.0, [6.612, 0.319]),
    (20.0, [3.778, 0.408]),
    (30.0, [2.731, 0.493]),
    (35.0, [2.397, 0.530]),
    (40.0, [2.130, 0.567]),
    (45.0, [1.926, 0.604]),
    (50.0, [1.754, 0.641]),
    (55.0, [1.611, 0.678]),
    (60.0, [1.486, 0.717]),
    (65.0, [1.378, 0.759]),
    (70.0, [1.284, 0.802]),
    (75.0, [1.202, 0.846]),
    (80.0, [1.128, 0.893]),
    (85.0, [1.061, 0.944]),
    (90.0, [1.000, 1.000]),
];

/// Seed Table 6-2, first block: a/b and C11, C22, C23, C33 (E-normalised, ν = 0.3).
const KALKER_A_OVER_B: [(f64, [f64; 4]); 10] = [
    (0.1, [1.35, 0.98, 0.195, 3.34]),
    (0.2, [1.37, 1.01, 0.242, 1.74]),
    (0.3, [1.40, 1.06, 0.288, 1.18]),
    (0.4, [1.44, 1.11, 0.328, 0.925]),
    (0.5, [1.47, 1.18, 0.368, 0.766]),
    (0.6, [1.50, 1.22, 0.410, 0.661]),
    (0.7, [1.54, 1.28, 0.451, 0.588]),
    (0.8, [1.57, 1.32, 0.493, 0.533]),
    (0.9, [1.60, 1.39, 0.535, 0.492]),
    (1.0, [1.60, 1.43, 0.579, 0.458]),
];

/// Seed Table 6-2, second block, its first column read as b/a (digest §10), ascending,
/// closed by the first block's a/b = b/a = 1 row: b/a and C11, C22, C23, C33 for a/b ≥ 1.
const KALKER_B_OVER_A: [(f64, [f64; 4]); 10] = [
    (0.1, [4.60, 5.15, 5.81, 0.183]),
    (0.2, [3.08, 3.26, 2.64, 0.215]),
    (0.3, [2.51, 2.54, 1.71, 0.246]),
    (0.4, [2.21, 2.15, 1.27, 0.275]),
    (0.5, [2.03, 1.93, 1.04, 0.304]),
    (0.6, [1.90, 1.76, 0.875, 0.336]),
    (0.7, [1.81, 1.65, 0.768, 0.366]),
    (0.8, [1.75, 1.56, 0.689, 0.396]),
    (0.9, [1.70, 1.49, 0.628, 0.425]),
    (1.0, [1.60, 1.43, 0.579, 0.458]),
];

/// Linear interpolation in a table sorted by its first column, clamped at the ends.
fn interpolate<const N: usize>(rows: &[(f64, [f64; N])], x: f64) -> [f64; N] {
    if x <= rows[0].0 {
        return rows[0].1;
    }
    for w in rows.windows(2) {
        if x <= w[1].0 {
            let t = (x - w[0].0) / (w[1].0 - w[0].0);
            return std::array::from_fn(|k| w[0].1[k] + t * (w[1].1[k] - w[0].1[k]));
        }
    }
    rows[rows.len() - 1].1
}

/// The contact ellipse: semi-axes a (rolling direction) and b (lateral), in m.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Ellipse {
    /// Semi-axis along the rail (m).
    pub a: f64,
    /// Semi-axis across the rail (m).
    pub b: f64,
}

/// The Hertz ellipse under normal force `n` (N) of a wheel of rolling radius `r` (m) with
/// transverse curvatures `kw` (wheel) and `kt` (rail), 1/m, positive convex (seed Eqs.
/// 6-19 to 6-22): 1/ρ = ¼(1/r + κ_w + κ_t), β = arccos[(ρ/4)|1/r − κ_w − κ_t|], m and n
/// from Table 6-1 (β below its first row, 10°, is read as 10°), and
/// a, b = 0.1506e-3 (m, n) (ρ N)^{1/3} m with the longer axis across the rail when
/// ρ/r > 2. `None` without a convex contact (1/r + κ_w + κ_t ≤ 0) or a load.
pub fn hertz_ellipse(n: f64, r: f64, kw: f64, kt: f64) -> Option<Ellipse> {
    let sum = 1.0 / r + kw + kt;
    if !(sum > 0.0 && n > 0.0 && r > 0.0) {
        return None;
    }
    let rho = 4.0 / sum;
    let beta = ((rho / 4.0) * (1.0 / r - kw - kt).abs())
        .min(1.0)
        .acos()
        .to_degrees()
        .max(HERTZ_MN[0].0);
    let [m, nn] = interpolate(&HERTZ_MN, beta);
    let scale = 0.1506e-3 * (rho * n).cbrt();
    Some(if rho / r <= 2.0 {
        Ellipse {
            a: m * scale,
            b: nn * scale,
        }
    } else {
        Ellipse {
            a: nn * scale,
            b: m * scale,
        }
    })
}

/// Kalker's linear creep coefficients (seed Eq. 6-23): f₁₁, f₂₂ (N), f₂₃ (N·m), f₃₃
/// (N·m²).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct CreepCoefficients {
    /// Longitudinal f₁₁ = C₁₁ E ab (N).
    pub f11: f64,
    /// Lateral f₂₂ = C₂₂ E ab (N).
    pub f22: f64,
    /// Lateral–spin f₂₃ = C₂₃ E (ab)^{3/2} (N·m).
    pub f23: f64,
    /// Spin f₃₃ = C₃₃ E (ab)² (N·m²).
    pub f33: f64,
}

/// The coefficients of an ellipse (Table 6-2 interpolated in a/b, or in b/a above 1).
pub fn creep_coefficients(e: Ellipse) -> CreepCoefficients {
    let g = e.a / e.b;
    let c = if g <= 1.0 {
        interpolate(&KALKER_A_OVER_B, g)
    } else {
        interpolate(&KALKER_B_OVER_A, 1.0 / g)
    };
    let ab = e.a * e.b;
    CreepCoefficients {
        f11: c[0] * STEEL_E * ab,
        f22: c[1] * STEEL_E * ab,
        f23: c[2] * STEEL_E * ab.powf(1.5),
        f33: c[3] * STEEL_E * ab * ab,
    }
}

/// Creepages: longitudinal ξ_x, lateral ξ_y (dimensionless) and spin φ (1/m).
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct Creepage {
    /// ξ_x.
    pub x: f64,
    /// ξ_y.
    pub y: f64,
    /// Spin (1/m).
    pub spin: f64,
}

/// Tangential forces on the wheel in the contact plane: F_x, F_y (N) and the spin
/// moment M_z (N·m).
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct CreepForce {
    /// Longitudinal (N).
    pub fx: f64,
    /// Lateral (N).
    pub fy: f64,
    /// Spin moment (N·m).
    pub mz: f64,
}

/// Kalker's linear theory (seed Eq. 6-26): F_x = −f₁₁ξ_x, F_y = −f₂₂ξ_y − f₂₃φ,
/// M_z = f₂₃ξ_y − f₃₃φ.
pub fn kalker_linear(f: &CreepCoefficients, c: Creepage) -> CreepForce {
    CreepForce {
        fx: -f.f11 * c.x,
        fy: -f.f22 * c.y - f.f23 * c.spin,
        mz: f.f23 * c.y - f.f33 * c.spin,
    }
}

/// The Shen–Hedrick–Elkins saturation (seed Eqs. 6-27 to 6-29): with F = |(F_x, F_y)|
/// and x = F/(μN), the resultant becomes μN (x − x²/3 + x³/27) for x ≤ 3 and μN above;
/// F_x, F_y and M_z are scaled alike.
pub fn shen_hedrick_elkins(f: CreepForce, mu: f64, n: f64) -> CreepForce {
    let total = f.fx.hypot(f.fy);
    let limit = mu * n.max(0.0);
    if total == 0.0 || limit == 0.0 {
        return CreepForce {
            fx: 0.0,
            fy: 0.0,
            mz: if limit == 0.0 { 0.0 } else { f.mz },
        };
    }
    let x = total / limit;
    let saturated = if x <= 3.0 {
        limit * (x - x * x / 3.0 + x * x * x / 27.0)
    } else {
        limit
    };
    let s = saturated / total;
    CreepForce {
        fx: s * f.fx,
        fy: s * f.fy,
        mz: s * f.mz,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_digest_ellipse_example() {
        // digest §6.5: r = 0.445 m, a cone (κ_w = 0) on a 0.25 m crown, N = 93.88 kN:
        // ρ = 0.6403 m, β = 73.7°, m = 1.223, n = 0.835, a = 7.22 mm, b = 4.92 mm
        let e = hertz_ellipse(93.88e3, 0.445, 0.0, 4.0).unwrap();
        assert!((e.a - 7.22e-3).abs() < 0.01e-3, "{e:?}");
        assert!((e.b - 4.92e-3).abs() < 0.01e-3, "{e:?}");
        assert!((e.a / e.b - 1.466).abs() < 2e-3);
        // against the closed-form Hertz result for a circular contact (β = 90°, m = n =
        // 1): a = [3Nρ(1 − ν²)/(4E)]^{1/3}: a sphere of radius R on a plane, ρ = 2R
        let r = 0.3;
        let c = hertz_ellipse(1e4, r, 1.0 / r, 0.0).unwrap();
        let exact = (3.0 * 1e4 * 2.0 * r * (1.0 - 0.09) / (4.0 * STEEL_E)).cbrt();
        assert!((c.a - exact).abs() < 1e-3 * exact && (c.b - exact).abs() < 1e-3 * exact);
        assert!(
            hertz_ellipse(1e4, 0.445, -10.0, 0.0).is_none(),
            "conformal: no ellipse"
        );
    }

    #[test]
    fn kalker_coefficients_follow_table_6_2_both_ways_of_a_over_b() {
        let ab = 1e-5;
        let at = |g: f64| {
            let b = (ab / g).sqrt();
            creep_coefficients(Ellipse { a: g * b, b })
        };
        let f = at(0.5);
        assert!((f.f11 / (STEEL_E * ab) - 1.47).abs() < 1e-9);
        assert!((f.f33 / (STEEL_E * ab * ab) - 0.766).abs() < 1e-9);
        // a/b = 2 is the second block's b/a = 0.5
        let f = at(2.0);
        assert!((f.f22 / (STEEL_E * ab) - 1.93).abs() < 1e-9);
        assert!((f.f23 / (STEEL_E * ab.powf(1.5)) - 1.04).abs() < 1e-9);
        // continuous through a/b = 1
        let (lo, hi) = (at(1.0 - 1e-9), at(1.0 + 1e-9));
        assert!((lo.f11 - hi.f11).abs() < 1e-6 * lo.f11);
        assert!((lo.f33 - hi.f33).abs() < 1e-6 * lo.f33);
    }

    #[test]
    fn shen_saturation_is_kalker_at_small_creepage_and_mu_n_at_large() {
        let e = hertz_ellipse(93.88e3, 0.445, 0.0, 4.0).unwrap();
        let f = creep_coefficients(e);
        let (mu, n) = (FRICTION, 93.88e3);
        // small creepage (F ≈ 0.03 N, F/μN ≈ 1e-6): the linear force within 1e-6
        let c = Creepage {
            x: 1e-9,
            y: -2e-9,
            spin: 1e-10,
        };
        let (lin, sat) = (
            kalker_linear(&f, c),
            shen_hedrick_elkins(kalker_linear(&f, c), mu, n),
        );
        assert!((sat.fx / lin.fx - 1.0).abs() < 1e-6 && (sat.fy / lin.fy - 1.0).abs() < 1e-6);
        // large creepage: the resultant is μN, in the direction of the linear force
        let c = Creepage {
            x: 0.02,
            y: 0.01,
            spin: 0.0,
        };
        let (lin, sat) = (
            kalker_linear(&f, c),
            shen_hedrick_elkins(kalker_linear(&f, c), mu, n),
        );
        assert!((sat.fx.hypot(sat.fy) - mu * n).abs() < 1e-9 * mu * n);
        assert!((sat.fx / sat.fy - lin.fx / lin.fy).abs() < 1e-12);
        // continuous with a continuous slope where the cubic meets μN (x = 3)
        let g = |x: f64| {
            let r = shen_hedrick_elkins(
                CreepForce {
                    fx: x * mu * n,
                    fy: 0.0,
                    mz: 0.0,
                },
                mu,
                n,
            );
            r.fx / (mu * n)
        };
        let h = 1e-6;
        assert!((g(3.0 - h) - 1.0).abs() < 1e-9 && (g(3.0 + h) - 1.0).abs() < 1e-12);
        assert!(((g(3.0) - g(3.0 - h)) / h).abs() < 1e-5);
        // monotonic between
        let mut last = 0.0;
        for k in 1..=300 {
            let v = g(0.01 * k as f64);
            assert!(v >= last);
            last = v;
        }
    }
}
