//! Transient analyses of a deck: time-varying and moving loads as a
//! [`LoadHistory`], output points interpolated by the beam elements, a streamed history
//! CSV and peak values.

use crate::deck::{Built, Deck, LayerPointSpec, Load, PointSpec, TimeFunction};
use crate::stream::CsvStream;
use elements::{LayerHandle, PlaneEqs};
use fe_core::DofMap;
use fe_core::{StateReader, StateWriter};
use meshes::LineMesh;
use solvers::filter::LowPass;
use solvers::transient::{LoadHistory, StepObserver};
use std::fmt::Write as _;

/// Equation numbers of the four vertical bending DOFs of element `e` of beam `b`, with
/// the element's interpolation.
fn element_eqs(built: &Built, dofs: &DofMap, b: usize, e: usize) -> PlaneEqs {
    let (d, shape) = built.beams[b].vertical[e];
    (d.map(|d| dofs.eq(d)), shape)
}

/// Point forces moving along one beam.
#[derive(Clone)]
struct Moving {
    /// The beam's deck index.
    beam: usize,
    mesh: LineMesh,
    /// Per element: equations and interpolation.
    elements: Vec<PlaneEqs>,
    /// Force of each axle (N, up) and its distance behind the first axle (m).
    axles: Vec<(f64, f64)>,
    /// Whether the distances never decrease: then the axles after one before the beam's
    /// start are before it too.
    in_order: bool,
    speed: f64,
    x0: f64,
    omega: Option<f64>,
    /// The smooth start's duration T (s), if any.
    ramp: Option<f64>,
    /// Uniform acceleration (m/s²).
    acceleration: f64,
}

impl Moving {
    /// The first axle's position (m) at t (s): x0 + v t + ½ a t².
    #[inline]
    fn head(&self, t: f64) -> f64 {
        self.x0 + self.speed * t + 0.5 * self.acceleration * t * t
    }

    /// The time (s) the first axle takes to travel `d` (m): the positive root of
    /// ½ a t² + v t − d = 0 (d/v without acceleration); infinite when it stops first.
    fn time_to(&self, d: f64) -> f64 {
        let (v, a) = (self.speed, self.acceleration);
        if a == 0.0 {
            return d / v;
        }
        let disc = v * v + 2.0 * a * d;
        if disc < 0.0 {
            return f64::INFINITY;
        }
        // the stable form of (−v + √disc)/a
        2.0 * d / (v + disc.sqrt())
    }
}

/// The factor ½(1 − cos πt/T) of a smooth start over T (s), 1 after it.
fn ramp_factor(ramp: Option<f64>, t: f64) -> f64 {
    match ramp {
        Some(r) if t < r => 0.5 * (1.0 - (std::f64::consts::PI * t / r).cos()),
        _ => 1.0,
    }
}

/// The deck's loads over the equations as functions of time.
#[derive(Clone)]
pub struct DeckLoads {
    patterns: Vec<(Vec<f64>, TimeFunction)>,
    moving: Vec<Moving>,
}

impl DeckLoads {
    /// Load patterns of the point/distributed loads and the moving loads, with the moving
    /// loads' speed replaced by `speed` when given.
    pub fn new(d: &Deck, built: &Built, dofs: &DofMap, speed: Option<f64>) -> Self {
        Self::with_train(d, built, dofs, speed, None)
    }

