//! The deck resolved once, after validation, into the typed parts the analyses are set
//! up from: the wheel–rail contact geometry (its contact table and friction) and every
//! train as the vehicle crate's [`Train`] of multibody cars — planar cars, or spatial
//! ones where the track carries spatial cars. The look-ups of names happen here, once;
//! what cannot be resolved is an error of the deck.

use super::error::KeyPath;
use super::measured::read_axles;
use super::schema::*;
use super::validate::vehicle_length;
use std::collections::HashMap;
use vehicle::profile::TransverseProfile;
use vehicle::wheel_rail::{ContactTable, TrackGeometry};
use vehicle::{
    hertz_constant, Body, Contact, ContactLaw, PlanarVehicle, SpatialBody, SpatialCar, Spring3d,
    Suspension, Train,
};

/// The parts of a deck resolved into models.
#[derive(Clone, Debug, Default)]
pub struct Parts {
    /// The wheel–rail geometry of spatial cars and wheelset analyses (the deck's
    /// `[wheel_rail]`, or the seed's), when the deck has either.
    pub wheel_rail: Option<WheelRail>,
    /// The deck's trains in deck order, each at its own speed.
    pub trains: Vec<Train>,
}

/// The wheel–rail contact of a deck: the track geometry (profiles, gauge, wheel radius),
/// its contact table over the wheelset's lateral offset and the friction coefficient.
#[derive(Clone, Debug)]
pub struct WheelRail {
    /// Profiles and track geometry.
    pub geometry: TrackGeometry,
    /// The contact table.
    pub table: ContactTable,
    /// Friction coefficient μ.
    pub mu: f64,
}

impl Parts {
    /// The trains of deck indices `ids`, at `speed` (m/s) when given, else each at its
    /// own.
    pub fn trains(&self, ids: &[usize], speed: Option<f64>) -> Vec<Train> {
        ids.iter()
            .map(|&i| Train {
                speed: speed.unwrap_or(self.trains[i].speed),
                ..self.trains[i].clone()
            })
            .collect()
    }
}

/// A reference that cannot be resolved: its key and why.
type Unresolved = (KeyPath, String);

/// The index of each name of a deck list.
fn indices<'a>(names: impl Iterator<Item = &'a str>) -> HashMap<String, usize> {
    names.enumerate().map(|(i, n)| (n.to_string(), i)).collect()
}

/// The index of `name` in `table` (a deck list of `what`), or the key and why not.
fn id(
    table: &HashMap<String, usize>,
    name: &str,
    what: &str,
    key: KeyPath,
) -> Result<usize, Unresolved> {
    table.get(name).copied().ok_or_else(|| {
        (
            key,
            format!("expected the name of a {what}, found \"{name}\""),
        )
    })
}

/// The node names of frames, supports, bearings and constraints and the frames'
/// sections resolved into their indices.
fn resolve_frames(d: &mut Deck, sections: &HashMap<String, usize>) -> Result<(), Unresolved> {
    let root = KeyPath::default();
    let nodes = indices(d.node.iter().map(|n| n.name.as_str()));
    let node = |name: &str, key: KeyPath| id(&nodes, name, "[[node]]", key);
    for (i, f) in d.frame.iter_mut().enumerate() {
        let k = root.key("frame").index(i);
        f.section_id = id(sections, &f.section, "section", k.key("section"))?;
        f.node_ids = (f.nodes.iter().enumerate())
            .map(|(j, n)| node(n, k.key("nodes").index(j)))
            .collect::<Result<_, _>>()?;
    }
    for (i, s) in d.support.iter_mut().enumerate() {
        s.node_id = node(&s.node, root.key("support").index(i).key("node"))?;
    }
    for (i, l) in d.load.iter_mut().enumerate() {
        if let Load::Nodal {
            node: n, node_id, ..
        } = l
        {
            *node_id = node(n, root.key("load").index(i).key("node"))?;
        }
    }
    for (i, b) in d.bearing.iter_mut().enumerate() {
        let k = root.key("bearing").index(i);
        b.node_ids = (
            node(&b.below, k.key("below"))?,
            node(&b.above, k.key("above"))?,
        );
    }
    for (i, c) in d.constraint.iter_mut().enumerate() {
        let k = root.key("constraint").index(i);
        let (master, slaves) = c.nodes();
        let m = node(master, k.key("master"))?;
        let s = (slaves.iter().enumerate())
            .map(|(j, n)| node(n, k.key("slaves").index(j)))
            .collect::<Result<_, _>>()?;
        *c.node_ids_mut() = (m, s);
    }
    Ok(())
}

