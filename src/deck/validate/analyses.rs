//! Checks of the structural analyses: layer overrides, transient steps and sweeps,
//! output points, frequency lists and mode requests.

use super::super::error::KeyPath;
use super::super::schema::*;
use super::beams::Beams;
use super::Checker;
use std::collections::HashSet;

/// Checks every `[[analysis]]` on the structure (`max_dofs`: the largest DOF count of
/// the model, for mode requests).
pub(super) fn check(c: &mut Checker, d: &Deck, beams: &Beams, max_dofs: f64) {
    let root = KeyPath::default();
    if d.analysis.is_empty() {
        c.fail(
            root.key("analysis"),
            "expected at least one [[analysis]]".into(),
        );
    }
    for (i, a) in d.analysis.iter().enumerate() {
        let k = root.key("analysis").index(i);
        layer_overrides(c, d, &k, a);
        transient(c, d, beams, &k, a);
        output_points(c, d, beams, &k, a);
        frequency_list(c, &k, a);
        modes(c, d, &k, a, max_dofs);
    }
}

/// The analysis' layer overrides: existing layers, k and c ≥ 0.
fn layer_overrides(c: &mut Checker, d: &Deck, k: &KeyPath, a: &Analysis) {
    let layers: HashSet<&str> = d.layer.iter().map(|s| s.name.as_str()).collect();
    for (name, o) in a.layers() {
        let kl = k.key("layers").key(name);
        if !layers.contains(name.as_str()) {
            c.fail(
                kl.clone(),
                format!("expected the name of a [[layer]], found \"{name}\""),
            );
        }
        if let Some(v) = o.k {
            c.non_negative(kl.key("k"), v, "N/m^2");
        }
        if let Some(v) = o.c {
            c.non_negative(kl.key("c"), v, "N·s/m^2");
        }
    }
}

/// The EN damping of a speed sweep: on a sweep of moving loads, instead of `rayleigh`,
/// with a positive span.
fn en_damping(c: &mut Checker, d: &Deck, k: &KeyPath, a: &Analysis) {
    let Analysis::Transient {
        speeds_kmh,
        rayleigh,
        en_damping: Some(e),
        ..
    } = a
    else {
        return;
    };
    let k = k.key("en_damping");
    if speeds_kmh.is_none() {
        c.fail(
            k.clone(),
            "EN 1991-2 6.4.6.3.1 damping belongs to a speed sweep: give `speeds_kmh`".into(),
        );
    }
    if rayleigh.is_some() {
        c.fail(
            k.clone(),
            "`en_damping` sets the sweep's Rayleigh damping: leave out `rayleigh`".into(),
        );
    }
    if let Some(l) = e.span_m {
        c.positive(k.key("span_m"), l, "m");
    } else if !d.load.iter().any(|l| matches!(l, Load::Moving { .. })) {
        c.fail(
            k.key("span_m"),
            "expected the span (m): without a moving load there is no loaded beam to take it from"
                .into(),
        );
    }
}

/// The EN keys of a speed sweep: a line speed the sweep reaches 1.2 times, a positive α.
fn en_sweep(c: &mut Checker, k: &KeyPath, a: &Analysis) {
    let Analysis::Transient {
        speeds_kmh,
        line_speed_kmh,
        lm71_alpha,
        checks,
        ..
    } = a
    else {
        return;
    };
    if (line_speed_kmh.is_some() || lm71_alpha.is_some()) && checks.is_none() {
        c.fail(
            k.key("checks"),
            "`line_speed_kmh` and `lm71_alpha` belong to the EN checks of a speed sweep: give `checks`".into(),
        );
    }
    if let Some(alpha) = lm71_alpha {
        c.positive(k.key("lm71_alpha"), *alpha, "–");
    }
    if let Some(v) = line_speed_kmh {
        c.positive(k.key("line_speed_kmh"), *v, "km/h");
        if let Some([_, to, _]) = speeds_kmh.filter(|_| v.is_finite()) {
            if to < 1.2 * v * (1.0 - 1e-12) {
                c.fail(k.key("speeds_kmh"), format!("EN 1991-2 6.4.6.2(1): a sweep for a line speed of {v} km/h reaches 1.2 × {v} = {} km/h; speeds_kmh ends at {to}", 1.2 * v));
            }
        }
    }
}

