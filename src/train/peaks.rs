//! The peaks of a run's vehicle outputs with where and when they occur: what the
//! plausibility diagnostics (crate::diagnostics) name.

use fe_core::{StateReader, StateWriter};

/// An extreme of a history: its value, the time t (s) and the place x (m along the
/// track) where it occurs.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Extreme {
    /// The value.
    pub value: f64,
    /// Time (s).
    pub t: f64,
    /// Place (m along the track; NaN where it has none).
    pub x: f64,
}

/// A spell of a wheel without contact force: where and when it began, how long it
/// lasted (s).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Spell {
    /// Start time (s).
    pub t: f64,
    /// The wheel's place at the start (m along the track).
    pub x: f64,
    /// Duration (s).
    pub duration: f64,
}

/// A wheel's contact force over a run (N, up on the wheel): its static value at t = 0,
/// its largest value with time and place, its smallest value and its longest spell
/// without contact.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactPeaks {
    /// The contact's name.
    pub name: String,
    /// The static force at t = 0 (N).
    pub static_n: f64,
    /// The largest force (N).
    pub max: Extreme,
    /// The smallest force (N).
    pub min_n: f64,
    /// The longest spell without contact, if the wheel ever lost it.
    pub longest_loss: Option<Spell>,
    /// The time and place where the spell in progress began.
    off_since: Option<(f64, f64)>,
}

impl ContactPeaks {
    /// Nothing recorded yet.
    pub fn new(name: &str) -> Self {
        ContactPeaks {
            name: name.to_string(),
            static_n: 0.0,
            max: Extreme {
                value: f64::NEG_INFINITY,
                t: f64::NAN,
                x: f64::NAN,
            },
            min_n: f64::INFINITY,
            longest_loss: None,
            off_since: None,
        }
    }

    /// Records the force `p` (N) at step `step`, time `t` (s), with the wheel at `x` (m);
    /// step 0 is the static state. A force of zero or less is a loss of contact.
    pub fn record(&mut self, step: usize, t: f64, x: f64, p: f64) {
        if step == 0 {
            self.static_n = p;
        }
        if p > self.max.value {
            self.max = Extreme { value: p, t, x };
        }
        self.min_n = self.min_n.min(p);
        match (p > 0.0, self.off_since) {
            (false, None) => self.off_since = Some((t, x)),
            (true, Some(_)) => self.close(t),
            _ => {}
        }
    }

    /// Ends the spell without contact in progress at time `t` (s), if any (the contact
    /// came back, or the run ended).
    pub fn close(&mut self, t: f64) {
        if let Some((t0, x0)) = self.off_since.take() {
            let duration = t - t0;
            if self.longest_loss.is_none_or(|s| duration > s.duration) {
                self.longest_loss = Some(Spell {
                    t: t0,
                    x: x0,
                    duration,
                });
            }
        }
    }

    /// The wheel unloading ΔQ/Q = (Q₀ − Q_min)/Q₀ (–): 1 when the wheel lost contact.
    pub fn unloading(&self) -> f64 {
        (self.static_n - self.min_n) / self.static_n
    }

    /// Writes the peaks into a checkpoint (NaN for what is not there).
    pub fn save(&self, w: &mut StateWriter) {
        let l = self
            .longest_loss
            .map_or([f64::NAN; 3], |s| [s.t, s.x, s.duration]);
        let o = self.off_since.map_or([f64::NAN; 2], |(t, x)| [t, x]);
        let m = self.max;
        w.f64s(&[self.static_n, m.value, m.t, m.x, self.min_n]);
        w.f64s(&l);
        w.f64s(&o);
    }

    /// Reads the peaks back from a checkpoint written by [`ContactPeaks::save`].
    pub fn restore(&mut self, r: &mut StateReader<'_>) -> Result<(), String> {
        let (mut a, mut l, mut o) = ([0.0; 5], [0.0; 3], [0.0; 2]);
        r.f64s_into(&mut a)?;
        r.f64s_into(&mut l)?;
        r.f64s_into(&mut o)?;
        self.static_n = a[0];
        self.max = Extreme {
            value: a[1],
            t: a[2],
            x: a[3],
        };
        self.min_n = a[4];
        self.longest_loss = (!l[2].is_nan()).then_some(Spell {
            t: l[0],
            x: l[1],
            duration: l[2],
        });
        self.off_since = (!o[0].is_nan()).then_some((o[0], o[1]));
        Ok(())
    }
}

/// A body's largest |vertical acceleration| (m/s²) and when it occurs; whether the deck
/// marks it as a car body (the diagnostics hold car bodies to a lower limit than
/// running gear).
#[derive(Clone, Debug, PartialEq)]
pub struct BodyPeak {
    /// The body's name.
    pub name: String,
    /// A car body (not a bogie or a wheelset).
    pub car_body: bool,
    /// The largest |az| (m/s²).
    pub az_abs_max: f64,
    /// Its time (s).
    pub t: f64,
}

impl BodyPeak {
    /// Records the acceleration `az` (m/s²) at time `t` (s).
    pub fn record(&mut self, t: f64, az: f64) {
        if az.abs() > self.az_abs_max {
            self.az_abs_max = az.abs();
            self.t = t;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The longest of two spells without contact is kept, with where it began; a spell
    /// open at the end is closed there.
    #[test]
    fn the_longest_loss_of_contact_is_kept() {
        let mut c = ContactPeaks::new("w");
        let forces = [5.0, 0.0, 0.0, 7.0, 0.0, 0.0, 0.0, 3.0, 0.0];
        for (i, p) in forces.iter().enumerate() {
            c.record(i, 0.1 * i as f64, 10.0 * i as f64, *p);
        }
        assert_eq!(c.static_n, 5.0);
        assert_eq!(
            (c.max.value, c.max.t, c.max.x),
            (7.0, 0.30000000000000004, 30.0)
        );
        let s = c.longest_loss.unwrap();
        assert_eq!((s.x, s.duration), (40.0, 0.7000000000000001 - 0.4));
        c.close(1.5);
        // the last spell (0.8 .. 1.5 s) is the longest now
        assert_eq!(c.longest_loss.unwrap().x, 80.0);
    }
}
