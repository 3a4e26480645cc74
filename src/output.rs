//! Results on disk and on screen: `summary.json` (every headline number with its name and
//! unit), CSV files of mode shapes and displacements, and a short stdout table.
//!
//! Files are written to a temporary name and renamed, so a file present in the output
//! folder is always complete.

use crate::analysis::{AnalysisResult, FrequencyResult, Outcome, TransientResult};
use serde_json::{json, Map, Value};
use std::fmt::Write as _;
use std::path::Path;

/// Writes `text` to `path` atomically (temporary file + rename).
pub fn write_atomic(path: &Path, text: &str) -> std::io::Result<()> {
    crate::files::write_atomic_at(path, &path.with_extension("tmp"), text.as_bytes())
}

/// The random seeds a deck's results depend on, by the key that sets them.
pub fn seeds(d: &crate::deck::Deck) -> Value {
    let mut m = Map::new();
    if let Some(t) = d.track.as_ref() {
        for (key, spec) in [
            ("irregularity", &t.irregularity),
            ("alignment", &t.alignment),
            ("cross_level", &t.cross_level),
        ] {
            if let Some(seed) = spec.as_ref().and_then(|s| s.seed()) {
                m.insert(format!("track.{key}.seed"), json!(seed));
            }
        }
    }
    Value::Object(m)
}

/// A finite number as JSON, or null (never a silent NaN).
fn num(v: f64) -> Value {
    if v.is_finite() {
        json!(v)
    } else {
        Value::Null
    }
}

/// Rows "beam,node,x_m,z_m" + one value per column for every beam station.
fn nodal_csv(
    r: &AnalysisResult,
    header: &[String],
    values: impl Fn(usize, fe_core::NodeId) -> f64,
) -> String {
    let mut s = String::from("beam,node,x_m,z_m");
    for h in header {
        s.push(',');
        s.push_str(h);
    }
    s.push('\n');
    for b in &r.built.beams {
        for (st, &n) in b.nodes.iter().enumerate() {
            let _ = write!(s, "{},{},{},{}", b.name, n.0, b.mesh.x[st], b.z);
            for c in 0..header.len() {
                let _ = write!(s, ",{:e}", values(c, n));
            }
            s.push('\n');
        }
    }
    s
}

/// Writes the analysis' CSV files into `dir` and returns its summary.json entry.
pub fn write_analysis(dir: &Path, r: &AnalysisResult) -> std::io::Result<Value> {
    let mut e = Map::new();
    e.insert(
        "model".into(),
        json!({"nodes": r.size.nodes, "elements": r.size.elements, "dofs": r.size.dofs, "nnz": r.size.nnz}),
    );
    let layers: Map<String, Value> = r
        .built
        .layers
        .iter()
        .map(|(n, (k, c))| (n.clone(), json!({"k_N_m2": k, "c_N_s_m2": c})))
        .collect();
    e.insert("layers".into(), Value::Object(layers));
    match &r.outcome {
        Outcome::Modal(m) => modal_entry(dir, r, m, &mut e)?,
        Outcome::DampedModal(dm) => damped_entry(dm, &mut e),
        Outcome::FrequencyResponse(fr) => frf_entry(fr, &mut e),
        Outcome::Transient(tr) => transient_entry(tr, &mut e),
        Outcome::Static(u) => static_entry(dir, r, u, &mut e)?,
    }
    e.insert("warnings".into(), json!(r.warnings));
    Ok(Value::Object(e))
}

