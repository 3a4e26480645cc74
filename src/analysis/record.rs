//! The typed results of a finished analysis that later stages of a run read (the
//! study's comparisons, trends, convergence and resonance checks), so that nothing reads
//! a result back from summary.json by key.

use super::{AnalysisResult, Outcome};
use crate::deck::Quantity;
use crate::transient::Peaks;

/// Peak |·| and root mean square of uz (m), vz (m/s) and az (m/s²) at one output point;
/// `None` where the analysis gives none or the value is not finite (summary.json's null).
#[derive(Clone, Debug, PartialEq)]
pub struct PointRecord {
    /// Output point name.
    pub name: String,
    /// Peak |uz|, |vz|, |az|.
    peak: [Option<f64>; 3],
    /// RMS of uz, vz, az.
    rms: [Option<f64>; 3],
}

/// The slot of a quantity in a [`PointRecord`].
fn slot(q: Quantity) -> usize {
    match q {
        Quantity::Uz => 0,
        Quantity::Vz => 1,
        Quantity::Az => 2,
    }
}

/// A finite value, or `None`.
fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

impl PointRecord {
    /// A point with the peaks |uz|, |vz|, |az| and no RMS (a sweep's envelope).
    pub fn peaks(name: &str, peak: [f64; 3]) -> Self {
        PointRecord {
            name: name.to_string(),
            peak: peak.map(finite),
            rms: [None; 3],
        }
    }

    /// The peak |q| over the run.
    pub fn peak(&self, q: Quantity) -> Option<f64> {
        self.peak[slot(q)]
    }

    /// The RMS of q over the run.
    pub fn rms(&self, q: Quantity) -> Option<f64> {
        self.rms[slot(q)]
    }
}

impl From<&Peaks> for PointRecord {
    fn from(p: &Peaks) -> Self {
        PointRecord {
            name: p.name.clone(),
            peak: [p.uz_abs_max(), p.vz_abs_max, p.az_abs_max].map(finite),
            rms: [p.rms.0, p.rms.1, p.rms.2].map(finite),
        }
    }
}

/// What the study reads of one finished analysis.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Record {
    /// Free DOFs (equations) of the analysed model, when it has one.
    pub dofs: Option<usize>,
    /// Peaks per output point, in the deck's order (transient analyses and sweeps).
    pub points: Vec<PointRecord>,
    /// Natural frequencies (Hz) of a modal analysis, lowest first (the damped
    /// frequencies of the oscillating modes of a damped one); `None` where not finite.
    pub freq_hz: Vec<Option<f64>>,
}

impl Record {
    /// The point named `name`, when the analysis reports it.
    pub fn point(&self, name: &str) -> Option<&PointRecord> {
        self.points.iter().find(|p| p.name == name)
    }
}

impl From<&AnalysisResult> for Record {
    fn from(r: &AnalysisResult) -> Self {
        let (points, freq_hz) = match &r.outcome {
            Outcome::Transient(t) => (t.peaks.iter().map(PointRecord::from).collect(), vec![]),
            Outcome::Modal(m) => (vec![], m.freq_hz().into_iter().map(finite).collect()),
            Outcome::DampedModal(dm) => (
                vec![],
                dm.iter()
                    .filter(|d| !d.over_damped())
                    .map(|d| finite(d.damped_frequency() / std::f64::consts::TAU))
                    .collect(),
            ),
            Outcome::Static(_) | Outcome::FrequencyResponse(_) => (vec![], vec![]),
        };
        Record {
            dofs: Some(r.size.dofs),
            points,
            freq_hz,
        }
    }
}
