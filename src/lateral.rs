//! Wheelset analyses of a deck on its `[wheel_rail]` geometry: Klingel's kinematic
//! oscillation of a free wheelset, and the hunting stability of the CRH5 bogie over a
//! speed sweep (vehicle::lateral). Each writes CSVs and a summary entry.

use crate::analysis::{AnalysisType, Context, Failure, Finished, Record, RunError};
use crate::deck::{Analysis, BogieSpec, Deck, SuspensionStageSpec, WheelRail};
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::Path;
use vehicle::lateral::{self, BogieData, LateralModel, SpringDamper, Suspension, WheelsetData};
use vehicle::wheel_rail::ContactTable;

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

/// What both wheelset analyses share: the analysis' name and output folder, the
/// contact geometry's CSV and the table's lines.
struct Wheelsets<'a> {
    name: String,
    out: &'a Path,
    geometry_csv: String,
    text: String,
}

impl Wheelsets<'_> {
    fn failed(&self, kind: Failure, message: String) -> RunError {
        RunError {
            analysis: self.name.clone(),
            kind,
            message,
        }
    }

    /// Writes `csv` to the file `file` of the output folder.
    fn write(&self, file: &str, csv: &str) -> Result<(), RunError> {
        crate::output::write_atomic(&self.out.join(file), csv).map_err(|e| {
            self.failed(
                Failure::Output,
                format!("cannot write in {}: {e}", self.out.display()),
            )
        })
    }
}

/// The wheelset analyses: Klingel's oscillation and the hunting sweep of a bogie.
pub struct WheelsetAnalysis;

impl AnalysisType for WheelsetAnalysis {
    fn run(&self, ctx: &Context, a: &Analysis) -> Result<Finished, RunError> {
        let (entry, table) = run(ctx.deck, a, ctx.out)?;
        Ok(Finished {
            entry,
            table,
            warnings: vec![],
            record: Record::default(),
        })
    }
}

/// Runs a wheelset analysis; (summary entry, stdout table).
fn run(d: &Deck, a: &Analysis, out: &Path) -> Result<(Value, String), RunError> {
    let name = a.name().to_string();
    let WheelRail {
        geometry,
        table,
        mu,
    } = d.parts.wheel_rail.clone().ok_or_else(|| RunError {
        analysis: name.clone(),
        kind: Failure::Model,
        message: "the deck's wheel–rail geometry was not resolved".into(),
    })?;
    let mut w = Wheelsets {
        geometry_csv: format!("{name}_contact_geometry.csv"),
        text: String::new(),
        name,
        out,
    };
    write_geometry(&table, &out.join(&w.geometry_csv)).map_err(|e| {
        w.failed(
            Failure::Output,
            format!("cannot write in {}: {e}", out.display()),
        )
    })?;
    w.text = format!(
        "analysis \"{}\": wheelset on the wheel–rail geometry (table ±{:.1} mm, {} rows)\n  equivalent conicity {:.5}, contact half-spacing b = {:.5} m, r0 = {} m\n",
        w.name,
        table.range().1 * 1e3,
        table.rows().len(),
        table.conicity(),
        table.half_spacing(),
        geometry.wheel_radius
    );
    let (wheelset, bogie) = match a {
        Analysis::Hunting {
            bogie_id: Some(b), ..
        } => bogie_data(&d.bogie[*b]),
        _ => lateral::crh5_bogie(),
    };
    let mut m = LateralModel {
        table,
        r0: geometry.wheel_radius,
        wheelset,
        bogie: None,
        mu,
    };
    match a {
        Analysis::WheelsetOscillation {
            speed,
            y0,
            distance,
            dt,
            ..
        } => oscillation((m, w), (*speed, *y0), (*distance, *dt)),
        Analysis::Hunting {
            speeds,
            y0,
            duration,
            dt,
            bogie: named,
            ..
        } => {
            m.bogie = Some(bogie);
            let run = HuntingRun {
                speeds: *speeds,
                y0: *y0,
                duration: *duration,
                dt: *dt,
                bogie: named.as_deref().unwrap_or("crh5"),
            };
            hunting((m, w), &run)
        }
        _ => unreachable!("only wheelset analyses come here"),
    }
}

