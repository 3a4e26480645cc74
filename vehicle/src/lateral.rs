//! Lateral dynamics of wheelsets on straight, rigid track: each wheelset has a lateral
//! displacement y and a yaw ψ and rides on the [`ContactTable`]; at each wheel the
//! creepages of its kinematics give Kalker's forces, saturated by Shen–Hedrick–Elkins
//! ([`crate::creep`]), and the normal force's lateral component gives the gravitational
//! stiffness. Wheelsets run alone (Klingel's kinematic oscillation) or in a bogie frame on
//! primary suspensions, the frame on secondary suspensions under a car body that runs
//! straight (the single-bogie model of hunting stability; Wickens 2003, ch. 3; Iwnicki
//! 2006, ch. 7).
//!
//! Creepages at a wheel whose contact lies at lateral offset ℓ from the wheelset centre
//! (contact angle δ, rolling radius r, nominal r₀, speed V): ξ_x = 1 − r/r₀ − ℓψ̇/V,
//! ξ_y = ẏ/(V cos δ) − ψ cos δ (the contact point follows the rail surface), spin
//! φ = ψ̇ cos δ/V ∓ sin δ/r (left −, right +), seed Eqs. 6-24, 6-25.

use crate::creep::{
    creep_coefficients, hertz_ellipse, kalker_linear, shen_hedrick_elkins, Creepage,
};
use crate::wheel_rail::ContactTable;
use faer::Mat;

/// A wheelset's inertia and the vertical load on its two wheels.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct WheelsetData {
    /// Mass (kg).
    pub mass: f64,
    /// Yaw moment of inertia (kg·m²).
    pub yaw_inertia: f64,
    /// Vertical load on the axle, its own weight included (N).
    pub axle_load: f64,
}

/// A spring and a dashpot in parallel.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct SpringDamper {
    /// Stiffness (N/m).
    pub k: f64,
    /// Damping (N·s/m).
    pub c: f64,
}

/// Suspension between two bodies: per side (two per stage), a longitudinal and a lateral
/// spring–damper at lateral half-spacing `d` (m): lateral 2k_y, yaw 2k_x d².
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Suspension {
    /// Longitudinal, per side.
    pub x: SpringDamper,
    /// Lateral, per side.
    pub y: SpringDamper,
    /// Lateral half-spacing of the two sides (m).
    pub d: f64,
}

/// A bogie frame with its wheelsets at ±`half_wheelbase`, under a straight-running body.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct BogieData {
    /// Frame mass (kg).
    pub mass: f64,
    /// Frame yaw inertia (kg·m²).
    pub yaw_inertia: f64,
    /// Half the distance between the wheelsets (m).
    pub half_wheelbase: f64,
    /// Wheelset–frame suspension.
    pub primary: Suspension,
    /// Frame–body suspension.
    pub secondary: Suspension,
}

/// Wheelsets (alone or in a bogie) on the contact table.
#[derive(Clone, Debug)]
pub struct LateralModel {
    /// Contact geometry.
    pub table: ContactTable,
    /// Nominal rolling radius r₀ (m).
    pub r0: f64,
    /// The wheelsets.
    pub wheelset: WheelsetData,
    /// A bogie carrying two wheelsets; `None`: one free wheelset.
    pub bogie: Option<BogieData>,
    /// Friction coefficient μ.
    pub mu: f64,
}

/// The rails' forces on one wheelset, in track axes.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct WheelsetForces {
    /// Lateral force on the left and right wheel (N): the creep force's lateral part
    /// and the normal force's lateral component.
    pub fy: [f64; 2],
    /// Yaw moment of the longitudinal creep forces and the spin moments (N·m).
    pub mz: f64,
}

