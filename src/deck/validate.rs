//! Semantic checks of a parsed deck: ranges, references, consistency.

use super::error::{Issue, KeyPath, Locator};
use super::schema::*;
use meshes::LineMesh;
use std::collections::{BTreeMap, HashSet};

mod analyses;
mod beams;
mod controllers;
mod frames;
mod loads;
mod mesh;
mod parts;
mod raw;
mod sections;
mod study;
mod theory;
mod vehicles;
mod wheelsets;
pub(crate) use vehicles::vehicle_length;

/// The diagnostics' limits: each positive.
fn diagnostics(c: &mut Checker, l: &DiagnosticsSpec) {
    let key = |k: &str| KeyPath::default().key("diagnostics").key(k);
    c.positive(key("wheel_force_ratio"), l.wheel_force_ratio, "–");
    c.positive(key("contact_loss_s"), l.contact_loss_s, "s");
    c.positive(key("car_body_az"), l.car_body_az, "m/s²");
    c.positive(key("running_gear_az"), l.running_gear_az, "m/s²");
    c.positive(key("support_step"), l.support_step, "m");
}

/// Relative tolerance for "x is at a node" and "beams have equal length".
pub(super) const GEOM_TOL: f64 = 1e-9;

struct Checker<'a> {
    loc: &'a Locator<'a>,
    issues: Vec<Issue>,
}

impl Checker<'_> {
    fn fail(&mut self, key: KeyPath, msg: String) {
        self.issues.push(self.loc.issue(key, msg, None));
    }

    fn positive(&mut self, key: KeyPath, v: f64, unit: &str) {
        if !(v.is_finite() && v > 0.0) {
            self.fail(
                key,
                format!("expected a positive finite number ({unit}), found {v}"),
            );
        }
    }

    fn non_negative(&mut self, key: KeyPath, v: f64, unit: &str) {
        if !(v.is_finite() && v >= 0.0) {
            self.fail(
                key,
                format!("expected a finite number ≥ 0 ({unit}), found {v}"),
            );
        }
    }

    /// An initial wheelset offset inside the contact table's range.
    fn within_table(&mut self, d: &Deck, key: KeyPath, y0: f64) {
        let range = d
            .wheel_rail
            .as_ref()
            .and_then(|w| w.table_range)
            .unwrap_or(0.012);
        if !(y0.is_finite() && y0.abs() < range) {
            self.fail(key, format!("expected an offset (m) inside the contact table, |y0| < table_range = {range}, found {y0}"));
        }
    }

    /// A Runge–Kutta step of the wheelset equations: the creep forces make them stiff.
    fn rk_step(&mut self, key: KeyPath, dt: f64) {
        if !(dt.is_finite() && dt > 0.0 && dt <= 1e-4) {
            self.fail(key, format!("expected a time step 0 < dt ≤ 1e-4 s (the creep forces make the wheelset equations stiff), found {dt}"));
        }
    }

    fn finite(&mut self, key: KeyPath, v: f64, unit: &str) {
        if !v.is_finite() {
            self.fail(key, format!("expected a finite number ({unit}), found {v}"));
        }
    }

    /// Checks a load's time function; a measured one is read from its file (relative to
    /// the deck's folder `dir`).
    fn time_function(&mut self, key: KeyPath, t: &TimeFunction, dir: &std::path::Path) {
        match t {
            TimeFunction::Constant => {}
            TimeFunction::Harmonic { omega, phase } => {
                self.finite(key.key("omega"), *omega, "rad/s");
                self.finite(key.key("phase"), *phase, "rad");
            }
            TimeFunction::Table { t, value } => {
                let ok = !t.is_empty()
                    && t.len() == value.len()
                    && t.iter().chain(value.iter()).all(|v| v.is_finite())
                    && t.windows(2).all(|w| w[1] > w[0]);
                if !ok {
                    self.fail(key, "expected equally long lists `t` (s, increasing) and `value` of finite numbers".into());
                }
            }
            TimeFunction::Csv(m) => {
                let problems = m.source().problems();
                for (k, e) in &problems {
                    self.fail(key.key(k), e.clone());
                }
                if let (true, Err(e)) = (problems.is_empty(), m.read(dir)) {
                    self.fail(key.key("file"), e);
                }
            }
        }
    }

    fn unique<'s>(&mut self, what: &str, names: impl Iterator<Item = &'s str>) {
        let mut seen = HashSet::new();
        for (i, n) in names.enumerate() {
            let key = KeyPath::default().key(what).index(i).key("name");
            if n.is_empty() {
                self.fail(key, "expected a non-empty name".into());
            } else if !seen.insert(n) {
                self.fail(key, format!("duplicate {what} name \"{n}\""));
            }
        }
    }

    fn end(&mut self, key: KeyPath, e: &EndSpec, layers: &HashSet<&str>) {
        match e {
            EndSpec::Elastic { kz, kr, cz, cr } => {
                self.non_negative(key.key("kz"), *kz, "N/m");
                self.non_negative(key.key("kr"), *kr, "N·m/rad");
                self.non_negative(key.key("cz"), *cz, "N·s/m");
                self.non_negative(key.key("cr"), *cr, "N·m·s/rad");
            }
            EndSpec::SeedSpring { layer } if !layers.contains(layer.as_str()) => {
                self.fail(
                    key.key("layer"),
                    format!("expected the name of a [[layer]], found \"{layer}\""),
                );
            }
            _ => {}
        }
    }
}

