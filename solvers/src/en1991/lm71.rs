//! Load Model 71 (EN 1991-2 6.3.2, Fig. 6.1): four axles of 250 kN 1.6 m apart, and
//! 80 kN/m on both sides beyond a 6.4 m zone around them (0.8 m past the outer axles),
//! applied where it is unfavourable; every value × α, the classification factor.
//! Its largest static effect along an influence line is the reference of the dynamic
//! check of EN 1991-2 6.4.6.5(3): Φ × α × LM71 against the dynamic effect of the
//! high-speed trains.

/// An axle force of LM71 (N).
pub const LM71_AXLE: f64 = 250e3;
/// The spacing of LM71's axles (m).
pub const LM71_SPACING: f64 = 1.6;
/// LM71's distributed load (N/m).
pub const LM71_UDL: f64 = 80e3;
/// The distance (m) past the outer axles where the distributed load may begin.
pub const LM71_ZONE_MARGIN: f64 = 0.8;

/// Sub-intervals of each element for the integral of the distributed load (composite
/// Simpson: exact for an influence line cubic within each element).
const SUBDIVISIONS: usize = 8;

/// The cumulative integral F(x) = ∫ max(s η, 0) over the grid, for the sign s, with its
/// derivative F′ = max(s η, 0) at the grid points.
struct Cumulative {
    x: Vec<f64>,
    f: Vec<f64>,
    df: Vec<f64>,
}

impl Cumulative {
    fn new(eta: &dyn Fn(f64) -> f64, x: &[f64], sign: f64) -> Self {
        let part = |v: f64| (sign * v).max(0.0);
        let df: Vec<f64> = x.iter().map(|&x| part(eta(x))).collect();
        let mut f = vec![0.0];
        for (w, d) in x.windows(2).zip(df.windows(2)) {
            let h = w[1] - w[0];
            let mid = part(eta(0.5 * (w[0] + w[1])));
            let step = h / 6.0 * (d[0] + 4.0 * mid + d[1]);
            f.push(f[f.len() - 1] + step);
        }
        Cumulative {
            x: x.to_vec(),
            f,
            df,
        }
    }

    /// F at x (cubic Hermite between grid points from F and F′, clamped to the grid).
    fn at(&self, x: f64) -> f64 {
        let (x0, xn) = (self.x[0], self.x[self.x.len() - 1]);
        let x = x.clamp(x0, xn);
        let i = self
            .x
            .partition_point(|&g| g <= x)
            .clamp(1, self.x.len() - 1);
        let (a, b) = (self.x[i - 1], self.x[i]);
        let h = b - a;
        let t = if h > 0.0 { (x - a) / h } else { 0.0 };
        let (t2, t3) = (t * t, t * t * t);
        (2.0 * t3 - 3.0 * t2 + 1.0) * self.f[i - 1]
            + (t3 - 2.0 * t2 + t) * h * self.df[i - 1]
            + (-2.0 * t3 + 3.0 * t2) * self.f[i]
            + (t3 - t2) * h * self.df[i]
    }
}

