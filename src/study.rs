//! A deck's `[study]`: reductions of cases against baselines, expected trends of peak
//! responses, mesh and time-step convergence, and the moving-load consistency check of a
//! train analysis; as summary.json's "study" entry and a report section.

use crate::analysis::{run_one, Outcome};
use crate::deck::{
    self, Analysis, Change, ContactOverride, Deck, Load, Quantity, ResonanceSpec, StudySpec,
};
use crate::transient::Peaks;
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

/// A point entry of an analysis' summary, if the analysis ran.
fn point<'a>(analyses: &'a Map<String, Value>, a: &str, p: &str) -> Option<&'a Value> {
    analyses.get(a)?.get("points")?.get(p)
}

/// Runs the deck's study over the summary entries of its analyses; reruns land in
/// `out/study/`.
pub fn run(
    d: &Deck,
    spec: &StudySpec,
    deck_path: &Path,
    deck_text: &str,
    analyses: &Map<String, Value>,
    out: &Path,
) -> Result<Study, String> {
    let mut md = String::from("## Study\n\n");
    let mut summary = Map::new();
    let mut comparisons = Vec::new();
    for c in &spec.compare {
        comparisons.push(compare(analyses, c, &mut md));
    }
    summary.insert("comparisons".into(), Value::Array(comparisons));
    let mut trends = Vec::new();
    for t in &spec.trend {
        trends.push(trend(analyses, t, &mut md));
    }
    summary.insert("trends".into(), Value::Array(trends));
    let variant = || {
        let mut v =
            deck::parse(deck_text, &deck_path.display().to_string()).map_err(|e| e.to_string())?;
        v.output = None;
        Ok::<Deck, String>(v)
    };
    if let Some(cv) = &spec.convergence {
        let mut entries = Vec::new();
        let _ = writeln!(
            md,
            "### Mesh and time-step convergence\n\nEach analysis rerun with Δt halved and every beam's elements doubled; relative change of the peak |uz| and |az| (limit {:.1} %).\n\n| analysis | point | quantity | base | refined | change | within the limit |\n|---|---|---|---|---|---|---|",
            cv.limit * 100.0
        );
        let mut notes = String::from("\n");
        for name in &cv.analyses {
            let mut v = variant()?;
            for b in &mut v.beam {
                b.elements *= 2;
            }
            let refined = refine(&mut v, name)?;
            let r = rerun(&v, name, &out.join("study").join(format!("{name}_refined")))?;
            let mut points = Map::new();
            let mut holds = true;
            for p in &cv.points {
                let peaks = r.0.iter().find(|k| &k.name == p).ok_or("point missing")?;
                let mut e = Map::new();
                for (q, refined_value) in [
                    (Quantity::Uz, peaks.uz_abs_max()),
                    (Quantity::Az, peaks.az_abs_max),
                ] {
                    let (label, key, _) = keys(q);
                    let Some(base) = point(analyses, name, p).and_then(|x| x[key].as_f64()) else {
                        continue;
                    };
                    let change = (refined_value - base).abs() / base.abs();
                    holds &= change < cv.limit;
                    let _ = writeln!(
                        md,
                        "| {name} | {p} | {label} | {base:.6e} | {refined_value:.6e} | {:.3} % | {} |",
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
            let base_dofs = analyses[name]["model"]["dofs"].clone();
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
                "\"{name}\": Δt {:e} → {:e} s, {} → {} DOFs; {}.\n",
                refined.0,
                refined.1,
                base_dofs,
                r.1,
                if holds {
                    "converged within the limit"
                } else {
                    "NOT converged within the limit"
                }
            );
        }
        md.push_str(&notes);
        summary.insert("convergence".into(), Value::Array(entries));
    }
    if let Some(r) = &spec.resonance {
        summary.insert("resonance".into(), resonance(d, r, analyses, &mut md));
    }
    if let Some(m) = &spec.moving_load_check {
        summary.insert(
            "moving_load_check".into(),
            moving_load_check(d, m, analyses, out, variant, &mut md)?,
        );
    }
    let summary = Value::Object(summary);
    let list = findings(&summary);
    let mut head = String::from("## Study\n\n### Findings\n\n");
    for f in &list {
        let _ = writeln!(head, "- {f}");
    }
    head.push('\n');
    if let Some(n) = &spec.notes {
        let _ = writeln!(head, "{}\n", n.trim());
    }
    let mut summary = summary;
    summary["findings"] = json!(list);
    Ok(Study {
        summary,
        markdown: head + md.trim_start_matches("## Study\n\n"),
    })
}

/// One line per expectation, check and resonance placement of a study's summary entry.
fn findings(s: &Value) -> Vec<String> {
    let mut out = Vec::new();
    let list = |k: &str| s[k].as_array().cloned().unwrap_or_default();
    let holds = |v: &Value| yes(v["holds"].as_bool().unwrap_or(false));
    for c in list("comparisons")
        .iter()
        .filter(|c| c.get("expect").is_some())
    {
        let ex = c["exceptions"].as_array().cloned().unwrap_or_default();
        out.push(format!(
            "\"{}\" {} against \"{}\" everywhere{}: {}{}.",
            c["case"].as_str().unwrap_or(""),
            c["expect"].as_str().unwrap_or(""),
            c["baseline"].as_str().unwrap_or(""),
            c["source"]
                .as_str()
                .map_or(String::new(), |s| format!(" ({s})")),
            holds(c),
            if ex.is_empty() {
                String::new()
            } else {
                let ex: Vec<&str> = ex.iter().filter_map(Value::as_str).collect();
                format!(" (exceptions: {})", ex.join(", "))
            }
        ));
    }
    for t in list("trends") {
        for x in t["expectations"].as_array().cloned().unwrap_or_default() {
            // "uz_abs_max_m" → "uz"
            let q = x["quantity"].as_str().unwrap_or("").split('_').next();
            out.push(format!(
                "{} increasing: peak |{}| at {} {}: {}.",
                t["parameter"].as_str().unwrap_or(""),
                q.unwrap_or(""),
                x["point"].as_str().unwrap_or(""),
                x["expect"].as_str().unwrap_or(""),
                holds(&x)
            ));
        }
    }
    for c in list("convergence") {
        out.push(format!(
            "Halving Δt and the element size changes the peaks of \"{}\" by less than {:.1} %: {}.",
            c["analysis"].as_str().unwrap_or(""),
            c["limit"].as_f64().unwrap_or(0.0) * 100.0,
            holds(&c)
        ));
    }
    for a in s["resonance"]["analyses"]
        .as_array()
        .cloned()
        .unwrap_or_default()
    {
        out.push(format!(
            "\"{}\" at {} m/s is {} resonance of mode {} (v / v_i = {:.3} for d = {} m, i = {}).",
            a["analysis"].as_str().unwrap_or(""),
            a["speed_m_s"],
            if a["resonance"].as_bool().unwrap_or(false) {
                "at"
            } else {
                "not at"
            },
            s["resonance"]["mode"],
            a["ratio"].as_f64().unwrap_or(f64::NAN),
            a["spacing_m"],
            a["order"]
        ));
    }
    if let Some(m) = s.get("moving_load_check") {
        out.push(format!(
            "The coupled model with constant wheel forces reproduces the moving-load solution of \"{}\" within {:.1} %: {}.",
            m["analysis"].as_str().unwrap_or(""),
            m["limit"].as_f64().unwrap_or(0.0) * 100.0,
            holds(m)
        ));
    }
    out
}

/// Halves the analysis' Δt (doubling `output_every`); returns (old Δt, new Δt) in s.
fn refine(v: &mut Deck, name: &str) -> Result<(f64, f64), String> {
    for a in &mut v.analysis {
        if let Analysis::Transient {
            name: n,
            dt,
            output_every,
            ..
        } = a
        {
            if n == name {
                let old = *dt;
                *dt /= 2.0;
                *output_every *= 2;
                return Ok((old, *dt));
            }
        }
    }
    Err(format!("no transient analysis \"{name}\""))
}

/// Runs analysis `name` of deck `v` with its outputs in `dir`: its peaks and DOFs.
fn rerun(v: &Deck, name: &str, dir: &Path) -> Result<(Vec<Peaks>, usize), String> {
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
        Outcome::Transient(t) => Ok((t.peaks, dofs)),
        _ => Err(format!("analysis \"{name}\" is not transient")),
    }
}

fn compare(analyses: &Map<String, Value>, c: &deck::CompareSpec, md: &mut String) -> Value {
    let _ = writeln!(
        md,
        "### \"{}\" against \"{}\"\n\nReduction = 1 − case / baseline (positive: the case responds less).\n\n| point | quantity | baseline peak | case peak | peak reduction | baseline RMS | case RMS | RMS reduction |\n|---|---|---|---|---|---|---|---|",
        c.case, c.baseline
    );
    let mut points = Map::new();
    let mut against = Vec::new();
    let names: Vec<String> = analyses
        .get(&c.baseline)
        .and_then(|a| a["points"].as_object())
        .map(|o| o.keys().cloned().collect())
        .unwrap_or_default();
    for p in &names {
        let (Some(b), Some(e)) = (point(analyses, &c.baseline, p), point(analyses, &c.case, p))
        else {
            continue;
        };
        let mut entry = Map::new();
        for q in QUANTITIES {
            let (label, peak, rms) = keys(q);
            let (Some(bp), Some(ep), Some(br), Some(er)) = (
                b[peak].as_f64(),
                e[peak].as_f64(),
                b[rms].as_f64(),
                e[rms].as_f64(),
            ) else {
                continue;
            };
            let (rp, rr) = (reduction(bp, ep), reduction(br, er));
            let _ = writeln!(
                md,
                "| {p} | {label} | {bp:.4e} | {ep:.4e} | {:.1} % | {br:.4e} | {er:.4e} | {:.1} % |",
                rp * 100.0,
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
        let _ = writeln!(
            md,
            "\nExpected{}: every peak and RMS of \"{}\" {} against \"{}\" — {}{}.\n",
            c.source
                .as_ref()
                .map_or(String::new(), |s| format!(" ({s})")),
            c.case,
            word(x),
            c.baseline,
            yes(holds),
            if against.is_empty() {
                String::new()
            } else {
                format!("; exceptions: {}", against.join(", "))
            }
        );
        v["expect"] = json!(word(x));
        v["holds"] = json!(holds);
        v["exceptions"] = json!(against);
        if let Some(s) = &c.source {
            v["source"] = json!(s);
        }
    } else {
        md.push('\n');
    }
    v
}

fn trend(analyses: &Map<String, Value>, t: &deck::TrendSpec, md: &mut String) -> Value {
    let _ = writeln!(
        md,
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
            .map(|a| point(analyses, a, &x.point).and_then(|p| p[key].as_f64()))
            .collect();
        let holds = values.iter().all(Option::is_some)
            && values.windows(2).all(|w| match (w[0], w[1], x.change) {
                (Some(a), Some(b), Change::Down) => b < a,
                (Some(a), Some(b), Change::Up) => b > a,
                _ => false,
            });
        let cells: Vec<String> = values
            .iter()
            .map(|v| v.map_or("failed".into(), |v| format!("{v:.4e}")))
            .collect();
        let _ = writeln!(
            md,
            "| {} | {label} | {} | {} | {} |",
            x.point,
            cells.join(" | "),
            word(x.change),
            yes(holds)
        );
        list.push(json!({
            "point": x.point,
            "quantity": key,
            "values": values,
            "expect": word(x.change),
            "holds": holds,
        }));
    }
    if let Some(s) = &t.source {
        let _ = writeln!(md, "\nExpectations from {s}.");
    }
    md.push('\n');
    json!({"parameter": t.parameter, "analyses": t.analyses, "expectations": list, "source": t.source})
}

/// The check of [`deck::MovingLoadCheckSpec`], and the interaction effect of the real
/// vehicles against those moving loads (for the record, not a check).
fn moving_load_check(
    d: &Deck,
    m: &deck::MovingLoadCheckSpec,
    analyses: &Map<String, Value>,
    out: &Path,
    variant: impl Fn() -> Result<Deck, String>,
    md: &mut String,
) -> Result<Value, String> {
    let name = &m.analysis;
    let dir = out.join("study");
    // the coupled solution with every contact force held at its static value
    let mut held = variant()?;
    let (trains, speed) = held
        .analysis
        .iter_mut()
        .find_map(|a| match a {
            Analysis::Transient {
                name: n,
                train_ids,
                speed,
                contact,
                ..
            } if n == name => {
                *contact = Some(ContactOverride::ConstantForce);
                Some((train_ids.clone(), *speed))
            }
            _ => None,
        })
        .ok_or_else(|| format!("no transient analysis \"{name}\""))?;
    crate::files::create_dir(&dir.join("constant_force"), true).map_err(|e| e.to_string())?;
    let a = held
        .analysis
        .iter()
        .find(|a| a.name() == name)
        .expect("found");
    let r = run_one(&held, a, Some(&dir.join("constant_force"))).map_err(|e| e.to_string())?;
    let Outcome::Transient(coupled) = r.outcome else {
        return Err(format!("analysis \"{name}\" is not transient"));
    };
    let statics: Vec<f64> = coupled
        .vehicle
        .as_ref()
        .ok_or("the analysis ran no trains")?
        .contacts
        .iter()
        .map(|c| c.1)
        .collect();
    // the same forces as moving loads on the rail, without the trains
    let fleet = vehicle::Fleet::new(&d.parts.trains(&trains, speed)).map_err(|e| e.to_string())?;
    let (rail, rail_id) = d
        .track
        .as_ref()
        .map(|t| (t.rail.clone(), t.rail_ids[0]))
        .ok_or("no [track]")?;
    let mut loaded = variant()?;
    for (j, p) in statics.iter().enumerate() {
        let x0 = fleet.contact_x(j, 0.0);
        loaded.load.push(Load::Moving {
            beam: rail.clone(),
            beam_id: rail_id,
            fz: Some(-p),
            train: None,
            axles_csv: None,
            measured: None,
            speed: fleet.contact_x(j, 1.0) - x0,
            x0: Some(x0),
            axles: vec![0.0],
            omega: None,
        });
    }
    // (a controller of the analysis acts in both runs alike)
    for a in &mut loaded.analysis {
        if let Analysis::Transient {
            name: n,
            trains,
            train_ids,
            ..
        } = a
        {
            if n == name {
                trains.clear();
                train_ids.clear();
            }
        }
    }
    let (moving, _) = rerun(&loaded, name, &dir.join("moving_loads"))?;
    let _ = writeln!(
        md,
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
            let real = point(analyses, name, p).and_then(|x| x[key].as_f64());
            let _ = writeln!(
                md,
                "| {p} | {label} | {va:.6e} | {vb:.6e} | {:.3} % | {} | {} |",
                diff * 100.0,
                real.map_or("failed".into(), |r| format!("{r:.6e}")),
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
        md,
        "\nConsistency check {}.\n",
        if holds { "passed" } else { "FAILED" }
    );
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
fn resonance(d: &Deck, r: &ResonanceSpec, analyses: &Map<String, Value>, md: &mut String) -> Value {
    let f = analyses
        .get(&r.modal)
        .and_then(|a| a["freq_hz"].get(r.mode as usize - 1))
        .and_then(Value::as_f64);
    let _ = writeln!(
        md,
        "### Resonance speeds of mode {}
",
        r.mode
    );
    let Some(f) = f else {
        let _ = writeln!(
            md,
            "The modal analysis \"{}\" gave no mode {}.\n",
            r.modal, r.mode
        );
        return json!({"error": format!("no mode {} from \"{}\"", r.mode, r.modal)});
    };
    const ORDERS: usize = 4;
    let _ = writeln!(
        md,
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
        let _ = writeln!(md, "| {sp} | {} |", cells.join(" | "));
        table.push(json!({"spacing_m": sp, "speeds_m_s": v}));
    }
    let _ = writeln!(
        md,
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
                md,
                "| {name} | {v} m/s ({:.0} km/h) | {vi:.1} m/s | {sp}, {i} | {:.3} | {} |",
                v * 3.6,
                v / vi,
                if at { "yes" } else { "no" }
            );
            placed.push(json!({
                "analysis": name, "speed_m_s": v, "nearest_m_s": vi, "spacing_m": sp,
                "order": i, "ratio": v / vi, "resonance": at,
            }));
        }
    }
    md.push('\n');
    json!({
        "modal": r.modal, "mode": r.mode, "freq_hz": f, "band": r.band,
        "speeds": table, "analyses": placed,
    })
}