/// Every reference of a validated deck by name resolved into the index it names: the
/// `*_id` fields of beams, layers, springs, masses, loads, output points, the track and
/// the controllers, and the controllers' modes.
fn resolve_ids(d: &mut Deck) -> Result<(), Unresolved> {
    let root = KeyPath::default();
    let beams = indices(d.beam.iter().map(|b| b.name.as_str()));
    let sections = indices(d.section.iter().map(|s| s.name.as_str()));
    let layers = indices(d.layer.iter().map(|l| l.name.as_str()));
    let beam = |name: &str, key: KeyPath| id(&beams, name, "beam", key);
    for (i, b) in d.beam.iter_mut().enumerate() {
        let k = root.key("beam").index(i).key("section");
        b.section_id = id(&sections, &b.section, "section", k)?;
    }
    resolve_frames(d, &sections)?;
    for (i, l) in d.layer.iter_mut().enumerate() {
        let k = root.key("layer").index(i);
        let lower = (l.lower != GROUND)
            .then(|| beam(&l.lower, k.key("lower")))
            .transpose()?;
        l.beam_ids = (beam(&l.upper, k.key("upper"))?, lower);
    }
    for (i, s) in d.spring.iter_mut().enumerate() {
        let k = root.key("spring").index(i);
        let to = s.to.as_deref().map(|t| beam(t, k.key("to"))).transpose()?;
        s.beam_ids = (beam(&s.beam, k.key("beam"))?, to);
    }
    for (i, m) in d.mass.iter_mut().enumerate() {
        m.beam_id = beam(&m.beam, root.key("mass").index(i).key("beam"))?;
    }
    for (i, l) in d.load.iter_mut().enumerate() {
        let k = root.key("load").index(i);
        if let Load::Moving {
            axles_csv: Some(f),
            axles_columns,
            measured,
            ..
        } = l
        {
            let axles = read_axles(&d.dir, f, axles_columns.as_ref());
            *measured = Some(axles.map_err(|e| (k.key("axles_csv"), e))?);
        }
        if let Load::Point {
            time: TimeFunction::Csv(m),
            ..
        }
        | Load::Distributed {
            time: TimeFunction::Csv(m),
            ..
        }
        | Load::Nodal {
            time: TimeFunction::Csv(m),
            ..
        } = l
        {
            m.table = m.read(&d.dir).map_err(|e| (k.key("time").key("file"), e))?;
        }
        let (Load::Point {
            beam: b, beam_id, ..
        }
        | Load::Distributed {
            beam: b, beam_id, ..
        }
        | Load::Moving {
            beam: b, beam_id, ..
        }) = l
        else {
            continue;
        };
        *beam_id = beam(b, k.key("beam"))?;
    }
    let bogies = indices(d.bogie.iter().map(|b| b.name.as_str()));
    let vehicles = indices(d.vehicle.iter().map(|v| v.name.as_str()));
    let train_names = indices(d.train.iter().map(|t| t.name.as_str()));
    let controllers = indices(d.controller.iter().map(|c| c.name.as_str()));
    for (i, a) in d.analysis.iter_mut().enumerate() {
        let k = root.key("analysis").index(i);
        let (points, layer_points) = match a {
            Analysis::Hunting {
                bogie: Some(b),
                bogie_id,
                ..
            } => {
                *bogie_id = Some(id(&bogies, b, "bogie", k.key("bogie"))?);
                continue;
            }
            Analysis::Modal {
                vehicle,
                vehicle_id,
                trains,
                train_ids,
                ..
            } => {
                *vehicle_id = vehicle
                    .as_deref()
                    .map(|v| id(&vehicles, v, "vehicle", k.key("vehicle")))
                    .transpose()?;
                *train_ids = trains
                    .iter()
                    .enumerate()
                    .map(|(j, t)| id(&train_names, t, "train", k.key("trains").index(j)))
                    .collect::<Result<_, _>>()?;
                continue;
            }
            Analysis::Transient {
                points,
                layer_points,
                trains,
                train_ids,
                controller,
                controller_id,
                ..
            } => {
                *train_ids = trains
                    .iter()
                    .enumerate()
                    .map(|(j, t)| id(&train_names, t, "train", k.key("trains").index(j)))
                    .collect::<Result<_, _>>()?;
                *controller_id = controller
                    .as_deref()
                    .map(|c| id(&controllers, c, "controller", k.key("controller")))
                    .transpose()?;
                (points, Some(layer_points))
            }
            Analysis::FrequencyResponse { points, .. } => (points, None),
            _ => continue,
        };
        for (j, p) in points.iter_mut().enumerate() {
            p.beam_id = beam(&p.beam, k.key("points").index(j).key("beam"))?;
        }
        for (j, p) in layer_points.into_iter().flatten().enumerate() {
            let kp = k.key("layer_points").index(j).key("layer");
            p.layer_id = id(&layers, &p.layer, "layer", kp)?;
        }
    }
    if let Some(t) = d.track.as_mut() {
        let k = root.key("track");
        let right = t
            .right_rail
            .as_deref()
            .map(|r| beam(r, k.key("right_rail")));
        t.rail_ids = std::iter::once(beam(&t.rail, k.key("rail")))
            .chain(right)
            .collect::<Result<_, _>>()?;
    }
    for (i, c) in d.controller.iter_mut().enumerate() {
        let k = root.key("controller").index(i);
        c.layer_id = id(&layers, &c.layer, "layer", k.key("layer"))?;
        c.controlled = match (c.kind, c.mode) {
            (ControllerKind::ActiveModalLqr, _) => c.modes.iter().map(|&m| m as usize).collect(),
            (_, Some(m)) => vec![m as usize],
            (_, None) => return Err((k.key("mode"), "expected the controlled mode".into())),
        };
    }
    Ok(())
}