/// A modal analysis: the mode shapes CSV (uz, ry at every node) and the modes.
fn modal_entry(
    dir: &Path,
    r: &AnalysisResult,
    m: &solvers::eigen::Modes,
    e: &mut Map<String, Value>,
) -> std::io::Result<()> {
    use fe_core::{Dof, NodeDof};
    let n = m.len();
    let file = format!("{}_modes.csv", r.name);
    let mut header: Vec<String> = (1..=n).map(|i| format!("uz_mode{i}")).collect();
    header.extend((1..=n).map(|i| format!("ry_mode{i}")));
    let csv = nodal_csv(r, &header, |c, node| {
        let (mode, dof) = if c < n {
            (c, Dof::Uz)
        } else {
            (c - n, Dof::Ry)
        };
        r.dofs.value(
            m.shapes
                .col(mode)
                .try_as_col_major()
                .expect("contiguous")
                .as_slice(),
            NodeDof::new(node, dof),
        )
    });
    write_atomic(&dir.join(&file), &csv)?;
    e.insert("type".into(), json!("modal"));
    e.insert("modes_csv".into(), json!(file));
    e.insert("method".into(), json!(m.method));
    e.insert("n_modes".into(), json!(n));
    e.insert(
        "omega_rad_s".into(),
        Value::Array(m.omega().into_iter().map(num).collect()),
    );
    e.insert(
        "freq_hz".into(),
        Value::Array(m.freq_hz().into_iter().map(num).collect()),
    );
    e.insert(
        "omega2_rad2_s2".into(),
        Value::Array(m.omega2.iter().map(|&v| num(v)).collect()),
    );
    e.insert("max_backward_error".into(), num(m.max_backward_error));
    e.insert("condition_estimate".into(), num(m.condition_estimate));
    e.insert(
        "sturm_check".into(),
        m.sturm.map_or(Value::Null, |s| json!({"shift_rad2_s2": num(s.shift), "count_below": s.count, "found_below": s.found, "passed": s.count == s.found})),
    );
    e.insert("lanczos_steps".into(), json!(m.lanczos_steps));
    e.insert("mode_shapes_csv".into(), json!(file));
    e.insert(
        "mode_shape_normalisation".into(),
        json!("mass (phi^T M phi = 1, units m/sqrt(kg))"),
    );
    Ok(())
}

/// Damped (complex) modes: the oscillating ones, the over-damped decay rates.
fn damped_entry(dm: &[solvers::eigen::damped::DampedMode], e: &mut Map<String, Value>) {
    let osc: Vec<_> = dm.iter().filter(|d| !d.over_damped()).collect();
    e.insert("type".into(), json!("modal"));
    e.insert("damped".into(), json!(true));
    e.insert("method".into(), json!("dense state space"));
    e.insert("n_modes".into(), json!(osc.len()));
    e.insert(
        "damped_omega_rad_s".into(),
        Value::Array(osc.iter().map(|d| num(d.damped_frequency())).collect()),
    );
    e.insert(
        "freq_hz".into(),
        Value::Array(
            osc.iter()
                .map(|d| num(d.damped_frequency() / std::f64::consts::TAU))
                .collect(),
        ),
    );
    e.insert(
        "damping_ratio".into(),
        Value::Array(osc.iter().map(|d| num(d.damping_ratio())).collect()),
    );
    e.insert(
        "omega_rad_s".into(),
        Value::Array(osc.iter().map(|d| num(d.omega())).collect()),
    );
    e.insert(
        "over_damped_decay_rates_1_s".into(),
        Value::Array(
            dm.iter()
                .filter(|d| d.over_damped())
                .map(|d| num(-d.lambda.re))
                .collect(),
        ),
    );
}

/// A frequency response: its CSV and the peaks of the points.
fn frf_entry(fr: &FrequencyResult, e: &mut Map<String, Value>) {
    e.insert("type".into(), json!("frequency_response"));
    e.insert("frequencies".into(), json!(fr.count));
    e.insert("frf_csv".into(), json!(fr.csv));
    let mut pts = Map::new();
    for (name, amp, w) in &fr.peaks {
        pts.insert(name.clone(), json!({"peak_amplitude_m": num(*amp), "omega_at_peak_rad_s": w, "freq_at_peak_hz": w / std::f64::consts::TAU}));
    }
    e.insert("points".into(), Value::Object(pts));
}

