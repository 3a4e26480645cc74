//! report.md of a run: the deck, model sizes, key results, pictures, solver statistics
//! and wall times, from the analyses' summary entries.

use serde_json::Value;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// What the report needs of one analysis besides its summary entry.
pub struct Ran {
    /// Analysis name.
    pub name: String,
    /// Wall time (s) of the analysis (build, solve, outputs).
    pub wall_s: f64,
    /// The printed results table.
    pub table: String,
}

fn f(v: &Value) -> String {
    v.as_f64()
        .map_or_else(|| v.to_string(), |x| format!("{x:.6e}"))
}

/// The report text.
pub fn text(
    deck_path: &Path,
    deck_text: &str,
    summary: &Value,
    ran: &[Ran],
    plots: &[(String, PathBuf)],
    dir: &Path,
    study: &str,
) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# vbi run report\n");
    let _ = writeln!(
        s,
        "Deck `{}`, vbi {}. Units SI (N, m, kg, s); ω in rad/s, f in Hz.\n",
        deck_path.display(),
        env!("CARGO_PKG_VERSION")
    );
    if let Some(t) = summary["title"].as_str().filter(|t| !t.is_empty()) {
        let _ = writeln!(s, "**{t}**\n");
    }
    model_table(&mut s, summary, ran);
    if !study.is_empty() {
        let _ = write!(s, "\n{study}");
    }
    for r in ran {
        analysis_section(&mut s, r, &summary["analyses"][&r.name], (plots, dir));
    }
    en_checks(&mut s, summary);
    figures(&mut s, plots, dir);
    let _ = writeln!(s, "\n## Deck\n\n```toml\n{}\n```", deck_text.trim_end());
    s
}

/// The model and wall time of every analysis run.
fn model_table(s: &mut String, summary: &Value, ran: &[Ran]) {
    let _ = writeln!(s, "## Model and wall times\n");
    let _ = writeln!(
        s,
        "| analysis | type | nodes | elements | DOFs | non-zeros of K | wall time (s) |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|");
    for r in ran {
        let a = &summary["analyses"][&r.name];
        let m = |k: &str| match &a["model"][k] {
            Value::Null => "–".to_string(),
            v => v.to_string(),
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {:.3} |",
            r.name,
            a["type"].as_str().unwrap_or("failed"),
            m("nodes"),
            m("elements"),
            m("dofs"),
            m("nnz"),
            r.wall_s
        );
    }
}

/// The section of one analysis: its table, its plots (in `dir`) and its warnings.
fn analysis_section(
    s: &mut String,
    r: &Ran,
    a: &Value,
    (plots, dir): (&[(String, PathBuf)], &Path),
) {
    let _ = writeln!(s, "\n## Analysis \"{}\"\n", r.name);
    if let Some(e) = a["error"].as_str() {
        let _ = writeln!(s, "**Failed:** {e}\n");
        return;
    }
    match a["type"].as_str() {
        Some("modal") => modal_section(s, a),
        Some("transient") => transient_section(s, a),
        _ => {
            let _ = writeln!(s, "```text\n{}```", r.table);
        }
    }
    for (an, png) in plots.iter().filter(|p| p.0 == r.name) {
        let rel = png.strip_prefix(dir).unwrap_or(png);
        let _ = writeln!(s, "\n![{an}]({})", rel.display());
    }
    for w in a["warnings"].as_array().into_iter().flatten() {
        let _ = writeln!(s, "\n> warning: {}", w.as_str().unwrap_or(""));
    }
}

/// A modal analysis: the frequencies and the solver's figures.
fn modal_section(s: &mut String, a: &Value) {
    let _ = writeln!(s, "| mode | ω (rad/s) | f (Hz) |\n|---|---|---|");
    let w = a["omega_rad_s"].as_array().cloned().unwrap_or_default();
    for (i, (w, fz)) in w
        .iter()
        .zip(a["freq_hz"].as_array().cloned().unwrap_or_default())
        .enumerate()
    {
        let _ = writeln!(
            s,
            "| {} | {:.6} | {:.6} |",
            i + 1,
            w.as_f64().unwrap_or(f64::NAN),
            fz.as_f64().unwrap_or(f64::NAN)
        );
    }
    if let Some(v) = a["vehicle"].as_str() {
        let _ = writeln!(
            s,
            "\nThe modes of vehicle \"{v}\" alone: {}.",
            a["basis"].as_str().unwrap_or("")
        );
        return;
    }
    let _ = writeln!(
        s,
        "\nSolver: {}, largest backward error {}, condition estimate {}, Lanczos steps {}.",
        a["method"].as_str().unwrap_or("?"),
        f(&a["max_backward_error"]),
        f(&a["condition_estimate"]),
        a["lanczos_steps"]
    );
}

/// The first lift-off of a summary's vehicles in words: the wheel, the time and step.
fn lift_off(l: &Value) -> String {
    match l["contact"].as_str() {
        None => "none".into(),
        Some(c) => format!(
            "wheel \"{c}\" at t = {:.5} s (step {})",
            l["t_s"].as_f64().unwrap_or(f64::NAN),
            l["step"]
        ),
    }
}

