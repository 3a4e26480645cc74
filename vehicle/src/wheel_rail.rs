//! Wheel–rail contact geometry of a wheelset on straight track (seed §6.4.1.3): for a
//! lateral displacement y of the wheelset, the roll angle and height at which both wheels
//! touch their rails, and at each contact the rolling radius, the contact angle and the
//! transverse curvatures of wheel and rail. Found by the seed's left–right iteration on
//! the minimum vertical gaps (Eqs. 6-16, 6-17), then tabulated over y for the time loop.
//!
//! Frames: track y lateral (positive to the left), z up; the wheelset's centre at
//! (y, z) rolled by φ (left side up). A wheel profile's s runs outward from the wheel's
//! inner face, its z is the radius increment; a rail profile's s runs across the head
//! from the crown outward (away from the track centre), its z is the height below the
//! crown. Rails are canted toward the track centre.

use crate::profile::TransverseProfile;

/// The track and wheelset geometry.
#[derive(Clone, Debug)]
pub struct TrackGeometry {
    /// Wheel tread profile (the same on both wheels, mirrored).
    pub wheel: TransverseProfile,
    /// Rail head profile.
    pub rail: TransverseProfile,
    /// Nominal rolling radius r₀ (m) at `nominal_s`.
    pub wheel_radius: f64,
    /// s of the nominal rolling circle on the wheel profile (m).
    pub nominal_s: f64,
    /// Distance between the wheels' inner faces (m).
    pub back_to_back: f64,
    /// Track gauge (m), between the rails' gauge faces 16 mm below the crowns.
    pub gauge: f64,
    /// Rail cant toward the track centre (rad), e.g. atan(1/40).
    pub inclination: f64,
}

/// One wheel's contact.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct ContactPoint {
    /// Lateral position of the contact in the track (m).
    pub y: f64,
    /// s on the wheel profile (m).
    pub s_wheel: f64,
    /// s on the rail profile (m).
    pub s_rail: f64,
    /// Rolling radius r (m).
    pub radius: f64,
    /// Contact angle δ (rad), positive with the normal leaning toward the track centre.
    pub angle: f64,
    /// Transverse curvature of the wheel at the contact (1/m), positive when convex.
    pub wheel_curvature: f64,
    /// Transverse curvature of the rail at the contact (1/m), positive when convex.
    pub rail_curvature: f64,
}

/// Both contacts of a wheelset at a lateral displacement.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct WheelsetContact {
    /// Lateral displacement y of the wheelset (m).
    pub y: f64,
    /// Roll angle φ (rad, left side up).
    pub roll: f64,
    /// Height of the wheelset centre over its centred position (m).
    pub z: f64,
    /// Left wheel.
    pub left: ContactPoint,
    /// Right wheel.
    pub right: ContactPoint,
}

/// The rail head canted and placed, sampled across: (y, z) with y strictly increasing
/// outward.
struct PlacedRail {
    y: Vec<f64>,
    z: Vec<f64>,
    s: Vec<f64>,
    /// Lookup of the samples: `first[k]` is the first sample with y ≥ y₀ + k h.
    first: Vec<usize>,
    h: f64,
}

impl PlacedRail {
    /// The samples, which must increase in y (a rail head seen from above).
    fn new(y: Vec<f64>, z: Vec<f64>, s: Vec<f64>) -> Result<Self, String> {
        if let Some(i) = (1..y.len()).find(|&i| y[i] <= y[i - 1]) {
            return Err(format!(
                "the rail profile, canted, folds back across the track at s = {:.3} mm: its \
                 points must advance laterally (an overhanging flank cannot be searched)",
                s[i] * 1e3
            ));
        }
        let n = y.len();
        let h = (y[n - 1] - y[0]) / n as f64;
        let first = (0..=n)
            .map(|k| y.partition_point(|&v| v < y[0] + k as f64 * h))
            .collect();
        Ok(Self { y, z, s, first, h })
    }

    /// The first sample with y ≥ `y` (the samples' partition point), searched between
    /// the lookup's neighbouring cells only.
    fn partition(&self, y: f64) -> usize {
        let nb = self.first.len() - 1;
        let k = (((y - self.y[0]) / self.h) as usize).min(nb - 1);
        let (lo, hi) = (self.first[k.saturating_sub(1)], self.first[(k + 2).min(nb)]);
        lo + self.y[lo..hi].partition_point(|&v| v < y)
    }