/// A transient: steps, Newton, the points' peaks, layer points, vehicles, control.
/// The modes a transient by modal superposition used, and with trains the truncation's
/// estimate: the share of as many modes again, stepped under the same loads and contact
/// forces without acting back.
fn modal_use(m: &crate::analysis::ModalUse) -> Value {
    let mut v = json!({
        "modes": m.freq_hz.len(),
        "freq_hz": m.freq_hz,
        "static_correction": m.static_correction,
    });
    if let Some((e, all)) = &m.estimate {
        v["method"] = json!("modal superposition coupled to the vehicles, generalized-α");
        v["estimate_modes"] = json!(all);
        v["error_estimate"] = num(e.displacement.max(e.acceleration));
        v["error_estimate_displacement"] = num(e.displacement);
        v["error_estimate_acceleration"] = num(e.acceleration);
    }
    v
}

fn transient_entry(tr: &TransientResult, e: &mut Map<String, Value>) {
    e.insert("type".into(), json!("transient"));
    e.insert("steps".into(), json!(tr.steps));
    e.insert("dt_s".into(), json!(tr.dt));
    e.insert("history_csv".into(), json!(tr.history_csv));
    if let Some(n) = &tr.newton {
        e.insert(
            "newton".into(),
            json!({
                "steps": n.steps,
                "iterations_max": n.iterations_max,
                "iterations_total": n.iterations_total,
                "converged_residual_max": num(n.residual_max),
            }),
        );
    }
    if let Some(m) = &tr.modal {
        e.insert("modal".into(), modal_use(m));
    }
    if let Some(r) = &tr.roundoff {
        e.insert(
            "round_off".into(),
            json!({
                "products": if r.members > 0 { "members from their deformations" } else { "assembled" },
                "members_from_deformations": r.members,
                "products_loss_estimate": num(r.products.loss()),
                "solve_loss_estimate": num(f64::EPSILON * r.solve.ratio),
                "solve_refinements": r.solve.refinements,
            }),
        );
    }
    let mut pts = Map::new();
    for p in &tr.peaks {
        let mut v = json!({
            "uz_max_m": num(p.uz_max.0), "t_at_uz_max_s": p.uz_max.1,
            "uz_min_m": num(p.uz_min.0), "t_at_uz_min_s": p.uz_min.1,
            "uz_abs_max_m": num(p.uz_abs_max()),
            "vz_abs_max_m_s": num(p.vz_abs_max), "az_abs_max_m_s2": num(p.az_abs_max),
            "my_abs_max_Nm": num(p.my_abs_max),
            "uz_rms_m": num(p.rms.0), "vz_rms_m_s": num(p.rms.1), "az_rms_m_s2": num(p.rms.2),
        });
        if let Some(a) = p.az_filtered_abs_max {
            v["az_filtered_abs_max_m_s2"] = num(a);
        }
        if let Some(s) = p.static_abs_max {
            v["static_uz_abs_max_m"] = num(s);
            v["daf"] = num(p.uz_abs_max() / s);
        }
        pts.insert(p.name.clone(), v);
    }
    e.insert("points".into(), Value::Object(pts));
    e.insert("envelopes".into(), envelopes_entry(&tr.envelopes));
    if let Some(s) = &tr.static_envelopes {
        e.insert("static_envelopes".into(), envelopes_entry(s));
    }
    if let Some(f) = &tr.part_forces {
        let parts = |list: &[crate::envelope::PartExtremes], unit: &str| -> Value {
            list.iter()
                .map(|(n, lo, hi)| {
                    let v = json!({
                        format!("min_{unit}"): num(lo.0), "x_at_min_m": num(lo.1),
                        format!("max_{unit}"): num(hi.0), "x_at_max_m": num(hi.1),
                    });
                    (n.clone(), v)
                })
                .collect::<Map<String, Value>>()
                .into()
        };
        e.insert(
            "pad_forces".into(),
            json!({"csv": f.csv.0, "compression_positive": true, "springs": parts(&f.pads, "N")}),
        );
        e.insert(
            "layer_forces".into(),
            json!({"csv": f.csv.1, "layers": parts(&f.layers, "N_m")}),
        );
    }
    if let Some((list, csv)) = &tr.reactions {
        let supports: Vec<Value> = list
            .iter()
            .map(|(p, (lo, hi))| {
                json!({
                    "beam": p.beam, "x_m": num(p.x), "dof": p.dof,
                    "min": num(lo.0), "t_at_min_s": num(lo.1),
                    "max": num(hi.0), "t_at_max_s": num(hi.1),
                })
            })
            .collect();
        e.insert(
            "reactions".into(),
            json!({"csv": csv, "unit": REACTION_UNIT, "sign": REACTION_SIGN, "supports": supports}),
        );
    }
    let layers: Map<String, Value> = tr
        .layer_peaks
        .iter()
        .map(|(n, q)| (n.clone(), json!({"q_abs_max_N_m": num(*q)})))
        .collect();
    e.insert("layer_points".into(), Value::Object(layers));
    if let Some(v) = &tr.vehicle {
        e.insert("vehicle".into(), vehicle_entry(v));
    }
    if let Some(f) = &tr.spectra {
        e.insert("spectra_csv".into(), json!(f));
    }
    if let Some(c) = &tr.control {
        e.insert("control".into(), control_entry(c));
    }
}

