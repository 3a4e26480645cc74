//! Envelopes along the beams: at every station of every beam, the least and greatest
//! vertical displacement uz (m), bending moment My (N·m, sagging positive) and shear
//! force Vz (N) over a run, as the beam elements interpolate them (`LineShape`: the
//! nodal uz, the element-end moments EI ψ′ and the elements' shear, averaged where two
//! elements meet). What a bridge is designed from: `<name>_envelopes.csv` and the
//! extremes per beam in summary.json.

use crate::deck::Built;
use fe_core::{DofMap, StateReader, StateWriter};
use solvers::transient::StepObserver;
use std::fmt::Write as _;

/// The equations a station's section forces read: uz and ry of the station and of its
/// neighbours (the DOFs of its one or two adjacent elements).
const TERMS: usize = 6;

/// A station of a beam: its beam and x, the equation of its uz (none where fixed) and
/// the terms of My and Vz on the equations `eqs` (the weights of the mean folded in;
/// an absent equation — a fixed DOF, a missing neighbour — as coefficient 0 on
/// equation 0).
struct Station {
    beam: usize,
    x: f64,
    uz: Option<usize>,
    eqs: [usize; TERMS],
    my: [f64; TERMS],
    vz: [f64; TERMS],
}

impl Station {
    /// uz, My, Vz from the displacements `u`.
    #[inline]
    fn values(&self, u: &[f64]) -> [f64; 3] {
        let (mut my, mut vz) = (0.0, 0.0);
        for ((&e, a), b) in self.eqs.iter().zip(&self.my).zip(&self.vz) {
            my += a * u[e];
            vz += b * u[e];
        }
        [self.uz.map_or(0.0, |e| u[e]), my, vz]
    }
}

/// The quantities' names and units in the CSV header.
const COLUMNS: [&str; 3] = ["uz_m", "my_Nm", "vz_N"];

/// The least and greatest uz, My, Vz at every station of every beam over the steps.
pub struct BeamEnvelopes {
    names: Vec<String>,
    stations: Vec<Station>,
    min: Vec<[f64; 3]>,
    max: Vec<[f64; 3]>,
}

/// A beam's extremes: per quantity (uz, My, Vz) the least and greatest value, each
/// with its x (m).
#[derive(Clone, Debug, PartialEq)]
pub struct BeamExtremes {
    /// The beam's name.
    pub beam: String,
    /// [uz, My, Vz]: ((least, its x), (greatest, its x)).
    pub extremes: [((f64, f64), (f64, f64)); 3],
}

impl BeamEnvelopes {
    /// Envelopes at every station of every beam of the model.
    pub fn new(built: &Built, dofs: &DofMap) -> Self {
        let mut stations = Vec::new();
        for (b, beam) in built.beams.iter().enumerate() {
            let n = beam.vertical.len();
            let side = |e: usize| {
                let (d, shape) = beam.vertical[e];
                (d.map(|d| dofs.eq(d)), shape)
            };
            for (s, &x) in beam.mesh.x.iter().enumerate() {
                // the elements ending (ξ = 1) and starting (ξ = 0) at this station
                let ends: Vec<(usize, f64)> = [(s.wrapping_sub(1), 1.0), (s, 0.0)]
                    .into_iter()
                    .filter(|(e, _)| *e < n)
                    .collect();
                let w = 1.0 / ends.len() as f64;
                // element e's DOF k is slot 2(e − s + 1) + k of [left node, this node, right node]
                let mut st = Station {
                    beam: b,
                    x,
                    uz: None,
                    eqs: [0; TERMS],
                    my: [0.0; TERMS],
                    vz: [0.0; TERMS],
                };
                for &(e, xi) in &ends {
                    let (eqs, shape) = side(e);
                    let first = 2 * (e + 1 - s);
                    let (m, v) = (shape.moment(xi), shape.shear());
                    for (k, eq) in eqs.iter().enumerate() {
                        if let Some(eq) = eq {
                            st.eqs[first + k] = *eq;
                            st.my[first + k] += w * m[k];
                            st.vz[first + k] += w * v[k];
                        }
                    }
                    if st.uz.is_none() {
                        st.uz = eqs[if xi == 0.0 { 0 } else { 2 }];
                    }
                }
                stations.push(st);
            }
        }
        let n = stations.len();
        BeamEnvelopes {
            names: built.beams.iter().map(|b| b.name.clone()).collect(),
            stations,
            min: vec![[f64::INFINITY; 3]; n],
            max: vec![[f64::NEG_INFINITY; 3]; n],
        }
    }

    /// Takes the displacements `u` of one step into the envelopes.
    pub fn record(&mut self, u: &[f64]) {
        for ((s, lo), hi) in self.stations.iter().zip(&mut self.min).zip(&mut self.max) {
            let v = s.values(u);
            for q in 0..3 {
                if v[q] < lo[q] {
                    lo[q] = v[q];
                }
                if v[q] > hi[q] {
                    hi[q] = v[q];
                }
            }
        }
    }

    /// The envelopes as CSV: beam, x, then the least and greatest of each quantity.
    pub fn csv(&self) -> String {
        let mut s = String::from("beam,x_m");
        for c in COLUMNS {
            let _ = write!(s, ",{c}_min,{c}_max");
        }
        s.push('\n');
        for ((st, lo), hi) in self.stations.iter().zip(&self.min).zip(&self.max) {
            let _ = write!(s, "{},{}", self.names[st.beam], st.x);
            for q in 0..3 {
                let _ = write!(s, ",{:e},{:e}", lo[q], hi[q]);
            }
            s.push('\n');
        }
        s
    }

    /// Each beam's extremes of the envelopes.
    pub fn extremes(&self) -> Vec<BeamExtremes> {
        let mut out: Vec<BeamExtremes> = self
            .names
            .iter()
            .map(|n| BeamExtremes {
                beam: n.clone(),
                extremes: [((f64::INFINITY, f64::NAN), (f64::NEG_INFINITY, f64::NAN)); 3],
            })
            .collect();
        for ((st, lo), hi) in self.stations.iter().zip(&self.min).zip(&self.max) {
            for (q, e) in out[st.beam].extremes.iter_mut().enumerate() {
                if lo[q] < e.0 .0 {
                    e.0 = (lo[q], st.x);
                }
                if hi[q] > e.1 .0 {
                    e.1 = (hi[q], st.x);
                }
            }
        }
        out
    }
}

impl StepObserver for BeamEnvelopes {
    fn observe(&mut self, _: usize, _: f64, u: &[f64], _: &[f64], _: &[f64]) -> Result<(), String> {
        self.record(u);
        Ok(())
    }

    fn save_state(&mut self, w: &mut StateWriter) -> Result<(), String> {
        for (lo, hi) in self.min.iter().zip(&self.max) {
            w.f64s(lo);
            w.f64s(hi);
        }
        Ok(())
    }

    fn restore_state(&mut self, r: &mut StateReader<'_>) -> Result<(), String> {
        for (lo, hi) in self.min.iter_mut().zip(&mut self.max) {
            r.f64s_into(lo)?;
            r.f64s_into(hi)?;
        }
        Ok(())
    }
}
