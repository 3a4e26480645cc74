//! Checks of the wheel–rail geometry and of the wheelset analyses (oscillation, hunting).

use super::super::error::KeyPath;
use super::super::schema::*;
use super::Checker;

/// Checks `[wheel_rail]`: positive sizes, profiles that exist and parse.
pub(super) fn wheel_rail(c: &mut Checker, d: &Deck) {
    let root = KeyPath::default();
    if let Some(w) = &d.wheel_rail {
        let k = root.key("wheel_rail");
        for (key, v, unit) in [
            ("wheel_radius", w.wheel_radius, "m"),
            ("back_to_back", w.back_to_back, "m"),
            ("gauge", w.gauge, "m"),
            ("friction", w.friction, "coefficient"),
            ("table_range", w.table_range, "m"),
            ("table_step", w.table_step, "m"),
        ] {
            if let Some(v) = v {
                c.positive(k.key(key), v, unit);
            }
        }
        for (key, v) in [
            ("nominal_s", w.nominal_s),
            ("rail_inclination", w.rail_inclination),
        ] {
            if let Some(v) = v {
                c.finite(
                    k.key(key),
                    v,
                    if key == "nominal_s" { "m" } else { "slope" },
                );
            }
        }
        // the defaults of deck::parts::geometry when a key is left out
        let (r, s) = (w.table_range.unwrap_or(0.012), w.table_step.unwrap_or(1e-4));
        if s > 0.0 && r / s > 1e5 {
            c.fail(
                k.key("table_step"),
                format!(
                    "expected at most 1e5 table rows, found a range of {r} m in steps of {s} m"
                ),
            );
        }
        for (key, p) in [("wheel", &w.wheel), ("rail", &w.rail)] {
            match p {
                ProfileSpec::Named(n) if n != "lm" && n != "seed_rail" => c.fail(
                    k.key(key),
                    format!(
                        "expected \"lm\", \"seed_rail\" or {{ csv = \"file\" }}, found \"{n}\""
                    ),
                ),
                ProfileSpec::Csv { csv } if !d.dir.join(csv).is_file() => c.fail(
                    k.key(key).key("csv"),
                    format!(
                        "expected a profile file (rows \"s_m, z_m\"), cannot find {}",
                        d.dir.join(csv).display()
                    ),
                ),
                ProfileSpec::Csv { .. } => {
                    if let Err(e) = crate::deck::parts::profile(d, p) {
                        c.fail(k.key(key).key("csv"), e);
                    }
                }
                _ => {}
            }
        }
        // the contact table of these profiles is built (and checked) when the valid deck
        // is resolved (deck::parts)
    }
}

/// Checks the wheelset oscillation and hunting analyses: speeds, y₀ within the contact
/// table, steps.
pub(super) fn analyses(c: &mut Checker, d: &Deck) {
    let root = KeyPath::default();
    for (i, a) in d.analysis.iter().enumerate() {
        let k = root.key("analysis").index(i);
        match a {
            Analysis::WheelsetOscillation {
                speed,
                y0,
                distance,
                dt,
                ..
            } => {
                c.positive(k.key("speed"), *speed, "m/s");
                c.within_table(d, k.key("y0"), *y0);
                c.positive(k.key("distance"), *distance, "m");
                c.rk_step(k.key("dt"), *dt);
                if *distance / (speed * dt) > 1e8 {
                    c.fail(
                        k.key("distance"),
                        "expected at most 1e8 steps (distance / (speed dt))".into(),
                    );
                }
            }
            Analysis::Hunting {
                speeds: [from, to, step],
                y0,
                duration,
                dt,
                bogie,
                ..
            } => {
                if let Some(b) = bogie {
                    if !d.bogie.iter().any(|x| &x.name == b) {
                        let names: Vec<&str> = d.bogie.iter().map(|x| x.name.as_str()).collect();
                        c.fail(
                            k.key("bogie"),
                            format!("expected the name of a [[bogie]] ({names:?}), found \"{b}\""),
                        );
                    }
                }
                if !(from.is_finite()
                    && *from > 0.0
                    && to >= from
                    && *step > 0.0
                    && (to - from) / step <= 1000.0)
                {
                    c.fail(k.key("speeds"), format!("expected [from, to, step] in m/s with 0 < from ≤ to, step > 0 and at most 1000 speeds, found [{from}, {to}, {step}]"));
                }
                c.within_table(d, k.key("y0"), *y0);
                c.positive(k.key("duration"), *duration, "s");
                c.rk_step(k.key("dt"), *dt);
                if *duration / dt > 1e8 {
                    c.fail(
                        k.key("duration"),
                        "expected at most 1e8 steps (duration / dt)".into(),
                    );
                }
            }
            _ => {}
        }
    }
}

/// Checks the `[[bogie]]` data: unique names, positive masses, inertias, lengths and axle
/// loads, non-negative suspension stiffness and damping.
pub(super) fn bogies(c: &mut Checker, d: &Deck) {
    c.unique("bogie", d.bogie.iter().map(|b| b.name.as_str()));
    for (i, b) in d.bogie.iter().enumerate() {
        let k = KeyPath::default().key("bogie").index(i);
        for (key, v, unit) in [
            ("frame_mass", b.frame_mass, "kg"),
            ("frame_yaw_inertia", b.frame_yaw_inertia, "kg·m²"),
            ("half_wheelbase", b.half_wheelbase, "m"),
            ("wheelset_mass", b.wheelset_mass, "kg"),
            ("wheelset_yaw_inertia", b.wheelset_yaw_inertia, "kg·m²"),
            ("axle_load", b.axle_load, "N"),
        ] {
            c.positive(k.key(key), v, unit);
        }
        for (stage, s) in [("primary", &b.primary), ("secondary", &b.secondary)] {
            let k = k.key(stage);
            for (key, v, unit) in [
                ("kx", s.kx, "N/m"),
                ("cx", s.cx, "N·s/m"),
                ("ky", s.ky, "N/m"),
                ("cy", s.cy, "N·s/m"),
            ] {
                c.non_negative(k.key(key), v, unit);
            }
            c.positive(k.key("d"), s.d, "m");
        }
    }
}