/// The controller's ranges, work and modes.
fn control_entry(c: &crate::control::ControlResult) -> Value {
    json!({
        "history_csv": c.csv,
        "type": c.kind,
        "layer_k_min_N_m2": num(c.k_range.0), "layer_k_max_N_m2": num(c.k_range.1),
        "layer_c_min_N_s_m2": num(c.c_range.0), "layer_c_max_N_s_m2": num(c.c_range.1),
        "current_min_A": num(c.current_range.0), "current_max_A": num(c.current_range.1),
        "actuator_q_abs_max_N_m": num(c.q_abs_max),
        "control_work_J": num(c.energy.0),
        "structure_energy_max_J": num(c.energy.1),
        "nominal": {"k_N_m2": c.nominal.0, "c_N_s_m2": c.nominal.1, "current_A": num(c.nominal.2)},
        "modes": c.modes.iter().map(|(n, w, g1, g2)| json!({"mode": n, "omega_rad_s": w, "g1": g1, "g2": g2})).collect::<Vec<_>>(),
    })
}

/// Linear statics: the displacements CSV and each beam's extremes.
fn static_entry(
    dir: &Path,
    r: &AnalysisResult,
    u: &[f64],
    e: &mut Map<String, Value>,
) -> std::io::Result<()> {
    use fe_core::{Dof, NodeDof};
    let file = format!("{}_displacements.csv", r.name);
    let header = ["uz_m".to_string(), "ry_rad".to_string()];
    let csv = nodal_csv(r, &header, |c, node| {
        r.dofs.value(
            u,
            NodeDof::new(node, if c == 0 { Dof::Uz } else { Dof::Ry }),
        )
    });
    write_atomic(&dir.join(&file), &csv)?;
    e.insert("type".into(), json!("static"));
    let mut beams = Map::new();
    for b in &r.built.beams {
        let w: Vec<f64> = b
            .nodes
            .iter()
            .map(|&n| r.dofs.value(u, NodeDof::new(n, Dof::Uz)))
            .collect();
        let (imin, imax) = (argext(&w, |a, b| a < b), argext(&w, |a, b| a > b));
        beams.insert(
            b.name.clone(),
            json!({"uz_min_m": num(w[imin]), "x_at_uz_min_m": b.mesh.x[imin], "uz_max_m": num(w[imax]), "x_at_uz_max_m": b.mesh.x[imax]}),
        );
    }
    e.insert("beams".into(), Value::Object(beams));
    if !r.built.frames.is_empty() {
        let (csv, frames) = frame_forces(r, u);
        let file = format!("{}_frames.csv", r.name);
        write_atomic(&dir.join(&file), &csv)?;
        e.insert("frames".into(), json!({"csv": file, "lines": frames}));
    }
    e.insert("displacements_csv".into(), json!(file));
    // the section forces along the beams: an envelope of the one state (least = greatest)
    let mut forces = crate::envelope::BeamEnvelopes::new(&r.built, &r.dofs);
    forces.record(u);
    let csv = format!("{}_envelopes.csv", r.name);
    write_atomic(&dir.join(&csv), &forces.csv())?;
    e.insert(
        "envelopes".into(),
        envelopes_entry(&(forces.extremes(), csv)),
    );
    static_reactions(dir, r, u, e)
}