/// A transient's steps, sweeps, checks, controller, damping and trains.
fn transient(c: &mut Checker, d: &Deck, beams: &Beams, k: &KeyPath, a: &Analysis) {
    if let Analysis::Transient {
        dt,
        duration,
        trains,
        speed,
        integrator,
        daf,
        controller,
        layer_change,
        speeds_kmh,
        moving_train,
        acceleration_cutoff_hz,
        checks,
        determinant_length,
        ..
    } = a
    {
        if let Some(t) = moving_train {
            if super::super::hslm(t).is_none() {
                c.fail(
                    k.key("moving_train"),
                    format!("expected \"hslm_a1\" … \"hslm_a10\", found \"{t}\""),
                );
            }
        }
        if let Some(fc) = acceleration_cutoff_hz {
            if !(fc.is_finite() && *fc > 0.0 && fc * dt < 0.5) {
                c.fail(k.key("acceleration_cutoff_hz"), format!("expected a cut-off (Hz) between 0 and the Nyquist frequency 1/(2 dt) = {}, found {fc}", 0.5 / dt));
            }
        }
        if checks.is_some() && 30.0 * dt >= 0.5 {
            c.fail(k.key("dt"), format!("the EN deck-acceleration check filters at 30 Hz or more (EN 1990 A2.4.4.2.1): expected dt < 1/60 s, found {dt}"));
        }
        if checks.is_some() && speeds_kmh.is_none() {
            c.fail(
                k.key("checks"),
                "EN checks summarise a speed sweep: give `speeds_kmh`".into(),
            );
        }
        if let Some(l) = determinant_length {
            c.positive(k.key("determinant_length"), *l, "m");
        }
        en_sweep(c, k, a);
        en_damping(c, d, k, a);
        c.controller_run(d, k.clone(), (controller, *layer_change), *integrator);
        if let Some([from, to, step]) = speeds_kmh {
            let n = (to - from) / step;
            if !(from.is_finite() && *from > 0.0 && to >= from && *step > 0.0 && n <= 10_000.0) {
                c.fail(k.key("speeds_kmh"), format!("expected [from, to, step] in km/h with 0 < from ≤ to, step > 0 and at most 10 000 speeds, found [{from}, {to}, {step}]"));
            }
            for (i, t) in trains.iter().enumerate() {
                let braking = d
                    .train
                    .iter()
                    .find(|s| &s.name == t)
                    .map(|s| s.acceleration);
                if braking.is_some_and(|b| b != 0.0) {
                    c.fail(k.key("trains").index(i), format!("a train sweep runs its trains at each speed of `speeds_kmh`, constant: train \"{t}\" has acceleration = {} m/s² (give a braking or accelerating train its own analyses)", braking.unwrap_or(0.0)));
                }
            }
        }
        c.positive(k.key("dt"), *dt, "s");
        if dt > duration {
            c.fail(
                k.key("dt"),
                format!(
                    "expected a time step no longer than the duration ({duration} s), found {dt}"
                ),
            );
        }
        if *daf && !trains.is_empty() {
            c.fail(k.key("daf"), "the DAF's quasi-static reference covers the deck's moving loads, not trains: run the trains' axle loads as a moving load for the DAF".into());
        }
        c.positive(k.key("duration"), *duration, "s");
        if let Some(v) = speed {
            c.positive(k.key("speed"), *v, "m/s");
        }
        c.step_count(d, &beams.meshes, k, a);
    }
    if let Analysis::Transient {
        rayleigh: Some(r), ..
    }
    | Analysis::FrequencyResponse {
        rayleigh: Some(r), ..
    } = a
    {
        c.rayleigh(k.key("rayleigh"), r);
    }
    if let Analysis::Transient {
        trains,
        speed,
        duration,
        integrator,
        contact,
        speeds_kmh,
        ..
    } = a
    {
        // a sweep's fastest case runs farthest: the crossing at its speed, then `duration`
        let (speed, duration) = match speeds_kmh {
            Some([_, to, _]) if *to > 0.0 => {
                let v = to / 3.6;
                let crossing = super::vehicles::train_crossing_distance(d, trains, &beams.meshes);
                (Some(v), duration + crossing / v)
            }
            _ => (*speed, *duration),
        };
        let run = super::vehicles::TrainRunSpec {
            trains,
            speed,
            duration,
            integrator: *integrator,
            contact: *contact,
        };
        c.train_run(d, k.clone(), &run, &beams.meshes);
    }
    if let Analysis::Transient {
        integrator: IntegratorSpec::Modal,
        modes,
        speeds_kmh,
        ..
    } = a
    {
        match (modes, speeds_kmh) {
            (Some(n), _) if *n < 1 => c.fail(
                k.key("modes"),
                format!("expected a number of modes ≥ 1, found {n}"),
            ),
            (None, None) => c.fail(
                k.key("modes"),
                "integrator = \"modal\" needs `modes` (the number of lowest modes superposed); a speed sweep without it takes every mode up to EN 1991-2 6.4.6.3.3's max(30 Hz, 1.5 f1, f3)".into(),
            ),
            _ => {}
        }
    }
    if let Analysis::Transient { output_every, .. } = a {
        if *output_every < 1 {
            c.fail(
                k.key("output_every"),
                format!("expected a whole number of steps ≥ 1, found {output_every}"),
            );
        }
    }
}