    /// [`DeckLoads::new`] with the standard train of every moving load that has one
    /// replaced by `train`.
    pub fn with_train(
        d: &Deck,
        built: &Built,
        dofs: &DofMap,
        speed: Option<f64>,
        replacement: Option<&str>,
    ) -> Self {
        let n = dofs.n_eq();
        let patterns = built
            .load_groups
            .iter()
            .map(|(loads, g)| {
                let mut f = vec![0.0; n];
                for l in loads {
                    dofs.add_force(&mut f, l.dof, l.value);
                }
                (f, g.clone())
            })
            .collect();
        let moving = d
            .load
            .iter()
            .filter_map(|l| match l {
                Load::Moving {
                    beam_id: b,
                    fz,
                    train,
                    measured,
                    speed: v,
                    x0,
                    axles,
                    omega,
                    ramp,
                    acceleration,
                    ..
                } => {
                    let b = *b;
                    let mesh = built.beams[b].mesh.clone();
                    let name = train.as_deref().map(|t| replacement.unwrap_or(t));
                    let axles: Vec<(f64, f64)> = match (name.and_then(crate::deck::hslm), measured)
                    {
                        (Some(t), _) => t.axles().into_iter().map(|x| (-t.force, x)).collect(),
                        (None, Some(m)) => m.iter().map(|&(x, p)| (-p, x)).collect(),
                        (None, None) => axles.iter().map(|&x| (fz.unwrap_or(0.0), x)).collect(),
                    };
                    let in_order = axles.windows(2).all(|w| w[1].1 >= w[0].1);
                    Some(Moving {
                        in_order,
                        beam: b,
                        elements: (0..mesh.n_elements())
                            .map(|e| element_eqs(built, dofs, b, e))
                            .collect(),
                        x0: x0.unwrap_or(mesh.x[0]),
                        mesh,
                        axles,
                        speed: speed.unwrap_or(*v),
                        omega: *omega,
                        ramp: *ramp,
                        acceleration: *acceleration,
                    })
                }
                _ => None,
            })
            .collect();
        Self { patterns, moving }
    }

    /// Whether any moving load exists.
    pub fn has_moving(&self) -> bool {
        !self.moving.is_empty()
    }

    /// Time (s) for every moving load's last axle to leave its beam (0 without moving loads).
    pub fn crossing_time(&self) -> f64 {
        self.moving
            .iter()
            .map(|m| {
                let end = m.mesh.x[m.mesh.x.len() - 1];
                let last = m.axles.iter().map(|a| a.1).fold(0.0, f64::max);
                m.time_to(end - m.x0 + last)
            })
            .fold(0.0, f64::max)
    }
}

impl DeckLoads {
    /// Each moving axle on its beam at time t (s): `each(beam, element, ξ, force)`, the
    /// force (N, up) with its time factor and smooth start.
    pub fn axle_loads(&self, t: f64, mut each: impl FnMut(usize, usize, f64, f64)) {
        self.each_axle(t, |m, e, xi, amp| each(m.beam, e, xi, amp));
    }

    /// [`DeckLoads::axle_loads`] with each axle's moving load.
    fn each_axle(&self, t: f64, mut each: impl FnMut(&Moving, usize, f64, f64)) {
        for m in &self.moving {
            let g = m.omega.map_or(1.0, |w| (w * t).sin()) * ramp_factor(m.ramp, t);
            let (head, start) = (m.head(t), m.mesh.x[0]);
            for &(fz, off) in &m.axles {
                let x = head - off;
                if let Some((e, xi)) = m.mesh.locate(x) {
                    each(m, e, xi, fz * g);
                } else if m.in_order && x < start {
                    // the rest of the train has not reached the beam
                    break;
                }
            }
        }
    }

    /// The time factor at t (s) of load group `i` of `Built::load_groups` (a point or
    /// distributed load).
    pub fn pattern_factor(&self, i: usize, t: f64) -> f64 {
        self.patterns[i].1.at(t)
    }
}

impl DeckLoads {
    /// Every nonzero nodal force (equation, value) of the loads at t (s): the load
    /// patterns' entries times their time factors, then the consistent nodal loads
    /// Nᵀ(ξ)·F of each axle on its element; an equation may come more than once (the
    /// forces add). A caller that needs only projections of f (modal loads) never forms
    /// it.
    pub fn each_nodal_force(&self, t: f64, mut force: impl FnMut(usize, f64)) {
        for (p, g) in &self.patterns {
            let s = g.at(t);
            if s != 0.0 {
                p.iter()
                    .enumerate()
                    .filter(|(_, b)| **b != 0.0)
                    .for_each(|(i, b)| force(i, s * b));
            }
        }
        self.each_axle(t, |m, e, xi, amp| {
            let (eqs, shape) = &m.elements[e];
            for (eq, ni) in eqs.iter().zip(shape.deflection(xi)) {
                if let Some(eq) = eq {
                    force(*eq, ni * amp);
                }
            }
        });
    }
}