/// The line mesh of a beam whose geometry is valid.
pub(super) fn beam_mesh(b: &Beam) -> Option<LineMesh> {
    let spans = b.span_lengths();
    let counts = b.element_counts();
    let ok =
        !spans.is_empty() && spans.iter().all(|l| l.is_finite() && *l > 0.0) && b.x0.is_finite();
    let counted = counts
        .iter()
        .all(|n| n.is_finite() && (1.0..=MAX_ELEMENTS as f64).contains(n));
    (ok && counted).then(|| {
        let counts: Vec<usize> = counts.iter().map(|&n| n as usize).collect();
        LineMesh::spans_counted(b.x0, &spans, &counts)
    })
}

/// Largest number of DOFs of a model (docs/deck.md), whatever the machine.
pub(super) const MAX_DOFS: f64 = 5e7;

/// Memory a model takes per DOF (bytes), for the estimate against the machine: K, M and C
/// (about 12 non-zeros per DOF each), the factor, and the Lanczos basis of a modal
/// analysis (about 100 vectors).
const BYTES_PER_DOF: f64 = 2048.0;

/// The machine's memory (bytes), where the system says (Linux: /proc/meminfo MemTotal).
fn machine_memory() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let kb: f64 = text
        .lines()
        .find_map(|l| l.strip_prefix("MemTotal:"))?
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()?;
    Some(kb * 1024.0)
}

impl Checker<'_> {
    /// The model's size estimated from its beams before anything is built: at most
    /// [`MAX_DOFS`] DOFs and an estimated memory within the machine's. The number of DOFs
    /// of the beams' nodes (an upper bound of the free DOFs), or None (and an issue with
    /// the estimate) when it is too large.
    fn model_size(&mut self, d: &Deck) -> Option<f64> {
        let per_node = if d.space == Space::Spatial { 6.0 } else { 2.0 };
        let nodes: f64 = d
            .beam
            .iter()
            .map(|b| {
                let counts = b.element_counts();
                counts
                    .iter()
                    .map(|n| {
                        if n.is_finite() {
                            n.clamp(0.0, MAX_ELEMENTS as f64)
                        } else {
                            0.0
                        }
                    })
                    .sum::<f64>()
                    + 1.0
            })
            .sum();
        let frame_nodes = self.frame_nodes(d);
        let nodes = nodes + frame_nodes;
        let frame_per_node = if d.space == Space::Spatial { 0.0 } else { 1.0 };
        let dofs = nodes * per_node + frame_nodes * frame_per_node;
        let bytes = dofs * BYTES_PER_DOF;
        let memory = machine_memory();
        let too_big = if dofs > MAX_DOFS {
            Some(format!("more than the {MAX_DOFS:e} DOFs vbi takes"))
        } else {
            memory
                .filter(|&m| bytes > m)
                .map(|m| format!("more than this machine's {:.1} GiB", m / GIB))
        };
        if let Some(why) = &too_big {
            self.fail(
                KeyPath::default().key("beam"),
                format!("the beams make a model of about {dofs:.3e} DOFs ({nodes:.3e} nodes), which needs about {:.1} GiB: {why}; use fewer `elements`", bytes / GIB),
            );
        }
        too_big.is_none().then_some(dofs)
    }
}