/// Output points: on existing beams (layers), within them, each name once.
fn output_points(c: &mut Checker, d: &Deck, beams: &Beams, k: &KeyPath, a: &Analysis) {
    let (points, layer_points): (&[PointSpec], &[LayerPointSpec]) = match a {
        Analysis::Transient {
            points,
            layer_points,
            ..
        } => (points, layer_points),
        Analysis::FrequencyResponse { points, .. } => (points, &[]),
        _ => (&[], &[]),
    };
    let mut seen = HashSet::new();
    for (j, p) in points.iter().enumerate() {
        let kp = k.key("points").index(j);
        if !seen.insert(p.name.as_str()) {
            c.fail(
                kp.key("name"),
                format!("duplicate point name \"{}\"", p.name),
            );
        }
        if let Some(m) = beams.get(c, kp.key("beam"), &p.beam) {
            if !p.x.is_finite() || m.locate(p.x).is_none() {
                c.fail(
                    kp.key("x"),
                    format!(
                        "expected x (m) on beam \"{}\" ({}..{}), found {}",
                        p.beam,
                        m.x[0],
                        m.x[m.x.len() - 1],
                        p.x
                    ),
                );
            }
        }
    }
    for (j, p) in layer_points.iter().enumerate() {
        let kp = k.key("layer_points").index(j);
        if !seen.insert(p.name.as_str()) {
            c.fail(
                kp.key("name"),
                format!("duplicate point name \"{}\"", p.name),
            );
        }
        match d.layer.iter().find(|l| l.name == p.layer) {
            None => c.fail(
                kp.key("layer"),
                format!("expected the name of a [[layer]], found \"{}\"", p.layer),
            ),
            Some(l) => {
                if let Some(m) = beams.meshes.get(l.upper.as_str()) {
                    if !p.x.is_finite() || m.locate(p.x).is_none() {
                        c.fail(
                            kp.key("x"),
                            format!(
                                "expected x (m) along layer \"{}\" ({}..{}), found {}",
                                p.layer,
                                m.x[0],
                                m.x[m.x.len() - 1],
                                p.x
                            ),
                        );
                    }
                }
            }
        }
    }
}

