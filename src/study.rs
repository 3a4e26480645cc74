//! A deck's `[study]`: reductions of cases against baselines, expected trends of peak
//! responses, mesh and time-step convergence, and the moving-load consistency check of a
//! train analysis; as summary.json's "study" entry and a report section.

use crate::analysis::TransientResult;
use crate::analysis::{run_one, Outcome, PointRecord, Record};
use crate::deck::{
    self, Analysis, Change, ContactOverride, Deck, Load, Quantity, ResonanceSpec, StudySpec,
};
use crate::report::{eng, eng_digits};
use serde_json::{json, Map, Value};
use std::fmt::Write;
use std::path::Path;

/// What a study found: its summary.json entry and its report section (Markdown).
pub struct Study {
    /// The "study" entry of summary.json.
    pub summary: Value,
    /// The report section.
    pub markdown: String,
}

/// Label, summary key of the peak |·| and summary key of the RMS of a quantity.
fn keys(q: Quantity) -> (&'static str, &'static str, &'static str) {
    match q {
        Quantity::Uz => ("uz (m)", "uz_abs_max_m", "uz_rms_m"),
        Quantity::Vz => ("vz (m/s)", "vz_abs_max_m_s", "vz_rms_m_s"),
        Quantity::Az => ("az (m/s²)", "az_abs_max_m_s2", "az_rms_m_s2"),
    }
}

/// The quantity's short name ("uz").
fn short(q: Quantity) -> &'static str {
    match q {
        Quantity::Uz => "uz",
        Quantity::Vz => "vz",
        Quantity::Az => "az",
    }
}

const QUANTITIES: [Quantity; 3] = [Quantity::Uz, Quantity::Vz, Quantity::Az];

fn word(c: Change) -> &'static str {
    match c {
        Change::Down => "down",
        Change::Up => "up",
    }
}

fn yes(b: bool) -> &'static str {
    if b {
        "holds"
    } else {
        "does not hold"
    }
}

/// The relative reduction 1 − case / baseline.
fn reduction(base: f64, case: f64) -> f64 {
    1.0 - case / base
}

/// The typed records of a run's finished analyses, by name (a failed analysis has none).
pub type Records = std::collections::BTreeMap<String, Record>;

/// A study being written: the analyses' records it reads, its report text and the
/// one-line findings (every expectation, check and resonance placement) in order.
struct Sheet<'a> {
    records: &'a Records,
    md: String,
    findings: Vec<String>,
}

impl<'a> Sheet<'a> {
    /// The record of point `p` of analysis `a`, if the analysis ran and reports it.
    fn point(&self, a: &str, p: &str) -> Option<&'a PointRecord> {
        self.records.get(a)?.point(p)
    }
}

/// What a study needs besides its spec: the deck (and its text and path, re-parsed for
/// the reruns), the records of the analyses and the output folder (reruns land in
/// `out/study/`).
pub struct StudyInput<'a> {
    /// The deck.
    pub deck: &'a Deck,
    /// Its path (for messages of the re-parse).
    pub deck_path: &'a Path,
    /// Its text.
    pub deck_text: &'a str,
    /// The finished analyses.
    pub records: &'a Records,
    /// The output folder.
    pub out: &'a Path,
}

