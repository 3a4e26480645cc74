//! Transient analyses against analytical solutions (issue 4): a moving force on a simply
//! supported beam (Frýba's series), and the harmonic midspan force on the SS–SS double
//! beam (the exact modal solution of seed Eq. 2-37).

mod common;
use common::*;

/// The midspan deflection (m) of the example deck's beam under P = −10 kN moving at v
/// (m/s): Frýba's series ([`fryba_series`]).
fn fryba_midspan(v: f64) -> impl Fn(f64) -> f64 {
    move |t: f64| fryba_series(v, t)
}

/// The largest |w − series| of a history's midspan deflection over the crossing of the
/// 10 m beam at v (m/s), and the history's peak |w|.
fn crossing_misfit(
    h: &std::collections::HashMap<String, Vec<f64>>,
    series: &dyn Fn(f64) -> f64,
    v: f64,
) -> (f64, f64) {
    let (t, w) = (&h["t_s"], &h["mid_uz_m"]);
    let peak = w.iter().map(|x| x.abs()).fold(0.0, f64::max);
    let err = t
        .iter()
        .zip(w)
        .filter(|(t, _)| **t <= 10.0 / v)
        .map(|(t, w)| (w - series(*t)).abs())
        .fold(0.0, f64::max);
    (err, peak)
}

#[test]
fn moving_force_matches_frybas_series_within_half_a_percent() {
    // Frýba 1999, Eq. 1.29 (`fryba_midspan`). FE: 40 elements, Newmark average, Δt = 1e-4 s. Tolerance 0.5 % of the peak (issue 4).
    let (s, out) = run("fryba", &example("moving_force_fryba.toml"));
    let (p, l, ei): (f64, f64, f64) = (-1e4, 10.0, 4e6);
    for (name, v) in [("v10", 10.0), ("v30", 30.0), ("v50", 50.0)] {
        let h = history(&out.join(format!("{name}_history.csv")));
        let (err, peak) = crossing_misfit(&h, &fryba_midspan(v), v);
        assert!(
            err < 5e-3 * peak,
            "{name}: max error {err:e} of peak {peak:e}"
        );
        // DAF against the quasi-static crossing, whose peak is PL³/48EI (nodally exact);
        // sampled at the steps, the force passes within δ = vΔt/2 of midspan, and
        // w(L/2 − δ)/w(L/2) = 1 − 12(δ/L)² + …, so the relative error is below 3(vΔt/L)²
        let pt = &s["analyses"][name]["points"]["mid"];
        let st = pt["static_uz_abs_max_m"].as_f64().unwrap();
        let exact = (p * l.powi(3) / (48.0 * ei)).abs();
        assert!(
            (st - exact).abs() <= 3.0 * (v * 1e-4 / l).powi(2) * exact + 1e-12 * exact,
            "{st} vs {exact}"
        );
        let daf = pt["daf"].as_f64().unwrap();
        assert!((daf - pt["uz_abs_max_m"].as_f64().unwrap() / st).abs() < 1e-12);
        assert!(daf > 1.0);
    }
}

#[test]
fn harmonic_midspan_force_on_the_double_beam_matches_the_exact_modal_solution() {
    // seed §2.5.2: f₁ = 10 000 sin(37.68 t) N at midspan of the upper beam, SS–SS, K = 1e5,
    // 2 s from rest. Exact: Eq. 2-37 over the exact modes below 20 000 rad/s (hinted by the
    // closed form so that close pairs separate). Tolerance 0.5 % of each beam's peak.
    use solvers::analytical::double_beam::harmonic_point_response;
    let (s, out) = run("forced", &example("ch2_forced_ss.toml"));
    let (db, hints) = ss_double_beam(1e5);
    let modes = db.modes(&db.natural_frequencies(20_000.0, &hints).unwrap());
    let h = history(&out.join("forced_history.csv"));
    for (beam, col) in [(0usize, "mid_upper_uz_m"), (1, "mid_lower_uz_m")] {
        let w = &h[col];
        let peak = w.iter().map(|x| x.abs()).fold(0.0, f64::max);
        let err = h["t_s"]
            .iter()
            .zip(w)
            .map(|(t, w)| {
                (w - harmonic_point_response(&modes, 1e4, (0, 5.0), (beam, 5.0), 37.68, Some(*t)))
                    .abs()
            })
            .fold(0.0, f64::max);
        assert!(
            err < 5e-3 * peak,
            "{col}: max error {err:e} of peak {peak:e}"
        );
        let reported = s["analyses"]["forced"]["points"][col.trim_end_matches("_uz_m")]
            ["uz_abs_max_m"]
            .as_f64()
            .unwrap();
        assert!(reported >= peak, "peaks use every step, the CSV every 10th");
    }
}

