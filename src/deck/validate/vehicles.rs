//! Checks of vehicles, trains, the track and the analyses that run trains.

use super::super::error::KeyPath;
use super::super::schema::*;
use super::Checker;
use meshes::LineMesh;
use std::collections::{BTreeMap, HashSet};

/// The most points of a tabulated irregularity (two numbers each).
const MAX_TABLE_POINTS: f64 = 1e7;

use vehicle::presets::{preset, preset_names};

/// Positions of a vehicle's contacts relative to its reference point (m), for a valid
/// vehicle spec.
pub(crate) fn contact_positions(v: &VehicleSpec) -> Vec<f64> {
    match v.preset.as_deref().and_then(preset) {
        Some(p) => (p.planar)(v.geometry(p))
            .contacts
            .iter()
            .map(|c| c.x)
            .collect(),
        None if v.is_spatial() => v
            .spatial_body
            .iter()
            .filter(|b| b.wheelset)
            .map(|b| b.x)
            .collect(),
        None => v.contact.iter().map(|c| c.x).collect(),
    }
}

/// The default car spacing of a vehicle (m).
pub(crate) fn vehicle_length(v: &VehicleSpec) -> Option<f64> {
    v.length
        .or(v.preset.as_deref().and_then(preset).map(|p| p.length))
}

/// The extent [rear, front] of a train's wheels at time t (m), for valid specs.
fn extent(t: &TrainSpec, v: &VehicleSpec, spacing: f64, speed: f64, time: f64) -> (f64, f64) {
    let xs = contact_positions(v);
    let front = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let rear = xs.iter().copied().fold(f64::INFINITY, f64::min);
    let head = t.start + speed * time + 0.5 * t.acceleration * time * time;
    (head - (front - rear) - (t.cars - 1) as f64 * spacing, head)
}

/// The longest distance (m) the trains named `trains` run until their last wheel passes
/// the end of the track's rail beam, from their places at t = 0 (as
/// [`crate::train::crossing_time`] times the speed); 0 without them.
pub(super) fn train_crossing_distance(
    d: &Deck,
    trains: &[String],
    meshes: &BTreeMap<&str, LineMesh>,
) -> f64 {
    let Some(rail) = d.track.as_ref().and_then(|t| meshes.get(t.rail.as_str())) else {
        return 0.0;
    };
    let end = rail.x[rail.x.len() - 1];
    trains
        .iter()
        .filter_map(|n| {
            let t = d.train.iter().find(|t| &t.name == n)?;
            let v = d.vehicle.iter().find(|v| v.name == t.vehicle)?;
            let spacing = t.car_spacing.or(vehicle_length(v)).unwrap_or(0.0);
            (!contact_positions(v).is_empty()).then(|| end - extent(t, v, spacing, 0.0, 0.0).0)
        })
        .fold(0.0, f64::max)
}

/// What a transient analysis says of its trains: their names, the speed that overrides
/// theirs (m/s), the run's duration (s), the integrator and the contact simplification.
#[derive(Copy, Clone)]
pub(super) struct TrainRunSpec<'a> {
    pub(super) trains: &'a [String],
    pub(super) speed: Option<f64>,
    pub(super) duration: f64,
    pub(super) integrator: IntegratorSpec,
    pub(super) contact: Option<ContactOverride>,
}

