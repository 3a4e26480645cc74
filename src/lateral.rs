//! Wheelset analyses of a deck on its `[wheel_rail]` geometry: Klingel's kinematic
//! oscillation of a free wheelset, and the hunting stability of the CRH5 bogie over a
//! speed sweep (vehicle::lateral). Each writes CSVs and a summary entry.

use crate::analysis::{Failure, RunError};
use crate::deck::{Analysis, BogieSpec, Deck, ProfileSpec, SuspensionStageSpec};
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::Path;
use vehicle::lateral::{self, BogieData, LateralModel, SpringDamper, Suspension, WheelsetData};
use vehicle::profile::TransverseProfile;
use vehicle::wheel_rail::{ContactTable, TrackGeometry};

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
            let text = crate::files::read_input(&path)
                .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
            let mut pts = Vec::new();
            for (i, line) in text.lines().enumerate().skip(1) {
                if line.trim().is_empty() {
                    continue;
                }
                let v: Vec<f64> = line
                    .split(',')
                    .map(|x| x.trim().parse::<f64>())
                    .collect::<Result<_, _>>()
                    .map_err(|e| {
                        format!("{}:{}: expected \"s_m, z_m\": {e}", path.display(), i + 1)
                    })?;
                if v.len() != 2 || !v.iter().all(|x| x.is_finite()) {
                    return Err(format!(
                        "{}:{}: expected two finite numbers \"s_m, z_m\", found {} cells{}",
                        path.display(),
                        i + 1,
                        v.len(),
                        if v.len() == 2 { " not both finite" } else { "" }
                    ));
                }
                pts.push((v[0], v[1]));
            }
            TransverseProfile::from_points(&pts).map_err(|e| format!("{}: {e}", path.display()))
        }
    }
}