#[test]
fn a_divergent_run_names_step_and_time_and_keeps_its_history() {
    // Newmark with β = 1e-6 is only conditionally stable: with Δt = 1e-3 s the stiffest
    // modes of a 100-element beam grow without bound
    let text = example("moving_force_fryba.toml")
        .split("[[analysis]]")
        .next()
        .unwrap()
        .replace("elements = 40", "elements = 100")
        .to_string()
        + "[[analysis]]\nname = \"bad\"\ntype = \"transient\"\ndt = 1e-3\nduration = 1.0\nbeta = 1e-6\npoints = [{ name = \"mid\", beam = \"beam\", x = 5.0 }]\n";
    let (code, err, summary) = run_text("diverge", &text);
    assert_eq!(code, 6, "divergence has its own exit status: {err}");
    assert!(
        (err.contains("not finite at step") || err.contains("diverged at step"))
            && err.contains("t = "),
        "{err}"
    );
    let s = summary.unwrap();
    assert!(s["analyses"]["bad"]["error"]
        .as_str()
        .unwrap()
        .contains("diverged"));
    let dir = std::env::temp_dir().join(format!(
        "vbi-test-{}-diverge/out/bad_history.csv",
        std::process::id()
    ));
    let h = history(&dir);
    assert!(h["t_s"].len() > 1 && h["mid_uz_m"].iter().all(|v| v.is_finite()));
}

#[test]
fn negative_numerical_damping_is_stopped_by_the_energy_bound() {
    // issue 25: Newmark γ = 0.45 on the seed's forced double beam (Δt = 1e-3 s) ran to
    // |u| = 1e65 m with exit 0 and no warning. The structure's energy is now held against
    // the energy its initial state and the loads supplied: the run stops with exit 6 at
    // an evaluation (every 100 steps), its history up to there written and finite.
    let text = example("ch2_forced_ss.toml").replace("dt = 1e-4 ", "dt = 1e-3\ngamma = 0.45 ");
    let (code, err, summary) = run_text("gamma_045", &text);
    assert_eq!(code, 6, "{err}");
    assert!(
        err.contains("diverged at step") && err.contains("energy grew to"),
        "{err}"
    );
    let s = summary.unwrap();
    assert!(s["analyses"]["forced"]["error"]
        .as_str()
        .unwrap()
        .contains("unstable"));
    let h = history(&out_dir("gamma_045").join("forced_history.csv"));
    let uz = &h["mid_upper_uz_m"];
    assert!(
        uz.len() > 1 && uz.iter().all(|v| v.is_finite() && v.abs() < 1.0),
        "{uz:?}"
    );
}

#[test]
fn modal_superposition_agrees_with_direct_integration_on_the_double_beam() {
    // issue 4: the seed §2.5.2 case by direct integration (Newmark) and by modal
    // superposition (40 modes, exact per-step integration, static correction) agree within
    // 0.5 % of each beam's peak midspan displacement over 2 s; without the static
    // correction 40 modes still agree (the point load's omitted modes are quasi-static)
    let base = example("ch2_forced_ss.toml");
    let (_, direct) = run("modal-direct", &base);
    let hd = history(&direct.join("forced_history.csv"));
    for (test, extra) in [
        (
            "modal-corr",
            "integrator = \"modal\"\nmodes = 40\nstatic_correction = true\n",
        ),
        ("modal-plain", "integrator = \"modal\"\nmodes = 40\n"),
    ] {
        let text = base.replace(
            "type = \"transient\"\n",
            &format!("type = \"transient\"\n{extra}"),
        );
        let (_, out) = run(test, &text);
        let hm = history(&out.join("forced_history.csv"));
        for col in ["mid_upper_uz_m", "mid_lower_uz_m"] {
            let peak = hd[col].iter().map(|x| x.abs()).fold(0.0, f64::max);
            let err = hd[col]
                .iter()
                .zip(&hm[col])
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(
                err < 5e-3 * peak,
                "{test} {col}: max difference {err:e} of peak {peak:e}"
            );
        }
    }
}