impl LoadHistory for DeckLoads {
    fn load_into(&mut self, t: f64, f: &mut [f64]) {
        f.fill(0.0);
        self.each_nodal_force(t, |i, v| f[i] += v);
    }
}

/// An output point: w(x) = Σ N_i(ξ) d_i over the element containing x.
pub struct Probe {
    /// Point name.
    pub name: String,
    eqs: [Option<usize>; 4],
    n: [f64; 4],
    /// The element's moment row: M = EI ψ′ (N·m), EI w″ for Euler–Bernoulli.
    moment: [f64; 4],
}

impl Probe {
    /// The probe of a deck point.
    pub fn new(built: &Built, dofs: &DofMap, p: &PointSpec) -> Self {
        Self::at(built, dofs, &p.name, (p.beam_id, p.x))
    }

    /// A probe of the rigid ground (the lower side of a foundation): always zero.
    pub fn ground(name: &str) -> Self {
        Self {
            name: name.to_string(),
            eqs: [None; 4],
            n: [0.0; 4],
            moment: [0.0; 4],
        }
    }

    /// The probe on the lower side of a layer at x (m): its lower beam, or the ground.
    pub fn lower_of(
        built: &Built,
        dofs: &DofMap,
        name: &str,
        (l, x): (&crate::deck::Layer, f64),
    ) -> Self {
        match l.beam_ids.1 {
            Some(b) => Self::at(built, dofs, name, (b, x)),
            None => Self::ground(name),
        }
    }

    /// The probe `name` on the beam of deck index `b` at x (m), a point of the beam.
    pub fn at(built: &Built, dofs: &DofMap, name: &str, (b, x): (usize, f64)) -> Self {
        let mesh = &built.beams[b].mesh;
        let (e, xi) = mesh.locate(x).expect("validated point position");
        let (eqs, shape) = element_eqs(built, dofs, b, e);
        Self {
            name: name.to_string(),
            eqs,
            n: shape.deflection(xi),
            moment: shape.moment(xi),
        }
    }

    /// The bending moment M (N·m, sagging positive) from displacements; within an
    /// element it is linear, so M converges at O(h²) between nodes.
    pub fn bending_moment(&self, u: &[f64]) -> f64 {
        self.eqs
            .iter()
            .zip(self.moment)
            .map(|(e, b)| e.map_or(0.0, |e| b * u[e]))
            .sum()
    }

    /// Adds the consistent nodal forces Nᵀ fz of a vertical point force fz (N, up) at
    /// the probe's place to `f` (over the equations).
    pub fn add_force(&self, fz: f64, f: &mut [f64]) {
        for (e, n) in self.eqs.iter().zip(self.n) {
            if let Some(e) = e {
                f[*e] += n * fz;
            }
        }
    }

    /// Adds `scale` times the probe's moment row (the vector b with M = b·u) to `f`:
    /// with K g = b, g·f is the moment at the probe under the static loads f
    /// (reciprocity, K symmetric).
    pub fn add_moment_row(&self, scale: f64, f: &mut [f64]) {
        for (e, b) in self.eqs.iter().zip(self.moment) {
            if let Some(e) = e {
                f[*e] += b * scale;
            }
        }
    }

    /// The interpolated value of a vector over the equations.
    pub fn value(&self, x: &[f64]) -> f64 {
        self.eqs
            .iter()
            .zip(self.n)
            .map(|(e, n)| e.map_or(0.0, |e| n * x[e]))
            .sum()
    }
}

/// A layer output point: q = k(w₁ − w₂) + c(ẇ₁ − ẇ₂) (N/m) from one probe on each beam,
/// with the layer's k and c in force at the step (a controller may change them).
pub struct LayerProbe {
    /// Point name.
    pub name: String,
    upper: Probe,
    lower: Probe,
    values: LayerHandle,
}