    /// Height (m) and profile s of the rail surface at lateral offset y (interpolated).
    fn at(&self, y: f64) -> Option<(f64, f64)> {
        let n = self.y.len();
        if !(self.y[0]..=self.y[n - 1]).contains(&y) {
            return None;
        }
        let i = self.partition(y).clamp(1, n - 1);
        let t = (y - self.y[i - 1]) / (self.y[i] - self.y[i - 1]);
        Some((
            self.z[i - 1] + t * (self.z[i] - self.z[i - 1]),
            self.s[i - 1] + t * (self.s[i] - self.s[i - 1]),
        ))
    }
}

/// The wheel profile sampled for the gap search: s every [`WHEEL_STEP`] across its range
/// and the height ζ(s) = −(r₀ + z(s)) of each point under the axle (m).
struct WheelSamples {
    s: Vec<f64>,
    zeta: Vec<f64>,
}

/// Steps of the wheel profile sampling in the gap search (m).
const WHEEL_STEP: f64 = 5e-5;
/// Steps of the rail sampling (m).
const RAIL_STEP: f64 = 1e-5;
/// Convergence of the left–right iteration on the gaps (m).
const GAP_TOL: f64 = 1e-11;

impl TrackGeometry {
    /// The seed's geometry: LM wheels (Eq. 6-14) of radius 0.445 m at 70 mm from the
    /// inner face (half the rolling-circle spacing then 1.353/2 + 0.070 = 0.7465 m, seed
    /// Table 6-4: d_r = 0.748 m) on its rail head (Eq. 6-15), standard gauge 1.435 m,
    /// rails canted 1:40, back-to-back 1.353 m.
    pub fn seed() -> Self {
        Self {
            wheel: TransverseProfile::lm_wheel(),
            rail: TransverseProfile::seed_rail(),
            wheel_radius: 0.445,
            nominal_s: 0.070,
            back_to_back: 1.353,
            gauge: 1.435,
            inclination: (1.0f64 / 40.0).atan(),
        }
    }

    /// The wheel radius (m) at s on the wheel profile.
    fn radius(&self, s: f64) -> Option<f64> {
        Some(self.wheel_radius + self.wheel.at(s)?.z - self.wheel.at(self.nominal_s)?.z)
    }

    /// The left rail, canted and placed at its gauge position: points relative to the
    /// track centre.; an error when the canted profile folds back across the track.
    fn placed_rail(&self) -> Result<PlacedRail, String> {
        let (lo, hi) = self.rail.range();
        let (c, sn) = (self.inclination.cos(), self.inclination.sin());
        let n = ((hi - lo) / RAIL_STEP).ceil() as usize;
        let mut pts: Vec<(f64, f64, f64)> = (0..=n)
            .map(|i| {
                let s = lo + (hi - lo) * i as f64 / n as f64;
                let z = self.rail.at(s).expect("in range").z;
                (s * c - z * sn, s * sn + z * c, s)
            })
            .collect();
        // the gauge face 16 mm below the top of the canted rail sits at gauge / 2
        let top = pts.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
        let face = pts
            .iter()
            .find(|p| p.1 >= top - 0.016)
            .map(|p| p.0)
            .expect("a rail head");
        let shift = self.gauge / 2.0 - face;
        for p in &mut pts {
            p.0 += shift;
            p.1 -= top;
        }
        PlacedRail::new(
            pts.iter().map(|p| p.0).collect(),
            pts.iter().map(|p| p.1).collect(),
            pts.iter().map(|p| p.2).collect(),
        )
    }

    /// The wheel profile sampled every [`WHEEL_STEP`] (points outside its range skipped).
    fn wheel_samples(&self) -> WheelSamples {
        let (lo, hi) = self.wheel.range();
        let n = ((hi - lo) / WHEEL_STEP).ceil() as usize;
        let r0 = self.r0();
        let (s, zeta) = (0..=n)
            .map(|i| lo + (hi - lo) * i as f64 / n as f64)
            .filter_map(|s| Some((s, -(r0 + self.wheel.at(s)?.z))))
            .unzip();
        WheelSamples { s, zeta }
    }

    /// The axle height over the wheel profile's origin (m).
    fn r0(&self) -> f64 {
        self.wheel_radius - self.wheel.at(self.nominal_s).map_or(0.0, |p| p.z)
    }

