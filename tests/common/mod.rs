//! Helpers shared by the integration tests.
#![allow(dead_code)]

pub mod discrete_beam;
pub mod seed_tables;

use vbi::analysis::{run_one, Outcome};
use vbi::deck;

/// A deck's first lines: a 10 m simply supported beam "b" of `elements` elements,
/// section "s" with EI = 4e6 N·m² and 100 kg/m (the seed's beam, §2.5.1).
pub fn span_10m(elements: usize) -> String {
    format!(
        "[[section]]\nname = \"s\"\nEI = 4e6\nm = 100.0\n[[beam]]\nname = \"b\"\nsection = \"s\"\nlength = 10.0\nelements = {elements}\nstart = \"simply_supported\"\nend = \"simply_supported\"\n"
    )
}

/// The text of an example deck.
pub fn example(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/examples/decks/{name}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .expect("example deck")
}

/// ω (rad/s) of every modal analysis of a deck text, in deck order.
pub fn modal_omegas(text: &str) -> Vec<(String, Vec<f64>)> {
    let d = deck::parse(text, "test.toml").unwrap_or_else(|e| panic!("{e}"));
    d.analysis
        .iter()
        .map(|a| {
            let r = run_one(&d, a, None).unwrap_or_else(|e| panic!("{e}"));
            match r.outcome {
                Outcome::Modal(m) => (r.name, m.omega()),
                _ => panic!("not modal"),
            }
        })
        .collect()
}