impl LayerProbe {
    /// The probe of a deck layer point (layer k and c after the analysis' overrides).
    pub fn new(d: &Deck, built: &Built, dofs: &DofMap, p: &LayerPointSpec) -> Self {
        let l = &d.layer[p.layer_id];
        let upper = Probe::at(built, dofs, &p.name, (l.beam_ids.0, p.x));
        let lower = Probe::lower_of(built, dofs, &p.name, (l, p.x));
        Self {
            name: p.name.clone(),
            upper,
            lower,
            values: built.layer_values[p.layer_id].clone(),
        }
    }

    /// q (N/m) from displacements and velocities, with the values in force.
    pub fn force(&self, u: &[f64], v: &[f64]) -> f64 {
        self.values.force(
            self.upper.value(u) - self.lower.value(u),
            self.upper.value(v) - self.lower.value(v),
        )
    }
}

/// Largest |q| (N/m) per layer output point, by name.
pub type LayerPeaks = Vec<(String, f64)>;

/// Peak values at one output point over all steps.
#[derive(Clone, Debug, PartialEq)]
pub struct Peaks {
    /// Point name.
    pub name: String,
    /// Largest uz (m) and its time (s).
    pub uz_max: (f64, f64),
    /// Smallest uz (m) and its time (s).
    pub uz_min: (f64, f64),
    /// Largest |vz| (m/s).
    pub vz_abs_max: f64,
    /// Largest |az| (m/s²).
    pub az_abs_max: f64,
    /// Largest |M| (N·m), bending moment EI w''.
    pub my_abs_max: f64,
    /// Largest |uz| of the quasi-static response (m), when asked for.
    pub static_abs_max: Option<f64>,
    /// Root mean square of uz (m), vz (m/s) and az (m/s²) over all steps (t = 0 included).
    pub rms: (f64, f64, f64),
    /// Largest |az| (m/s²) after the low-pass filter, when asked for.
    pub az_filtered_abs_max: Option<f64>,
}

impl Peaks {
    /// The peaks of point `name` before any step: with a filtered |az| when `filtered`,
    /// with the quasi-static |uz| when `statics`.
    pub fn start(name: &str, (filtered, statics): (bool, bool)) -> Self {
        Peaks {
            name: name.to_string(),
            uz_max: (f64::NEG_INFINITY, 0.0),
            uz_min: (f64::INFINITY, 0.0),
            vz_abs_max: 0.0,
            az_abs_max: 0.0,
            my_abs_max: 0.0,
            static_abs_max: statics.then_some(0.0),
            rms: (0.0, 0.0, 0.0),
            az_filtered_abs_max: filtered.then_some(0.0),
        }
    }

    /// max |uz| (m).
    pub fn uz_abs_max(&self) -> f64 {
        self.uz_max.0.abs().max(self.uz_min.0.abs())
    }
}

/// Streams t, uz, vz, az of every probe to CSV every k-th step and tracks peaks at every
/// step. The file is flushed when the writer is dropped, so a run that stops early
/// leaves a valid CSV up to its last step.
pub struct HistoryWriter {
    out: CsvStream,
    probes: Vec<Probe>,
    layer_probes: Vec<LayerProbe>,
    /// Largest |q| (N/m) per layer probe.
    pub layer_peaks: Vec<f64>,
    every: usize,
    /// Peaks so far, one per probe.
    pub peaks: Vec<Peaks>,
    /// Sums of squares of (uz, vz, az) per probe and the number of states summed.
    squares: (Vec<[f64; 3]>, usize),
    /// Low-pass filters of az, one per probe (none when not asked for).
    filters: Vec<LowPass>,
}

