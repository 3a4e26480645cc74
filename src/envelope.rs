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

/// A pad (discrete spring) as the force envelope reads it: its cell, its force rows
/// (equation, ∂f/∂u weight) with its k, tension stiffness and dashpot c.
struct Pad {
    cell: crate::deck::SpringCell,
    terms: Vec<(usize, f64)>,
    k: f64,
    k_tension: Option<f64>,
    c: f64,
}

impl Pad {
    /// The pad's compression force (N, positive pressing): −(k δ + c δ̇), with the
    /// tension branch of a bilinear pad, δ = Σ wᵢ uᵢ its stretch.
    fn compression(&self, u: &[f64], v: &[f64]) -> f64 {
        let (mut d, mut dv) = (0.0, 0.0);
        for &(e, w) in &self.terms {
            d += w * u[e];
            dv += w * v[e];
        }
        let k = match self.k_tension {
            Some(kt) if d > 0.0 => kt,
            _ => self.k,
        };
        -(k * d + self.c * dv)
    }
}

/// A layer station: its layer, x, the uz equations above and below it and the layer's
/// values in force.
struct LayerStation {
    layer: usize,
    x: f64,
    upper: Option<usize>,
    lower: Option<usize>,
    values: elements::LayerHandle,
}

/// The least and greatest force of every pad (compression positive, N) and of every
/// layer station (q = k Δw + c Δẇ, upper minus lower, N/m, with the values in force at
/// each step) over a run.
pub struct PartForces {
    pads: Vec<Pad>,
    pad_range: Vec<(f64, f64)>,
    layers: Vec<LayerStation>,
    layer_range: Vec<(f64, f64)>,
    names: (Vec<String>, Vec<String>),
}

/// A part's extremes: its name, the least and greatest force, each with its x (m).
pub type PartExtremes = (String, (f64, f64), (f64, f64));

impl PartForces {
    /// The forces of every pad and layer of the model.
    pub fn new(d: &crate::deck::Deck, built: &Built, dofs: &DofMap) -> Self {
        use fe_core::{Dof, NodeDof};
        let pads: Vec<Pad> = built
            .spring_cells
            .iter()
            .map(|&cell| {
                let el = &built.model.elements[cell.element];
                let n = el.dofs().len();
                let (mut k, mut c) = (faer::Mat::<f64>::zeros(n, n), faer::Mat::<f64>::zeros(n, n));
                el.stiffness(k.as_mut());
                el.damping(c.as_mut());
                let s = &d.spring[cell.spring];
                // K + C = (k + c) w wᵀ: the weights are its first row over k + c (w₀ = 1);
                // a spring with neither carries no force
                let scale = if s.k + s.c > 0.0 {
                    1.0 / (s.k + s.c)
                } else {
                    0.0
                };
                let terms = el
                    .dofs()
                    .iter()
                    .enumerate()
                    .filter_map(|(j, nd)| Some((dofs.eq(*nd)?, (k[(0, j)] + c[(0, j)]) * scale)))
                    .collect();
                Pad {
                    cell,
                    terms,
                    k: s.k,
                    k_tension: s.k_tension,
                    c: s.c,
                }
            })
            .collect();
        let uz = |n| dofs.eq(NodeDof::new(n, Dof::Uz));
        let mut layers = Vec::new();
        for (i, cell) in built.layer_cells.iter().enumerate() {
            // each cell's start station, and the end station of a layer's last cell
            let station = |j: usize| LayerStation {
                layer: cell.layer,
                x: built.model.nodes[cell.upper_nodes[j].0].x,
                upper: uz(cell.upper_nodes[j]),
                lower: uz(cell.lower_nodes[j]),
                values: cell.values.clone(),
            };
            layers.push(station(0));
            if built
                .layer_cells
                .get(i + 1)
                .is_none_or(|c| c.layer != cell.layer)
            {
                layers.push(station(1));
            }
        }
        PartForces {
            pad_range: vec![(f64::INFINITY, f64::NEG_INFINITY); pads.len()],
            layer_range: vec![(f64::INFINITY, f64::NEG_INFINITY); layers.len()],
            pads,
            layers,
            names: (
                (0..d.spring.len())
                    .map(|i| format!("spring[{i}]"))
                    .collect(),
                d.layer.iter().map(|l| l.name.clone()).collect(),
            ),
        }
    }

