//! Speed sweeps: one transient analysis run at every speed of a range, in parallel
//! (rayon; the cases are independent, so the results do not depend on the thread
//! count), each in its own folder, with the envelopes of the peaks against speed.

use crate::analysis::{
    AnalysisType, Context, Failure, Finished, Outcome, PointRecord, Record, RunError,
};
use crate::deck::{Analysis, Deck};
use rayon::prelude::*;
use serde_json::{json, Map, Value};
use std::fmt::Write;
use std::path::Path;

mod en_checks;
mod en_damping;
mod modal;
mod running;

pub use running::Running;

/// The speeds (km/h) of a sweep [from, to, step], both ends included.
pub fn speeds(range: [f64; 3]) -> Vec<f64> {
    let [from, to, step] = range;
    let n = ((to - from) / step + 1e-9).floor() as usize;
    (0..=n).map(|i| from + step * i as f64).collect()
}

/// One case of a sweep: its speed (km/h), the peaks at the output points and, when
/// trains ran, their running quantities.
#[derive(Clone, Debug)]
pub struct Case {
    /// The speed (km/h).
    pub kmh: f64,
    /// The peaks at the output points.
    pub peaks: Vec<crate::transient::Peaks>,
    /// The trains' running quantities, when trains ran.
    pub running: Option<Running>,
}

/// The peaks of a case as a shard summary stores them (what the envelopes read).
fn case_json(c: &Case) -> Value {
    json!({
        "speed_kmh": c.kmh,
        "points": c.peaks.iter().map(|p| json!({
            "name": p.name,
            "uz_max_m": p.uz_max.0,
            "uz_min_m": p.uz_min.0,
            "az_abs_max_m_s2": p.az_abs_max,
            "az_filtered_abs_max_m_s2": p.az_filtered_abs_max,
            "static_abs_max_m": p.static_abs_max,
        })).collect::<Vec<_>>(),
        "running": c.running.map(|r| r.json()),
    })
}

/// A case back from a shard summary.
fn case_from_json(c: &Value) -> Option<Case> {
    let peaks = c["points"]
        .as_array()?
        .iter()
        .map(|p| {
            Some(crate::transient::Peaks {
                name: p["name"].as_str()?.to_string(),
                uz_max: (p["uz_max_m"].as_f64()?, 0.0),
                uz_min: (p["uz_min_m"].as_f64()?, 0.0),
                vz_abs_max: 0.0,
                az_abs_max: p["az_abs_max_m_s2"].as_f64()?,
                my_abs_max: 0.0,
                static_abs_max: p["static_abs_max_m"].as_f64(),
                rms: (0.0, 0.0, 0.0),
                az_filtered_abs_max: p["az_filtered_abs_max_m_s2"].as_f64(),
            })
        })
        .collect::<Option<Vec<_>>>()?;
    let running = match &c["running"] {
        Value::Null => None,
        r => Some(Running::from_json(r)?),
    };
    Some(Case {
        kmh: c["speed_kmh"].as_f64()?,
        peaks,
        running,
    })
}

/// The cases of a sweep that shard `i` of `n` runs (1-based): every n-th speed.
pub fn in_shard(index: usize, shard: Option<(usize, usize)>) -> bool {
    shard.is_none_or(|(i, n)| index % n == i - 1)
}

/// A transient analysis run at every speed of `speeds_kmh`.
pub struct SpeedSweep;

impl AnalysisType for SpeedSweep {
    /// Runs the sweep (or the shard's part of it). A shard's entry holds its cases for
    /// [`merge`].
    fn run(&self, ctx: &Context, a: &Analysis) -> Result<Finished, RunError> {
        let Analysis::Transient {
            speeds_kmh: Some(range),
            ..
        } = a
        else {
            unreachable!("a speed sweep is a transient analysis with speeds_kmh")
        };
        let (d, out) = (ctx.deck, ctx.out);
        let Cases {
            rows: cases,
            warnings,
            model,
            modal,
        } = run_cases(a, *range, ctx)?;
        let mut f = match ctx.shard {
            Some((i, n)) => Finished {
                entry: json!({
                    "type": "speed_sweep_shard",
                    "shard": [i, n],
                    "cases": cases.iter().map(case_json).collect::<Vec<_>>(),
                }),
                table: format!(
                    "analysis \"{}\": shard {i}/{n} of a speed sweep, {} speeds\n",
                    a.name(),
                    cases.len()
                ),
                warnings: vec![],
                record: Record::default(),
            },
            None => envelope(d, a, *range, out, cases, model)?,
        };
        f.entry["warnings"] = json!(warnings);
        if let Some(m) = modal {
            f.entry["modal"] = m;
        }
        f.warnings = warnings;
        Ok(f)
    }