/// The frames of a static solution u: per member its section forces at both faces
/// (`<name>_frames.csv`: frame, member, the end's s from the line's start (m) and x, y,
/// z, then N, V_y, V_z, T, M_y, M_z in the member's axes, [`elements::Frame3d::section_forces`])
/// and per line the largest |translation| and |section force| with where they are.
fn frame_forces(r: &AnalysisResult, u: &[f64]) -> (String, Map<String, Value>) {
    let mut csv = String::from("frame,member,end,s_m,x_m,y_m,z_m,N_N,Vy_N,Vz_N,T_Nm,My_Nm,Mz_Nm\n");
    let mut lines = Map::new();
    for f in &r.built.frames {
        let (mut s, mut peak) = (0.0, [(0.0f64, 0.0f64); 6]);
        for (i, m) in f.members.iter().enumerate() {
            let ue: Vec<f64> = fe_core::Element::dofs(m)
                .iter()
                .map(|d| r.dofs.value(u, *d))
                .collect();
            for (end, forces) in m.section_forces(&ue).into_iter().enumerate() {
                let at = s + end as f64 * m.axes.length;
                let p = r.built.model.nodes[f.nodes[i + end].0];
                let values: Vec<String> = forces.iter().map(|v| format!("{v:e}")).collect();
                csv.push_str(&format!(
                    "{},{i},{},{at},{},{},{},{}\n",
                    f.name,
                    ["a", "b"][end],
                    p.x,
                    p.y,
                    p.z,
                    values.join(",")
                ));
                for (k, v) in forces.iter().enumerate() {
                    if v.abs() > peak[k].0.abs() {
                        peak[k] = (*v, at);
                    }
                }
            }
            s += m.axes.length;
        }
        let (umax, p) = largest_translation(r, f, u);
        let names = ["N_N", "Vy_N", "Vz_N", "T_Nm", "My_Nm", "Mz_Nm"];
        let mut entry = Map::new();
        entry.insert("u_max_m".into(), json!(num(umax)));
        entry.insert("at_m".into(), json!([p.x, p.y, p.z]));
        for (name, (v, at)) in names.iter().zip(peak) {
            entry.insert(format!("{name}_peak"), json!({"value": num(v), "s_m": at}));
        }
        lines.insert(f.name.clone(), Value::Object(entry));
    }
    (csv, lines)
}

/// The largest |translation| (m) of a frame line's nodes in u, and that node.
fn largest_translation(
    r: &AnalysisResult,
    f: &crate::deck::FrameInfo,
    u: &[f64],
) -> (f64, fe_core::Node) {
    use fe_core::{Dof, NodeDof};
    let moved = |n: &fe_core::NodeId| {
        let t = [Dof::Ux, Dof::Uy, Dof::Uz].map(|d| r.dofs.value(u, NodeDof::new(*n, d)));
        (t.iter().map(|x| x * x).sum::<f64>().sqrt(), *n)
    };
    let first = (0.0, f.nodes[0]);
    let (m, n) = (f.nodes.iter().map(moved)).fold(first, |a, b| if b.0 > a.0 { b } else { a });
    (m, r.built.model.nodes[n.0])
}