    /// Whether the model has pads or layers.
    pub fn is_empty(&self) -> bool {
        self.pads.is_empty() && self.layers.is_empty()
    }

    /// Takes one step's displacements and velocities into the extremes.
    pub fn record(&mut self, u: &[f64], v: &[f64]) {
        let grow = |r: &mut (f64, f64), f: f64| {
            if f < r.0 {
                r.0 = f;
            }
            if f > r.1 {
                r.1 = f;
            }
        };
        for (p, r) in self.pads.iter().zip(&mut self.pad_range) {
            grow(r, p.compression(u, v));
        }
        let at = |e: Option<usize>, x: &[f64]| e.map_or(0.0, |e| x[e]);
        for (s, r) in self.layers.iter().zip(&mut self.layer_range) {
            let dw = at(s.upper, u) - at(s.lower, u);
            let dv = at(s.upper, v) - at(s.lower, v);
            grow(r, s.values.force(dw, dv));
        }
    }

    /// The pads' CSV (spring, x, least and greatest compression) and the layers' (layer,
    /// x, least and greatest q).
    pub fn csv(&self) -> (String, String) {
        let mut pads = String::from("spring,x_m,compression_min_N,compression_max_N\n");
        for (p, r) in self.pads.iter().zip(&self.pad_range) {
            let _ = writeln!(
                pads,
                "{},{},{:e},{:e}",
                self.names.0[p.cell.spring], p.cell.x, r.0, r.1
            );
        }
        let mut layers = String::from("layer,x_m,q_min_N_m,q_max_N_m\n");
        for (s, r) in self.layers.iter().zip(&self.layer_range) {
            let _ = writeln!(
                layers,
                "{},{},{:e},{:e}",
                self.names.1[s.layer], s.x, r.0, r.1
            );
        }
        (pads, layers)
    }

    /// Per deck spring row and per layer: the least and greatest force with their x.
    pub fn extremes(&self) -> (Vec<PartExtremes>, Vec<PartExtremes>) {
        let fold = |names: &[String], items: Vec<(usize, f64, (f64, f64))>| {
            let mut out: Vec<PartExtremes> = names
                .iter()
                .map(|n| {
                    (
                        n.clone(),
                        (f64::INFINITY, f64::NAN),
                        (f64::NEG_INFINITY, f64::NAN),
                    )
                })
                .collect();
            for (i, x, r) in items {
                let o = &mut out[i];
                if r.0 < o.1 .0 {
                    o.1 = (r.0, x);
                }
                if r.1 > o.2 .0 {
                    o.2 = (r.1, x);
                }
            }
            out
        };
        let pads = self.pads.iter().zip(&self.pad_range);
        let layers = self.layers.iter().zip(&self.layer_range);
        (
            fold(
                &self.names.0,
                pads.map(|(p, r)| (p.cell.spring, p.cell.x, *r)).collect(),
            ),
            fold(
                &self.names.1,
                layers.map(|(s, r)| (s.layer, s.x, *r)).collect(),
            ),
        )
    }
}

impl StepObserver for PartForces {
    fn observe(&mut self, _: usize, _: f64, u: &[f64], v: &[f64], _: &[f64]) -> Result<(), String> {
        self.record(u, v);
        Ok(())
    }

    fn save_state(&mut self, w: &mut StateWriter) -> Result<(), String> {
        for r in self.pad_range.iter().chain(&self.layer_range) {
            w.f64s(&[r.0, r.1]);
        }
        Ok(())
    }

    fn restore_state(&mut self, r: &mut StateReader<'_>) -> Result<(), String> {
        for x in self.pad_range.iter_mut().chain(&mut self.layer_range) {
            let mut v = [0.0; 2];
            r.f64s_into(&mut v)?;
            *x = (v[0], v[1]);
        }
        Ok(())
    }
}