impl Checker<'_> {
    /// The nodes of the frame lines (an upper bound: named nodes shared by lines count
    /// once per line end; 0 for a segment whose geometry is invalid).
    fn frame_nodes(&self, d: &Deck) -> f64 {
        let points: std::collections::HashMap<&str, [f64; 3]> = (d.node.iter())
            .map(|p| (p.name.as_str(), [p.x, p.y, p.z]))
            .collect();
        let at = |n: &String| points.get(n.as_str()).copied();
        d.frame
            .iter()
            .map(|f| {
                let segments = f.nodes.windows(2).map(|w| match (at(&w[0]), at(&w[1])) {
                    (Some(a), Some(b)) => {
                        let l = (0..3).map(|k| (b[k] - a[k]).powi(2)).sum::<f64>().sqrt();
                        let n = f.element_count(l);
                        if n.is_finite() {
                            n.clamp(0.0, MAX_ELEMENTS as f64)
                        } else {
                            0.0
                        }
                    }
                    _ => 0.0,
                });
                segments.sum::<f64>() + 1.0
            })
            .sum()
    }
}

const GIB: f64 = 1024.0 * 1024.0 * 1024.0;

/// Largest number of time steps of one run (docs/deck.md).
pub(super) const MAX_STEPS: f64 = 1e8;

impl Checker<'_> {
    /// At most [`MAX_STEPS`] steps per run of a transient analysis: duration / dt, and for
    /// each speed of a sweep (the crossing time at the lowest speed + duration) / dt.
    fn step_count(
        &mut self,
        d: &Deck,
        meshes: &BTreeMap<&str, LineMesh>,
        k: &KeyPath,
        a: &Analysis,
    ) {
        let Analysis::Transient {
            dt,
            duration,
            speeds_kmh,
            trains,
            ..
        } = a
        else {
            return;
        };
        if !(*dt > 0.0 && *duration > 0.0) {
            return;
        }
        let lowest = speeds_kmh
            .map(|[from, _, _]| from / 3.6)
            .filter(|v| *v > 0.0);
        let distance =
            crossing_distance(d, meshes).max(vehicles::train_crossing_distance(d, trains, meshes));
        let crossing = lowest.map_or(0.0, |v| distance / v);
        let steps = (duration + crossing) / dt;
        if steps.is_nan() || steps > MAX_STEPS {
            let what = match lowest {
                Some(v) => format!(
                    "the crossing at the lowest speed ({v:.4e} m/s) and `duration`, over `dt`"
                ),
                None => "duration / dt".to_string(),
            };
            self.fail(
                k.key(if lowest.is_some() {
                    "speeds_kmh"
                } else {
                    "duration"
                }),
                format!("expected at most {MAX_STEPS:e} steps per run, found {steps:.3e} ({what})"),
            );
        }
    }
}

impl Checker<'_> {
    /// Rayleigh damping C = a₀M + a₁K: either a₀ (1/s) and a₁ (s), both ≥ 0, or two
    /// frequencies f₁ < f₂ (Hz) with damping ratios ζ ≥ 0 that give a₀, a₁ ≥ 0 (a negative
    /// coefficient makes C indefinite: energy would be fed in).
    fn rayleigh(&mut self, k: KeyPath, r: &RayleighSpec) {
        let direct = [r.alpha, r.beta];
        let modal = [r.f1_hz, r.zeta1, r.f2_hz, r.zeta2];
        if modal.iter().all(Option::is_some) && direct.iter().all(Option::is_none) {
            let [f1, z1, f2, z2] = modal.map(Option::unwrap_or_default);
            self.positive(k.key("f1_hz"), f1, "Hz");
            self.positive(k.key("f2_hz"), f2, "Hz");
            self.non_negative(k.key("zeta1"), z1, "damping ratio");
            self.non_negative(k.key("zeta2"), z2, "damping ratio");
            if f1 > 0.0 && f2 > 0.0 && z1 >= 0.0 && z2 >= 0.0 {
                let (a0, a1) = r.coefficients();
                if f2 <= f1 {
                    self.fail(
                        k.key("f2_hz"),
                        format!("expected f2_hz > f1_hz, found {f2} ≤ {f1}"),
                    );
                } else if !(a0 >= 0.0 && a1 >= 0.0) {
                    self.fail(k.clone(), format!("these ratios give a₀ = {a0:.4e} 1/s, a₁ = {a1:.4e} s: a negative coefficient makes the damping feed energy in; expected ζ₁ f₂/f₁ ≥ ζ₂ ≥ ζ₁ f₁/f₂"));
                }
            }
        } else if modal.iter().all(Option::is_none) && direct.iter().any(Option::is_some) {
            if let Some(a) = r.alpha {
                self.non_negative(k.key("alpha"), a, "1/s");
            }
            if let Some(b) = r.beta {
                self.non_negative(k.key("beta"), b, "s");
            }
        } else {
            self.fail(k, "expected `alpha` (1/s) and `beta` (s), or all of `f1_hz`, `zeta1`, `f2_hz`, `zeta2`".into());
        }
    }
}