/// A deck text with every `elements = N` set to `n`.
pub fn with_elements(text: &str, n: usize) -> String {
    text.lines()
        .map(|l| {
            if l.trim_start().starts_with("elements =") {
                format!("elements = {n}")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Standard parameter set of the seed (§2.5.1): e = EI (N m²), m = ρA (kg/m), L (m).
pub const E: f64 = 4e6;
pub const M: f64 = 100.0;
pub const L: f64 = 10.0;

/// Runs the `vbi` binary with `args`; returns (exit code, stdout, stderr).
pub fn vbi(args: &[&str]) -> (i32, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_vbi"))
        .args(args)
        .output()
        .expect("run vbi");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A fresh scratch folder for one test.
pub fn scratch(test: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("vbi-test-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Static displacements uz (m) of beam `beam` at its stations, from the first (static)
/// analysis of a deck text: (x, uz, ry).
pub fn static_uz(text: &str, beam: &str) -> Vec<(f64, f64, f64)> {
    use fe_core::{Dof, NodeDof};
    let d = deck::parse(text, "test.toml").unwrap_or_else(|e| panic!("{e}"));
    let r = run_one(&d, &d.analysis[0], None).unwrap_or_else(|e| panic!("{e}"));
    let Outcome::Static(u) = &r.outcome else {
        panic!("not static")
    };
    let b = r.built.beams.iter().find(|b| b.name == beam).unwrap();
    b.nodes
        .iter()
        .enumerate()
        .map(|(s, &n)| {
            (
                b.mesh.x[s],
                r.dofs.value(u, NodeDof::new(n, Dof::Uz)),
                r.dofs.value(u, NodeDof::new(n, Dof::Ry)),
            )
        })
        .collect()
}

/// The model part of a deck text (everything before the first `[[analysis]]`).
pub fn model_part(text: &str) -> String {
    text.split("[[analysis]]").next().unwrap().to_string()
}

/// The output folder [`run_text`] uses for `test`.
pub fn out_dir(test: &str) -> std::path::PathBuf {
    std::env::temp_dir()
        .join(format!("vbi-test-{}-{test}", std::process::id()))
        .join("out")
}

/// Writes `text` as a deck in a scratch folder and runs `vbi run` on it; returns the exit
/// code, stderr and summary.json (when written).
pub fn run_text(test: &str, text: &str) -> (i32, String, Option<serde_json::Value>) {
    let dir = scratch(test);
    let deck = dir.join("deck.toml");
    std::fs::write(&deck, text).unwrap();
    let out = out_dir(test);
    let (code, _, err) = vbi(&[
        "run",
        deck.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let summary = std::fs::read_to_string(out.join("summary.json"))
        .ok()
        .map(|s| serde_json::from_str(&s).unwrap());
    (code, err, summary)
}

/// The exact model of the seed's Ch. 3 Case 2 (identical beams, upper spring supported
/// with K and C at its ends, lower simply supported, K = 1e4 N/m²) at layer damping c.
pub fn ch3_case2_exact(c: f64) -> solvers::analytical::damped::DampedDoubleBeam {
    use solvers::analytical::double_beam::{Beam, DoubleBeam, End};
    let sp = End::Elastic { kz: 1e4, kr: 0.0 };
    let ss = End::SimplySupported;
    solvers::analytical::damped::DampedDoubleBeam {
        elastic: DoubleBeam {
            length: L,
            upper: Beam {
                ei: E,
                m: M,
                start: sp,
                end: sp,
            },
            lower: Beam {
                ei: E,
                m: M,
                start: ss,
                end: ss,
            },
            k: 1e4,
        },
        c,
        end_dashpots: [[c, c], [0.0, 0.0]],
    }
}

/// The seed's SS–SS identical double beam (standard set, layer K in N/m²) and its
/// closed-form frequencies of n = 1…99 (both branches) as hints for the exact root search.
pub fn ss_double_beam(k: f64) -> (solvers::analytical::double_beam::DoubleBeam, Vec<f64>) {
    use solvers::analytical::double_beam::{Beam, DoubleBeam, End};
    let ss = End::SimplySupported;
    let b = Beam {
        ei: E,
        m: M,
        start: ss,
        end: ss,
    };
    let hints = (1..100)
        .flat_map(|n| {
            let l4 = (n as f64 * std::f64::consts::PI / L).powi(4);
            [(l4 * E / M).sqrt(), (l4 * E / M + 2.0 * k / M).sqrt()]
        })
        .collect();
    (
        DoubleBeam {
            length: L,
            upper: b,
            lower: b,
            k,
        },
        hints,
    )
}

/// Columns of a history CSV by header name.
pub fn history(path: &std::path::Path) -> std::collections::HashMap<String, Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); header.len()];
    for l in lines {
        for (c, v) in l.split(',').enumerate() {
            cols[c].push(v.parse().unwrap());
        }
    }
    header.into_iter().zip(cols).collect()
}

/// The largest difference between two runs' histories, over the largest |value|.
pub fn history_misfit(a: &std::path::Path, b: &std::path::Path) -> f64 {
    let (ha, hb) = (history(a), history(b));
    let mut worst = 0.0f64;
    for (col, x) in &ha {
        let y = &hb[col];
        let peak = x.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
        let d = x
            .iter()
            .zip(y)
            .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
        worst = worst.max(d / peak);
    }
    worst
}

/// Runs a deck text in a scratch folder; returns (summary, output folder).
pub fn run(test: &str, text: &str) -> (serde_json::Value, std::path::PathBuf) {
    let (code, err, summary) = run_text(test, text);
    assert_eq!(code, 0, "{err}");
    (summary.expect("summary.json"), out_dir(test))
}

/// A controlled layer's output checked against its control history: at every control
/// row, the layer point `point`'s q against k(t)(w₁ − w₂) + c(t)(ẇ₁ − ẇ₂) from the
/// control history and the history points `mid_upper`, `mid_lower` of the analysis
/// `analysis` in `out`. Returns the largest misfit over the largest |q|, the rows
/// checked, the control history's k and c, and its times.
pub fn layer_force_misfit(
    out: &std::path::Path,
    analysis: &str,
    point: &str,
) -> (f64, usize, [Vec<f64>; 3]) {
    let h = history(&out.join(format!("{analysis}_history.csv")));
    let ctl = history(&out.join(format!("{analysis}_control.csv")));
    let col = |m: &std::collections::HashMap<String, Vec<f64>>, k: &str| m[k].clone();
    let (t, q) = (col(&h, "t_s"), col(&h, &format!("{point}_q_N_m")));
    let (wu, wl) = (col(&h, "mid_upper_uz_m"), col(&h, "mid_lower_uz_m"));
    let (vu, vl) = (col(&h, "mid_upper_vz_m_s"), col(&h, "mid_lower_vz_m_s"));
    let (tc, k, c) = (
        col(&ctl, "t_s"),
        col(&ctl, "layer_k_N_m2"),
        col(&ctl, "layer_c_N_s_m2"),
    );
    let scale = q.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let mut worst = 0.0f64;
    for (j, tj) in tc.iter().enumerate() {
        let i = t
            .iter()
            .position(|x| x == tj)
            .expect("a history row at each control row");
        let expect = k[j] * (wu[i] - wl[i]) + c[j] * (vu[i] - vl[i]);
        worst = worst.max((q[i] - expect).abs() / scale);
    }
    (worst, tc.len(), [k, c, tc])
}

/// The body of the `[[analysis]]` named `name` of a deck text (what follows its
/// `[[analysis]]` line, `[output]` cut off) with the layer point `q_mid` on the layer
/// `layer` at x = 5 m added.
pub fn with_layer_point(text: &str, name: &str) -> String {
    text.split("[[analysis]]")
        .skip(1)
        .find(|a| a.contains(&format!("name = \"{name}\"")))
        .unwrap()
        .split("[output]")
        .next()
        .unwrap()
        .replace(
            "points = [",
            "layer_points = [{ name = \"q_mid\", layer = \"layer\", x = 5.0 }]\npoints = [",
        )
}

/// The midspan deflection (m) of moving_force_fryba.toml's beam (L = 10 m, EI = 4e6
/// N·m², 100 kg/m) under P = −10 kN moving at v (m/s), at t (s), by Frýba 1999, Eq. 1.29
/// (undamped): w(x,t) = w₀ Σ_j [sin jΩt − (α/j) sin ω_j t] sin(jπx/L) / (j²(j² − α²)),
/// w₀ = 2PL³/(π⁴EI), Ω = πv/L, ω_j = j²ω₁, α = Ω/ω₁, 0 ≤ t ≤ L/v; 399 terms.
pub fn fryba_series(v: f64, t: f64) -> f64 {
    let (p, l, ei, m): (f64, f64, f64, f64) = (-1e4, 10.0, 4e6, 100.0);
    let pi = std::f64::consts::PI;
    let w1 = (pi / l).powi(2) * (ei / m).sqrt();
    let (big, w0) = (pi * v / l, 2.0 * p * l.powi(3) / (pi.powi(4) * ei));
    let alpha = big / w1;
    (1..400)
        .map(|j| {
            let j = j as f64;
            (((j * big * t).sin() - alpha / j * (j * j * w1 * t).sin()) * (j * pi / 2.0).sin())
                / (j * j * (j * j - alpha * alpha))
        })
        .sum::<f64>()
        * w0
}
