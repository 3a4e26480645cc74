//! Checks of the loads: point, distributed and moving.

use super::super::error::KeyPath;
use super::super::schema::*;
use super::beams::Beams;
use super::Checker;

/// Checks every `[[load]]`: its beam and position, its values and time function; moving
/// loads' axles, trains and speeds.
pub(super) fn check(c: &mut Checker, d: &Deck, beams: &Beams) {
    let root = KeyPath::default();
    for (i, l) in d.load.iter().enumerate() {
        let k = root.key("load").index(i);
        match l {
            Load::Point {
                beam,
                x,
                fz,
                my,
                fy,
                mx,
                mz,
                time,
                ..
            } => {
                c.time_function(k.key("time"), time, &d.dir);
                c.finite(k.key("fz"), *fz, "N");
                c.finite(k.key("my"), *my, "N·m");
                for (key, v, unit) in [("fy", fy, "N"), ("mx", mx, "N·m"), ("mz", mz, "N·m")] {
                    c.finite(k.key(key), *v, unit);
                    if *v != 0.0 && d.space != Space::Spatial {
                        c.fail(k.key(key), format!("`{key}` acts on the lateral and twist DOFs of spatial beams: set `space = \"spatial\"` or remove it"));
                    }
                }
                if let Some(m) = beams.get(c, k.key("beam"), beam) {
                    if m.locate(*x).is_none() {
                        c.fail(
                            k.key("x"),
                            format!(
                                "expected x (m) on beam \"{beam}\" ({}..{}), found {x}",
                                m.x[0],
                                m.x[m.x.len() - 1]
                            ),
                        );
                    }
                }
            }
            Load::Distributed {
                beam,
                q,
                from,
                to,
                time,
                ..
            } => {
                c.time_function(k.key("time"), time, &d.dir);
                c.finite(k.key("q"), *q, "N/m");
                if let Some(m) = beams.get(c, k.key("beam"), beam) {
                    let (x0, x1) = (m.x[0], m.x[m.x.len() - 1]);
                    let (a, b) = (from.unwrap_or(x0), to.unwrap_or(x1));
                    if !(a.is_finite() && b.is_finite() && x0 <= a && a < b && b <= x1) {
                        c.fail(k.clone(), format!("expected {x0} ≤ from < to ≤ {x1} (m) on beam \"{beam}\", found from = {a}, to = {b}"));
                    }
                }
            }
            Load::Moving { .. } => {}
            Load::Nodal { .. } => {
                let (_, values, time) = l.nodal().expect("a nodal load");
                c.time_function(k.key("time"), time, &d.dir);
                let spatial = d.space == Space::Spatial;
                let keys = [
                    ("fx", "N", true),
                    ("fy", "N", false),
                    ("fz", "N", true),
                    ("mx", "N·m", false),
                    ("my", "N·m", true),
                    ("mz", "N·m", false),
                ];
                for ((key, unit, plane), v) in keys.into_iter().zip(values) {
                    c.finite(k.key(key), v, unit);
                    if v != 0.0 && !spatial && !plane {
                        c.fail(k.key(key), format!("`{key}` acts on a DOF of spatial decks only: set `space = \"spatial\"` or remove it"));
                    }
                }
            }
        }
    }

    for (i, l) in d.load.iter().enumerate() {
        if let Load::Moving {
            beam,
            fz,
            train,
            axles_csv,
            axles_columns,
            speed,
            x0,
            axles,
            omega,
            ramp,
            acceleration,
            ..
        } = l
        {
            let k = root.key("load").index(i);
            let mesh = beams.get(c, k.key("beam"), beam);
            if let Some(t) = ramp {
                c.positive(k.key("ramp"), *t, "s");
            }
            c.finite(k.key("acceleration"), *acceleration, "m/s²");
            if *acceleration < 0.0 && speed.is_finite() && *speed > 0.0 {
                // braking: it must not stop before its first axle has crossed the beam
                let stop = speed * speed / (2.0 * -acceleration);
                if let Some(m) = &mesh {
                    let travel = m.x[m.x.len() - 1] - x0.unwrap_or(m.x[0]);
                    if stop < travel {
                        c.fail(k.key("acceleration"), format!("braking at {acceleration} m/s² from {speed} m/s the load stops after {stop:.4} m, before its first axle crosses the beam ({travel:.4} m): a load standing still is a static load; lessen the braking"));
                    }
                }
            }
            if *acceleration != 0.0 {
                let swept = d.analysis.iter().any(|a| {
                    matches!(
                        a,
                        Analysis::Transient {
                            speeds_kmh: Some(_),
                            ..
                        }
                    )
                });
                if swept {
                    c.fail(k.key("acceleration"), "a speed sweep runs each speed constant: a moving load with `acceleration` belongs to single transient analyses".into());
                }
            }
            let problems = axles_columns.as_ref().map(|a| a.source().problems());
            for (key, e) in problems.iter().flatten() {
                c.fail(k.key("axles_columns").key(key), e.clone());
            }
            match (axles_csv, problems.is_some_and(|p| !p.is_empty())) {
                (Some(f), false) => {
                    if let Err(e) =
                        super::super::measured::read_axles(&d.dir, f, axles_columns.as_ref())
                    {
                        c.fail(k.key("axles_csv"), e);
                    }
                }
                (None, _) if axles_columns.is_some() => c.fail(
                    k.key("axles_columns"),
                    "says how `axles_csv` is written, and there is no `axles_csv`".into(),
                ),
                _ => {}
            }
            if [fz.is_some(), train.is_some(), axles_csv.is_some()]
                .iter()
                .filter(|x| **x)
                .count()
                != 1
            {
                c.fail(k.clone(), "expected exactly one of `fz` (N per axle, with `axles`), `train` (a standard train) or `axles_csv` (a measured train)".into());
            }
            if (train.is_some() || axles_csv.is_some()) && axles.as_slice() != [0.0] {
                c.fail(k.key("axles"), "a standard `train` brings its own axles: give either `train` or `fz` with `axles`".into());
            }
            if let Some(f) = fz {
                c.finite(k.key("fz"), *f, "N");
            }
            if let Some(t) = train.as_ref().filter(|t| super::super::hslm(t).is_none()) {
                c.fail(
                    k.key("train"),
                    format!("expected \"hslm_a1\" … \"hslm_a10\", found \"{t}\""),
                );
            }
            c.positive(k.key("speed"), *speed, "m/s");
            if let Some(x) = x0 {
                c.finite(k.key("x0"), *x, "m");
            }
            if axles.is_empty() {
                c.fail(
                    k.key("axles"),
                    "expected at least one axle offset (m)".into(),
                );
            }
            for (j, a) in axles.iter().enumerate() {
                c.non_negative(k.key("axles").index(j), *a, "m behind the first axle");
            }
            if let Some(w) = omega {
                c.finite(k.key("omega"), *w, "rad/s");
            }
        }
    }
}