/// Resolves a validated deck: its references by name into indices, and its parts; Err:
/// the key and what cannot be resolved (the contact table of the deck's profiles, which
/// only building it checks).
pub(super) fn resolve(d: &mut Deck) -> Result<Parts, Unresolved> {
    resolve_ids(d)?;
    let spatial = d.track.as_ref().is_some_and(|t| t.spatial_cars());
    let wheelsets = d.analysis.iter().any(|a| {
        matches!(
            a,
            Analysis::WheelsetOscillation { .. } | Analysis::Hunting { .. }
        )
    });
    let wheel_rail = match d.wheel_rail.is_some() || spatial || wheelsets {
        true => {
            let (geometry, table, mu) =
                geometry(d).map_err(|e| (KeyPath::default().key("wheel_rail"), e))?;
            Some(WheelRail {
                geometry,
                table,
                mu,
            })
        }
        false => None,
    };
    let half_spacing = match (&wheel_rail, spatial) {
        (Some(w), true) => Some(w.table.half_spacing()),
        _ => None,
    };
    let trains = d
        .train
        .iter()
        .enumerate()
        .map(|(i, t)| {
            train(d, t, half_spacing).map_err(|e| (KeyPath::default().key("train").index(i), e))
        })
        .collect::<Result<_, _>>()?;
    Ok(Parts { wheel_rail, trains })
}

/// A train of the deck; with `half_spacing` (m) its cars are spatial ones with contact
/// points ±`half_spacing` apart.
fn train(d: &Deck, t: &TrainSpec, half_spacing: Option<f64>) -> Result<Train, String> {
    let v = d
        .vehicle
        .iter()
        .find(|v| v.name == t.vehicle)
        .ok_or_else(|| format!("train \"{}\": no vehicle \"{}\"", t.name, t.vehicle))?;
    let car = match half_spacing {
        Some(b) => spatial_car(v, b)?.into(),
        None => planar_vehicle(v)?.into(),
    };
    Ok(Train {
        name: t.name.clone(),
        cars: vec![car; t.cars as usize],
        car_spacing: t.car_spacing.or(vehicle_length(v)).unwrap_or(0.0),
        speed: t.speed,
        start: t.start,
        acceleration: t.acceleration,
    })
}

/// The index of the body `name` among `names`, or why not.
fn body_index<'a>(
    mut names: impl Iterator<Item = &'a str>,
    name: &str,
    v: &VehicleSpec,
) -> Result<usize, String> {
    names
        .position(|b| b == name)
        .ok_or_else(|| format!("vehicle \"{}\": no body \"{name}\"", v.name))
}

/// The spatial car of a vehicle spec (a preset with a spatial model, or the deck's
/// `spatial_body` and `spatial_spring`) for wheel contacts at ±`half_spacing` (m).
fn spatial_car(v: &VehicleSpec, half_spacing: f64) -> Result<SpatialCar, String> {
    if let Some(p) = v.preset.as_deref().and_then(vehicle::presets::preset) {
        let spatial = p.spatial.ok_or_else(|| {
            format!(
                "vehicle \"{}\": the preset has no spatial model for spatial cars",
                v.name
            )
        })?;
        let mut car = spatial(half_spacing, v.geometry(p));
        car.name = v.name.clone();
        return Ok(car);
    }
    let index = |name: &str| body_index(v.spatial_body.iter().map(|b| b.name.as_str()), name, v);
    let bodies = v
        .spatial_body
        .iter()
        .map(|b| SpatialBody {
            name: b.name.clone(),
            mass: b.mass,
            inertia: b.inertia,
            x: b.x,
            z: b.z,
            wheelset: b.wheelset,
            ride: b.car_body.unwrap_or_else(|| b.name.ends_with("car_body")),
        })
        .collect();
    let springs = v
        .spatial_spring
        .iter()
        .map(|s| {
            Ok(Spring3d {
                name: s.name.clone(),
                upper: index(&s.upper)?,
                lower: index(&s.lower)?,
                at: s.at,
                k: s.k,
                c: s.c,
            })
        })
        .collect::<Result<_, String>>()?;
    let r = v
        .wheel_radius
        .ok_or_else(|| format!("vehicle \"{}\": a spatial car needs wheel_radius", v.name))?;
    Ok(SpatialCar::new(
        &v.name,
        bodies,
        springs,
        half_spacing,
        ContactLaw::Hertz {
            g: hertz_constant(r),
            wheels: 1.0,
        },
    ))
}