/// Runs the deck's study over the records of its analyses.
pub fn run(spec: &StudySpec, input: &StudyInput) -> Result<Study, String> {
    let StudyInput {
        deck: d,
        deck_path,
        deck_text,
        records,
        out,
    } = *input;
    let mut sheet = Sheet {
        records,
        md: String::new(),
        findings: Vec::new(),
    };
    let mut summary = Map::new();
    let comparisons: Vec<Value> = spec
        .compare
        .iter()
        .map(|c| compare(&mut sheet, c))
        .collect();
    summary.insert("comparisons".into(), Value::Array(comparisons));
    let trends: Vec<Value> = spec.trend.iter().map(|t| trend(&mut sheet, t)).collect();
    summary.insert("trends".into(), Value::Array(trends));
    let variant = || {
        let mut v =
            deck::parse(deck_text, &deck_path.display().to_string()).map_err(|e| e.to_string())?;
        v.output = None;
        Ok::<Deck, String>(v)
    };
    if let Some(cv) = &spec.convergence {
        let entries = convergence(&mut sheet, cv, &variant, out)?;
        summary.insert("convergence".into(), Value::Array(entries));
    }
    if let Some(r) = &spec.resonance {
        summary.insert("resonance".into(), resonance(&mut sheet, d, r));
    }
    if let Some(m) = &spec.moving_load_check {
        let check = moving_load_check(&mut sheet, (d, m), out, variant)?;
        summary.insert("moving_load_check".into(), check);
    }
    let mut head = String::from("## Study\n\n### Findings\n\n");
    for f in &sheet.findings {
        let _ = writeln!(head, "- {f}");
    }
    head.push('\n');
    if let Some(n) = &spec.notes {
        let _ = writeln!(head, "{}\n", n.trim());
    }
    summary.insert("findings".into(), json!(sheet.findings));
    Ok(Study {
        summary: Value::Object(summary),
        markdown: head + &sheet.md,
    })
}

/// The mesh and time-step convergence: each analysis rerun with Δt halved and every
/// beam's elements doubled, the relative change of its points' peak |uz| and |az|.
fn convergence(
    sheet: &mut Sheet,
    cv: &deck::ConvergenceSpec,
    variant: &impl Fn() -> Result<Deck, String>,
    out: &Path,
) -> Result<Vec<Value>, String> {
    let mut entries = Vec::new();
    let _ = writeln!(
        sheet.md,
        "### Mesh and time-step convergence\n\nEach analysis rerun with Δt halved and every beam's elements doubled; relative change of the peak |uz| and |az| (limit {:.1} %).\n\n| analysis | point | quantity | base | refined | change | within the limit |\n|---|---|---|---|---|---|---|",
        cv.limit * 100.0
    );
    let mut notes = String::from("\n");
    for name in &cv.analyses {
        let mut v = variant()?;
        for b in &mut v.beam {
            b.refine();
        }
        let refined = refine(&mut v, name)?;
        let r = rerun(&v, name, &out.join("study").join(format!("{name}_refined")))?;
        let mut points = Map::new();
        let mut holds = true;
        for p in &cv.points {
            let peaks =
                r.0.peaks
                    .iter()
                    .find(|k| &k.name == p)
                    .ok_or("point missing")?;
            let mut e = Map::new();
            for (q, refined_value) in [
                (Quantity::Uz, peaks.uz_abs_max()),
                (Quantity::Az, peaks.az_abs_max),
            ] {
                let (label, key, _) = keys(q);
                let Some(base) = sheet.point(name, p).and_then(|x| x.peak(q)) else {
                    continue;
                };
                let change = (refined_value - base).abs() / base.abs();
                holds &= change < cv.limit;
                let _ = writeln!(
                    sheet.md,
                    "| {name} | {p} | {label} | {} | {} | {:.3} % | {} |",
                    eng_digits(base, "", 6),
                    eng_digits(refined_value, "", 6),
                    change * 100.0,
                    if change < cv.limit { "yes" } else { "no" }
                );
                e.insert(
                    key.into(),
                    json!({"base": base, "refined": refined_value, "change": change}),
                );
            }
            points.insert(p.clone(), Value::Object(e));
        }
        let base_dofs = sheet.records.get(name).and_then(|r| r.dofs);
        entries.push(json!({
            "analysis": name,
            "base": {"dt_s": refined.0, "dofs": base_dofs},
            "refined": {"dt_s": refined.1, "dofs": r.1},
            "points": points,
            "limit": cv.limit,
            "holds": holds,
        }));
        let _ = writeln!(
            notes,
            "\"{name}\": Δt {} → {}, {} → {} DOFs; {}.\n",
            eng(refined.0, "s"),
            eng(refined.1, "s"),
            base_dofs.map_or("–".into(), |n| n.to_string()),
            r.1,
            if holds {
                "converged within the limit"
            } else {
                "NOT converged within the limit"
            }
        );
        sheet.findings.push(format!(
            "Halving Δt and the element size changes the peaks of \"{name}\" by less than {:.1} %: {}.",
            cv.limit * 100.0,
            yes(holds)
        ));
    }
    sheet.md.push_str(&notes);
    Ok(entries)
}