    fn sharded(&self) -> bool {
        true
    }
}

/// The unsharded sweep from the cases of its shards' summary entries (every speed of the
/// range exactly once): the same envelope and entry as one run.
pub fn merge(
    d: &Deck,
    a: &Analysis,
    range: [f64; 3],
    out: &Path,
    shards: &[&Value],
) -> Result<Finished, RunError> {
    let bad = |message: String| RunError {
        analysis: a.name().to_string(),
        kind: Failure::Model,
        message,
    };
    let mut cases = Vec::new();
    for e in shards {
        for c in e["cases"].as_array().into_iter().flatten() {
            cases.push(
                case_from_json(c)
                    .ok_or_else(|| bad(format!("a shard summary's case is unreadable: {c}")))?,
            );
        }
    }
    cases.sort_by(|x, y| x.kmh.total_cmp(&y.kmh));
    let want = speeds(range);
    if cases.len() != want.len() || cases.iter().zip(&want).any(|(c, v)| c.kmh != *v) {
        return Err(bad(format!(
            "the shards hold {} of the {} speeds of the sweep (a shard missing or given twice?)",
            cases.len(),
            want.len()
        )));
    }
    let model = model_frequencies(d, a)?;
    let mut f = envelope(d, a, range, out, cases, model)?;
    // a modal sweep: the shards' modes are the same, the estimate the largest of theirs
    if let Some(m) = shards.iter().find_map(|e| e.get("modal")) {
        let mut m = m.clone();
        m["error_estimate"] = json!(shards
            .iter()
            .filter_map(|e| e["modal"]["error_estimate"].as_f64())
            .fold(0.0, f64::max));
        f.entry["modal"] = m;
    }
    f.warnings = shards
        .iter()
        .flat_map(|e| e["warnings"].as_array().into_iter().flatten())
        .filter_map(|w| w.as_str().map(String::from))
        .collect();
    f.entry["warnings"] = json!(f.warnings);
    Ok(f)
}

/// The model's f₁ and f₃ (Hz): the EN 1990 A2.4.4.2.1 cut-off and the resonance speeds.
fn model_frequencies(d: &Deck, a: &Analysis) -> Result<(f64, f64), RunError> {
    let fail = |message: String| RunError {
        analysis: a.name().to_string(),
        kind: Failure::Model,
        message,
    };
    let built = crate::deck::build(d, a.layers());
    let dofs = fe_core::DofMap::build(&built.model).map_err(|e| fail(e.to_string()))?;
    let asm = fe_core::Assembler::new(&built.model, &dofs).map_err(|e| fail(e.to_string()))?;
    let k = asm.assemble(&built.model, fe_core::Coeffs::STIFFNESS);
    let m = asm.assemble(&built.model, fe_core::Coeffs::MASS);
    let f = solvers::eigen::solve(
        &k,
        &m,
        solvers::eigen::ModeRequest::Lowest(3.min(dofs.n_eq())),
        &Default::default(),
    )
    .map_err(|e| fail(format!("the model's frequencies: {e}")))?
    .freq_hz();
    Ok((f[0], f[f.len() - 1]))
}

/// What a sweep's cases and envelope read of its analysis: the EN checks' track, the
/// acceleration filter's cut-off (Hz: the deck's, or with `checks` EN 1990
/// A2.4.4.2.1's max(30 Hz, 1.5 f₁, f₃)) and the standard train replacing the loads'.
struct Sweep<'a> {
    checks: Option<crate::deck::TrackKind>,
    cutoff: Option<f64>,
    moving_train: Option<&'a str>,
}