#[test]
fn modal_superposition_rejects_element_dashpots() {
    let text = example("ch2_forced_ss.toml")
        .replace("k = 1e5         # N/m^2", "k = 1e5\nc = 100.0")
        .replace(
            "type = \"transient\"\n",
            "type = \"transient\"\nintegrator = \"modal\"\nmodes = 10\n",
        );
    let (code, err, _) = run_text("modal-dashpot", &text);
    assert_eq!(code, 3, "{err}");
    assert!(err.contains("non-proportional damping"), "{err}");
}

#[test]
fn bending_moment_output_tends_to_the_static_moment() {
    // SS beam, P = −10 kN at midspan ramped on over 1 s, heavily damped (ζ = 0.7 at
    // 3.14 and 30 Hz): after 4 s the response is static to well below 1e-4, and the Hermite
    // elements are exact for a nodal point load, so M(L/2) = |P|L/4 = 25 kN·m (sagging:
    // w'' > 0 under a downward load) to 1e-4; a quarter point, |P|L/8, to 1e-4 as well
    let text = r#"
[[section]]
name = "s"
EI = 4e6
m = 100
[[beam]]
name = "beam"
section = "s"
length = 10.0
elements = 40
start = "simply_supported"
end = "simply_supported"
[[load]]
type = "point"
beam = "beam"
x = 5.0
fz = -1e4
time = { type = "table", t = [0.0, 1.0], value = [0.0, 1.0] }
[[analysis]]
name = "ramp"
type = "transient"
dt = 1e-3
duration = 4.0
rayleigh = { f1_hz = 3.14, zeta1 = 0.7, f2_hz = 30.0, zeta2 = 0.7 }
points = [{ name = "mid", beam = "beam", x = 5.0 }, { name = "quarter", beam = "beam", x = 2.5 }]
"#;
    let (s, out) = run("moment", text);
    let h = history(&out.join("ramp_history.csv"));
    let last = |c: &str| *h[c].last().unwrap();
    assert!(
        (last("mid_my_Nm") - 25_000.0).abs() < 1e-4 * 25_000.0,
        "{}",
        last("mid_my_Nm")
    );
    assert!(
        (last("quarter_my_Nm") - 12_500.0).abs() < 1e-4 * 12_500.0,
        "{}",
        last("quarter_my_Nm")
    );
    assert!(
        s["analyses"]["ramp"]["points"]["mid"]["my_abs_max_Nm"]
            .as_f64()
            .unwrap()
            >= 25_000.0 * (1.0 - 1e-4)
    );
}

#[test]
fn layer_force_output_tends_to_the_static_layer_force() {
    // SS–SS identical double beam (seed Case 1, K = 1e5), q = −10 kN/m on the upper beam
    // ramped on over 1 s and damped (ζ = 0.7): at 4 s the layer force per length at midspan
    // is K·d(L/2), d = w₁ − w₂ = Σ_odd 4q/(nπ) sin(nπ/2)/(e(nπ/L)⁴ + 2K) (statics test), to 1e-4
    let text = model_part(&example("ch2_case1.toml"))
        + r#"
[[load]]
type = "distributed"
beam = "upper"
q = -1e4
time = { type = "table", t = [0.0, 1.0], value = [0.0, 1.0] }
[[analysis]]
name = "ramp"
type = "transient"
dt = 1e-3
duration = 4.0
rayleigh = { f1_hz = 3.14, zeta1 = 0.7, f2_hz = 30.0, zeta2 = 0.7 }
layers = { layer = { k = 1e5 } }
layer_points = [{ name = "mid", layer = "layer", x = 5.0 }]
"#;
    let (s, out) = run("layer-force", &text);
    let h = history(&out.join("ramp_history.csv"));
    let q = *h["mid_q_N_m"].last().unwrap();
    let pi = std::f64::consts::PI;
    let d: f64 = (0..4000)
        .map(|i| (2 * i + 1) as f64)
        .map(|n| 4.0 * -1e4 / (n * pi) * (n * pi / 2.0).sin() / (E * (n * pi / L).powi(4) + 2e5))
        .sum();
    let exact = 1e5 * d;
    assert!((q - exact).abs() < 1e-4 * exact.abs(), "{q} vs {exact}");
    assert!(
        s["analyses"]["ramp"]["layer_points"]["mid"]["q_abs_max_N_m"]
            .as_f64()
            .unwrap()
            >= q.abs() * (1.0 - 1e-9)
    );
}