/// The longest distance a moving load of the deck travels until its last axle leaves its
/// beam (m), as [`crate::transient::DeckLoads::crossing_time`] times the speed.
fn crossing_distance(d: &Deck, meshes: &BTreeMap<&str, LineMesh>) -> f64 {
    d.load
        .iter()
        .filter_map(|l| match l {
            Load::Moving {
                beam,
                train,
                axles_csv,
                axles_columns,
                x0,
                axles,
                ..
            } => {
                let m = meshes.get(beam.as_str())?;
                let last = match (train, axles_csv) {
                    (Some(t), _) => {
                        super::hslm(t).map_or(0.0, |h| h.axles().into_iter().fold(0.0, f64::max))
                    }
                    (_, Some(f)) => super::measured::read_axles(&d.dir, f, axles_columns.as_ref())
                        .map_or(0.0, |p| p.iter().map(|a| a.0).fold(0.0, f64::max)),
                    _ => axles.iter().copied().fold(0.0, f64::max),
                };
                Some(m.x[m.x.len() - 1] - x0.unwrap_or(m.x[0]) + last)
            }
            _ => None,
        })
        .fold(0.0, f64::max)
}

/// Largest number of elements per span accepted.
const MAX_ELEMENTS: i64 = 10_000_000;

/// The deck's `[mesh]` read into named nodes and frames ([`mesh::expand`]), and beams
/// given by `nodes` placed from their named nodes: x0, y, z and the spans
/// ([`frames::place_beams`]); the problems of either.
pub(super) fn place_beams(d: &mut Deck, loc: &Locator) -> Vec<Issue> {
    let mut c = Checker {
        loc,
        issues: Vec::new(),
    };
    mesh::expand(&mut c, d);
    frames::place_beams(&mut c, d);
    c.issues
}

/// The problems only a resolved deck shows (its names made indices): the constraints
/// against each other and the supports.
pub(super) fn resolved(d: &Deck, loc: &Locator) -> Vec<Issue> {
    let mut c = Checker {
        loc,
        issues: Vec::new(),
    };
    frames::consistent(&mut c, d);
    c.issues
}

/// All problems of the deck (empty when valid).
pub(super) fn validate(d: &Deck, loc: &Locator) -> Vec<Issue> {
    let mut c = Checker {
        loc,
        issues: Vec::new(),
    };
    let root = KeyPath::default();
    c.issues.extend(raw::issues(loc));
    c.unique("section", d.section.iter().map(|s| s.name.as_str()));
    c.unique("beam", d.beam.iter().map(|s| s.name.as_str()));
    c.unique("layer", d.layer.iter().map(|s| s.name.as_str()));
    c.unique("analysis", d.analysis.iter().map(|s| s.name()));
    let layers: HashSet<&str> = d.layer.iter().map(|s| s.name.as_str()).collect();

    sections::check(&mut c, d);
    beams::required(&mut c, d);
    wheelsets::wheel_rail(&mut c, d);
    wheelsets::analyses(&mut c, d);
    wheelsets::bogies(&mut c, d);
    let max_dofs = c.model_size(d);
    let sized = max_dofs.is_some();
    let max_dofs = max_dofs.unwrap_or(f64::INFINITY);
    let beams = beams::check(&mut c, d, &layers, sized);
    parts::check(&mut c, d, &beams);
    frames::check(&mut c, d);
    loads::check(&mut c, d, &beams);
    vehicles::check(&mut c, d, &beams.meshes);
    controllers::check(&mut c, d);
    study::check(&mut c, d);
    diagnostics(&mut c, &d.diagnostics);
    for (key, v) in [
        ("wheel_unloading", d.running_safety.wheel_unloading),
        ("derailment_quotient", d.running_safety.derailment_quotient),
    ] {
        if let Some(v) = v {
            c.positive(KeyPath::default().key("running_safety").key(key), v, "–");
        }
    }
    theory::check(&mut c, d);
    if let Some(n) = d.output.as_ref().and_then(|o| o.vtk_every) {
        if n < 1 {
            c.fail(
                root.key("output").key("vtk_every"),
                format!("expected a number of steps ≥ 1, found {n}"),
            );
        }
    }
    if let Some(v) = &d.verify {
        c.positive(
            root.key("verify").key("tolerance"),
            v.tolerance,
            "relative error",
        );
    }
    analyses::check(&mut c, d, &beams, max_dofs);
    c.issues
}
