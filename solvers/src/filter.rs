//! Filters for response histories: the low-pass of EN 1990 A2.4.4.2.1's deck
//! accelerations, taken up to a cut-off frequency.

use fe_core::{StateReader, StateWriter};

/// A 4th-order Butterworth low-pass filter as two biquad sections (bilinear transform
/// with the cut-off prewarped, Bristow-Johnson's "Audio EQ Cookbook" coefficients;
/// section quality factors 1/(2 cos(π/8)) and 1/(2 cos(3π/8))): |H| = 1/√2 at the
/// cut-off, flat below, −24 dB per octave above.
#[derive(Clone, Debug)]
pub struct LowPass {
    /// Per section: b0, b1, b2, a1, a2 (normalised) and the state x₁, x₂, y₁, y₂.
    sections: [([f64; 5], [f64; 4]); 2],
}

impl LowPass {
    /// Cut-off `fc` (Hz) for samples `dt` (s) apart; `None` unless 0 < fc < 1/(2 dt).
    pub fn new(fc: f64, dt: f64) -> Option<Self> {
        if !(fc > 0.0 && fc * dt < 0.5) {
            return None;
        }
        let w0 = 2.0 * std::f64::consts::PI * fc * dt;
        let (s, c) = w0.sin_cos();
        let section = |q: f64| {
            let alpha = s / (2.0 * q);
            let a0 = 1.0 + alpha;
            (
                [
                    (1.0 - c) / 2.0 / a0,
                    (1.0 - c) / a0,
                    (1.0 - c) / 2.0 / a0,
                    -2.0 * c / a0,
                    (1.0 - alpha) / a0,
                ],
                [0.0; 4],
            )
        };
        let pi8 = std::f64::consts::PI / 8.0;
        Some(Self {
            sections: [section(0.5 / pi8.cos()), section(0.5 / (3.0 * pi8).cos())],
        })
    }

    /// Appends the filter's state (its delay lines) to a checkpoint.
    pub fn save_state(&self, w: &mut StateWriter) {
        for (_, st) in &self.sections {
            w.f64s(st);
        }
    }

    /// Restores the state of [`LowPass::save_state`].
    pub fn restore_state(&mut self, r: &mut StateReader<'_>) -> Result<(), String> {
        for (_, st) in self.sections.iter_mut() {
            r.f64s_into(st)?;
        }
        Ok(())
    }

    /// Filters one sample.
    pub fn step(&mut self, x: f64) -> f64 {
        let mut v = x;
        for (k, st) in self.sections.iter_mut() {
            let y = k[0] * v + k[1] * st[0] + k[2] * st[1] - k[3] * st[2] - k[4] * st[3];
            *st = [v, st[0], y, st[2]];
            v = y;
        }
        v
    }
}

#[cfg(test)]
mod tests {
    use super::LowPass;

    /// Steady-state amplitude of the filtered sine of frequency f (Hz).
    fn gain(fc: f64, f: f64) -> f64 {
        let dt = 1e-3;
        let mut lp = LowPass::new(fc, dt).unwrap();
        let n = 200_000;
        let mut peak = 0.0f64;
        for i in 0..n {
            let y = lp.step((2.0 * std::f64::consts::PI * f * i as f64 * dt).sin());
            if i > n / 2 {
                peak = peak.max(y.abs());
            }
        }
        peak
    }

    #[test]
    fn butterworth_gain_is_flat_below_minus_3_db_at_and_falls_24_db_per_octave_above_the_cut_off() {
        // analog 4th-order Butterworth |H| = 1/√(1 + (f/fc)⁸); the bilinear transform
        // keeps it exactly at fc and closely below; 1e-3 relative (sampled peaks)
        let fc = 30.0;
        assert!(
            (gain(fc, fc) - 0.5f64.sqrt()).abs() < 1e-3,
            "{}",
            gain(fc, fc)
        );
        assert!((gain(fc, 3.0) - 1.0).abs() < 1e-3);
        let above = gain(fc, 60.0);
        let analog = 1.0 / (1.0f64 + 2.0f64.powi(8)).sqrt();
        assert!(above < 1.2 * analog, "{above} vs analog {analog}");
        assert!(LowPass::new(600.0, 1e-3).is_none());
    }
}