/// A transient: the points' peaks and the vehicles' contact forces.
fn transient_section(s: &mut String, a: &Value) {
    let _ = writeln!(s, "{} steps of {} s.\n", a["steps"], a["dt_s"]);
    let _ = writeln!(s, "| point | max uz (m) | min uz (m) | max \\|vz\\| (m/s) | max \\|az\\| (m/s²) | max \\|M\\| (N·m) | DAF |\n|---|---|---|---|---|---|---|");
    if let Some(p) = a["points"].as_object() {
        for (n, v) in p {
            let _ = writeln!(
                s,
                "| {n} | {} | {} | {} | {} | {} | {} |",
                f(&v["uz_max_m"]),
                f(&v["uz_min_m"]),
                f(&v["vz_abs_max_m_s"]),
                f(&v["az_abs_max_m_s2"]),
                f(&v["my_abs_max_Nm"]),
                v.get("daf").map_or("–".into(), f)
            );
        }
    }
    let v = &a["vehicle"];
    if v.is_object() {
        let _ = writeln!(s, "\nVehicles ({} DOFs): largest body |az| {} m/s²; contact iterations ≤ {}, last correction ≤ {} of the wheel load; first lift-off: {}.\n", v["dofs"], f(&v["az_abs_max_m_s2"]), v["contact_iterations_max"], f(&v["contact_last_correction_max"]), lift_off(&v["first_lift_off"]));
        let _ = writeln!(
            s,
            "| contact | static (N) | max (N) | min (N) |\n|---|---|---|---|"
        );
        if let Some(c) = v["contacts"].as_object() {
            for (n, c) in c {
                let _ = writeln!(
                    s,
                    "| {n} | {} | {} | {} |",
                    f(&c["static_N"]),
                    f(&c["max_N"]),
                    f(&c["min_N"])
                );
            }
        }
    }
}

/// The EN checks of the speed sweeps, when any were made.
fn en_checks(s: &mut String, summary: &Value) {
    let sweeps: Vec<(&String, &Value)> = summary["analyses"].as_object().map_or(vec![], |m| {
        m.iter()
            .filter(|(_, a)| a["type"] == "speed_sweep")
            .collect()
    });
    if sweeps.iter().any(|(_, a)| {
        a["points"]
            .as_object()
            .is_some_and(|p| p.values().any(|v| v["checks"].is_object()))
    }) {
        let _ = writeln!(s, "\n## EN checks of the speed sweeps\n");
        let _ = writeln!(s, "EN 1990 A2.4.4.2.1: the peak deck acceleration against its limit. EN 1991-2 6.4.6.5(3): the design uses the larger of the trains' dynamic effect and Φ α LM71 (static, from the same model); this table says which governs, it is not a pass or fail.\n\n| analysis | point | max filtered \\|az\\| (m/s²) | at (km/h) | limit | acceleration | max dynamic \\|uz\\| (m) | φ′dyn | Φ₂ α LM71 (m) | governs (Φ₂) |\n|---|---|---|---|---|---|---|---|---|---|");
        for (n, a) in &sweeps {
            for (p, v) in a["points"].as_object().into_iter().flatten() {
                let c = &v["checks"];
                if !c.is_object() {
                    continue;
                }
                let yes = |b: &Value| match b.as_bool() {
                    Some(true) => "within",
                    Some(false) => "EXCEEDED",
                    None => "–",
                };
                let lm71 = &c["lm71"];
                let governs = match lm71["governs_phi2"].as_str() {
                    Some("dynamic") => "dynamic effect",
                    Some(_) => "LM71 × Φ₂",
                    None => "–",
                };
                let _ = writeln!(
                    s,
                    "| {n} | {p} | {:.4} | {} | {} | {} | {:.4e} | {:.4} | {:.4e} | {governs} |",
                    v["az_filtered_abs_max_m_s2"].as_f64().unwrap_or(f64::NAN),
                    v["speed_at_az_filtered_max_kmh"],
                    c["acceleration_limit_m_s2"],
                    yes(&c["acceleration_pass"]),
                    v["uz_abs_max_m"].as_f64().unwrap_or(f64::NAN),
                    lm71["phi_dyn_prime"].as_f64().unwrap_or(f64::NAN),
                    lm71["phi2_m"].as_f64().unwrap_or(f64::NAN),
                );
            }
        }
        let _ = writeln!(s, "\nFirst natural frequency and cut-off: {}.", sweeps.first().map_or(String::new(), |(_, a)| format!("f₁ = {:.3} Hz, f₃ = {:.3} Hz, filter {:.2} Hz; resonance speeds n₀D/i (km/h) of the first sweep: {}", a["f1_hz"].as_f64().unwrap_or(f64::NAN), a["f3_hz"].as_f64().unwrap_or(f64::NAN), a["acceleration_cutoff_hz"].as_f64().unwrap_or(f64::NAN), a["resonance_speeds_kmh"])));
    }
}

/// The run's envelope, comparison and frequency figures (in `dir`).
fn figures(s: &mut String, plots: &[(String, PathBuf)], dir: &Path) {
    for (_, png) in plots.iter().filter(|p| p.0 == "envelopes") {
        let rel = png.strip_prefix(dir).unwrap_or(png);
        let _ = writeln!(s, "\n![envelope]({})", rel.display());
    }
    let compared: Vec<_> = plots.iter().filter(|p| p.0 == "comparison").collect();
    if !compared.is_empty() {
        let _ = writeln!(s, "\n## The analyses compared\n");
        for (_, png) in compared {
            let rel = png.strip_prefix(dir).unwrap_or(png);
            let _ = writeln!(s, "![comparison]({})", rel.display());
        }
    }
    for (_, png) in plots.iter().filter(|p| p.0 == "frequencies") {
        let rel = png.strip_prefix(dir).unwrap_or(png);
        let _ = writeln!(
            s,
            "\n## Frequencies against the layer stiffness\n\n![frequencies]({})",
            rel.display()
        );
    }
}