/// The support reactions of a static solution u: `<name>_reactions.csv` (beam, x, DOF,
/// reaction) and their list in the summary.
fn static_reactions(
    dir: &Path,
    r: &AnalysisResult,
    u: &[f64],
    e: &mut Map<String, Value>,
) -> std::io::Result<()> {
    let reactions = crate::reactions::SupportReactions::new(&r.built, &r.dofs, None)
        .map_err(std::io::Error::other)?;
    let Some(mut reactions) = reactions.into_nonempty() else {
        return Ok(());
    };
    let zeros = vec![0.0; u.len()];
    let values = reactions.values(0.0, [u, &zeros, &zeros]).to_vec();
    let file = format!("{}_reactions.csv", r.name);
    let mut csv = String::from("beam,x_m,dof,reaction_N_or_Nm\n");
    let mut list = Vec::new();
    for (p, v) in reactions.places().iter().zip(values) {
        csv.push_str(&format!("{},{},{},{v:e}\n", p.beam, p.x, p.dof));
        list.push(json!({"beam": p.beam, "x_m": num(p.x), "dof": p.dof, "reaction": num(v)}));
    }
    write_atomic(&dir.join(&file), &csv)?;
    e.insert(
        "reactions".into(),
        json!({"csv": file, "unit": REACTION_UNIT, "sign": REACTION_SIGN, "supports": list}),
    );
    Ok(())
}

/// The unit of the reactions in summary.json.
const REACTION_UNIT: &str = "N (ux, uy, uz) or N·m (rx, ry, rz)";
/// Their sign convention.
const REACTION_SIGN: &str =
    "the support's force on the beam, positive along the DOF (uz up: a bearing in compression)";

fn argext(v: &[f64], better: impl Fn(f64, f64) -> bool) -> usize {
    (0..v.len()).fold(0, |best, i| if better(v[i], v[best]) { i } else { best })
}