/// The transient analysis `name` of deck `v`, to change.
fn transient_mut<'a>(v: &'a mut Deck, name: &str) -> Result<&'a mut Analysis, String> {
    v.analysis
        .iter_mut()
        .find(|a| matches!(a, Analysis::Transient { name: n, .. } if n == name))
        .ok_or_else(|| format!("no transient analysis \"{name}\""))
}

/// Halves the analysis' Δt (doubling `output_every`); returns (old Δt, new Δt) in s.
fn refine(v: &mut Deck, name: &str) -> Result<(f64, f64), String> {
    let Analysis::Transient {
        dt, output_every, ..
    } = transient_mut(v, name)?
    else {
        unreachable!("a transient analysis")
    };
    let old = *dt;
    *dt /= 2.0;
    *output_every *= 2;
    Ok((old, *dt))
}

/// Runs analysis `name` of deck `v` with its outputs in `dir`: its peaks and DOFs.
fn rerun(v: &Deck, name: &str, dir: &Path) -> Result<(Box<TransientResult>, usize), String> {
    crate::files::create_dir(dir, true)
        .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let a = v
        .analysis
        .iter()
        .find(|a| a.name() == name)
        .ok_or_else(|| format!("no analysis \"{name}\""))?;
    let r = run_one(v, a, Some(dir)).map_err(|e| e.to_string())?;
    let dofs = r.size.dofs;
    match r.outcome {
        Outcome::Transient(t) => Ok((t, dofs)),
        _ => Err(format!("analysis \"{name}\" is not transient")),
    }
}

/// A case's peaks and RMS against its baseline's at every point of the baseline.
fn compare(sheet: &mut Sheet, c: &deck::CompareSpec) -> Value {
    let _ = writeln!(
        sheet.md,
        "### \"{}\" against \"{}\"\n\nReduction = 1 − case / baseline (positive: the case responds less).\n\n| point | quantity | baseline peak | case peak | peak reduction | baseline RMS | case RMS | RMS reduction |\n|---|---|---|---|---|---|---|---|",
        c.case, c.baseline
    );
    let mut points = Map::new();
    let mut against = Vec::new();
    let names: Vec<String> = sheet
        .records
        .get(&c.baseline)
        .map(|r| r.points.iter().map(|p| p.name.clone()).collect())
        .unwrap_or_default();
    for p in &names {
        let (Some(b), Some(e)) = (sheet.point(&c.baseline, p), sheet.point(&c.case, p)) else {
            continue;
        };
        let mut entry = Map::new();
        for q in QUANTITIES {
            let (label, peak, rms) = keys(q);
            let (Some(bp), Some(ep), Some(br), Some(er)) =
                (b.peak(q), e.peak(q), b.rms(q), e.rms(q))
            else {
                continue;
            };
            let (rp, rr) = (reduction(bp, ep), reduction(br, er));
            let _ = writeln!(
                sheet.md,
                "| {p} | {label} | {} | {} | {:.1} % | {} | {} | {:.1} % |",
                eng(bp, ""),
                eng(ep, ""),
                rp * 100.0,
                eng(br, ""),
                eng(er, ""),
                rr * 100.0
            );
            if let Some(x) = c.expect {
                for (what, r) in [("peak", rp), ("RMS", rr)] {
                    let ok = match x {
                        Change::Down => r > 0.0,
                        Change::Up => r < 0.0,
                    };
                    if !ok {
                        against.push(format!("{what} {label} at {p} ({:+.1} %)", -r * 100.0));
                    }
                }
            }
            entry.insert(
                peak.into(),
                json!({"baseline": bp, "case": ep, "reduction": rp}),
            );
            entry.insert(
                rms.into(),
                json!({"baseline": br, "case": er, "reduction": rr}),
            );
        }
        points.insert(p.clone(), Value::Object(entry));
    }
    let mut v = json!({"baseline": c.baseline, "case": c.case, "points": points});
    if let Some(x) = c.expect {
        let holds = against.is_empty() && !points.is_empty();
        let source = c
            .source
            .as_ref()
            .map_or(String::new(), |s| format!(" ({s})"));
        let exceptions = |sep: &str| {
            if against.is_empty() {
                String::new()
            } else {
                format!("{sep}exceptions: {}", against.join(", "))
            }
        };
        let _ = writeln!(
            sheet.md,
            "\nExpected{source}: every peak and RMS of \"{}\" {} against \"{}\" — {}{}.\n",
            c.case,
            word(x),
            c.baseline,
            yes(holds),
            exceptions("; ")
        );
        let listed = exceptions(" (");
        sheet.findings.push(format!(
            "\"{}\" {} against \"{}\" everywhere{source}: {}{}.",
            c.case,
            word(x),
            c.baseline,
            yes(holds),
            if listed.is_empty() {
                listed
            } else {
                listed + ")"
            }
        ));
        v["expect"] = json!(word(x));
        v["holds"] = json!(holds);
        v["exceptions"] = json!(against);
        if let Some(s) = &c.source {
            v["source"] = json!(s);
        }
    } else {
        sheet.md.push('\n');
    }
    v
}