    /// The smallest vertical gap (m) between the left wheel and the left rail for the
    /// wheelset at (y, z, φ), and where it is (wheel s, track y); `side` = +1 left, −1
    /// right (mirrored).
    fn min_gap(
        &self,
        rail: &PlacedRail,
        wheel: &WheelSamples,
        y: f64,
        z: f64,
        roll: f64,
        side: f64,
    ) -> (f64, f64, f64) {
        let (lo, hi) = self.wheel.range();
        let (c, sn) = (roll.cos(), roll.sin());
        let n = ((hi - lo) / WHEEL_STEP).ceil() as usize;
        let r0 = self.r0();
        // the gap at a wheel point (s, ζ); the right rail is the left one mirrored: look
        // it up at −y
        let gap_at = |s: f64, zeta: f64| -> Option<(f64, f64)> {
            let eta = side * (self.back_to_back / 2.0 + s);
            let ty = y + eta * c - zeta * sn;
            let tz = z + eta * sn + zeta * c;
            let (rz, _) = rail.at(side * ty)?;
            Some((tz - rz, ty))
        };
        let gap = |s: f64| gap_at(s, -(r0 + self.wheel.at(s)?.z));
        let mut best = (f64::INFINITY, lo, 0.0);
        for (&s, &zeta) in wheel.s.iter().zip(&wheel.zeta) {
            if let Some((g, ty)) = gap_at(s, zeta) {
                if g < best.0 {
                    best = (g, s, ty);
                }
            }
        }
        // parabolic refinement around the sampled minimum
        let h = (hi - lo) / n as f64;
        if let (Some((gm, _)), Some((g0, _)), Some((gp, _))) =
            (gap(best.1 - h), gap(best.1), gap(best.1 + h))
        {
            let d = gm - 2.0 * g0 + gp;
            if d > 0.0 {
                let t = (0.5 * (gm - gp) / d).clamp(-1.0, 1.0);
                if let Some((g, ty)) = gap(best.1 + t * h) {
                    if g <= best.0 {
                        best = (g, best.1 + t * h, ty);
                    }
                }
            }
        }
        best
    }

    /// The contact of the wheelset displaced laterally by y (m), by the left–right
    /// iteration: roll and lift until both minimum gaps vanish (seed Eqs. 6-16, 6-17).
    pub fn solve(&self, y: f64) -> Result<WheelsetContact, String> {
        self.solve_on(&self.placed_rail()?, &self.wheel_samples(), y)
    }

    fn solve_on(
        &self,
        rail: &PlacedRail,
        wheel: &WheelSamples,
        y: f64,
    ) -> Result<WheelsetContact, String> {
        let (mut z, mut roll) = (0.0, 0.0);
        for _ in 0..100 {
            let (gl, sl, yl) = self.min_gap(rail, wheel, y, z, roll, 1.0);
            let (gr, sr, yr) = self.min_gap(rail, wheel, y, z, roll, -1.0);
            if !(gl.is_finite() && gr.is_finite()) {
                return Err(format!(
                    "no wheel–rail contact for the wheelset displaced by {y} m (beyond the profiles)"
                ));
            }
            if gl.abs() < GAP_TOL && gr.abs() < GAP_TOL {
                let point = |s: f64, ty: f64, side: f64| -> ContactPoint {
                    let (_, s_rail) = rail.at(side * ty).expect("on the rail");
                    let w = self.wheel.at(s).expect("on the wheel");
                    let r = self.rail.at(s_rail).expect("on the rail");
                    ContactPoint {
                        y: ty,
                        s_wheel: s,
                        s_rail,
                        radius: self.radius(s).expect("on the wheel"),
                        angle: self.inclination + r.slope.atan(),
                        wheel_curvature: -w.curvature(),
                        rail_curvature: -r.curvature(),
                    }
                };
                return Ok(WheelsetContact {
                    y,
                    roll,
                    z,
                    left: point(sl, yl, 1.0),
                    right: point(sr, yr, -1.0),
                });
            }
            // both gaps to zero: lift by dz, roll by dφ (a point at lateral offset e from
            // the centre rises by e dφ)
            let dphi = -(gl - gr) / (yl - yr);
            z += -gl - (yl - y) * dphi;
            roll += dphi;
        }
        Err(format!(
            "the wheel–rail contact search did not converge for the wheelset displaced by {y} m"
        ))
    }