impl HistoryWriter {
    /// Creates the CSV and writes its header.
    pub fn create(
        path: &std::path::Path,
        probes: Vec<Probe>,
        layer_probes: Vec<LayerProbe>,
        every: usize,
        filter: Option<LowPass>,
    ) -> std::io::Result<Self> {
        let mut header = String::from("t_s");
        for p in &probes {
            let _ = write!(header, ",{0}_uz_m,{0}_vz_m_s,{0}_az_m_s2,{0}_my_Nm", p.name);
        }
        for p in &layer_probes {
            let _ = write!(header, ",{}_q_N_m", p.name);
        }
        let out = CsvStream::create(path, &header)?;
        let peaks = probes
            .iter()
            .map(|p| Peaks::start(&p.name, (filter.is_some(), false)))
            .collect();
        let layer_peaks = vec![0.0; layer_probes.len()];
        let squares = (vec![[0.0; 3]; probes.len()], 0);
        let filters = filter.map_or(Vec::new(), |f| vec![f; probes.len()]);
        Ok(Self {
            squares,
            filters,
            out,
            probes,
            layer_probes,
            layer_peaks,
            every,
            peaks,
        })
    }

    /// Flushes the file; returns the point peaks and the layer-force peaks (name, max |q|).
    pub fn finish(mut self) -> std::io::Result<(Vec<Peaks>, LayerPeaks)> {
        self.out.flush()?;
        let n = self.squares.1.max(1) as f64;
        for (p, s) in self.peaks.iter_mut().zip(&self.squares.0) {
            p.rms = ((s[0] / n).sqrt(), (s[1] / n).sqrt(), (s[2] / n).sqrt());
        }
        let layers = self
            .layer_probes
            .iter()
            .map(|p| p.name.clone())
            .zip(self.layer_peaks)
            .collect();
        Ok((self.peaks, layers))
    }
}

impl StepObserver for HistoryWriter {
    fn observe(
        &mut self,
        step: usize,
        t: f64,
        u: &[f64],
        v: &[f64],
        a: &[f64],
    ) -> Result<(), String> {
        let write = step.is_multiple_of(self.every);
        if write {
            let _ = write!(self.out.row, "{t:e}");
        }
        self.squares.1 += 1;
        for ((p, pk), sq) in self
            .probes
            .iter()
            .zip(self.peaks.iter_mut())
            .zip(self.squares.0.iter_mut())
        {
            let (w, vz, az) = (p.value(u), p.value(v), p.value(a));
            sq[0] += w * w;
            sq[1] += vz * vz;
            sq[2] += az * az;
            if w > pk.uz_max.0 {
                pk.uz_max = (w, t);
            }
            if w < pk.uz_min.0 {
                pk.uz_min = (w, t);
            }
            let my = p.bending_moment(u);
            pk.vz_abs_max = pk.vz_abs_max.max(vz.abs());
            pk.az_abs_max = pk.az_abs_max.max(az.abs());
            pk.my_abs_max = pk.my_abs_max.max(my.abs());
            if write {
                let _ = write!(self.out.row, ",{w:e},{vz:e},{az:e},{my:e}");
            }
        }
        for ((p, pk), f) in self
            .probes
            .iter()
            .zip(self.peaks.iter_mut())
            .zip(self.filters.iter_mut())
        {
            let af = f.step(p.value(a)).abs();
            pk.az_filtered_abs_max = pk.az_filtered_abs_max.map(|m| m.max(af));
        }
        for (p, pk) in self.layer_probes.iter().zip(self.layer_peaks.iter_mut()) {
            let q = p.force(u, v);
            *pk = pk.max(q.abs());
            if write {
                let _ = write!(self.out.row, ",{q:e}");
            }
        }
        if write {
            self.out.end_row().map_err(|e| e.to_string())?;
        }
        Ok(())
    }

    fn save_state(&mut self, w: &mut StateWriter) -> Result<(), String> {
        self.out.save_state(w)?;
        for p in &self.peaks {
            for x in [p.uz_max.0, p.uz_max.1, p.uz_min.0, p.uz_min.1] {
                w.f64(x);
            }
            for x in [p.vz_abs_max, p.az_abs_max, p.my_abs_max] {
                w.f64(x);
            }
            w.f64(p.az_filtered_abs_max.unwrap_or(f64::NAN));
        }
        for s in &self.squares.0 {
            w.f64s(s);
        }
        w.usize(self.squares.1);
        w.f64s(&self.layer_peaks);
        for f in &self.filters {
            f.save_state(w);
        }
        Ok(())
    }

