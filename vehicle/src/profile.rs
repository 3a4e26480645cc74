//! Transverse profiles of wheels and rails: height z (m) over a lateral coordinate s (m),
//! as piecewise circular arcs and lines (the LM wheel tread of seed Eq. 6-14, the rail
//! head of Eq. 6-15) or through measured points (a cubic spline).

/// One piece of a profile over [a, b] (m).
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Piece {
    /// z = z0 + slope (s − a).
    Line {
        /// Start (m).
        a: f64,
        /// End (m).
        b: f64,
        /// z at a (m).
        z0: f64,
        /// dz/ds.
        slope: f64,
    },
    /// z = zc + sign √(R² − (s − sc)²): a cap (sign +1) or a cup (sign −1).
    Arc {
        /// Start (m).
        a: f64,
        /// End (m).
        b: f64,
        /// Centre (m).
        sc: f64,
        /// Centre height (m).
        zc: f64,
        /// Radius R (m).
        r: f64,
        /// +1: cap (convex upward), −1: cup.
        sign: f64,
    },
    /// z = c₀ + c₁ t + c₂ t² + c₃ t³ with t = s − a (a spline interval).
    Cubic {
        /// Start (m).
        a: f64,
        /// End (m).
        b: f64,
        /// Coefficients.
        c: [f64; 4],
    },
}

impl Piece {
    fn range(&self) -> (f64, f64) {
        match *self {
            Piece::Line { a, b, .. } | Piece::Arc { a, b, .. } | Piece::Cubic { a, b, .. } => {
                (a, b)
            }
        }
    }

    /// z, dz/ds and d²z/ds² at s.
    fn eval(&self, s: f64) -> (f64, f64, f64) {
        match *self {
            Piece::Line { a, z0, slope, .. } => (z0 + slope * (s - a), slope, 0.0),
            Piece::Arc {
                sc, zc, r, sign, ..
            } => {
                let u = s - sc;
                let w = (r * r - u * u).max(1e-30).sqrt();
                (zc + sign * w, -sign * u / w, -sign * r * r / (w * w * w))
            }
            Piece::Cubic { a, c, .. } => {
                let t = s - a;
                (
                    c[0] + t * (c[1] + t * (c[2] + t * c[3])),
                    c[1] + t * (2.0 * c[2] + 3.0 * t * c[3]),
                    2.0 * c[2] + 6.0 * t * c[3],
                )
            }
        }
    }
}

/// A transverse profile: pieces in increasing s, each starting where the last ends.
#[derive(Clone, Debug, PartialEq)]
pub struct TransverseProfile {
    pieces: Vec<Piece>,
}

/// A point of a profile: height, slope and curvature d²z/ds² (1/m).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ProfilePoint {
    /// z (m).
    pub z: f64,
    /// dz/ds.
    pub slope: f64,
    /// d²z/ds² (1/m); the curvature of the curve is z''/(1 + z'²)^{3/2}.
    pub second: f64,
}

impl ProfilePoint {
    /// Signed curvature of the profile curve (1/m): negative for a cap, positive for a
    /// cup.
    pub fn curvature(&self) -> f64 {
        self.second / (1.0 + self.slope * self.slope).powf(1.5)
    }
}

const MM: f64 = 1e-3;

impl TransverseProfile {
    /// A profile from its pieces, in increasing s.
    fn from_pieces(pieces: Vec<Piece>) -> Self {
        Self { pieces }
    }