    /// The contacts tabulated over y ∈ [−y_max, y_max] (m) every `step` (m); the rows
    /// are independent searches, solved in parallel (the same table on any thread count).
    pub fn table(&self, y_max: f64, step: f64) -> Result<ContactTable, String> {
        use rayon::prelude::*;
        let (rail, wheel) = (self.placed_rail()?, self.wheel_samples());
        let n = (y_max / step).round() as usize;
        let rows = (0..=2 * n)
            .into_par_iter()
            .map(|i| self.solve_on(&rail, &wheel, -y_max + step * i as f64))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(ContactTable {
            y0: -y_max,
            step,
            rows,
        })
    }
}

/// Contacts precomputed over a uniform grid of lateral displacements, linearly
/// interpolated: the contact evaluation of the time loop.
#[derive(Clone, Debug)]
pub struct ContactTable {
    y0: f64,
    step: f64,
    rows: Vec<WheelsetContact>,
}

fn lerp_point(a: &ContactPoint, b: &ContactPoint, t: f64) -> ContactPoint {
    let l = |x: f64, y: f64| x + t * (y - x);
    ContactPoint {
        y: l(a.y, b.y),
        s_wheel: l(a.s_wheel, b.s_wheel),
        s_rail: l(a.s_rail, b.s_rail),
        radius: l(a.radius, b.radius),
        angle: l(a.angle, b.angle),
        wheel_curvature: l(a.wheel_curvature, b.wheel_curvature),
        rail_curvature: l(a.rail_curvature, b.rail_curvature),
    }
}

impl ContactTable {
    /// The range of tabulated displacements (m).
    pub fn range(&self) -> (f64, f64) {
        (self.y0, self.y0 + self.step * (self.rows.len() - 1) as f64)
    }

    /// The tabulated rows.
    pub fn rows(&self) -> &[WheelsetContact] {
        &self.rows
    }

    /// The contact at y (m), clamped to the table's range.
    pub fn at(&self, y: f64) -> WheelsetContact {
        let u = ((y - self.y0) / self.step).clamp(0.0, (self.rows.len() - 1) as f64);
        let i = (u.floor() as usize).min(self.rows.len() - 2);
        let t = u - i as f64;
        let (a, b) = (&self.rows[i], &self.rows[i + 1]);
        WheelsetContact {
            y,
            roll: a.roll + t * (b.roll - a.roll),
            z: a.z + t * (b.z - a.z),
            left: lerp_point(&a.left, &b.left, t),
            right: lerp_point(&a.right, &b.right, t),
        }
    }

    /// Half the lateral spacing b (m) of the contact points of a centred wheelset:
    /// b = (y_L − y_R)/2 at y = 0.
    pub fn half_spacing(&self) -> f64 {
        let c = self.at(0.0);
        0.5 * (c.left.y - c.right.y)
    }