#[test]
fn suddenly_applied_distributed_load_matches_the_exact_duhamel_solution() {
    // issue 3 (Eqs. 2-31 … 2-36): q = −10 kN/m on [2, 7] m of the upper beam from t = 0,
    // SS–SS double beam (K = 1e5), 1 s. Exact: Duhamel integral over the exact modes below
    // 20 000 rad/s (closed-form hints separate the pairs); FE: 100 elements, Newmark,
    // Δt = 1e-4 s. Agreement within 0.5 % of each beam's peak at midspan (the load's step
    // excites high modes, which Newmark's period error slightly detunes).
    use solvers::analytical::double_beam::{duhamel_response, SpatialLoad};
    let text = model_part(&example("ch2_forced_ss.toml"))
        + "[[analysis]]\nname = \"step\"\ntype = \"transient\"\ndt = 1e-4\nduration = 1.0\npoints = [{ name = \"u\", beam = \"upper\", x = 5.0 }, { name = \"l\", beam = \"lower\", x = 5.0 }]\n";
    let text = text.replace(
        "[[load]]\ntype = \"point\"\nbeam = \"upper\"\nx = 5.0         # m\nfz = 1e4        # N (amplitude)\ntime = { type = \"harmonic\", omega = 37.68 }   # rad/s\n",
        "[[load]]\ntype = \"distributed\"\nbeam = \"upper\"\nq = -1e4\nfrom = 2.0\nto = 7.0\n",
    );
    assert!(text.contains("type = \"distributed\""), "deck edit");
    let (_, out) = run("duhamel", &text);
    let h = history(&out.join("step_history.csv"));
    let (db, hints) = ss_double_beam(1e5);
    let modes = db.modes(&db.natural_frequencies(20_000.0, &hints).unwrap());
    let load = SpatialLoad::Distributed {
        beam: 0,
        from: 2.0,
        to: 7.0,
        q: -1e4,
    };
    for (beam, col) in [(0usize, "u_uz_m"), (1, "l_uz_m")] {
        let exact = duhamel_response(&modes, load, |_| 1.0, (beam, 5.0), 1e-4, 10_000);
        let fe = &h[col];
        let peak = exact.iter().map(|x| x.abs()).fold(0.0, f64::max);
        let err = fe
            .iter()
            .zip(&exact)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            err < 5e-3 * peak,
            "{col}: max error {err:e} of peak {peak:e}"
        );
    }
    // the harmonic point load through the same Duhamel recurrence equals the closed form
    // Eq. 2-37 up to the linear interpolation of sin Ωt, whose error is at most (ΩΔt)²/8 of
    // the amplitude; allowing for a dynamic amplification below 8, (ΩΔt)² = 1.4e-5 of the
    // peak (observed 1.1e-6)
    use solvers::analytical::double_beam::harmonic_point_response;
    let pt = SpatialLoad::Point {
        beam: 0,
        x: 5.0,
        f: 1e4,
    };
    let d = duhamel_response(&modes, pt, |t| (37.68 * t).sin(), (1, 5.0), 1e-4, 20_000);
    let peak = d.iter().map(|x| x.abs()).fold(0.0, f64::max);
    for (i, w) in d.iter().enumerate().step_by(97) {
        let c = harmonic_point_response(
            &modes,
            1e4,
            (0, 5.0),
            (1, 5.0),
            37.68,
            Some(i as f64 * 1e-4),
        );
        assert!(
            (w - c).abs() < (37.68f64 * 1e-4).powi(2) * peak,
            "t = {}: {w} vs {c}",
            i as f64 * 1e-4
        );
    }
}