/// The contact forces on a wheelset at lateral displacement y (m, relative to the
/// track), yaw ψ (rad), their rates ẏ (m/s), ψ̇ (rad/s), speed v (m/s), carrying the
/// vertical wheel loads `load` (N, left and right) on the contact table: Kalker's linear
/// creep forces saturated by Shen–Hedrick–Elkins with friction μ (module docs).
pub fn wheelset_forces(
    table: &ContactTable,
    r0: f64,
    mu: f64,
    (y, psi, vy, vpsi): (f64, f64, f64, f64),
    v: f64,
    load: [f64; 2],
) -> WheelsetForces {
    let c = table.at(y);
    let mut out = WheelsetForces::default();
    for (i, (side, p)) in [(1.0, &c.left), (-1.0, &c.right)].into_iter().enumerate() {
        let (sd, cd) = p.angle.sin_cos();
        let n = load[i].max(0.0) / cd;
        let lever = p.y - y;
        let creep = Creepage {
            x: 1.0 - p.radius / r0 - lever * vpsi / v,
            y: vy / (v * cd) - psi * cd,
            spin: vpsi * cd / v - side * sd / p.radius,
        };
        let f = match hertz_ellipse(n, p.radius, p.wheel_curvature, p.rail_curvature) {
            Some(e) => shen_hedrick_elkins(kalker_linear(&creep_coefficients(e), creep), mu, n),
            None => Default::default(),
        };
        // the normal force leans toward the track centre on both rails
        out.fy[i] = f.fy * cd - side * n * sd;
        out.mz += -lever * f.fx + f.mz;
    }
    out
}

/// Lateral force (N) and yaw moment (N·m) of the rails on a wheelset of the model.
fn contact_forces(m: &LateralModel, y: f64, psi: f64, vy: f64, vpsi: f64, v: f64) -> (f64, f64) {
    let half = m.wheelset.axle_load / 2.0;
    let f = wheelset_forces(&m.table, m.r0, m.mu, (y, psi, vy, vpsi), v, [half, half]);
    (f.fy[0] + f.fy[1], f.mz)
}

impl LateralModel {
    /// Degrees of freedom: (y, ψ) of each wheelset, then of the frame.
    pub fn dofs(&self) -> usize {
        if self.bogie.is_some() {
            6
        } else {
            2
        }
    }

    /// The state derivative: state = [q, q̇] with q = (y₁, ψ₁[, y₂, ψ₂, y_f, ψ_f]).
    pub fn rhs(&self, v: f64, state: &[f64], out: &mut [f64]) {
        let n = self.dofs();
        let (q, qd) = state.split_at(n);
        let mut f = [0.0; 6];
        let ws = self.wheelset;
        let nw = if self.bogie.is_some() { 2 } else { 1 };
        for i in 0..nw {
            let (fy, mz) =
                contact_forces(self, q[2 * i], q[2 * i + 1], qd[2 * i], qd[2 * i + 1], v);
            f[2 * i] += fy;
            f[2 * i + 1] += mz;
        }
        let mut mass = [ws.mass, ws.yaw_inertia, ws.mass, ws.yaw_inertia, 0.0, 0.0];
        if let Some(b) = &self.bogie {
            mass[4] = b.mass;
            mass[5] = b.yaw_inertia;
            let (yb, pb, vyb, vpb) = (q[4], q[5], qd[4], qd[5]);
            let p = &b.primary;
            for (i, x) in [(0usize, b.half_wheelbase), (1, -b.half_wheelbase)] {
                // relative lateral motion at the axle and relative yaw
                let dy = q[2 * i] - yb - x * pb;
                let dvy = qd[2 * i] - vyb - x * vpb;
                let lat = -2.0 * (p.y.k * dy + p.y.c * dvy);
                let dp = q[2 * i + 1] - pb;
                let dvp = qd[2 * i + 1] - vpb;
                let yaw = -2.0 * p.d * p.d * (p.x.k * dp + p.x.c * dvp);
                f[2 * i] += lat;
                f[2 * i + 1] += yaw;
                f[4] -= lat;
                f[5] -= yaw + x * lat;
            }
            let s = &b.secondary;
            f[4] -= 2.0 * (s.y.k * yb + s.y.c * vyb);
            f[5] -= 2.0 * s.d * s.d * (s.x.k * pb + s.x.c * vpb);
        }
        out[..n].copy_from_slice(qd);
        for k in 0..n {
            out[n + k] = f[k] / mass[k];
        }
    }