    /// The LM wheel tread of seed Eq. 6-14 (TB/T 449): s from the wheel's inner face
    /// outward, z the radius increment over the tread at s = 48 mm (the flange is at
    /// s < 48 mm; the tread tapers 1:20 to 100 mm, then 1:10).
    pub fn lm_wheel() -> Self {
        let arc = |a: f64, b: f64, sc: f64, zc: f64, r: f64, sign: f64| Piece::Arc {
            a: a * MM,
            b: b * MM,
            sc: sc * MM,
            zc: zc * MM,
            r: r * MM,
            sign,
        };
        let line = |a: f64, b: f64, z0: f64, slope: f64| Piece::Line {
            a: a * MM,
            b: b * MM,
            z0: z0 * MM,
            slope,
        };
        Self::from_pieces(vec![
            arc(0.0, 6.5714, 23.0, 4.2265, 23.0, 1.0),
            arc(6.5714, 16.0, 18.0, 9.1255, 16.0, 1.0),
            arc(16.0, 29.3351, 15.0, 9.0313, 16.0, 1.0),
            arc(29.3351, 31.2716, -13.6701, -5.1822, 48.0, 1.0),
            arc(31.2716, 48.0, 48.1247, 17.9996, 18.0, -1.0),
            line(48.0, 100.0, 0.0, -0.05),
            line(100.0, 129.8623, -2.6, -0.1),
            arc(129.8623, 135.0, 129.2653, -11.5565, 6.0, 1.0),
        ])
    }

    /// The rail head of seed Eq. 6-15 (a 60 kg/m head): s across the head from its
    /// centre, z below its crown, symmetric. The printed flank line starts at 35.4 mm,
    /// 0.77 mm below the end of the R13 arc (digest §6.3); here it starts at the arc's
    /// tangent point for slope −20 (35.4633 mm), so the profile is smooth.
    pub fn seed_rail() -> Self {
        // tangent point of the R13 arc centred at (22.4795, −14.8648) with slope −20
        let (sc, zc, r) = (22.4795, -14.8648, 13.0);
        let u = r * 20.0 / 401f64.sqrt();
        let (st, zt) = (sc + u, zc + (r * r - u * u).sqrt());
        let half = [
            (0.0, 10.0, 0.0, -250.0, 250.0),
            (10.0, 25.35, 7.3874, -80.1573, 80.0),
            (25.35, st, sc, zc, r),
        ];
        let mut pieces = vec![Piece::Line {
            a: -36.5 * MM,
            b: -st * MM,
            z0: (zt - 20.0 * (36.5 - st)) * MM,
            slope: 20.0,
        }];
        for &(a, b, c, z, r) in half.iter().rev() {
            pieces.push(Piece::Arc {
                a: -b * MM,
                b: -a * MM,
                sc: -c * MM,
                zc: z * MM,
                r: r * MM,
                sign: 1.0,
            });
        }
        for &(a, b, c, z, r) in &half {
            pieces.push(Piece::Arc {
                a: a * MM,
                b: b * MM,
                sc: c * MM,
                zc: z * MM,
                r: r * MM,
                sign: 1.0,
            });
        }
        pieces.push(Piece::Line {
            a: st * MM,
            b: 36.5 * MM,
            z0: zt * MM,
            slope: -20.0,
        });
        Self::from_pieces(pieces)
    }