impl Checker<'_> {
    /// A preset's geometry: positive spacings, the wheelbase inside the bogie spacing,
    /// the wheels within the car's length.
    fn car_geometry(&mut self, k: &KeyPath, v: &VehicleSpec, p: &vehicle::presets::Preset) {
        let g = v.geometry(p);
        self.positive(k.key("bogie_spacing"), g.bogie_spacing, "m");
        self.positive(k.key("wheelbase"), g.wheelbase, "m");
        if g.wheelbase >= g.bogie_spacing {
            self.fail(k.key("wheelbase"), format!("expected a wheelbase shorter than the bogie spacing {} m, found {} m: the bogies' axles would cross", g.bogie_spacing, g.wheelbase));
        }
        let length = v.length.unwrap_or(p.length);
        if g.bogie_spacing + g.wheelbase > length {
            self.fail(k.key("length"), format!("the outer axles lie {} m apart (bogie_spacing + wheelbase), more than the car's length {length} m: trains of it would overlap; give `length`", g.bogie_spacing + g.wheelbase));
        }
    }

    fn vehicle(&mut self, k: KeyPath, v: &VehicleSpec) {
        if let Some(l) = v.length {
            self.positive(k.key("length"), l, "m");
        }
        if let Some(p) = &v.preset {
            if preset(p).is_none() {
                self.fail(
                    k.key("preset"),
                    format!("expected one of {:?}, found \"{p}\"", preset_names()),
                );
            }
            if !(v.body.is_empty()
                && v.suspension.is_empty()
                && v.contact.is_empty()
                && v.spatial_body.is_empty()
                && v.spatial_spring.is_empty()
                && v.wheel_radius.is_none())
            {
                self.fail(
                    k.clone(),
                    "a preset vehicle takes no body, suspension, contact, spatial_body, spatial_spring or wheel_radius".into(),
                );
            }
            if let Some(p) = preset(p) {
                self.car_geometry(&k, v, p);
            }
            return;
        }
        for key in ["bogie_spacing", "wheelbase"] {
            let given = if key == "wheelbase" {
                v.wheelbase
            } else {
                v.bogie_spacing
            };
            if given.is_some() {
                self.fail(k.key(key), format!("`{key}` moves the bogies or axles of a preset vehicle: give `preset`, or place the bodies and contacts"));
            }
        }
        if v.is_spatial() {
            self.spatial_vehicle(k, v);
            return;
        }
        if !v.spatial_spring.is_empty() || v.wheel_radius.is_some() {
            self.fail(
                k.clone(),
                "`spatial_spring` and `wheel_radius` belong to a spatial car: give its [[vehicle.spatial_body]]".into(),
            );
        }
        if v.body.is_empty() || v.contact.is_empty() {
            self.fail(
                k.clone(),
                "expected a `preset`, or at least one [[vehicle.body]] and one [[vehicle.contact]]"
                    .into(),
            );
        }
        let mut names = HashSet::new();
        for (i, b) in v.body.iter().enumerate() {
            let kb = k.key("body").index(i);
            if !names.insert(b.name.as_str()) {
                self.fail(
                    kb.key("name"),
                    format!("duplicate body name \"{}\"", b.name),
                );
            }
            self.positive(kb.key("mass"), b.mass, "kg");
            if let Some(j) = b.pitch_inertia {
                self.positive(kb.key("pitch_inertia"), j, "kg·m²");
            }
            self.finite(kb.key("x"), b.x, "m");
        }
        let body = |c: &mut Self, key: KeyPath, name: &str| {
            if !names.contains(name) {
                c.fail(
                    key,
                    format!(
                        "expected the name of a body of vehicle \"{}\", found \"{name}\"",
                        v.name
                    ),
                );
            }
        };
        for (i, s) in v.suspension.iter().enumerate() {
            let ks = k.key("suspension").index(i);
            body(self, ks.key("upper"), &s.upper);
            body(self, ks.key("lower"), &s.lower);
            if s.upper == s.lower {
                self.fail(
                    ks.key("lower"),
                    "expected a body other than the upper one".into(),
                );
            }
            self.finite(ks.key("x"), s.x, "m");
            self.non_negative(ks.key("k"), s.k, "N/m");
            self.non_negative(ks.key("c"), s.c, "N·s/m");
        }
        for (i, c) in v.contact.iter().enumerate() {
            let kc = k.key("contact").index(i);
            body(self, kc.key("body"), &c.body);
            self.finite(kc.key("x"), c.x, "m");
            let needed: &[&str] = match c.law {
                LawSpec::Hertz => &["radius"],
                LawSpec::Linear => &["k"],
                LawSpec::Rigid => &[],
            };
            for (key, v, unit) in [
                ("radius", c.radius, "m"),
                ("k", c.k, "N/m"),
                ("wheels", c.wheels, "wheels"),
            ] {
                let applies = needed.contains(&key) || (key == "wheels" && c.law == LawSpec::Hertz);
                match (v, applies) {
                    (Some(v), true) => self.positive(kc.key(key), v, unit),
                    (None, true) if needed.contains(&key) => {
                        self.fail(kc.key(key), format!("the {:?} law needs `{key}`", c.law))
                    }
                    (Some(_), false) => self.fail(
                        kc.key(key),
                        format!("`{key}` does not apply to the {:?} law", c.law),
                    ),
                    _ => {}
                }
            }
        }
    }

    /// A spatial car of one's own: bodies (at least one wheelset) with positive masses
    /// and inertias, springs between two different bodies of it, a wheel radius; no
    /// planar parts.
    fn spatial_vehicle(&mut self, k: KeyPath, v: &VehicleSpec) {
        if !(v.body.is_empty() && v.suspension.is_empty() && v.contact.is_empty()) {
            self.fail(
                k.clone(),
                "a spatial car (spatial_body) takes no body, suspension or contact".into(),
            );
        }
        match v.wheel_radius {
            Some(r) => self.positive(k.key("wheel_radius"), r, "m"),
            None => self.fail(
                k.key("wheel_radius"),
                "a spatial car needs `wheel_radius` (m) for its Hertz wheels".into(),
            ),
        }
        if !v.spatial_body.iter().any(|b| b.wheelset) {
            self.fail(
                k.key("spatial_body"),
                "expected at least one body with `wheelset = true`".into(),
            );
        }
        let mut names = HashSet::new();
        for (i, b) in v.spatial_body.iter().enumerate() {
            let kb = k.key("spatial_body").index(i);
            if !names.insert(b.name.as_str()) {
                self.fail(
                    kb.key("name"),
                    format!("duplicate body name \"{}\"", b.name),
                );
            }
            self.positive(kb.key("mass"), b.mass, "kg");
            for (j, axis) in ["roll", "pitch", "yaw"].iter().enumerate() {
                if !(b.wheelset && j == 1) {
                    self.positive(
                        kb.key("inertia").index(j),
                        b.inertia[j],
                        &format!("kg·m², {axis}"),
                    );
                }
            }
            self.finite(kb.key("x"), b.x, "m");
            self.finite(kb.key("z"), b.z, "m");
        }
        for (i, s) in v.spatial_spring.iter().enumerate() {
            let ks = k.key("spatial_spring").index(i);
            for (key, name) in [("upper", &s.upper), ("lower", &s.lower)] {
                if !names.contains(name.as_str()) {
                    self.fail(ks.key(key), format!("expected the name of a spatial_body of vehicle \"{}\", found \"{name}\"", v.name));
                }
            }
            if s.upper == s.lower {
                self.fail(
                    ks.key("lower"),
                    "expected a body other than the upper one".into(),
                );
            }
            for j in 0..3 {
                self.finite(ks.key("at").index(j), s.at[j], "m");
                self.non_negative(ks.key("k").index(j), s.k[j], "N/m");
                self.non_negative(ks.key("c").index(j), s.c[j], "N·s/m");
            }
        }
    }

    fn track(&mut self, d: &Deck, meshes: &BTreeMap<&str, LineMesh>) {
        let Some(t) = &d.track else { return };
        let k = KeyPath::default().key("track");
        if !meshes.contains_key(t.rail.as_str()) && !d.beam.iter().any(|b| b.name == t.rail) {
            self.fail(
                k.key("rail"),
                format!("expected the name of a [[beam]], found \"{}\"", t.rail),
            );
        }
        self.non_negative(k.key("rigid_before"), t.rigid_before, "m");
        self.non_negative(k.key("rigid_after"), t.rigid_after, "m");
        if let Some(r) = &t.right_rail {
            let kr = k.key("right_rail");
            if d.space != Space::Spatial {
                self.fail(
                    kr,
                    "two rails need `space = \"spatial\"` at the top of the deck; a plane deck runs spatial cars on its one rail with `spatial_vehicles = true`".into(),
                );
            } else {
                match (meshes.get(t.rail.as_str()), meshes.get(r.as_str())) {
                    (_, None) => self.fail(kr, format!("expected the name of a [[beam]], found \"{r}\"")),
                    (Some(a), Some(b)) if a != b => self.fail(kr, format!("the two rails need the same mesh: give \"{}\" and \"{r}\" the same x0, spans and elements", t.rail)),
                    _ if r == &t.rail => self.fail(kr, "expected a beam other than `rail` (the left one)".into()),
                    _ => {}
                }
            }
            if t.spatial_vehicles == Some(false) {
                self.fail(
                    k.key("spatial_vehicles"),
                    "two rails always carry spatial cars: drop `spatial_vehicles = false` or `right_rail`".into(),
                );
            }
        }
        if t.spatial_cars() {
            for v in &d.vehicle {
                if !v.is_spatial()
                    && v.preset
                        .as_deref()
                        .and_then(preset)
                        .is_none_or(|p| p.spatial.is_none())
                {
                    let spatial: Vec<String> = vehicle::presets::PRESETS
                        .iter()
                        .filter(|p| p.spatial.is_some())
                        .map(|p| format!("\"{}\"", p.name))
                        .collect();
                    self.fail(KeyPath::default().key("vehicle"), format!("vehicle \"{}\": spatial cars are the spatial models of presets (preset = {}) or spatial cars of the deck ([[vehicle.spatial_body]])", v.name, spatial.join(" or ")));
                }
            }
        } else {
            for (i, v) in d.vehicle.iter().enumerate() {
                if v.is_spatial() {
                    self.fail(KeyPath::default().key("vehicle").index(i).key("spatial_body"), format!("vehicle \"{}\" is a spatial car: it runs on spatial tracks (`right_rail` in a spatial deck, or `spatial_vehicles = true`)", v.name));
                }
            }
        }
        for (key, spec) in [("alignment", &t.alignment), ("cross_level", &t.cross_level)] {
            if spec.is_some() && !t.spatial_cars() {
                self.fail(
                    k.key(key),
                    format!("`{key}` acts on spatial cars: give `right_rail` (spatial deck) or `spatial_vehicles = true`"),
                );
            }
        }
        for (key, spec) in [
            ("irregularity", &t.irregularity),
            ("alignment", &t.alignment),
            ("cross_level", &t.cross_level),
        ] {
            let rail = meshes
                .get(t.rail.as_str())
                .map_or(0.0, |m| m.x[m.x.len() - 1] - m.x[0]);
            if key == "cross_level" && matches!(spec, Some(IrregularitySpec::German { .. })) {
                self.fail(k.key(key).key("type"), "the German spectra give the vertical profile (`irregularity`) and the alignment (`alignment`); give the cross-level as `fra` or `csv`".into());
            }
            self.irregularity(d, k.key(key), spec.as_ref(), rail);
        }
    }

    /// An irregularity spec: FRA class and factor, or a German disturbance level, with
    /// wavelengths and terms; or a readable CSV.
    fn irregularity(&mut self, d: &Deck, ki: KeyPath, spec: Option<&IrregularitySpec>, rail: f64) {
        match spec {
            Some(IrregularitySpec::Fra {
                class,
                k: kf,
                lambda_min,
                lambda_max,
                terms,
                ..
            }) => {
                if !(1..=6).contains(class) {
                    self.fail(
                        ki.key("class"),
                        format!("expected an FRA track class 1 to 6, found {class}"),
                    );
                }
                self.positive(ki.key("k"), *kf, "factor of seed Eq. 6-30");
                self.sampled(&ki, (*lambda_min, *lambda_max), *terms, rail);
            }
            Some(IrregularitySpec::German {
                lambda_min,
                lambda_max,
                terms,
                ..
            }) => {
                self.sampled(&ki, (*lambda_min, *lambda_max), *terms, rail);
            }
            Some(IrregularitySpec::Csv(m)) => {
                let problems = m.source().problems();
                for (key, e) in &problems {
                    self.fail(ki.key(key), e.clone());
                }
                if let (true, Err(e)) = (problems.is_empty(), m.read(&d.dir)) {
                    self.fail(ki.key("file"), e);
                }
            }
            None => {}
        }
    }

    /// The wavelengths [λ_min, λ_max] (m) and terms of a sampled spectrum, tabulated
    /// along the `rail` (m) at λ_min/64 ([`vehicle::irregularity::Profile::tabulate`]):
    /// at most [`MAX_TABLE_POINTS`] points.
    fn sampled(
        &mut self,
        ki: &KeyPath,
        (lambda_min, lambda_max): (f64, f64),
        terms: i64,
        rail: f64,
    ) {
        self.positive(ki.key("lambda_min"), lambda_min, "m");
        let points = 64.0 * (rail + 2.0) / lambda_min;
        if lambda_min > 0.0 && (points.is_nan() || points > MAX_TABLE_POINTS) {
            self.fail(ki.key("lambda_min"), format!("the irregularity is tabulated every λ_min/64 along the {rail} m rail: {points:.3e} points ({:.3e} bytes), more than {MAX_TABLE_POINTS:e}; expected lambda_min ≥ {:.3e} m", 16.0 * points, 64.0 * (rail + 2.0) / MAX_TABLE_POINTS));
        }
        if !(lambda_max.is_finite() && lambda_max > lambda_min) {
            self.fail(ki.key("lambda_max"), format!("expected a wavelength (m) longer than lambda_min = {lambda_min}, found {lambda_max}"));
        }
        if !(1..=1_000_000).contains(&terms) {
            self.fail(
                ki.key("terms"),
                format!("expected 1 to 1000000 terms, found {terms}"),
            );
        }
    }

    /// A transient analysis that runs trains: names, track, wheels within the track over
    /// the run, trains apart.
    pub(super) fn train_run(
        &mut self,
        d: &Deck,
        k: KeyPath,
        run: &TrainRunSpec,
        meshes: &BTreeMap<&str, LineMesh>,
    ) {
        let TrainRunSpec {
            trains,
            speed,
            duration,
            integrator,
            contact,
        } = *run;
        if trains.is_empty() {
            return;
        }
        let Some(track) = &d.track else {
            self.fail(
                k.key("trains"),
                "trains need a [track] (the rail beam they run on)".into(),
            );
            return;
        };
        let rigid = contact == Some(ContactOverride::Rigid)
            || (contact != Some(ContactOverride::Linearised)
                && trains.iter().any(|n| {
                    d.train
                        .iter()
                        .filter(|t| &t.name == n)
                        .filter_map(|t| d.vehicle.iter().find(|v| v.name == t.vehicle))
                        .any(|v| v.contact.iter().any(|c| c.law == LawSpec::Rigid))
                }));
        if rigid
            && !matches!(
                integrator,
                IntegratorSpec::Hht | IntegratorSpec::GeneralizedAlpha
            )
        {
            self.fail(k.key("integrator"), "rigid contacts (the moving-mass simplification) need a dissipative integrator: \"hht\" or \"generalized_alpha\" (Newmark's trapezoidal rule does not damp the constraint forces, which then grow without bound)".into());
        }
        let rail = meshes.get(track.rail.as_str());
        let mut placed: Vec<(&str, [(f64, f64); 2])> = Vec::new();
        let mut seen = HashSet::new();
        for (i, name) in trains.iter().enumerate() {
            let kt = k.key("trains").index(i);
            if !seen.insert(name.as_str()) {
                self.fail(kt, format!("train \"{name}\" is listed twice"));
                continue;
            }
            let Some(t) = d.train.iter().find(|t| &t.name == name) else {
                self.fail(
                    kt,
                    format!("expected the name of a [[train]], found \"{name}\""),
                );
                continue;
            };
            let Some(v) = d.vehicle.iter().find(|v| v.name == t.vehicle) else {
                continue;
            };
            let spacing = t.car_spacing.or(vehicle_length(v)).unwrap_or(0.0);
            let v_run = speed.unwrap_or(t.speed);
            if !(v_run.is_finite() && v_run > 0.0 && t.start.is_finite() && t.cars >= 1)
                || contact_positions(v).is_empty()
            {
                continue;
            }
            let v_end = v_run + t.acceleration * duration;
            if v_end.is_nan() || v_end <= 0.0 {
                self.fail(kt.clone(), format!("train \"{name}\": at {v_run} m/s with acceleration {} m/s² it stops at t = {:.4} s, before the end of the run ({duration} s): the wheel–rail model needs the train moving; shorten the run or lessen the braking", t.acceleration, -v_run / t.acceleration));
                continue;
            }
            let e0 = extent(t, v, spacing, v_run, 0.0);
            let e1 = extent(t, v, spacing, v_run, duration);
            if let Some(m) = rail {
                let (lo, hi) = (
                    m.x[0] - track.rigid_before,
                    m.x[m.x.len() - 1] + track.rigid_after,
                );
                let tol = 1e-6 * (hi - lo);
                if e0.0 < lo - tol {
                    self.fail(kt.clone(), format!("train \"{name}\": its last wheel is at x = {:.3} m at t = 0, outside the track {lo}..{hi} m (rail \"{}\" with rigid_before = {} m)", e0.0, track.rail, track.rigid_before));
                }
                if e1.1 > hi + tol {
                    self.fail(kt.clone(), format!("train \"{name}\": its leading wheel reaches x = {:.3} m at t = {duration} s, beyond the track {lo}..{hi} m (rail \"{}\" with rigid_after = {} m); shorten the run or lengthen rigid_after", e1.1, track.rail, track.rigid_after));
                }
            }
            for (other, [o0, o1]) in &placed {
                let overlap = |a: (f64, f64), b: (f64, f64)| a.0 <= b.1 && b.0 <= a.1;
                if overlap(e0, *o0)
                    || overlap(e1, *o1)
                    || (e0.0 - o0.0).signum() != (e1.0 - o1.0).signum()
                {
                    self.fail(kt.clone(), format!("trains \"{name}\" and \"{other}\" overlap on the track during the run (wheels {:.3}..{:.3} m and {:.3}..{:.3} m at t = 0)", e0.0, e0.1, o0.0, o0.1));
                }
            }
            placed.push((name.as_str(), [e0, e1]));
        }
    }
}