    /// Classical Runge–Kutta over `steps` steps of `dt` (s) at speed `v` (m/s) from
    /// `state`; `observe(t, state)` after each step.
    pub fn simulate(
        &self,
        v: f64,
        state: &mut [f64],
        dt: f64,
        steps: usize,
        mut observe: impl FnMut(f64, &[f64]),
    ) {
        let m = state.len();
        let (mut k1, mut k2, mut k3, mut k4, mut tmp) = (
            vec![0.0; m],
            vec![0.0; m],
            vec![0.0; m],
            vec![0.0; m],
            vec![0.0; m],
        );
        for step in 1..=steps {
            self.rhs(v, state, &mut k1);
            for i in 0..m {
                tmp[i] = state[i] + 0.5 * dt * k1[i];
            }
            self.rhs(v, &tmp, &mut k2);
            for i in 0..m {
                tmp[i] = state[i] + 0.5 * dt * k2[i];
            }
            self.rhs(v, &tmp, &mut k3);
            for i in 0..m {
                tmp[i] = state[i] + dt * k3[i];
            }
            self.rhs(v, &tmp, &mut k4);
            for i in 0..m {
                state[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            observe(step as f64 * dt, state);
        }
    }

    /// The largest real part (1/s) of the eigenvalues of the system linearised about the
    /// centred run at speed v (central differences of [`LateralModel::rhs`]).
    pub fn growth_rate(&self, v: f64) -> f64 {
        let m = 2 * self.dofs();
        let mut a = Mat::<f64>::zeros(m, m);
        let (mut fp, mut fm, mut x) = (vec![0.0; m], vec![0.0; m], vec![0.0; m]);
        for j in 0..m {
            let h = 1e-7;
            x.fill(0.0);
            x[j] = h;
            self.rhs(v, &x, &mut fp);
            x[j] = -h;
            self.rhs(v, &x, &mut fm);
            for i in 0..m {
                a[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
            }
        }
        a.eigenvalues()
            .map(|ev| ev.iter().map(|e| e.re).fold(f64::NEG_INFINITY, f64::max))
            .unwrap_or(f64::NAN)
    }

    /// The critical speed (m/s) in [lo, hi] where the centred run loses stability (the
    /// largest real part crosses zero), by bisection to `tol`; `None` when stable (or
    /// unstable) over the whole range.
    pub fn critical_speed(&self, lo: f64, hi: f64, tol: f64) -> Option<f64> {
        let (mut a, mut b) = (lo, hi);
        if self.growth_rate(a) >= 0.0 || self.growth_rate(b) < 0.0 {
            return None;
        }
        while b - a > tol {
            let c = 0.5 * (a + b);
            if self.growth_rate(c) < 0.0 {
                a = c;
            } else {
                b = c;
            }
        }
        Some(0.5 * (a + b))
    }
}

/// One speed of a hunting sweep.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct SweepPoint {
    /// Speed (m/s).
    pub speed: f64,
    /// Largest real part of the linearised system's eigenvalues (1/s).
    pub growth_rate: f64,
    /// Largest |y| of the leading wheelset over the last quarter of the nonlinear run,
    /// over the initial offset y₀: below 1 the motion decays.
    pub amplitude_ratio: f64,
}

impl LateralModel {
    /// The hunting sweep of a bogie model: at each speed the linear growth rate and a
    /// nonlinear run of `duration` (s, RK4 step `dt`) from the wheelsets and the frame
    /// offset by `y0` (m), in parallel over the speeds.
    pub fn hunting_sweep(
        &self,
        speeds: &[f64],
        y0: f64,
        duration: f64,
        dt: f64,
    ) -> Vec<SweepPoint> {
        use rayon::prelude::*;
        let n = 2 * self.dofs();
        speeds
            .par_iter()
            .map(|&v| {
                let mut s = vec![0.0; n];
                // every lateral coordinate y (q alternates y, ψ) offset by y₀
                for k in (0..self.dofs()).step_by(2) {
                    s[k] = y0;
                }
                let steps = (duration / dt).round() as usize;
                let mut late = 0.0f64;
                self.simulate(v, &mut s, dt, steps, |t, st| {
                    if t > 0.75 * duration {
                        late = late.max(st[0].abs());
                    }
                });
                SweepPoint {
                    speed: v,
                    growth_rate: self.growth_rate(v),
                    amplitude_ratio: late / y0,
                }
            })
            .collect()
    }
}

/// Klingel's kinematic wavelength λ = 2π √(r₀ b / γ_e) (m) for rolling radius r₀, half the
/// contact-point spacing b and equivalent conicity γ_e.
pub fn klingel_wavelength(r0: f64, b: f64, conicity: f64) -> f64 {
    2.0 * std::f64::consts::PI * (r0 * b / conicity).sqrt()
}

/// The mean wavelength (m) of a lateral motion y(t) sampled every dt (s) at speed v:
/// the distance between successive upward zero crossings (interpolated), averaged;
/// `None` with fewer than two crossings.
pub fn wavelength(y: &[f64], dt: f64, v: f64) -> Option<f64> {
    let ups: Vec<f64> = y
        .windows(2)
        .enumerate()
        .filter(|(_, w)| w[0] < 0.0 && w[1] >= 0.0)
        .map(|(i, w)| (i as f64 + w[0] / (w[0] - w[1])) * dt)
        .collect();
    (ups.len() >= 2).then(|| v * (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64)
}

/// The seed's CRH5 bogie (Table 6-4) for lateral stability: wheelsets 1 950 kg and
/// 900 kg·m² carrying (m_c/4 + m_b/2 + m_w) g = 187.77 kN each, frame 2 929 kg and
/// 2 806 kg·m², half wheelbase d_w = 0.5 m as printed (the digest flags it as short for a
/// real CRH5), primary K₁x = K₁y = 1.2944e6 N/m, C₁x = C₁y = 1.77e4 N·s/m at d₁ = 1.10 m,
/// secondary K₂x = K₂y = 7e6 N/m, C₂x = C₂y = 1e4 N·s/m at d₂ = 1.10 m per side.
pub fn crh5_bogie() -> (WheelsetData, BogieData) {
    let g = crate::GRAVITY;
    let sd = |k: f64, c: f64| SpringDamper { k, c };
    (
        WheelsetData {
            mass: 1950.0,
            yaw_inertia: 900.0,
            axle_load: (6.2904e4 / 4.0 + 2929.0 / 2.0 + 1950.0) * g,
        },
        BogieData {
            mass: 2929.0,
            yaw_inertia: 2806.0,
            half_wheelbase: 0.5,
            primary: Suspension {
                x: sd(1.2944e6, 1.77e4),
                y: sd(1.2944e6, 1.77e4),
                d: 1.10,
            },
            secondary: Suspension {
                x: sd(7.0e6, 1.0e4),
                y: sd(7.0e6, 1.0e4),
                d: 1.10,
            },
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wheel_rail::TrackGeometry;

    fn model(bogie: bool) -> LateralModel {
        let g = TrackGeometry::seed();
        let (wheelset, b) = crh5_bogie();
        LateralModel {
            table: g.table(0.012, 0.0001).unwrap(),
            r0: g.wheel_radius,
            wheelset,
            bogie: bogie.then_some(b),
            mu: crate::creep::FRICTION,
        }
    }

    #[test]
    fn a_free_wheelset_oscillates_with_klingels_wavelength() {
        // Klingel (1883): λ = 2π √(r₀ b / γ_e); a free wheelset at 5 m/s from y = 1 mm,
        // 60 m of run: within 3 % (issue 7); found 0.13 %
        let m = model(false);
        let lk = klingel_wavelength(m.r0, m.table.half_spacing(), m.table.conicity());
        let (v, dt) = (5.0, 2e-5);
        let mut s = vec![0.001, 0.0, 0.0, 0.0];
        let mut y = Vec::new();
        m.simulate(v, &mut s, dt, (60.0 / v / dt) as usize, |_, st| {
            y.push(st[0])
        });
        let l = wavelength(&y, dt, v).unwrap();
        assert!((l / lk - 1.0).abs() < 0.03, "{l} vs Klingel {lk}");
        assert!((lk - 15.82).abs() < 0.01, "{lk}");
    }

    #[test]
    fn the_bogie_hunts_above_its_critical_speed_only() {
        // the linear critical speed (largest real part of the eigenvalues through zero),
        // then the nonlinear run from a 3 mm offset: it decays at 0.9 v_cr and does not
        // at 1.1 v_cr
        let m = model(true);
        let vcr = m.critical_speed(10.0, 400.0, 0.05).unwrap();
        assert!(m.growth_rate(0.95 * vcr) < 0.0 && m.growth_rate(1.05 * vcr) > 0.0);
        for (f, decays) in [(0.9, true), (1.1, false)] {
            let v = f * vcr;
            let dt = 1e-5;
            let mut s = vec![0.0; 12];
            s[0] = 0.003;
            s[2] = 0.003;
            s[4] = 0.003;
            let mut last = 0.0f64;
            let steps = (2.0 / dt) as usize;
            m.simulate(v, &mut s, dt, steps, |t, st| {
                if t > 1.5 {
                    last = last.max(st[0].abs());
                }
            });
            assert_eq!(
                last < 0.0015,
                decays,
                "{v} m/s: amplitude {last} after 1.5 s"
            );
        }
    }
}