/// The kinematic oscillation of a free wheelset from y₀ (m) at `speed` (m/s) over
/// `distance` (m) in steps `dt` (s): its wavelength against Klingel's.
fn oscillation(
    (m, mut w): (LateralModel, Wheelsets),
    (speed, y0): (f64, f64),
    (distance, dt): (f64, f64),
) -> Result<(Value, String), RunError> {
    let steps = (distance / speed / dt).round() as usize;
    let mut state = vec![y0, 0.0, 0.0, 0.0];
    let mut y = Vec::with_capacity(steps);
    let mut csv = String::from("t_s,x_m,y_m,yaw_rad\n");
    let every = (steps / 2000).max(1);
    m.simulate(speed, &mut state, dt, steps, |t, s| {
        y.push(s[0]);
        if y.len() % every == 0 {
            let _ = writeln!(csv, "{t:e},{:e},{:e},{:e}", speed * t, s[0], s[1]);
        }
    });
    let history_csv = format!("{}_history.csv", w.name);
    w.write(&history_csv, &csv)?;
    let (b, conicity) = (m.table.half_spacing(), m.table.conicity());
    let klingel = lateral::klingel_wavelength(m.r0, b, conicity);
    let simulated = lateral::wavelength(&y, dt, speed).ok_or_else(|| {
        w.failed(
            Failure::Model,
            format!("fewer than two oscillations in {distance} m: run longer"),
        )
    })?;
    let _ = writeln!(
        w.text,
        "  kinematic wavelength: simulated {simulated:.4} m, Klingel {klingel:.4} m ({:+.2} %)",
        (simulated / klingel - 1.0) * 100.0
    );
    let entry = json!({
        "type": "wheelset_oscillation",
        "speed_m_s": speed,
        "simulated_wavelength_m": simulated,
        "klingel_wavelength_m": klingel,
        "wavelength_relative_difference": simulated / klingel - 1.0,
        "equivalent_conicity": conicity,
        "contact_half_spacing_m": b,
        "rolling_radius_m": m.r0,
        "history_csv": history_csv,
        "contact_geometry_csv": w.geometry_csv,
    });
    Ok((entry, w.text))
}

/// A hunting analysis' sweep: speeds [from, to, step] (m/s), the initial offset y₀ (m),
/// the duration (s) and step (s) of each run, and the bogie's name.
struct HuntingRun<'a> {
    speeds: [f64; 3],
    y0: f64,
    duration: f64,
    dt: f64,
    bogie: &'a str,
}

/// The hunting stability of a bogie over a speed sweep and its critical speed.
fn hunting(
    (m, mut w): (LateralModel, Wheelsets),
    run: &HuntingRun,
) -> Result<(Value, String), RunError> {
    let [from, to, step] = run.speeds;
    let n = ((to - from) / step).round() as usize;
    let list: Vec<f64> = (0..=n).map(|i| from + step * i as f64).collect();
    let runs: Vec<(f64, f64, f64)> = m
        .hunting_sweep(&list, run.y0, run.duration, run.dt)
        .into_iter()
        .map(|p| (p.speed, p.growth_rate, p.amplitude_ratio))
        .collect();
    let critical = m.critical_speed(from, to, 0.01 * step.min(1.0));
    let mut csv = String::from("speed_m_s,growth_rate_1_s,amplitude_ratio,decays\n");
    let _ = writeln!(
        w.text,
        "  speed (m/s)   growth rate (1/s)   late amplitude / y0"
    );
    for (v, g, r) in &runs {
        let _ = writeln!(csv, "{v:e},{g:e},{r:e},{}", *r < 1.0);
        let _ = writeln!(w.text, "  {v:11.2}   {g:17.4}   {r:19.4}");
    }
    let sweep_csv = format!("{}_sweep.csv", w.name);
    w.write(&sweep_csv, &csv)?;
    let _ = match critical {
        Some(v) => writeln!(w.text, "  critical speed {v:.2} m/s ({:.1} km/h)", v * 3.6),
        None => writeln!(w.text, "  no loss of stability between {from} and {to} m/s"),
    };
    let entry = json!({
        "type": "hunting",
        "bogie": run.bogie,
        "critical_speed_m_s": critical,
        "critical_speed_km_h": critical.map(|v| v * 3.6),
        "equivalent_conicity": m.table.conicity(),
        "speeds": runs.iter().map(|(v, g, r)| json!({
            "speed_m_s": v, "growth_rate_1_s": g, "amplitude_ratio": r, "decays": *r < 1.0,
        })).collect::<Vec<_>>(),
        "sweep_csv": sweep_csv,
        "contact_geometry_csv": w.geometry_csv,
    });
    Ok((entry, w.text))
}