impl<'a> Sweep<'a> {
    /// Of sweep `a` on a model of f₁, f₃ (Hz).
    fn of(a: &'a Analysis, (f1, f3): (f64, f64)) -> Self {
        let Analysis::Transient {
            checks,
            acceleration_cutoff_hz,
            moving_train,
            ..
        } = a
        else {
            unreachable!("validated: sweeps are transient")
        };
        Sweep {
            checks: *checks,
            cutoff: acceleration_cutoff_hz
                .or(checks.map(|_| solvers::en1991::acceleration_cutoff_hz(f1, f3))),
            moving_train: moving_train.as_deref(),
        }
    }
}

/// The cases a sweep ran, their warnings (each naming its speed) and the model's f₁, f₃
/// (Hz).
struct Cases {
    rows: Vec<Case>,
    warnings: Vec<String>,
    model: (f64, f64),
    /// The modal path's account of its modes (`modal::Basis::json`), when it ran.
    modal: Option<Value>,
}

/// Runs the cases of a sweep in parallel (those of the context's shard), one progress bar
/// over them; with their warnings (each naming its speed) and f₁, f₃ (Hz).
fn run_cases(a: &Analysis, range: [f64; 3], ctx: &Context) -> Result<Cases, RunError> {
    let (d, out, shard) = (ctx.deck, ctx.out, ctx.shard);
    let name = a.name().to_string();
    let failed = |kind: Failure, message: String| RunError {
        analysis: name.clone(),
        kind,
        message,
    };
    let fail = |message: String| failed(Failure::Model, message);
    let dir = out.join(format!("{name}_sweep"));
    crate::files::create_dir(&dir, true).map_err(|e| {
        failed(
            Failure::Output,
            format!("cannot create {}: {e}", dir.display()),
        )
    })?;
    let kmh: Vec<f64> = speeds(range)
        .into_iter()
        .enumerate()
        .filter(|(i, _)| in_shard(*i, shard))
        .map(|(_, v)| v)
        .collect();
    let (f1, f3) = model_frequencies(d, a)?;
    let Sweep {
        cutoff,
        moving_train,
        ..
    } = Sweep::of(a, (f1, f3));
    let damping = en_damping::en_damping(d, a, (f1, f3), cutoff);
    let built = crate::deck::build(d, a.layers());
    let dofs = fe_core::DofMap::build(&built.model).map_err(|e| fail(e.to_string()))?;
    if let (Some(fc), Analysis::Transient { dt, .. }) = (cutoff, a) {
        // the filtered accelerations need the response sampled above 2 fc
        if fc * dt >= 0.5 {
            return Err(fail(format!(
                "the EN deck-acceleration check filters at max(30 Hz, 1.5 f1, f3) = {fc:.4} Hz (f1 = {f1:.4} Hz, f3 = {f3:.4} Hz), above the Nyquist frequency 1/(2 dt) = {:.4} Hz of dt = {dt} s: use dt < {:.4e} s",
                0.5 / dt,
                0.5 / fc
            )));
        }
    }
    let trains: &[usize] = match a {
        Analysis::Transient { train_ids, .. } => train_ids,
        _ => &[],
    };
    let basis =
        modal_basis(a, (&built, &dofs), (cutoff, (f1, f3)), damping.as_ref()).map_err(&fail)?;
    let bar = crate::transient::Progress::cases(&name, kmh.len(), ctx.opts.quiet);
    let quiet = crate::analysis::RunOptions {
        quiet: true,
        ..Default::default()
    };
    let results: Vec<Result<CaseRun, RunError>> = kmh
        .par_iter()
        .map(|&v| {
            let mut case = a.clone();
            let Analysis::Transient {
                name: n,
                speed,
                speeds_kmh,
                duration,
                acceleration_cutoff_hz: c,
                rayleigh,
                ..
            } = &mut case
            else {
                unreachable!("validated: sweeps are transient")
            };
            if let Some(e) = &damping {
                *rayleigh = Some(e.rayleigh);
            }
            // a plain, short file name whatever the speed (1e300 km/h is not 301 digits)
            *n = crate::deck::compact_numbers(&format!("{name}_v{v}"));
            *speed = Some(v / 3.6);
            *speeds_kmh = None;
            *c = cutoff;
            let loads = crate::transient::DeckLoads::with_train(
                d,
                &built,
                &dofs,
                Some(v / 3.6),
                moving_train,
            );
            let crossing = loads
                .crossing_time()
                .max(crate::train::crossing_time(d, &built, trains, v / 3.6).map_err(&fail)?);
            *duration += crossing;
            match (&basis, &mut case) {
                (Some(b), Analysis::Transient { modes, .. }) if !trains.is_empty() => {
                    // trains: each case the coupled run over the basis' modes
                    *modes = Some(b.used() as i64);
                }
                (Some(b), _) => {
                    let ran = modal_case(b, (&case, v), loads, cutoff)
                        .map_err(|e| failed(Failure::Diverged, format!("at {v} km/h: {e}")));
                    bar.case_done();
                    return ran;
                }
                _ => {}
            }
            let r = crate::analysis::run_one_with(d, &case, Some(&dir), &quiet)?;
            bar.case_done();
            let warnings = r.warnings.iter().map(|w| format!("at {v} km/h: {w}"));
            match r.outcome {
                Outcome::Transient(t) => {
                    let error = t
                        .modal
                        .as_ref()
                        .and_then(|m| m.estimate)
                        .map_or(0.0, |(e, _)| e.displacement.max(e.acceleration));
                    let case = Case {
                        kmh: v,
                        running: t.vehicle.as_ref().map(Running::of),
                        peaks: t.peaks,
                    };
                    Ok((case, warnings.collect(), error))
                }
                _ => unreachable!("a transient analysis"),
            }
        })
        .collect();
    let (mut rows, mut warnings, mut error) = (Vec::new(), Vec::new(), 0.0f64);
    for r in results {
        let (case, w, e) = r?;
        rows.push(case);
        warnings.extend(w);
        error = error.max(e);
    }
    Ok(Cases {
        rows,
        warnings,
        model: (f1, f3),
        modal: basis.map(|b| b.json(error, !trains.is_empty())),
    })
}