/// The stdout table of one analysis.
pub fn table(r: &AnalysisResult) -> String {
    let mut s = String::new();
    match &r.outcome {
        Outcome::Modal(m) => {
            let _ = writeln!(
                s,
                "analysis \"{}\": modal, {} ({} DOFs)",
                r.name, m.method, r.size.dofs
            );
            let _ = writeln!(s, "  mode   omega [rad/s]        f [Hz]");
            for (i, (w, f)) in m.omega().iter().zip(m.freq_hz()).enumerate() {
                let _ = writeln!(s, "  {:>4}  {:>14.6}  {:>12.6}", i + 1, w, f);
            }
            if let Some(st) = m.sturm {
                let _ = writeln!(
                    s,
                    "  Sturm check: {} eigenvalues below {:.4e} rad²/s², {} found",
                    st.count, st.shift, st.found
                );
            }
        }
        Outcome::DampedModal(dm) => {
            let _ = writeln!(
                s,
                "analysis \"{}\": damped modes, dense state space ({} DOFs)",
                r.name, r.size.dofs
            );
            let _ = writeln!(
                s,
                "  mode   omega_D [rad/s]      f_D [Hz]    ratio xi   |lambda| [rad/s]"
            );
            for (i, d) in dm.iter().filter(|d| !d.over_damped()).enumerate() {
                let w = d.damped_frequency();
                let _ = writeln!(
                    s,
                    "  {:>4}  {:>14.6}  {:>12.6}  {:>10.5}  {:>16.6}",
                    i + 1,
                    w,
                    w / std::f64::consts::TAU,
                    d.damping_ratio(),
                    d.omega()
                );
            }
            for d in dm.iter().filter(|d| d.over_damped()) {
                let _ = writeln!(s, "  over-damped: decay rate {:.6} 1/s", -d.lambda.re);
            }
        }
        Outcome::FrequencyResponse(fr) => {
            let _ = writeln!(
                s,
                "analysis \"{}\": frequency response, {} frequencies ({} DOFs)",
                r.name, fr.count, r.size.dofs
            );
            for (name, amp, w) in &fr.peaks {
                let _ = writeln!(
                    s,
                    "  point {name:<14} peak amplitude {amp:.6e} m at {w:.4} rad/s ({:.4} Hz)",
                    w / std::f64::consts::TAU
                );
            }
        }
        Outcome::Transient(tr) => {
            let _ = writeln!(
                s,
                "analysis \"{}\": transient, {} steps of {} s ({} DOFs)",
                r.name, tr.steps, tr.dt, r.size.dofs
            );
            for p in &tr.peaks {
                let _ = write!(
                    s,
                    "  point {:<14} max |uz| = {:.6e} m, max |az| = {:.4e} m/s²",
                    p.name,
                    p.uz_abs_max(),
                    p.az_abs_max
                );
                if let Some(st) = p.static_abs_max {
                    let _ = write!(s, ", DAF = {:.4}", p.uz_abs_max() / st);
                }
                s.push('\n');
            }
            if let Some(v) = &tr.vehicle {
                let amax = v.bodies.iter().map(|b| b.az_abs_max).fold(0.0, f64::max);
                let pmin = v
                    .contacts
                    .iter()
                    .map(|c| c.min_n)
                    .fold(f64::INFINITY, f64::min);
                let pmax = v.contacts.iter().map(|c| c.max.value).fold(0.0, f64::max);
                let _ = writeln!(
                    s,
                    "  vehicles: {} DOFs, contact force {:.4e}..{:.4e} N, max |body az| = {:.4e} m/s², contact iterations ≤ {}{}",
                    v.dofs,
                    pmin,
                    pmax,
                    amax,
                    v.stats.iterations_max,
                    v.stats
                        .first_lift_off
                        .as_ref()
                        .map_or(String::new(), |(st, t, c)| format!(
                            ", wheel lift-off: {c} at step {st} (t = {t:.5} s)"
                        ))
                );
            }
        }
        Outcome::Static(u) => {
            let _ = writeln!(s, "analysis \"{}\": static ({} DOFs)", r.name, r.size.dofs);
            for f in &r.built.frames {
                let (m, p) = largest_translation(r, f, u);
                let _ = writeln!(
                    s,
                    "  frame {:<11} max |u| = {m:.6e} m at ({}, {}, {}) m",
                    f.name, p.x, p.y, p.z
                );
            }
            for b in &r.built.beams {
                let w: Vec<f64> = b
                    .nodes
                    .iter()
                    .map(|&n| r.dofs.value(u, fe_core::NodeDof::new(n, fe_core::Dof::Uz)))
                    .collect();
                let i = argext(&w, |a, b| a.abs() > b.abs());
                let _ = writeln!(
                    s,
                    "  beam {:<12} max |uz| = {:.6e} m at x = {} m",
                    b.name,
                    w[i].abs(),
                    b.mesh.x[i]
                );
            }
        }
    }
    for w in &r.warnings {
        let _ = writeln!(s, "  warning: {w}");
    }
    s
}

/// The beams' extremes along them and the envelope CSV.
fn envelopes_entry((beams, csv): &(Vec<crate::envelope::BeamExtremes>, String)) -> Value {
    let mut e = Map::new();
    for b in beams {
        let mut v = Map::new();
        for ((lo, hi), key) in b.extremes.iter().zip(crate::envelope::COLUMNS) {
            v.insert(format!("{key}_min"), num(lo.0));
            v.insert(format!("x_at_{key}_min"), num(lo.1));
            v.insert(format!("{key}_max"), num(hi.0));
            v.insert(format!("x_at_{key}_max"), num(hi.1));
        }
        e.insert(b.beam.clone(), Value::Object(v));
    }
    json!({"csv": csv, "beams": e})
}

/// A running-safety quantity's largest value against the deck's limit, if it gives one.
pub(crate) fn running_safety(max: f64, limit: Option<f64>) -> Value {
    json!({
        "max": num(max),
        "limit": limit,
        "within": limit.filter(|_| max.is_finite()).map(|l| max <= l),
    })
}