/// The peaks of points along analyses of an increasing parameter against their expected
/// changes.
fn trend(sheet: &mut Sheet, t: &deck::TrendSpec) -> Value {
    let _ = writeln!(
        sheet.md,
        "### Trend: {} increasing over {}\n\n| point | peak of | {} | expected | finding |\n|---|---|{}---|---|",
        t.parameter,
        t.analyses.join(", "),
        t.analyses.join(" | "),
        "---|".repeat(t.analyses.len())
    );
    let mut list = Vec::new();
    for x in &t.expect {
        let (label, key, _) = keys(x.quantity);
        let values: Vec<Option<f64>> = t
            .analyses
            .iter()
            .map(|a| sheet.point(a, &x.point).and_then(|p| p.peak(x.quantity)))
            .collect();
        let holds = values.iter().all(Option::is_some)
            && values.windows(2).all(|w| match (w[0], w[1], x.change) {
                (Some(a), Some(b), Change::Down) => b < a,
                (Some(a), Some(b), Change::Up) => b > a,
                _ => false,
            });
        let cells: Vec<String> = values
            .iter()
            .map(|v| v.map_or("failed".into(), |v| eng(v, "")))
            .collect();
        let _ = writeln!(
            sheet.md,
            "| {} | {label} | {} | {} | {} |",
            x.point,
            cells.join(" | "),
            word(x.change),
            yes(holds)
        );
        sheet.findings.push(format!(
            "{} increasing: peak |{}| at {} {}: {}.",
            t.parameter,
            short(x.quantity),
            x.point,
            word(x.change),
            yes(holds)
        ));
        list.push(json!({
            "point": x.point,
            "quantity": key,
            "values": values,
            "expect": word(x.change),
            "holds": holds,
        }));
    }
    if let Some(s) = &t.source {
        let _ = writeln!(sheet.md, "\nExpectations from {s}.");
    }
    sheet.md.push('\n');
    json!({"parameter": t.parameter, "analyses": t.analyses, "expectations": list, "source": t.source})
}

/// Deck `v` with the trains of analysis `name` replaced by `moving` loads on the rail:
/// each contact j of the fleet a constant force `statics[j]` (N, downwards) at the
/// contact's place and speed, from rest. A controller of the analysis acts alike.
fn moving_loads(
    d: &Deck,
    mut v: Deck,
    name: &str,
    (fleet, statics): (&vehicle::Fleet, &[f64]),
) -> Result<Deck, String> {
    let (rail, rail_id) = d
        .track
        .as_ref()
        .map(|t| (t.rail.clone(), t.rail_ids[0]))
        .ok_or("no [track]")?;
    for (j, p) in statics.iter().enumerate() {
        let motion = fleet.contact_motion(j);
        v.load.push(Load::Moving {
            beam: rail.clone(),
            beam_id: rail_id,
            fz: Some(-p),
            train: None,
            axles_csv: None,
            axles_columns: None,
            measured: None,
            speed: motion.v0,
            x0: Some(motion.x0),
            axles: vec![0.0],
            omega: None,
            ramp: None,
            acceleration: motion.a,
        });
    }
    if let Analysis::Transient {
        trains, train_ids, ..
    } = transient_mut(&mut v, name)?
    {
        trains.clear();
        train_ids.clear();
    }
    Ok(v)
}