/// What a case of a sweep leaves: the case, its warnings and the modal path's error
/// estimate (0 for direct integration).
type CaseRun = (Case, Vec<String>, f64);

/// The case at `v` km/h of a modal sweep (`case`: the sweep's analysis at that speed,
/// its duration the crossing plus the sweep's), under `loads`, the accelerations
/// low-passed at `cutoff` (Hz).
fn modal_case(
    b: &modal::Basis,
    (case, v): (&Analysis, f64),
    loads: crate::transient::DeckLoads,
    cutoff: Option<f64>,
) -> Result<CaseRun, String> {
    let Analysis::Transient {
        dt, duration, daf, ..
    } = case
    else {
        unreachable!("validated: sweeps are transient")
    };
    let steps = (duration / dt).round().max(1.0) as usize;
    let filter = cutoff.and_then(|fc| solvers::filter::LowPass::new(fc, *dt));
    let (peaks, error) = modal::run_case(b, loads, (*dt, steps), (filter, *daf))?;
    let case = Case {
        kmh: v,
        running: None,
        peaks,
    };
    Ok((case, vec![], error))
}

/// The modes of a modal sweep (`integrator = "modal"`): its `modes`, or every mode up
/// to the acceleration cut-off (EN 1991-2 6.4.6.3.3, max(30 Hz, 1.5 f₁, f₃), when the
/// sweep has none of its own); `None` for a direct sweep.
fn modal_basis(
    a: &Analysis,
    model: (&crate::deck::Built, &fe_core::DofMap),
    (cutoff, (f1, f3)): (Option<f64>, (f64, f64)),
    damping: Option<&en_damping::EnDamping>,
) -> Result<Option<modal::Basis>, String> {
    let Analysis::Transient {
        integrator: crate::deck::IntegratorSpec::Modal,
        modes,
        modal_damping,
        rayleigh,
        ..
    } = a
    else {
        return Ok(None);
    };
    let cut = match modes {
        Some(n) => modal::Cut::Count(*n as usize),
        None => modal::Cut::Frequency(
            cutoff.unwrap_or_else(|| solvers::en1991::acceleration_cutoff_hz(f1, f3)),
        ),
    };
    let rayleigh = damping.map(|e| &e.rayleigh).or(rayleigh.as_ref());
    let a01 = rayleigh.map_or((0.0, 0.0), |r| r.coefficients());
    modal::Basis::new(a, model, cut, (modal_damping.unwrap_or(0.0), a01)).map(Some)
}

