//! The largest static effect of a train's axle loads along an influence line: the static
//! deflection y_stat of a real train in EN 1991-2 6.4.6.5(3), (1 + φ′dyn + φ″/2) y_stat,
//! where φ′dyn = max|y_dyn|/y_stat − 1 of a run with vehicle–bridge interaction.

/// Placements per element length of the train's first axle (its positions step by the
/// shortest element / this).
const SUBDIVISIONS: usize = 8;

/// The largest effect Σ_k P_k η(s − o_k) of point loads P_k (N, downward) at distances
/// o_k ≥ 0 (m) behind the first, for the influence line `eta` (the effect of a unit
/// downward force at x) on the line of stations `stations` (m; a load off the line adds
/// nothing), over the first load's positions s from the line's start to its end plus
/// the train's length, stepping by the shortest element / `SUBDIVISIONS` (8).
pub fn axle_loads_extreme(eta: &dyn Fn(f64) -> f64, stations: &[f64], loads: &[(f64, f64)]) -> f64 {
    let (a, b) = (stations[0], stations[stations.len() - 1]);
    let h = stations
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min)
        / SUBDIVISIONS as f64;
    let length = loads.iter().map(|l| l.0).fold(0.0, f64::max);
    let steps = ((b - a + length) / h).ceil() as usize;
    let on_line = |x: f64| if (a..=b).contains(&x) { eta(x) } else { 0.0 };
    (0..=steps)
        .map(|i| {
            let s = a + i as f64 * h;
            loads.iter().map(|&(o, p)| p * on_line(s - o)).sum::<f64>()
        })
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The midspan deflection of a simple span (L, EI) under a unit downward force at x.
    fn midspan(l: f64, ei: f64) -> impl Fn(f64) -> f64 {
        move |x: f64| {
            let a = x.min(l - x);
            a * (3.0 * l * l - 4.0 * a * a) / (48.0 * ei)
        }
    }

    #[test]
    fn one_and_two_axles_on_a_simple_span_are_the_hand_computations() {
        // one load P: P L³/48EI at midspan; two loads P, d apart, symmetric about midspan
        // (each at L/2 ∓ d/2, the maximum of the symmetric influence line's sum):
        // 2P (L/2 − d/2)(3L² − 4(L/2 − d/2)²)/48EI. 20 elements: both placements on the
        // grid, exact to round-off
        let (l, ei, p, d) = (10.0, 4e6, 1e5, 2.0);
        let stations: Vec<f64> = (0..=20).map(|i| l * i as f64 / 20.0).collect();
        let eta = midspan(l, ei);
        let one = axle_loads_extreme(&eta, &stations, &[(0.0, p)]);
        let exact = p * l.powi(3) / (48.0 * ei);
        assert!((one / exact - 1.0).abs() < 1e-12, "{one} vs {exact}");
        let two = axle_loads_extreme(&eta, &stations, &[(0.0, p), (d, p)]);
        let a = l / 2.0 - d / 2.0;
        let exact = 2.0 * p * a * (3.0 * l * l - 4.0 * a * a) / (48.0 * ei);
        assert!((two / exact - 1.0).abs() < 1e-12, "{two} vs {exact}");
        // a train longer than the span: only the loads on it count
        let long = axle_loads_extreme(&eta, &stations, &[(0.0, p), (30.0, p)]);
        assert!((long / (p * l.powi(3) / (48.0 * ei)) - 1.0).abs() < 1e-12);
    }
}