    /// Equivalent conicity γ_e = d(r_L − r_R)/dy / 2 at the centre (the slope of the
    /// rolling-radius difference, central difference over one step).
    pub fn conicity(&self) -> f64 {
        let (a, b) = (self.at(-self.step), self.at(self.step));
        ((b.left.radius - b.right.radius) - (a.left.radius - a.right.radius)) / (4.0 * self.step)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn left_and_right_mirror_each_other() {
        // a wheelset displaced by −y is the mirror image of one displaced by +y
        let g = TrackGeometry::seed();
        let t = g.table(0.012, 0.0005).unwrap();
        let n = t.rows().len();
        for (a, b) in t.rows().iter().zip(t.rows().iter().rev()).take(n / 2 + 1) {
            assert!((a.y + b.y).abs() < 1e-15);
            assert!((a.roll + b.roll).abs() < 1e-12, "{} {}", a.roll, b.roll);
            assert!((a.z - b.z).abs() < 1e-12);
            for (p, q) in [(&a.left, &b.right), (&a.right, &b.left)] {
                assert!((p.radius - q.radius).abs() < 1e-12);
                assert!((p.angle - q.angle).abs() < 1e-9);
                assert!((p.y + q.y).abs() < 1e-12);
                assert!((p.wheel_curvature - q.wheel_curvature).abs() < 1e-6);
            }
        }
        let c = g.solve(0.0).unwrap();
        assert!(c.roll.abs() < 1e-12 && (c.left.radius - c.right.radius).abs() < 1e-12);
        // centred: the tread contact is at the nominal rolling circle, on the 1:20 taper
        assert!(
            (c.left.s_wheel - 0.070).abs() < 0.5e-3,
            "{}",
            c.left.s_wheel
        );
        assert!(
            (c.left.angle - (0.05f64).atan()).abs() < 1e-4,
            "{}",
            c.left.angle
        );
    }

    #[test]
    fn the_rail_lookup_finds_the_partition_point() {
        let rail = TrackGeometry::seed().placed_rail().unwrap();
        let (a, b) = (rail.y[0], rail.y[rail.y.len() - 1]);
        for k in 0..=20_000 {
            let y = a + (b - a) * k as f64 / 20_000.0;
            assert_eq!(rail.partition(y), rail.y.partition_point(|&v| v < y), "{y}");
        }
        for &y in &rail.y {
            assert_eq!(rail.partition(y), rail.y.partition_point(|&v| v < y), "{y}");
        }
    }

    #[test]
    fn the_table_reproduces_the_direct_search() {
        // off the grid of a 0.1 mm table: on the tread (linear in y) to 1e-7 m and 1e-5
        // rad; in flange contact within the interpolation error, which peaks where the
        // contact point races over the concave flange root (0.39 mm of radius and
        // 0.043 rad at y = 9.73 mm; 0.03 mm and 6e-4 rad at 9.85 mm): 0.5 mm, 0.05 rad
        let g = TrackGeometry::seed();
        let t = g.table(0.012, 0.0001).unwrap();
        for y in [-0.00733, -0.00211, 0.00037, 0.00519, 0.00871] {
            let (a, b) = (t.at(y), g.solve(y).unwrap());
            assert!((a.left.radius - b.left.radius).abs() < 1e-7, "{y}");
            assert!((a.right.radius - b.right.radius).abs() < 1e-7, "{y}");
            assert!((a.left.angle - b.left.angle).abs() < 1e-5, "{y}");
            assert!((a.roll - b.roll).abs() < 1e-7, "{y}");
        }
        for y in [0.00973, 0.00985, 0.01031, 0.01117, 0.01173] {
            let (a, b) = (t.at(y), g.solve(y).unwrap());
            assert!((a.left.radius - b.left.radius).abs() < 5e-4, "{y}");
            assert!((a.left.angle - b.left.angle).abs() < 0.05, "{y}");
        }
    }

    #[test]
    fn contact_parameters_are_continuous_across_profile_joints() {
        // sweep y in 0.02 mm steps through the flange contact, where the wheel contact
        // point crosses the joints of Eq. 6-14 (29.3351 and 31.2716 mm): the rolling
        // radius and the contact angle change by less than 1 mm and 0.05 rad per step
        // there (they are continuous: the pieces join with equal slopes; near the
        // concave flange root they change fast), against the jump from tread to flange
        // contact at y ≈ 9.3 mm (9 mm of radius, 50°)
        let g = TrackGeometry::seed();
        let wheel_joints = g.wheel.joints();
        let (mut crossings, mut prev) = (0, g.solve(0.0096).unwrap());
        for k in 1..=120 {
            let c = g.solve(0.0096 + 2e-5 * k as f64).unwrap();
            let crossed = wheel_joints
                .iter()
                .any(|&j| (prev.left.s_wheel - j) * (c.left.s_wheel - j) < 0.0);
            if crossed {
                crossings += 1;
                assert!(
                    (c.left.angle - prev.left.angle).abs() < 0.05,
                    "angle jump at {}",
                    c.y
                );
                assert!(
                    (c.left.radius - prev.left.radius).abs() < 1e-3,
                    "radius jump at {}",
                    c.y
                );
            }
            prev = c;
        }
        assert!(crossings >= 1, "no joint crossed");
    }

    #[test]
    fn equivalent_conicity_of_the_lm_tread() {
        // on the straight 1:20 part of the tread r = r₀ − 0.05 (s − 70 mm), so
        // r_L − r_R = 0.05 (s_R − s_L) exactly; the contact moves over the wheel a little
        // faster than the wheelset (the rail crown is curved), so γ_e is a little above
        // the taper: 0.0524
        let g = TrackGeometry::seed();
        let t = g.table(0.012, 0.0001).unwrap();
        for r in t.rows().iter().filter(|r| r.y.abs() <= 0.008) {
            let dr = r.left.radius - r.right.radius;
            assert!(
                (dr - 0.05 * (r.right.s_wheel - r.left.s_wheel)).abs() < 1e-9,
                "{}",
                r.y
            );
        }
        let c = t.conicity();
        assert!((c - 0.0524).abs() < 5e-4, "{c}");
    }
}