    fn restore_state(&mut self, r: &mut StateReader<'_>) -> Result<(), String> {
        self.out.restore_state(r)?;
        for p in &mut self.peaks {
            p.uz_max = (r.f64()?, r.f64()?);
            p.uz_min = (r.f64()?, r.f64()?);
            p.vz_abs_max = r.f64()?;
            p.az_abs_max = r.f64()?;
            p.my_abs_max = r.f64()?;
            let f = r.f64()?;
            p.az_filtered_abs_max = p.az_filtered_abs_max.map(|_| f);
        }
        for s in &mut self.squares.0 {
            r.f64s_into(s)?;
        }
        self.squares.1 = r.usize()?;
        r.f64s_into(&mut self.layer_peaks)?;
        for f in &mut self.filters {
            f.restore_state(r)?;
        }
        Ok(())
    }
}

/// Several observers of one run, called in order.
pub struct Observers<'a>(pub Vec<&'a mut dyn StepObserver>);

impl StepObserver for Observers<'_> {
    fn observe(
        &mut self,
        step: usize,
        t: f64,
        u: &[f64],
        v: &[f64],
        a: &[f64],
    ) -> Result<(), String> {
        for o in self.0.iter_mut() {
            o.observe(step, t, u, v, a)?;
        }
        Ok(())
    }

    fn save_state(&mut self, w: &mut StateWriter) -> Result<(), String> {
        self.0.iter_mut().try_for_each(|o| o.save_state(w))
    }

    fn restore_state(&mut self, r: &mut StateReader<'_>) -> Result<(), String> {
        self.0.iter_mut().try_for_each(|o| o.restore_state(r))
    }
}

/// A progress bar on stderr for runs of many steps; drawn only on a terminal (hidden
/// when stderr is piped or in CI).
pub struct Progress {
    bar: indicatif::ProgressBar,
    every: usize,
}

impl Progress {
    /// A bar over `steps` steps labelled with the analysis name.
    pub fn new(name: &str, steps: usize) -> Self {
        Self {
            bar: bar(name, steps, "steps"),
            every: (steps / 500).max(1),
        }
    }

    /// No bar: a case of a sweep (whose own bar counts the cases), or `vbi run --quiet`.
    pub fn hidden() -> Self {
        Self {
            bar: indicatif::ProgressBar::hidden(),
            every: usize::MAX,
        }
    }

    /// One bar over the `cases` speeds of a sweep (hidden when `hide`), advanced by
    /// [`Progress::case_done`] from any thread.
    pub fn cases(name: &str, cases: usize, hide: bool) -> Self {
        match hide {
            true => Self::hidden(),
            false => Self {
                bar: bar(name, cases, "speeds"),
                every: usize::MAX,
            },
        }
    }

    /// One more case of the sweep done.
    pub fn case_done(&self) {
        self.bar.inc(1);
    }
}

/// A bar on stderr over `len` items of `unit`, labelled `name`.
fn bar(name: &str, len: usize, unit: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(len as u64),
        indicatif::ProgressDrawTarget::stderr_with_hz(4),
    );
    let template =
        format!("{{msg}} [{{bar:40}}] {{pos}}/{{len}} {unit}, {{elapsed}} elapsed, ETA {{eta}}");
    if let Ok(style) = indicatif::ProgressStyle::with_template(&template) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_message(name.to_string());
    bar
}

impl StepObserver for Progress {
    fn observe(
        &mut self,
        step: usize,
        _t: f64,
        _u: &[f64],
        _v: &[f64],
        _a: &[f64],
    ) -> Result<(), String> {
        if step.is_multiple_of(self.every) {
            self.bar.set_position(step as u64);
        }
        Ok(())
    }

    // a bar has nothing to carry over a restart
    fn save_state(&mut self, _: &mut StateWriter) -> Result<(), String> {
        Ok(())
    }

    fn restore_state(&mut self, _: &mut StateReader<'_>) -> Result<(), String> {
        Ok(())
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.bar.finish_and_clear();
    }
}