    /// A natural cubic spline through measured points (s, z) in m, s increasing.
    pub fn from_points(points: &[(f64, f64)]) -> Result<Self, String> {
        let n = points.len();
        if n < 3 {
            return Err(format!("a profile needs at least 3 points, found {n}"));
        }
        if points.iter().any(|p| !(p.0.is_finite() && p.1.is_finite())) {
            return Err("profile points must be finite".into());
        }
        if let Some(w) = points.windows(2).find(|w| w[1].0 <= w[0].0) {
            return Err(format!(
                "profile points must have increasing s: {} after {}",
                w[1].0, w[0].0
            ));
        }
        // second derivatives M_i of the natural spline (M_0 = M_{n−1} = 0), Thomas
        let h: Vec<f64> = points.windows(2).map(|w| w[1].0 - w[0].0).collect();
        let mut diag = vec![0.0; n];
        let mut rhs = vec![0.0; n];
        let mut upper = vec![0.0; n];
        for i in 1..n - 1 {
            diag[i] = 2.0 * (h[i - 1] + h[i]);
            upper[i] = h[i];
            rhs[i] = 6.0
                * ((points[i + 1].1 - points[i].1) / h[i]
                    - (points[i].1 - points[i - 1].1) / h[i - 1]);
        }
        let mut m = vec![0.0; n];
        for i in 2..n - 1 {
            let f = h[i - 1] / diag[i - 1];
            diag[i] -= f * upper[i - 1];
            rhs[i] -= f * rhs[i - 1];
        }
        for i in (1..n - 1).rev() {
            m[i] = (rhs[i] - upper[i] * m[i + 1]) / diag[i];
        }
        let pieces = (0..n - 1)
            .map(|i| {
                let (s0, z0) = points[i];
                let z1 = points[i + 1].1;
                let hi = h[i];
                Piece::Cubic {
                    a: s0,
                    b: points[i + 1].0,
                    c: [
                        z0,
                        (z1 - z0) / hi - hi * (2.0 * m[i] + m[i + 1]) / 6.0,
                        m[i] / 2.0,
                        (m[i + 1] - m[i]) / (6.0 * hi),
                    ],
                }
            })
            .collect();
        Ok(Self::from_pieces(pieces))
    }

    /// The profile mirrored about s = 0 (a left wheel from a right one).
    pub fn mirrored(&self) -> Self {
        let pieces = self
            .pieces
            .iter()
            .rev()
            .map(|p| match *p {
                Piece::Line { a, b, z0, slope } => Piece::Line {
                    a: -b,
                    b: -a,
                    z0: z0 + slope * (b - a),
                    slope: -slope,
                },
                Piece::Arc {
                    a,
                    b,
                    sc,
                    zc,
                    r,
                    sign,
                } => Piece::Arc {
                    a: -b,
                    b: -a,
                    sc: -sc,
                    zc,
                    r,
                    sign,
                },
                Piece::Cubic { a, b, c } => {
                    // z(−s) as a cubic in t' = s' − (−b), s' = −s
                    let h = b - a;
                    let z = |t: f64| c[0] + t * (c[1] + t * (c[2] + t * c[3]));
                    let d1 = |t: f64| c[1] + t * (2.0 * c[2] + 3.0 * t * c[3]);
                    let d2 = |t: f64| 2.0 * c[2] + 6.0 * t * c[3];
                    Piece::Cubic {
                        a: -b,
                        b: -a,
                        c: [z(h), -d1(h), d2(h) / 2.0, -c[3]],
                    }
                }
            })
            .collect();
        Self::from_pieces(pieces)
    }

    /// The range [s_first, s_last] (m).
    pub fn range(&self) -> (f64, f64) {
        (
            self.pieces[0].range().0,
            self.pieces[self.pieces.len() - 1].range().1,
        )
    }

    /// The ends of the pieces (m), inner joints only.
    pub fn joints(&self) -> Vec<f64> {
        self.pieces.iter().skip(1).map(|p| p.range().0).collect()
    }