/// The check of [`deck::MovingLoadCheckSpec`], and the interaction effect of the real
/// vehicles against those moving loads (for the record, not a check).
fn moving_load_check(
    sheet: &mut Sheet,
    (d, m): (&Deck, &deck::MovingLoadCheckSpec),
    out: &Path,
    variant: impl Fn() -> Result<Deck, String>,
) -> Result<Value, String> {
    let name = &m.analysis;
    let dir = out.join("study");
    // the coupled solution with every contact force held at its static value
    let mut held = variant()?;
    let Analysis::Transient {
        train_ids,
        speed,
        contact,
        ..
    } = transient_mut(&mut held, name)?
    else {
        unreachable!("a transient analysis")
    };
    *contact = Some(ContactOverride::ConstantForce);
    let (trains, speed) = (train_ids.clone(), *speed);
    let (coupled, _) = rerun(&held, name, &dir.join("constant_force"))?;
    let statics: Vec<f64> = coupled
        .vehicle
        .as_ref()
        .ok_or("the analysis ran no trains")?
        .contacts
        .iter()
        .map(|c| c.static_n)
        .collect();
    let fleet = vehicle::Fleet::new(&d.parts.trains(&trains, speed)).map_err(|e| e.to_string())?;
    let loaded = moving_loads(d, variant()?, name, (&fleet, &statics))?;
    let (moving, _) = rerun(&loaded, name, &dir.join("moving_loads"))?;
    let moving = moving.peaks;
    let _ = writeln!(
        sheet.md,
        "### Moving-load consistency of \"{name}\"\n\nThe analysis rerun (a) with every wheel–rail contact force held at its static value through the coupled solution and (b) with the trains replaced by `moving` loads of those {} forces on the rail, from rest; (a) must reproduce (b) within {:.1} %. The last column compares the analysis itself (real vehicles, irregularity) with (b): the vehicle–bridge interaction, for the record.\n\n| point | peak of | (a) coupled, constant forces | (b) moving loads | difference | analysis (real vehicles) | vs (b) |\n|---|---|---|---|---|---|---|",
        statics.len(),
        m.limit * 100.0
    );
    let mut points = Map::new();
    let mut holds = true;
    for p in &m.points {
        let a = coupled.peaks.iter().find(|k| &k.name == p).ok_or("point")?;
        let b = moving.iter().find(|k| &k.name == p).ok_or("point")?;
        let mut e = Map::new();
        for (q, va, vb) in [
            (Quantity::Uz, a.uz_abs_max(), b.uz_abs_max()),
            (Quantity::Az, a.az_abs_max, b.az_abs_max),
        ] {
            let (label, key, _) = keys(q);
            let diff = (va - vb).abs() / vb.abs();
            holds &= diff < m.limit;
            let real = sheet.point(name, p).and_then(|x| x.peak(q));
            let _ = writeln!(
                sheet.md,
                "| {p} | {label} | {} | {} | {:.3} % | {} | {} |",
                eng_digits(va, "", 6),
                eng_digits(vb, "", 6),
                diff * 100.0,
                real.map_or("failed".into(), |r| eng_digits(r, "", 6)),
                real.map_or("–".into(), |r| format!(
                    "{:+.1} %",
                    (r / vb - 1.0) * 100.0
                ))
            );
            e.insert(
                key.into(),
                json!({"constant_force": va, "moving_loads": vb, "difference": diff, "vehicles": real}),
            );
        }
        points.insert(p.clone(), Value::Object(e));
    }
    let _ = writeln!(
        sheet.md,
        "\nConsistency check {}.\n",
        if holds { "passed" } else { "FAILED" }
    );
    sheet.findings.push(format!(
        "The coupled model with constant wheel forces reproduces the moving-load solution of \"{name}\" within {:.1} %: {}.",
        m.limit * 100.0,
        yes(holds)
    ));
    Ok(json!({
        "analysis": name,
        "axle_loads_N": statics,
        "points": points,
        "limit": m.limit,
        "holds": holds,
    }))
}