#[test]
fn viscoelastic_forced_response_matches_the_exact_complex_modal_solution() {
    // issue 3: Ch. 3 Case 2 (K = 1e4, C = 100, end dashpots C), f = −10 kN sin(30 t) at
    // midspan of the upper beam, 2 s from rest. Exact: complex-modal solution on the 80
    // lowest exact undamped modes with the full modal damping matrix; FE: direct
    // Newmark integration, 100 elements, Δt = 1e-4 s, consistent layer damping. Within
    // 0.5 % of each beam's peak at midspan.
    use solvers::analytical::damped::complex_modal_response;
    use solvers::analytical::double_beam::SpatialLoad;
    let text = model_part(&example("ch3_frf_case2.toml")).replace(
        "fz = -1e4       # N (amplitude)\n",
        "fz = -1e4\ntime = { type = \"harmonic\", omega = 30.0 }\n",
    ) + "[[analysis]]\nname = \"visco\"\ntype = \"transient\"\ndt = 1e-4\nduration = 2.0\npoints = [{ name = \"u\", beam = \"upper\", x = 5.0 }, { name = \"l\", beam = \"lower\", x = 5.0 }]\n";
    assert!(text.contains("omega = 30.0"), "deck edit");
    let (_, out) = run("visco", &text);
    let h = history(&out.join("visco_history.csv"));
    let exact = ch3_case2_exact(100.0);
    // the FE frequencies (80 modes, Lanczos) as hints for the exact root search, which must
    // then find exactly 80 roots below the midpoint of FE modes 80 and 81
    let fe_modes = modal_omegas(
        &(model_part(&example("ch3_frf_case2.toml"))
            + "[[analysis]]\nname = \"m\"\ntype = \"modal\"\nmodes = 81\n"),
    );
    let hints = &fe_modes[0].1;
    let cut = 0.5 * (hints[79] + hints[80]);
    let roots = exact.elastic.natural_frequencies(cut, hints).unwrap();
    assert_eq!(roots.len(), 80, "exact root count below the cut");
    let modes = exact.elastic.modes(&roots);
    let load = SpatialLoad::Point {
        beam: 0,
        x: 5.0,
        f: -1e4,
    };
    for (beam, col) in [(0usize, "u_uz_m"), (1, "l_uz_m")] {
        let w = complex_modal_response(
            &exact,
            &modes,
            load,
            |t| (30.0 * t).sin(),
            (beam, 5.0),
            1e-4,
            20_000,
        )
        .unwrap();
        let fe = &h[col];
        let peak = w.iter().map(|x| x.abs()).fold(0.0, f64::max);
        let err = fe
            .iter()
            .zip(&w)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            err < 5e-3 * peak,
            "{col}: max error {err:e} of peak {peak:e}"
        );
    }
}