    /// The profile at s; `None` outside its range.
    pub fn at(&self, s: f64) -> Option<ProfilePoint> {
        let (lo, hi) = self.range();
        if !(lo..=hi).contains(&s) {
            return None;
        }
        let i = self.pieces.partition_point(|p| p.range().1 < s);
        let (z, slope, second) = self.pieces[i.min(self.pieces.len() - 1)].eval(s);
        Some(ProfilePoint { z, slope, second })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lm_pieces_join_within_two_tenths_of_a_micrometre() {
        // digest §6.3: the pieces of Eq. 6-14 join "within 1e-4 mm" at heights 20.3231,
        // 25.0, 16.138, 11.677, 0.0, −2.6, −5.586 mm; with the printed 4-decimal
        // coefficients the f4/f5 joint (31.2716 mm) misses by 1.5e-4 mm, the others by
        // less than 1e-4 mm
        let w = TransverseProfile::lm_wheel();
        let heights = [20.3231, 25.0, 16.138, 11.677, 0.0, -2.6, -5.586];
        for (i, (p, q)) in w.pieces.windows(2).map(|x| (x[0], x[1])).enumerate() {
            let s = p.range().1;
            let (a, b) = (p.eval(s).0, q.eval(s).0);
            assert!((a - b).abs() < 2e-7, "joint {i} at {s}: {a} vs {b}");
            assert!((a / MM - heights[i]).abs() < 2e-3, "joint {i}: {}", a / MM);
        }
    }

    #[test]
    fn the_rail_head_is_symmetric_smooth_and_crowned() {
        let r = TransverseProfile::seed_rail();
        // (between the joints: the printed pieces meet within 1e-4 mm, so a joint is
        // evaluated on one side or the other)
        for k in 0..730 {
            let s = (k as f64 * 0.05 + 0.013) * MM;
            let (p, q) = (r.at(s).unwrap(), r.at(-s).unwrap());
            assert!(
                (p.z - q.z).abs() < 1e-12 && (p.slope + q.slope).abs() < 1e-9,
                "{s}"
            );
        }
        // continuity of z at the joints within 2e-4 mm, except the printed R80/R13 joint
        // at 25.35 mm, where the printed pieces step by 14.3 µm (digest §6.3: −2.2 vs
        // −2.1857 mm); the slope is continuous at the R13/flank joint of the fix
        for j in r.joints() {
            let (a, b) = (r.at(j - 1e-9).unwrap(), r.at(j + 1e-9).unwrap());
            let step = (a.z - b.z).abs();
            if (j.abs() - 25.35 * MM).abs() < 1e-12 {
                assert!((step / MM - 0.0143).abs() < 1e-3, "{step}");
            } else {
                assert!(step < 2e-7, "z jump {step} at {j}");
            }
        }
        let st = 35.4633 * MM;
        let (a, b) = (r.at(st - 1e-9).unwrap(), r.at(st + 1e-9).unwrap());
        assert!((a.slope - b.slope).abs() < 1e-3, "{} {}", a.slope, b.slope);
        assert!((b.z / MM + 14.2156).abs() < 1e-3, "{}", b.z / MM);
        // the crown: z = 0, the R250 cap
        let c = r.at(0.0).unwrap();
        assert!(c.z.abs() < 1e-12 && (c.curvature() + 1.0 / 0.25).abs() < 1e-9);
    }

    #[test]
    fn a_spline_through_arc_points_recovers_the_arc() {
        // 41 points of a 300 mm cap: z, slope and curvature inside within 1e-6 m,
        // 1e-4 and 5 %
        let r = 0.3;
        let pts: Vec<(f64, f64)> = (0..=40)
            .map(|i| {
                let s = -0.04 + 0.002 * i as f64;
                (s, (r * r - s * s).sqrt() - r)
            })
            .collect();
        let p = TransverseProfile::from_points(&pts).unwrap();
        for s in [-0.02, 0.0, 0.013] {
            let q = p.at(s).unwrap();
            let z = (r * r - s * s).sqrt() - r;
            assert!((q.z - z).abs() < 1e-6);
            assert!((q.slope + s / (r * r - s * s).sqrt()).abs() < 1e-4);
            assert!(
                (q.curvature() + 1.0 / r).abs() < 0.05 / r,
                "{}",
                q.curvature()
            );
        }
        let m = p.mirrored();
        for s in [-0.035, -0.01, 0.02] {
            let (a, b) = (p.at(s).unwrap(), m.at(-s).unwrap());
            assert!((a.z - b.z).abs() < 1e-12 && (a.slope + b.slope).abs() < 1e-9);
            assert!((a.second - b.second).abs() < 1e-6);
        }
        assert!(TransverseProfile::from_points(&[(0.0, 0.0), (0.0, 1.0), (1.0, 0.0)]).is_err());
    }
}