/// The largest |effect| of α × LM71 on a line of stations `stations` (m, the element
/// boundaries of the loaded beam), for the influence line `eta` (the effect of a unit
/// downward force at x): over both signs and every placement of the axles — each axle,
/// and the group's centre, at every point of a grid of `SUBDIVISIONS` (8) per element —
/// the axles on the line plus the distributed load wherever it adds to the effect
/// outside the axles' zone.
pub fn lm71_extreme(eta: &dyn Fn(f64) -> f64, stations: &[f64], alpha: f64) -> f64 {
    let grid: Vec<f64> = stations
        .windows(2)
        .flat_map(|w| {
            (0..SUBDIVISIONS).map(move |k| w[0] + (w[1] - w[0]) * k as f64 / SUBDIVISIONS as f64)
        })
        .chain(stations.last().copied())
        .collect();
    let (a, b) = (grid[0], grid[grid.len() - 1]);
    let on_line = |x: f64| if (a..=b).contains(&x) { eta(x) } else { 0.0 };
    let axles = |s: f64| -> f64 {
        (0..4)
            .map(|j| on_line(s - LM71_SPACING * j as f64))
            .sum::<f64>()
    };
    let mut best: f64 = 0.0;
    for sign in [1.0, -1.0] {
        let udl = Cumulative::new(eta, &grid, sign);
        let total = udl.at(b);
        for &g in &grid {
            let mut placements: Vec<f64> = (0..4).map(|j| g + LM71_SPACING * j as f64).collect();
            placements.push(g + 1.5 * LM71_SPACING);
            for s in placements {
                let zone = udl.at(s + LM71_ZONE_MARGIN)
                    - udl.at(s - 3.0 * LM71_SPACING - LM71_ZONE_MARGIN);
                let effect = sign * LM71_AXLE * axles(s) + LM71_UDL * (total - zone);
                best = best.max(effect);
            }
        }
    }
    alpha * best
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The midspan deflection of a simply supported span L under LM71 centred on it, by
    /// hand: Σ P a(3L² − 4a²)/(48EI) over the axles a = L/2 ∓ 0.8, ∓ 2.4 m from the
    /// supports, plus 2q ∫₀^{L/2−3.2} a(3L² − 4a²)/(48EI) da = 2q [3L²a²/2 − a⁴]/(48EI).
    fn by_hand(l: f64, ei: f64) -> f64 {
        let point = |a: f64| a * (3.0 * l * l - 4.0 * a * a) / (48.0 * ei);
        let axles: f64 = [0.8, 2.4]
            .iter()
            .map(|d| 2.0 * LM71_AXLE * point(0.5 * l - d))
            .sum();
        let e = 0.5 * l - 1.5 * LM71_SPACING - LM71_ZONE_MARGIN;
        let udl = 2.0 * LM71_UDL * (1.5 * l * l * e * e - e.powi(4)) / (48.0 * ei);
        axles + udl
    }

    /// The exact influence line of the midspan deflection of a simply supported span
    /// (Maxwell: the deflection line under a unit force at midspan).
    fn midspan_influence(l: f64, ei: f64) -> impl Fn(f64) -> f64 {
        move |x: f64| {
            let a = x.min(l - x);
            a * (3.0 * l * l - 4.0 * a * a) / (48.0 * ei)
        }
    }

    #[test]
    fn lm71_on_a_simple_span_is_the_hand_computation() {
        // the 32 m girder of examples/decks/hslm_32m.toml, 0.5 m elements: the largest
        // effect is with the axles centred (a grid placement), to 1e-12
        let (l, ei) = (32.0, 3.45e11);
        let stations: Vec<f64> = (0..=64).map(|i| 0.5 * i as f64).collect();
        let y = lm71_extreme(&midspan_influence(l, ei), &stations, 1.0);
        let hand = by_hand(l, ei);
        assert!((y / hand - 1.0).abs() < 1e-12, "{y} against {hand}");
        // α scales every load
        let y = lm71_extreme(&midspan_influence(l, ei), &stations, 1.33);
        assert!((y / (1.33 * hand) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn the_distributed_load_is_applied_only_where_it_is_unfavourable() {
        // an influence line positive on [0, 10] and negative on [10, 20]: the largest
        // effect loads the positive half-wave only; against the closed-form integral of
        // sin over the loaded part, maximised over placements 1 mm apart (5e-6)
        use std::f64::consts::PI;
        let eta = |x: f64| (PI * x / 10.0).sin();
        let stations: Vec<f64> = (0..=80).map(|i| 0.25 * i as f64).collect();
        let y = lm71_extreme(&eta, &stations, 1.0);
        let area = |lo: f64, hi: f64| {
            let (lo, hi) = (lo.clamp(0.0, 10.0), hi.clamp(0.0, 10.0));
            10.0 / PI * ((PI * lo / 10.0).cos() - (PI * hi / 10.0).cos())
        };
        let effect = |s: f64| {
            let axles: f64 = (0..4)
                .map(|j| s - 1.6 * j as f64)
                .filter(|x| (0.0..=20.0).contains(x))
                .map(eta)
                .sum();
            LM71_AXLE * axles + LM71_UDL * (area(0.0, 10.0) - area(s - 5.6, s + 0.8))
        };
        let expect = (0..=25_000)
            .map(|i| effect(i as f64 * 1e-3))
            .fold(f64::NEG_INFINITY, f64::max);
        assert!((y / expect - 1.0).abs() < 5e-6, "{y} against {expect}");
    }
}