/// A frequency response's frequencies: a list or a range, exactly one.
fn frequency_list(c: &mut Checker, k: &KeyPath, a: &Analysis) {
    if let Analysis::FrequencyResponse {
        omega_rad_s,
        omega_range_rad_s,
        ..
    } = a
    {
        match (omega_rad_s, omega_range_rad_s) {
            (Some(list), None) => {
                if list.is_empty() || list.iter().any(|w| !(w.is_finite() && *w >= 0.0)) {
                    c.fail(k.key("omega_rad_s"), format!("expected a non-empty list of frequencies Ω ≥ 0 (rad/s), found {list:?}"));
                }
            }
            (None, Some([from, to, count])) => {
                if !(from.is_finite() && to.is_finite() && *from >= 0.0 && to >= from && *count >= 1.0 && count.fract() == 0.0 && *count <= 1e6) {
                    c.fail(k.key("omega_range_rad_s"), format!("expected [from, to, count] with 0 ≤ from ≤ to (rad/s) and a whole count from 1 to 1e6, found [{from}, {to}, {count}]"));
                }
            }
            _ => c.fail(k.clone(), "expected exactly one of `omega_rad_s` (a list, rad/s) or `omega_range_rad_s` ([from, to, count])".into()),
        }
    }
}

/// The modes of the structure with trains standing on it: undamped, of the structure
/// (not a vehicle alone), on a track of planar vehicles.
fn coupled_modes(c: &mut Checker, d: &Deck, k: &KeyPath, (vehicle, damped): (bool, bool)) {
    let why = match &d.track {
        _ if vehicle => Some("`trains` and `vehicle` exclude each other: the modes of the structure with trains standing on it, or of a vehicle alone"),
        _ if damped => Some("the coupled modes at rest are undamped: remove `damped`"),
        None => Some("trains need a [track] (the rail beam they stand on)"),
        Some(t) if t.spatial_cars() => Some("the coupled modes at rest are those of planar vehicles: spatial cars (wheel–rail creep) have no linearisation at rest"),
        Some(_) => None,
    };
    if let Some(why) = why {
        c.fail(k.key("trains"), why.into());
    }
}

/// A modal analysis' request: a count or a band, exactly one; the shift finite.
fn modes(c: &mut Checker, d: &Deck, k: &KeyPath, a: &Analysis, max_dofs: f64) {
    if let Analysis::Modal {
        modes,
        band_hz,
        shift,
        vehicle,
        damped,
        trains,
        ..
    } = a
    {
        if vehicle.is_some() && *damped {
            c.fail(
                k.key("damped"),
                "the modes of a vehicle alone are undamped (its K and M): remove `damped`".into(),
            );
        }
        if !trains.is_empty() {
            coupled_modes(c, d, k, (vehicle.is_some(), *damped));
        }
        match (modes, band_hz) {
            (Some(n), None) if *n as f64 > max_dofs && vehicle.is_none() => c.fail(
                k.key("modes"),
                format!("expected at most as many modes as the model has DOFs (at most {max_dofs}), found {n}"),
            ),
            (Some(n), None) if *n < 1 => c.fail(
                k.key("modes"),
                format!("expected a number of modes ≥ 1, found {n}"),
            ),
            (None, Some(b)) => {
                if b.len() != 2
                    || !(b[0].is_finite() && b[1].is_finite() && 0.0 <= b[0] && b[0] < b[1])
                {
                    c.fail(
                        k.key("band_hz"),
                        format!("expected [f_lo, f_hi] with 0 ≤ f_lo < f_hi (Hz), found {b:?}"),
                    );
                }
            }
            (Some(_), None) => {}
            _ => c.fail(
                k.clone(),
                "expected exactly one of `modes` (count) or `band_hz` ([f_lo, f_hi] in Hz)"
                    .into(),
            ),
        }
        if let Some(s) = shift {
            c.finite(k.key("shift"), *s, "rad^2/s^2");
        }
    }
}