/// The envelope CSV: per speed, every point's peak |uz|, |az|, filtered |az| and DAF.
fn envelope_csv(rows: &[Case]) -> String {
    let mut csv = String::from("speed_kmh,speed_m_s");
    for p in &rows[0].peaks {
        let p = &p.name;
        let _ = write!(
            csv,
            ",{p}_uz_abs_max_m,{p}_az_abs_max_m_s2,{p}_az_filtered_abs_max_m_s2,{p}_daf"
        );
    }
    if let Some(r) = &rows[0].running {
        csv.push_str(&r.header());
    }
    csv.push('\n');
    for Case {
        kmh: v,
        peaks,
        running,
    } in rows
    {
        let _ = write!(csv, "{v},{}", v / 3.6);
        for p in peaks {
            let af = p.az_filtered_abs_max.unwrap_or(f64::NAN);
            let _ = write!(
                csv,
                ",{:e},{:e},{af:e},{:e}",
                p.uz_abs_max(),
                p.az_abs_max,
                daf(p)
            );
        }
        if let Some(r) = running {
            csv.push_str(&r.cells());
        }
        csv.push('\n');
    }
    csv
}

/// The dynamic amplification max|uz| / max|uz_static| of a case's point (NaN without a
/// quasi-static response).
fn daf(p: &crate::transient::Peaks) -> f64 {
    p.static_abs_max.map_or(f64::NAN, |s| p.uz_abs_max() / s)
}

/// The largest finite value of (value, speed) pairs with its speed (the first of equal
/// ones); none when no value is finite.
fn largest(xs: impl Iterator<Item = (f64, f64)>) -> Option<(f64, f64)> {
    xs.filter(|x| x.0.is_finite())
        .fold(None, |m: Option<(f64, f64)>, x| match m {
            Some(m) if x.0 <= m.0 => Some(m),
            _ => Some(x),
        })
}

/// One point's largest values over the speeds, each with the speed (km/h) where it
/// occurs: −∞ and NaN where no case gave a finite value.
struct PointEnvelope {
    uz: (f64, f64),
    az: (f64, f64),
    daf: (f64, f64),
    az_filtered: (f64, f64),
}

impl PointEnvelope {
    /// The envelope of point `i` over the cases.
    fn of(rows: &[Case], i: usize) -> Self {
        let at_max = |f: &dyn Fn(&crate::transient::Peaks) -> f64| {
            largest(rows.iter().map(|c| (f(&c.peaks[i]), c.kmh)))
                .unwrap_or((f64::NEG_INFINITY, f64::NAN))
        };
        PointEnvelope {
            uz: at_max(&|p| p.uz_abs_max()),
            az: at_max(&|p| p.az_abs_max),
            daf: at_max(&daf),
            az_filtered: at_max(&|p| p.az_filtered_abs_max.unwrap_or(f64::NAN)),
        }
    }

    /// Its summary entry (without the EN checks).
    fn entry(&self) -> Value {
        let finite = |v: (f64, f64)| v.0.is_finite().then_some(v);
        let daf = finite(self.daf);
        let mut entry = json!({
            "uz_abs_max_m": self.uz.0, "speed_at_uz_max_kmh": self.uz.1,
            "az_abs_max_m_s2": self.az.0, "speed_at_az_max_kmh": self.az.1,
            "daf_max": daf.map(|d| d.0),
            "speed_at_daf_max_kmh": daf.map(|d| d.1),
        });
        if let Some(azf) = finite(self.az_filtered) {
            entry["az_filtered_abs_max_m_s2"] = json!(azf.0);
            entry["speed_at_az_filtered_max_kmh"] = json!(azf.1);
        }
        entry
    }
}

/// The resonance speeds (km/h) v_i = f₁ d / i (i = 1 … 4) of the sweep's standard
/// train (its regular coach length d), when it runs one, or of its first train of
/// several cars (d its car spacing).
fn resonance_kmh(d: &Deck, a: &Analysis, moving_train: Option<&str>, f1: f64) -> Vec<f64> {
    let coach = moving_train
        .or_else(|| {
            d.load.iter().find_map(|l| match l {
                crate::deck::Load::Moving { train: Some(t), .. } => Some(t.as_str()),
                _ => None,
            })
        })
        .and_then(crate::deck::hslm)
        .map(|t| t.coach_length);
    let car = || match a {
        Analysis::Transient { train_ids, .. } => d
            .parts
            .trains(train_ids, None)
            .into_iter()
            .find(|t| t.cars.len() > 1)
            .map(|t| t.car_spacing),
        _ => None,
    };
    coach.or_else(car).map_or(vec![], |l| {
        let v = solvers::en1991::resonance_speeds(f1, l, 4);
        v.into_iter().map(|v| v * 3.6).collect()
    })
}