/// The deck's wheel–rail geometry, its contact table and friction coefficient.
pub fn geometry(d: &Deck) -> Result<(TrackGeometry, ContactTable, f64), String> {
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

/// Writes the contact geometry over y: rolling-radius difference, contact angles, roll.
fn write_geometry(table: &ContactTable, path: &Path) -> std::io::Result<()> {
    let mut s = String::from(
        "y_m,radius_difference_m,left_angle_deg,right_angle_deg,roll_rad,left_radius_m,right_radius_m\n",
    );
    for r in table.rows() {
        let _ = writeln!(
            s,
            "{:e},{:e},{:e},{:e},{:e},{:e},{:e}",
            r.y,
            r.left.radius - r.right.radius,
            r.left.angle.to_degrees(),
            r.right.angle.to_degrees(),
            r.roll,
            r.left.radius,
            r.right.radius
        );
    }
    crate::output::write_atomic(path, &s)
}

/// The wheelset and bogie data of a deck's `[[bogie]]`.
fn bogie_data(b: &BogieSpec) -> (WheelsetData, BogieData) {
    let stage = |s: &SuspensionStageSpec| Suspension {
        x: SpringDamper { k: s.kx, c: s.cx },
        y: SpringDamper { k: s.ky, c: s.cy },
        d: s.d,
    };
    (
        WheelsetData {
            mass: b.wheelset_mass,
            yaw_inertia: b.wheelset_yaw_inertia,
            axle_load: b.axle_load,
        },
        BogieData {
            mass: b.frame_mass,
            yaw_inertia: b.frame_yaw_inertia,
            half_wheelbase: b.half_wheelbase,
            primary: stage(&b.primary),
            secondary: stage(&b.secondary),
        },
    )
}

/// Runs a wheelset analysis; (summary entry, stdout table).
pub fn run(d: &Deck, a: &Analysis, out: &Path) -> Result<(Value, String), RunError> {
    let name = a.name().to_string();
    let failed = |kind: Failure, message: String| RunError {
        analysis: name.clone(),
        kind,
        message,
    };
    let (g, table, mu) = geometry(d).map_err(|e| failed(Failure::Model, e))?;
    let io = |e: std::io::Error| {
        failed(
            Failure::Output,
            format!("cannot write in {}: {e}", out.display()),
        )
    };
    let geometry_csv = format!("{name}_contact_geometry.csv");
    write_geometry(&table, &out.join(&geometry_csv)).map_err(io)?;
    let c0 = table.at(0.0);
    let b = 0.5 * (c0.left.y - c0.right.y);
    let conicity = table.conicity();
    let (wheelset, bogie) = match a {
        Analysis::Hunting {
            bogie: Some(name), ..
        } => bogie_data(
            d.bogie
                .iter()
                .find(|b| &b.name == name)
                .expect("validated bogie"),
        ),
        _ => lateral::crh5_bogie(),
    };
    let mut text = format!(
        "analysis \"{name}\": wheelset on the wheel–rail geometry (table ±{:.1} mm, {} rows)\n  equivalent conicity {conicity:.5}, contact half-spacing b = {b:.5} m, r0 = {} m\n",
        table.range().1 * 1e3,
        table.rows().len(),
        g.wheel_radius
    );
    let entry = match a {
        Analysis::WheelsetOscillation {
            speed,
            y0,
            distance,
            dt,
            ..
        } => {
            let m = LateralModel {
                table,
                r0: g.wheel_radius,
                wheelset,
                bogie: None,
                mu,
            };
            let steps = (distance / speed / dt).round() as usize;
            let mut state = vec![*y0, 0.0, 0.0, 0.0];
            let mut y = Vec::with_capacity(steps);
            let mut csv = String::from("t_s,x_m,y_m,yaw_rad\n");
            let every = (steps / 2000).max(1);
            m.simulate(*speed, &mut state, *dt, steps, |t, s| {
                y.push(s[0]);
                if y.len() % every == 0 {
                    let _ = writeln!(csv, "{t:e},{:e},{:e},{:e}", speed * t, s[0], s[1]);
                }
            });
            let history_csv = format!("{name}_history.csv");
            crate::output::write_atomic(&out.join(&history_csv), &csv).map_err(io)?;
            let klingel = lateral::klingel_wavelength(g.wheel_radius, b, conicity);
            let simulated = lateral::wavelength(&y, *dt, *speed).ok_or_else(|| {
                failed(
                    Failure::Model,
                    format!("fewer than two oscillations in {distance} m: run longer"),
                )
            })?;
            let _ = writeln!(
                text,
                "  kinematic wavelength: simulated {simulated:.4} m, Klingel {klingel:.4} m ({:+.2} %)",
                (simulated / klingel - 1.0) * 100.0
            );
            json!({
                "type": "wheelset_oscillation",
                "speed_m_s": speed,
                "simulated_wavelength_m": simulated,
                "klingel_wavelength_m": klingel,
                "wavelength_relative_difference": simulated / klingel - 1.0,
                "equivalent_conicity": conicity,
                "contact_half_spacing_m": b,
                "rolling_radius_m": g.wheel_radius,
                "history_csv": history_csv,
                "contact_geometry_csv": geometry_csv,
            })
        }
        Analysis::Hunting {
            speeds,
            y0,
            duration,
            dt,
            ..
        } => {
            let m = LateralModel {
                table,
                r0: g.wheel_radius,
                wheelset,
                bogie: Some(bogie),
                mu,
            };
            let [from, to, step] = *speeds;
            let n = ((to - from) / step).round() as usize;
            let list: Vec<f64> = (0..=n).map(|i| from + step * i as f64).collect();
            let runs: Vec<(f64, f64, f64)> = m
                .hunting_sweep(&list, *y0, *duration, *dt)
                .into_iter()
                .map(|p| (p.speed, p.growth_rate, p.amplitude_ratio))
                .collect();
            let critical = m.critical_speed(from, to, 0.01 * step.min(1.0));
            let mut csv = String::from("speed_m_s,growth_rate_1_s,amplitude_ratio,decays\n");
            let _ = writeln!(
                text,
                "  speed (m/s)   growth rate (1/s)   late amplitude / y0"
            );
            for (v, g, r) in &runs {
                let _ = writeln!(csv, "{v:e},{g:e},{r:e},{}", *r < 1.0);
                let _ = writeln!(text, "  {v:11.2}   {g:17.4}   {r:19.4}");
            }
            let sweep_csv = format!("{name}_sweep.csv");
            crate::output::write_atomic(&out.join(&sweep_csv), &csv).map_err(io)?;
            match critical {
                Some(v) => {
                    let _ = writeln!(text, "  critical speed {v:.2} m/s ({:.1} km/h)", v * 3.6);
                }
                None => {
                    let _ = writeln!(text, "  no loss of stability between {from} and {to} m/s");
                }
            }
            json!({
                "type": "hunting",
                "bogie": match a {
                    Analysis::Hunting { bogie: Some(b), .. } => b.as_str(),
                    _ => "crh5",
                },
                "critical_speed_m_s": critical,
                "critical_speed_km_h": critical.map(|v| v * 3.6),
                "equivalent_conicity": conicity,
                "speeds": runs.iter().map(|(v, g, r)| json!({
                    "speed_m_s": v, "growth_rate_1_s": g, "amplitude_ratio": r, "decays": *r < 1.0,
                })).collect::<Vec<_>>(),
                "sweep_csv": sweep_csv,
                "contact_geometry_csv": geometry_csv,
            })
        }
        _ => unreachable!("only wheelset analyses come here"),
    };
    Ok((entry, text))
}