#[test]
fn loads_the_time_step_cannot_follow_are_flagged() {
    // issue 25, D22: a load at 3e8 m/s that is never applied and Ω = 1e300 ran in silence
    let dir = scratch("meaningless_loads");
    let cases = [
        (
            "ch2_forced_ss.toml",
            "omega = 37.68 }",
            "omega = 1e300 }",
            "beyond the Nyquist limit it is aliased",
        ),
        (
            "moving_force_fryba.toml",
            "speed = 10.0    # m/s\n",
            "speed = 3e8    # m/s\n",
            "they are hardly applied",
        ),
    ];
    for (deck, from, to, says) in cases {
        let text = example(deck);
        assert!(text.contains(from), "{deck}");
        let path = dir.join(deck);
        std::fs::write(&path, text.replacen(from, to, 2)).unwrap();
        let out = dir.join(deck.trim_end_matches(".toml"));
        let (code, _, err) = vbi(&[
            "run",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{err}");
        assert!(
            err.contains("warning: analysis") && err.contains(says),
            "{deck}: {err}"
        );
    }
}

/// A 10 m simply supported beam (40 elements) with `extra` deck text and a transient of
/// 0.5 s (dt = 1e-3 s) writing the midspan history.
fn beam_on_supports(extra: &str) -> String {
    format!(
        "[[section]]\nname = \"s\"\nEI = 4e6\nm = 100\n[[beam]]\nname = \"beam\"\nsection = \"s\"\nlength = 10.0\nelements = 40\nstart = \"simply_supported\"\nend = \"simply_supported\"\n{extra}\n[[analysis]]\nname = \"t\"\ntype = \"transient\"\ndt = 1e-3\nduration = 0.5\nspeed = 20.0\npoints = [{{ name = \"mid\", beam = \"beam\", x = 5.0 }}, {{ name = \"q\", beam = \"beam\", x = 2.5 }}]\n"
    )
}

#[test]
fn a_tensionless_support_that_lifts_off_carries_nothing() {
    // issue 19 (a nonlinear element under moving loads): a tensionless midspan support
    // under a suddenly applied upward midspan force stays stretched (every mode's
    // 1 − cos ω t ≥ 0), so the beam moves as if the support were not there: the Newton
    // run equals the run without it (1e-9 of each peak)
    let load = "[[load]]\ntype = \"point\"\nbeam = \"beam\"\nx = 5.0\nfz = 1e4\n";
    let support = "[[spring]]\nbeam = \"beam\"\nx = 5.0\nk = 1e8\nk_tension = 0.0\n";
    let (s_free, free) = run("lift_free", &beam_on_supports(load));
    let (s, lifted) = run("lift_off", &beam_on_supports(&(load.to_string() + support)));
    let misfit = history_misfit(&free.join("t_history.csv"), &lifted.join("t_history.csv"));
    assert!(misfit < 1e-9, "{misfit:e}");
    // Newton convergence is reported: every step solved, the branch switch corrected,
    // each step converged to the 1e-10 tolerance; a linear model reports no Newton
    let n = &s["analyses"]["t"]["newton"];
    assert_eq!(n["steps"], 500, "{n}");
    assert!(n["iterations_max"].as_u64().unwrap() >= 1, "{n}");
    assert!(
        n["converged_residual_max"].as_f64().unwrap() <= 1e-10,
        "{n}"
    );
    assert!(s_free["analyses"]["t"].get("newton").is_none());
    // pressed down instead, the support holds: midspan nearly still (k = 1e8 N/m)
    let down = load.replace("fz = 1e4", "fz = -1e4");
    let (s, _) = run("lift_held", &beam_on_supports(&(down + support)));
    let w = s["analyses"]["t"]["points"]["mid"]["uz_abs_max_m"]
        .as_f64()
        .unwrap();
    assert!(w < 2.0 * 1e4 / 1e8, "{w:e}");
}

#[test]
fn tensionless_pads_that_stay_compressed_give_the_linear_run() {
    // a row of ground pads every 0.25 m under the beam's weight (−5 kN/m, ramped up over
    // 0.1 s, about 5 periods of the beam on its pads, so it hardly rings) and a 20 m/s
    // moving force of 10 kN: every pad stays compressed, so the tensionless pads (Newton
    // iterations) give the linear pads' history within 1e-9
    let parts = "[[load]]\ntype = \"distributed\"\nbeam = \"beam\"\nq = -5e3\ntime = { type = \"table\", t = [0.0, 0.1], value = [0.0, 1.0] }\n[[load]]\ntype = \"moving\"\nbeam = \"beam\"\nfz = -1e4\nspeed = 20.0\n[[spring]]\nbeam = \"beam\"\nx = 0.25\nx_end = 9.75\nspacing = 0.25\nk = 2e6\n";
    let (_, linear) = run("pads_linear", &beam_on_supports(parts));
    let (_, tensionless) = run(
        "pads_tensionless",
        &beam_on_supports(&parts.replace("k = 2e6\n", "k = 2e6\nk_tension = 0.0\n")),
    );
    let misfit = history_misfit(
        &linear.join("t_history.csv"),
        &tensionless.join("t_history.csv"),
    );
    assert!(misfit < 1e-9, "{misfit:e}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(tensionless.join("summary.json")).unwrap())
            .unwrap();
    let n = &s["analyses"]["t"]["newton"];
    assert_eq!(
        (n["steps"].as_u64(), n["iterations_total"].as_u64()),
        (Some(500), Some(0)),
        "{n}"
    );
    // linear statics refuses a solution that stretches a tensionless pad (the beam's
    // weight turned upward)
    let up = beam_on_supports(
        "[[load]]\ntype = \"distributed\"\nbeam = \"beam\"\nq = 5e3\n[[spring]]\nbeam = \"beam\"\nx = 0.25\nx_end = 9.75\nspacing = 0.25\nk = 2e6\nk_tension = 0.0\n",
    ) + "[[analysis]]\nname = \"s\"\ntype = \"static\"\n";
    let (code, err, _) = run_text("pads_static_up", &up);
    assert_eq!(code, 3, "{err}");
    assert!(err.contains("k_tension"), "{err}");
}

#[test]
fn translational_lumping_crosses_as_the_series_says() {
    // the moving force of Frýba's series (the test above) on the beam with
    // mass = "translational" (rotations massless: M singular, a₀ on the DOFs with mass):
    // at 30 m/s the midspan history within 1e-4 of the peak from 20 elements on, ten
    // times closer than HRZ lumping at 20
    let misfit = |mass: &str, elements: usize| {
        let deck = example("moving_force_fryba.toml").replace(
            "elements = 40 ",
            &format!("mass = \"{mass}\"\nelements = {elements} "),
        );
        let (_, out) = run(&format!("fryba_{mass}_{elements}"), &deck);
        let h = history(&out.join("v30_history.csv"));
        let (err, peak) = crossing_misfit(&h, &fryba_midspan(30.0), 30.0);
        err / peak
    };
    // measured (2-core VM): translational 1.5e-4, 2.8e-5, 1.5e-5 of the peak at 10, 20,
    // 40 elements; consistent 1.3e-4, 4.7e-6, 1.3e-5 (the floor of Δt = 1e-4 s and the
    // sampling); HRZ ("lumped") 3.6e-3, 9.7e-4, 2.6e-4, its O(h²)
    for n in [20, 40] {
        let e = misfit("translational", n);
        assert!(e < 1e-4, "{n} elements: misfit {e:e} of the peak");
    }
    assert!(misfit("translational", 20) < 0.1 * misfit("lumped", 20));
}

#[test]
fn modal_superposition_runs_with_every_mode_of_a_small_model() {
    // issue 20: all modes of a small model (the forced double beam at 4 elements per
    // beam: 16 DOFs, the dense solver's every eigenpair). With the complete basis the
    // static correction's residual flexibility K⁻¹ − Σ φφᵀ/ω² vanishes, so the runs with
    // and without it agree to round-off (1e-9 of the peak), and both agree with Newmark
    // on the same model within 0.5 % of the peak (Newmark's period error, Δt of the deck)
    let base = with_elements(&example("ch2_forced_ss.toml"), 4);
    let (_, direct) = run("all-modes-direct", &base);
    let hd = history(&direct.join("forced_history.csv"));
    let modal = |test: &str, extra: &str| {
        let text = base.replace(
            "type = \"transient\"\n",
            &format!("type = \"transient\"\nintegrator = \"modal\"\nmodes = 16\n{extra}"),
        );
        let (s, out) = run(test, &text);
        assert_eq!(s["analyses"]["forced"]["model"]["dofs"], 16, "every mode");
        history(&out.join("forced_history.csv"))
    };
    let plain = modal("all-modes-plain", "");
    let corrected = modal("all-modes-corrected", "static_correction = true\n");
    for col in ["mid_upper_uz_m", "mid_lower_uz_m"] {
        let peak = hd[col].iter().map(|x| x.abs()).fold(0.0, f64::max);
        let diff = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max)
        };
        let corr = diff(&plain[col], &corrected[col]);
        assert!(
            corr <= 1e-9 * peak,
            "{col}: correction {corr:e} of {peak:e}"
        );
        let err = diff(&hd[col], &plain[col]);
        assert!(err < 5e-3 * peak, "{col}: {err:e} of peak {peak:e}");
    }
}