/// The train speeds (m/s) of a transient analysis: its `speed`, or each train's.
fn train_speeds(d: &Deck, name: &str) -> Vec<f64> {
    let mut v: Vec<f64> = d
        .analysis
        .iter()
        .filter_map(|a| match a {
            Analysis::Transient {
                name: n,
                train_ids,
                speed,
                ..
            } if n == name => Some(d.parts.trains(train_ids, *speed)),
            _ => None,
        })
        .flatten()
        .map(|t| t.speed)
        .collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

/// Resonance speeds v_i = f_n d / i (i = 1 … 4) and the analyses' speeds against them.
fn resonance(sheet: &mut Sheet, d: &Deck, r: &ResonanceSpec) -> Value {
    let f = sheet
        .records
        .get(&r.modal)
        .and_then(|a| a.freq_hz.get(r.mode as usize - 1).copied().flatten());
    let _ = writeln!(
        sheet.md,
        "### Resonance speeds of mode {}
",
        r.mode
    );
    let Some(f) = f else {
        let _ = writeln!(
            sheet.md,
            "The modal analysis \"{}\" gave no mode {}.\n",
            r.modal, r.mode
        );
        return json!({"error": format!("no mode {} from \"{}\"", r.mode, r.modal)});
    };
    const ORDERS: usize = 4;
    let _ = writeln!(
        sheet.md,
        "Mode {} of \"{}\": f = {f:.4} Hz (ω = {:.4} rad/s). Loads repeating every d excite it at the speeds v_i = f d / i (EN 1991-2 6.4.6.3.2):\n\n| d (m) | v₁ | v₂ | v₃ | v₄ |\n|---|---|---|---|---|",
        r.mode,
        r.modal,
        2.0 * std::f64::consts::PI * f
    );
    let mut table = Vec::new();
    for &sp in &r.spacings {
        let v = solvers::en1991::resonance_speeds(f, sp, ORDERS);
        let cells: Vec<String> = v
            .iter()
            .map(|v| format!("{v:.1} m/s ({:.0} km/h)", v * 3.6))
            .collect();
        let _ = writeln!(sheet.md, "| {sp} | {} |", cells.join(" | "));
        table.push(json!({"spacing_m": sp, "speeds_m_s": v}));
    }
    let _ = writeln!(
        sheet.md,
        "\n| analysis | train speed | nearest resonance speed | d (m), i | v / v_i | resonance (within ±{:.0} %) |\n|---|---|---|---|---|---|",
        r.band * 100.0
    );
    // every (spacing d, order i, resonance speed v_i)
    let resonances: Vec<(f64, usize, f64)> = r
        .spacings
        .iter()
        .flat_map(|&sp| {
            let v = solvers::en1991::resonance_speeds(f, sp, ORDERS);
            v.into_iter().enumerate().map(move |(i, v)| (sp, i + 1, v))
        })
        .collect();
    let mut placed = Vec::new();
    for name in &r.analyses {
        for v in train_speeds(d, name) {
            let nearest = resonances
                .iter()
                .min_by(|a, b| (v / a.2 - 1.0).abs().total_cmp(&(v / b.2 - 1.0).abs()));
            let Some(&(sp, i, vi)) = nearest else {
                return json!({"error": "no spacings"});
            };
            let at = (v / vi - 1.0).abs() <= r.band;
            let _ = writeln!(
                sheet.md,
                "| {name} | {v} m/s ({:.0} km/h) | {vi:.1} m/s | {sp}, {i} | {:.3} | {} |",
                v * 3.6,
                v / vi,
                if at { "yes" } else { "no" }
            );
            sheet.findings.push(format!(
                "\"{name}\" at {v} m/s is {} resonance of mode {} (v / v_i = {:.3} for d = {sp} m, i = {i}).",
                if at { "at" } else { "not at" },
                r.mode,
                v / vi
            ));
            placed.push(json!({
                "analysis": name, "speed_m_s": v, "nearest_m_s": vi, "spacing_m": sp,
                "order": i, "ratio": v / vi, "resonance": at,
            }));
        }
    }
    sheet.md.push('\n');
    json!({
        "modal": r.modal, "mode": r.mode, "freq_hz": f, "band": r.band,
        "speeds": table, "analyses": placed,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::transient::Peaks;

    /// A record with one point "mid" of the given peak |uz|, |vz|, |az| and RMS.
    fn record(peak: [f64; 3], rms: [f64; 3]) -> Record {
        let p = Peaks {
            name: "mid".into(),
            uz_max: (peak[0], 0.1),
            uz_min: (-0.5 * peak[0], 0.2),
            vz_abs_max: peak[1],
            az_abs_max: peak[2],
            my_abs_max: 0.0,
            static_abs_max: None,
            rms: (rms[0], rms[1], rms[2]),
            az_filtered_abs_max: None,
        };
        Record {
            dofs: Some(10),
            points: vec![PointRecord::from(&p)],
            freq_hz: vec![],
        }
    }

    /// The comparison reads the typed records: reduction 1 − case / baseline of every
    /// peak and RMS, and its finding states the expectation.
    #[test]
    fn comparison_of_typed_records() {
        let records: Records = [
            ("base".to_string(), record([2.0, 4.0, 8.0], [1.0, 2.0, 4.0])),
            ("case".to_string(), record([1.0, 3.0, 2.0], [0.5, 1.0, 1.0])),
        ]
        .into();
        let mut sheet = Sheet {
            records: &records,
            md: String::new(),
            findings: vec![],
        };
        let spec = deck::CompareSpec {
            baseline: "base".into(),
            case: "case".into(),
            expect: Some(Change::Down),
            source: None,
        };
        let v = compare(&mut sheet, &spec);
        let mid = &v["points"]["mid"];
        assert_eq!(mid["uz_abs_max_m"]["reduction"], 0.5);
        assert_eq!(mid["vz_abs_max_m_s"]["reduction"], 0.25);
        assert_eq!(mid["az_rms_m_s2"]["reduction"], 0.75);
        assert_eq!(v["holds"], true);
        assert_eq!(
            sheet.findings,
            ["\"case\" down against \"base\" everywhere: holds."]
        );
    }

    /// A trend over records that fails at one step is found not to hold, and a missing
    /// analysis (one that failed) never holds.
    #[test]
    fn trend_of_typed_records() {
        let records: Records = [
            ("a".to_string(), record([1.0, 1.0, 1.0], [1.0; 3])),
            ("b".to_string(), record([2.0, 1.0, 0.5], [1.0; 3])),
        ]
        .into();
        let mut sheet = Sheet {
            records: &records,
            md: String::new(),
            findings: vec![],
        };
        let expect = |quantity| deck::Expectation {
            point: "mid".into(),
            quantity,
            change: Change::Up,
        };
        let spec = deck::TrendSpec {
            parameter: "speed".into(),
            analyses: vec!["a".into(), "b".into()],
            expect: vec![expect(Quantity::Uz), expect(Quantity::Az)],
            source: None,
        };
        let v = trend(&mut sheet, &spec);
        assert_eq!(v["expectations"][0]["holds"], true);
        assert_eq!(v["expectations"][1]["holds"], false);
        assert_eq!(
            sheet.findings[1],
            "speed increasing: peak |az| at mid up: does not hold."
        );
        let spec = deck::TrendSpec {
            analyses: vec!["a".into(), "failed".into()],
            ..spec
        };
        assert_eq!(trend(&mut sheet, &spec)["expectations"][0]["holds"], false);
    }
}