fn vehicle_entry(v: &crate::train::VehicleResult) -> Value {
    let contacts: Map<String, Value> = v
        .contacts
        .iter()
        .map(|c| {
            let mut e = json!({
                "static_N": num(c.static_n), "max_N": num(c.max.value), "min_N": num(c.min_n),
                "t_at_max_s": num(c.max.t), "x_at_max_m": num(c.max.x),
                "unloading_dQ_Q": num(c.unloading()),
            });
            if let Some(s) = c.longest_loss {
                e["longest_loss_of_contact"] =
                    json!({"duration_s": s.duration, "t_s": s.t, "x_m": s.x});
            }
            (c.name.clone(), e)
        })
        .collect();
    let bodies: Map<String, Value> = v
        .bodies
        .iter()
        .map(|b| {
            (
                b.name.clone(),
                json!({"az_abs_max_m_s2": num(b.az_abs_max), "t_at_max_s": b.t}),
            )
        })
        .collect();
    let suspensions: Map<String, Value> = v
        .suspensions
        .iter()
        .map(|(n, f)| (n.clone(), json!({"force_abs_max_N": num(*f)})))
        .collect();
    let lift = |x: &Option<(usize, f64, String)>| {
        x.as_ref().map_or(
            Value::Null,
            |(s, t, c)| json!({"step": s, "t_s": t, "contact": c}),
        )
    };
    let trains: Vec<Value> = v
        .trains
        .iter()
        .map(|(n, veh, cars, speed)| json!({"name": n, "vehicle": veh, "cars": cars, "speed_m_s": speed}))
        .collect();
    let mut entry = json!({
        "trains": trains,
        "history_csv": v.csv,
        "dofs": v.dofs,
        "az_abs_max_m_s2": num(v.bodies.iter().map(|b| b.az_abs_max).fold(0.0, f64::max)),
        "contacts": contacts,
        "bodies": bodies,
        "suspensions": suspensions,
        "bounce_freq_hz": v.bounce_omega.map(|w| num(w / std::f64::consts::TAU)),
        "contact_iterations_max": v.stats.iterations_max,
        "contact_last_correction_max": num(v.stats.last_correction_max),
        "first_lift_off": lift(&v.stats.first_lift_off),
        "separated_contact_steps": v.stats.separated,
        "first_tension": lift(&v.stats.first_tension),
        "sperling_wz": v.sperling.iter().map(|(n, w)| (n.clone(), num(*w))).collect::<Map<String, Value>>(),
    });
    let unloading = v.contacts.iter().map(|c| c.unloading()).fold(0.0, f64::max);
    entry["wheel_unloading"] = running_safety(unloading, v.limits.wheel_unloading);
    if !v.lateral.is_empty() {
        // spatial cars: lateral wheel forces, derailment quotients, lateral accelerations
        entry["wheels_lateral"] = v
            .lateral
            .iter()
            .map(|(n, y, q)| {
                (
                    n.clone(),
                    json!({"Y_abs_max_N": num(*y), "Y_over_Q_max": num(*q)}),
                )
            })
            .collect::<Map<String, Value>>()
            .into();
        let quotient = v.lateral.iter().map(|l| l.2).fold(0.0, f64::max);
        entry["Y_over_Q_max"] = num(quotient);
        entry["derailment_quotient"] = running_safety(quotient, v.limits.derailment_quotient);
        entry["ay_abs_max_m_s2"] = num(v.bodies_lateral.iter().map(|b| b.1).fold(0.0, f64::max));
        entry["bodies_lateral"] = v
            .bodies_lateral
            .iter()
            .map(|(n, a)| (n.clone(), json!({"ay_abs_max_m_s2": num(*a)})))
            .collect::<Map<String, Value>>()
            .into();
    }
    if let Some(i) = &v.irregularity {
        let rms: Map<String, Value> = i.rms.iter().map(|(n, r)| (n.clone(), num(*r))).collect();
        entry["irregularity"] = json!({"csv": i.csv, "psd_csv": i.psd_csv, "rms_m": rms});
    }
    entry
}