/// The envelopes of a sweep's cases (CSV), its summary entry, table and record.
fn envelope(
    d: &Deck,
    a: &Analysis,
    range: [f64; 3],
    out: &Path,
    rows: Vec<Case>,
    (f1, f3): (f64, f64),
) -> Result<Finished, RunError> {
    let name = a.name().to_string();
    let Sweep {
        checks,
        cutoff,
        moving_train,
    } = Sweep::of(a, (f1, f3));
    let kmh = speeds(range);
    let file = format!("{name}_envelope.csv");
    crate::output::write_atomic(&out.join(&file), &envelope_csv(&rows)).map_err(|e| RunError {
        analysis: name.clone(),
        kind: Failure::Output,
        message: format!("cannot write {file}: {e}"),
    })?;
    let checks = checks
        .map(|track| en_checks::EnChecks::new(d, a, track, f1))
        .transpose()?;
    let mut pts = Map::new();
    let mut record = Record::default();
    let mut table = format!(
        "analysis \"{name}\": speed sweep, {} speeds {}..{} km/h\n",
        rows.len(),
        kmh[0],
        kmh[kmh.len() - 1]
    );
    for (i, p) in rows[0].peaks.iter().map(|p| &p.name).enumerate() {
        let env = PointEnvelope::of(&rows, i);
        let _ = writeln!(
            table,
            "  point {p:<14} max |uz| = {:.6e} m at {} km/h, max |az| = {:.4e} m/s² at {} km/h",
            env.uz.0, env.uz.1, env.az.0, env.az.1
        );
        let mut entry = env.entry();
        if let Some(en) = &checks {
            let (checked, line) = en.point(i, &env);
            entry["checks"] = checked;
            table.push_str(&line);
        }
        pts.insert(p.clone(), entry);
        record
            .points
            .push(PointRecord::peaks(p, [env.uz.0, f64::NAN, env.az.0]));
    }
    let running: Vec<(f64, Running)> = rows
        .iter()
        .filter_map(|c| Some((c.kmh, c.running?)))
        .collect();
    let vehicles = (!running.is_empty()).then(|| {
        let (entry, text) = running::envelope(&running, d.running_safety);
        table.push_str(&text);
        entry
    });
    let damping = en_damping::en_damping(d, a, (f1, f3), cutoff).map(|e| e.entry);
    if let Some(e) = &damping {
        let _ = writeln!(
            table,
            "  EN 1991-2 6.4.6.3.1: damping ζ = {:.4} % (Table 6.6 {:.4} % + Δζ {:.4} % of Eq. (6.13), span {} m), as Rayleigh damping at {:.4} and {:.4} Hz",
            100.0 * e["zeta"].as_f64().unwrap_or(f64::NAN),
            100.0 * e["zeta_table_6_6"].as_f64().unwrap_or(f64::NAN),
            100.0 * e["delta_zeta_eq_6_13"].as_f64().unwrap_or(f64::NAN),
            e["span_m"],
            e["rayleigh_f1_hz"].as_f64().unwrap_or(f64::NAN),
            e["rayleigh_f2_hz"].as_f64().unwrap_or(f64::NAN),
        );
    }
    let mut entry = json!({
        "type": "speed_sweep",
        "en_damping": damping,
        "f1_hz": f1,
        "f3_hz": f3,
        "acceleration_cutoff_hz": cutoff,
        "resonance_speeds_kmh": resonance_kmh(d, a, moving_train, f1),
        "speeds": rows.len(),
        "speed_range_kmh": range,
        "envelope_csv": file,
        "cases_folder": format!("{name}_sweep"),
        "points": pts,
    });
    if let Some(v) = vehicles {
        entry["vehicles"] = v;
    }
    Ok(Finished {
        entry,
        table,
        warnings: vec![],
        record,
    })
}