/// The planar multibody model of a vehicle spec (a preset, or the deck's bodies,
/// suspensions and contacts).
pub fn planar_vehicle(v: &VehicleSpec) -> Result<PlanarVehicle, String> {
    if let Some(p) = v.preset.as_deref().and_then(vehicle::presets::preset) {
        return Ok(PlanarVehicle {
            name: v.name.clone(),
            ..(p.planar)(v.geometry(p))
        });
    }
    let body = |name: &str| body_index(v.body.iter().map(|b| b.name.as_str()), name, v);
    let missing = |key: &str, c: &ContactSpec| {
        format!(
            "vehicle \"{}\", contact \"{}\": the law needs `{key}`",
            v.name, c.name
        )
    };
    let bodies = v
        .body
        .iter()
        .map(|b| Body {
            name: b.name.clone(),
            mass: b.mass,
            pitch_inertia: b.pitch_inertia,
            x: b.x,
            ride: b.is_car_body(),
        })
        .collect();
    let suspensions = v
        .suspension
        .iter()
        .map(|s| {
            Ok(Suspension {
                name: s.name.clone(),
                upper: body(&s.upper)?,
                lower: body(&s.lower)?,
                x: s.x,
                k: s.k,
                c: s.c,
            })
        })
        .collect::<Result<_, String>>()?;
    let contacts = v
        .contact
        .iter()
        .map(|c| {
            let law = match c.law {
                LawSpec::Hertz => ContactLaw::Hertz {
                    g: hertz_constant(c.radius.ok_or_else(|| missing("radius", c))?),
                    wheels: c.wheels.unwrap_or(2.0),
                },
                LawSpec::Linear => ContactLaw::Linear {
                    k: c.k.ok_or_else(|| missing("k", c))?,
                    offset: 0.0,
                },
                LawSpec::Rigid => ContactLaw::Rigid,
            };
            Ok(Contact {
                name: c.name.clone(),
                body: body(&c.body)?,
                x: c.x,
                law,
            })
        })
        .collect::<Result<_, String>>()?;
    Ok(PlanarVehicle {
        name: v.name.clone(),
        bodies,
        suspensions,
        contacts,
    })
}

/// A profile of the deck (built-in or measured).
pub(crate) fn profile(d: &Deck, p: &ProfileSpec) -> Result<TransverseProfile, String> {
    match p {
        ProfileSpec::Named(n) if n == "lm" => Ok(TransverseProfile::lm_wheel()),
        ProfileSpec::Named(n) if n == "seed_rail" => Ok(TransverseProfile::seed_rail()),
        ProfileSpec::Named(n) => Err(format!(
            "expected the profile \"lm\" or \"seed_rail\", or {{ csv = \"file\" }}, found \"{n}\""
        )),
        ProfileSpec::Csv { csv } => {
            let path = d.dir.join(csv);
            let pts = super::measured::read_transverse(&path)?;
            TransverseProfile::from_points(&pts).map_err(|e| format!("{}: {e}", path.display()))
        }
    }
}

/// The deck's wheel–rail geometry, its contact table and friction coefficient.
pub(crate) fn geometry(d: &Deck) -> Result<(TrackGeometry, ContactTable, f64), String> {
    let mut g = TrackGeometry::seed();
    let (mut mu, mut range, mut step) = (vehicle::creep::FRICTION, 0.012, 1e-4);
    if let Some(w) = &d.wheel_rail {
        g.wheel = profile(d, &w.wheel)?;
        g.rail = profile(d, &w.rail)?;
        g.wheel_radius = w.wheel_radius.unwrap_or(g.wheel_radius);
        g.nominal_s = w.nominal_s.unwrap_or(g.nominal_s);
        g.back_to_back = w.back_to_back.unwrap_or(g.back_to_back);
        g.gauge = w.gauge.unwrap_or(g.gauge);
        g.inclination = w.rail_inclination.map_or(g.inclination, f64::atan);
        mu = w.friction.unwrap_or(mu);
        range = w.table_range.unwrap_or(range);
        step = w.table_step.unwrap_or(step);
    }
    let table = g
        .table(range, step)
        .map_err(|e| format!("[wheel_rail]: {e}"))?;
    Ok((g, table, mu))
}