/// Checks vehicles, trains and the track.
pub(super) fn check(c: &mut Checker, d: &Deck, meshes: &BTreeMap<&str, LineMesh>) {
    let root = KeyPath::default();
    c.unique("vehicle", d.vehicle.iter().map(|v| v.name.as_str()));
    c.unique("train", d.train.iter().map(|v| v.name.as_str()));
    for (i, v) in d.vehicle.iter().enumerate() {
        c.vehicle(root.key("vehicle").index(i), v);
    }
    for (i, t) in d.train.iter().enumerate() {
        let k = root.key("train").index(i);
        c.positive(k.key("speed"), t.speed, "m/s");
        c.finite(k.key("start"), t.start, "m");
        c.finite(k.key("acceleration"), t.acceleration, "m/s²");
        if t.cars < 1 {
            c.fail(
                k.key("cars"),
                format!("expected at least 1 car, found {}", t.cars),
            );
        }
        let Some(v) = d.vehicle.iter().find(|v| v.name == t.vehicle) else {
            c.fail(
                k.key("vehicle"),
                format!(
                    "expected the name of a [[vehicle]], found \"{}\"",
                    t.vehicle
                ),
            );
            continue;
        };
        match t.car_spacing.or(vehicle_length(v)) {
            Some(s) => {
                let xs = contact_positions(v);
                let base = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max)
                    - xs.iter().copied().fold(f64::INFINITY, f64::min);
                if !(s.is_finite() && s > base) && t.cars > 1 {
                    c.fail(k.key("car_spacing"), format!("expected a car spacing (m) longer than the car's wheelbase {base} m (the cars would overlap), found {s}"));
                }
            }
            None if t.cars > 1 => c.fail(
                k.key("car_spacing"),
                format!(
                    "expected the car spacing (m): vehicle \"{}\" has no `length`",
                    v.name
                ),
            ),
            None => {}
        }
    }
    c.track(d, meshes);
}
