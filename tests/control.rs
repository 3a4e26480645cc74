//! Control of the layer (issue 8): the seed's Chapter 4 and 5 cases run from the example
//! decks with no control, active IMSC + LQR, the semi-active layer and an on–off layer;
//! the seed's qualitative findings as assertions, the device limits over whole runs.

mod common;
use common::*;

/// Peak |uz| (m) at a point of an analysis.
fn peak(s: &serde_json::Value, analysis: &str, point: &str) -> f64 {
    s["analyses"][analysis]["points"][point]["uz_abs_max_m"]
        .as_f64()
        .unwrap()
}

#[test]
fn control_cases_of_chapters_4_and_5_reduce_the_response_as_the_seed_reports() {
    // seed §4.6 / §5.6: active control reduces both beams' response in every case;
    // semi-active lies between uncontrolled and active. vbi agrees except for the upper
    // beam of Case 3 under active control, which rises (+11 % in Ch. 4, +20 % in Ch. 5)
    // while the lower beam falls by 29 % / 23 %: the actuator only acts between the beams,
    // the upper (clamped) beam's midspan motion is carried by the in-phase mode 1 that
    // it cannot control, and the forces for modes 3 and 4 spill into it (the shapes
    // φ₁ − φ₂ are not modally orthogonal; the seed's modal solution drops this
    // coupling, digest §4.4). See docs/control.md.
    for ch in [4, 5] {
        for case in [1, 2, 3] {
            let name = format!("ch{ch}_case{case}");
            let (s, _) = run(&name, &example(&format!("{name}.toml")));
            for beam in ["mid_upper", "mid_lower"] {
                let (u, a, sa) = (
                    peak(&s, "uncontrolled", beam),
                    peak(&s, "active", beam),
                    peak(&s, "semi_active", beam),
                );
                if case == 3 && beam == "mid_upper" {
                    assert!(
                        a > u,
                        "{name} {beam}: the documented exception changed: {a} vs {u}"
                    );
                } else {
                    assert!(
                        a < u,
                        "{name} {beam}: active {a} not below uncontrolled {u}"
                    );
                }
                assert!(
                    u.min(a) <= sa && sa <= u.max(a),
                    "{name} {beam}: semi-active {sa} not between uncontrolled {u} and active {a}"
                );
            }
            // Case 1: the resonance of the upper beam is eliminated (peak down by > 75 %)
            if case == 1 {
                let (u, a, sa) = (
                    peak(&s, "uncontrolled", "mid_upper"),
                    peak(&s, "active", "mid_upper"),
                    peak(&s, "semi_active", "mid_upper"),
                );
                assert!(a < 0.25 * u && sa < 0.75 * u, "{name}: {u} {a} {sa}");
            }
        }
    }
}

#[test]
fn the_semi_active_and_on_off_layers_stay_within_their_limits_over_a_whole_run() {
    // K ∈ [7e4, 1.4e5], C ∈ [C_min, C_max] and I ∈ [0, I_m] at every step (issue 8),
    // checked on the control history (every 4th step) and on the run's extremes
    for (name, cmin, cmax) in [("ch4_case1", 0.0, 0.0), ("ch5_case2", 35.0, 70.0)] {
        let (s, out) = run(&format!("{name}_limits"), &example(&format!("{name}.toml")));
        for a in ["semi_active", "on_off"] {
            let c = &s["analyses"][a]["control"];
            let range = |k: &str| c[k].as_f64().unwrap();
            assert!(
                range("layer_k_min_N_m2") >= 7e4 && range("layer_k_max_N_m2") <= 1.4e5,
                "{c}"
            );
            assert!(
                range("layer_c_min_N_s_m2") >= cmin && range("layer_c_max_N_s_m2") <= cmax,
                "{c}"
            );
            assert!(
                range("current_min_A") >= 0.0 && range("current_max_A") <= 1.0,
                "{c}"
            );
            let h = history(&out.join(format!("{a}_control.csv")));
            assert!(h["layer_k_N_m2"].iter().all(|k| (7e4..=1.4e5).contains(k)));
            assert!(h["layer_c_N_s_m2"]
                .iter()
                .all(|k| (cmin..=cmax).contains(k)));
            assert!(h["current_A"].iter().all(|i| (0.0..=1.0).contains(i)));
            // K and C follow the current (seed Eq. 5-22): K = K_min + I (K_max − K_min)
            for (k, i) in h["layer_k_N_m2"].iter().zip(&h["current_A"]) {
                assert!((k - (7e4 + i * 7e4)).abs() < 1e-6, "{k} {i}");
            }
        }
        // the seed's default current I₀/I_m = 3/7 (digest §5.4)
        let i0 = s["analyses"]["semi_active"]["control"]["nominal"]["current_A"]
            .as_f64()
            .unwrap();
        assert!((i0 - 3.0 / 7.0).abs() < 1e-12);
    }
}

#[test]
fn bad_controllers_give_clear_errors() {
    let base = example("ch5_case1.toml");
    for (name, text, key, msg) in [
        (
            "k_range",
            base.replacen("k_min = 7e4 ", "k_min = 1.2e5 ", 1),
            "controller[1].k_min",
            "expected 0 ≤ k_min ≤ the layer's k = 100000 ≤ k_max",
        ),
        (
            "no_weight",
            base.replacen("alpha = 1e3\n", "", 1),
            "controller[0].alpha",
            "needs the LQR weight `alpha`",
        ),
        (
            "unknown",
            base.replacen("controller = \"semi\"", "controller = \"smart\"", 1),
            "analysis[2].controller",
            "expected the name of a [[controller]], found \"smart\"",
        ),
        (
            "matrix_change_of_no_layer",
            base.replacen(
                "controller = \"active\"",
                "controller = \"active\"\nlayer_change = \"matrix\"",
                1,
            ),
            "analysis[1].layer_change",
            "the active controller changes no layer",
        ),
        (
            "matrix_change_without_controller",
            base.replacen(
                "name = \"uncontrolled\"",
                "name = \"uncontrolled\"\nlayer_change = \"matrix\"",
                1,
            ),
            "analysis[0].layer_change",
            "applies to an analysis with a `controller`",
        ),
        (
            "current_mismatch",
            base.replacen("c_min = 70 ", "c_min = 80 ", 1),
            "controller[1]",
            "must sit at the same current",
        ),
    ] {
        let (code, err, _) = run_text(name, &text);
        assert_eq!(code, 2, "{name}: {err}");
        assert!(err.contains(key) && err.contains(msg), "{name}: {err}");
    }
}

#[test]
fn the_layer_current_follows_its_command_with_the_response_lag() {
    // response_time τ: the coil current obeys dI/dt = (I_cmd − I)/τ, exact for a command
    // held over a step: I_{n+1} − I_cmd = q (I_n − I_cmd) with q = e^{−Δt/τ}. The on–off
    // law commands either 0 or I_m = 1, so every step must satisfy one of the two
    // recurrences (to 1e-12), and both must occur; without the lag the current jumps
    // between the two limits.
    let tau = 0.02;
    let text = example("ch5_case1.toml")
        .replacen(
            "name = \"on_off\"\ntype = \"on_off\"",
            &format!("name = \"on_off\"\ntype = \"on_off\"\nresponse_time = {tau}   # s"),
            1,
        )
        .replace("output_every = 4", "output_every = 1");
    let (s, out) = run("response_lag", &text);
    let dt = s["analyses"]["on_off"]["dt_s"].as_f64().unwrap();
    let q = (-dt / tau).exp();
    let i = &history(&out.join("on_off_control.csv"))["current_A"];
    let (mut up, mut down) = (0, 0);
    for w in i.windows(2) {
        let towards_max = ((1.0 - w[1]) - q * (1.0 - w[0])).abs() < 1e-12;
        let towards_zero = (w[1] - q * w[0]).abs() < 1e-12;
        assert!(towards_max || towards_zero, "{} → {}", w[0], w[1]);
        up += towards_max as usize;
        down += towards_zero as usize;
    }
    assert!(up > 100 && down > 100, "{up} {down}");
    assert!(i.iter().all(|x| (0.0..=1.0).contains(x)));
    // a controller whose actuator is a force has no current to lag
    let bad = example("ch5_case1.toml").replacen(
        "name = \"active\"\ntype = \"active_modal_lqr\"",
        "name = \"active\"\ntype = \"active_modal_lqr\"\nresponse_time = 0.01",
        1,
    );
    let (code, err, _) = run_text("response_lag_active", &bad);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("controller[0].response_time")
            && err.contains("not to an active actuator force"),
        "{err}"
    );
}

#[test]
fn a_switching_layer_that_pumps_energy_in_is_stopped_with_its_energy_balance() {
    // issue 25, D1: Ch. 4 Case 3 run for 60 s instead of 4 s gave exit 0 and peaks of
    // 10 811 m (semi-active) and 5.8e23 m (on–off) against 0.02 m uncontrolled. Cause: the
    // layer is undamped (c = 0) and the switching of its stiffness does work
    // ½ΔK∫(w₁ − w₂)² dx at each switch; the laws decide from mode 3 alone while the layer
    // deformation holds other modes, so stiffening a deformed layer feeds them energy
    // (parametric excitation) that nothing removes. The energy balance names it: the run
    // stops (exit 6) once the control has fed in ≥ 90 % of an energy grown 10³ times
    // beyond what the structure held while the loads dominated. The growth starts from
    // round-off, so its onset moves with it: the semi-active run stopped at 12.8 s with
    // the assembled K u and at 17.85 s with the beams' forces from their deformations
    // (issue 26); 24 s covers it.
    let dir = scratch("pumping_layer");
    let text = example("ch4_case3.toml");
    let head = text.split("[[analysis]]").next().unwrap();
    for (law, duration) in [("on_off", 10.0), ("semi", 24.0)] {
        let deck = dir.join(format!("{law}.toml"));
        std::fs::write(
            &deck,
            format!(
                "{head}[[analysis]]\nname = \"run\"\ntype = \"transient\"\ndt = 5e-4\nduration = {duration}\ncontroller = \"{law}\"\noutput_every = 40\npoints = [{{ name = \"mid\", beam = \"upper\", x = 5.0 }}]\n"
            ),
        )
        .unwrap();
        let out = dir.join(law);
        let (code, _, err) = vbi(&[
            "run",
            deck.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 6, "{law}: {err}");
        assert!(
            err.contains("the control law pumps energy into the structure"),
            "{err}"
        );
        assert!(err.contains("the control fed in"), "{err}");
    }
    // the 4 s runs of the example stay well clear: the control's net work is reported
    let (s, _) = run("ch4_case3_energy", &example("ch4_case3.toml"));
    for a in ["semi_active", "on_off", "active"] {
        let c = &s["analyses"][a]["control"];
        let (w, e) = (
            c["control_work_J"].as_f64().unwrap(),
            c["structure_energy_max_J"].as_f64().unwrap(),
        );
        assert!(w.is_finite() && e > 0.0, "{a}: {c}");
        println!("{a}: control work {w:.4e} J, largest energy {e:.4e} J");
    }
}

#[test]
fn a_layer_changed_through_the_matrices_approaches_the_load_splitting_as_dt_shrinks() {
    // issue 19, point 1: the semi-active analysis of ch5_case1 run both ways, the change
    // as the load −L(ΔK ũ + ΔC ṽ) at the predictors (layer_change = "load") and through
    // K + ΔK L, C + ΔC L with the effective matrix re-valued ("matrix"), over 2 s at
    // Δt = 5e-4 s, Δt/2 and Δt/4. Both integrate the same time-varying system
    // consistently, so their midspan displacements approach each other as Δt shrinks:
    // required below 1 % of the largest value at Δt and at least 1.5 times smaller per
    // halving (measured 3.2e-3, 4.9e-4, 2.3e-4). In "matrix" mode the layer point
    // reports k(t)Δw + c(t)Δẇ of the values in force (1e-9).
    let text = example("ch5_case1.toml");
    let model = model_part(&text);
    let semi = with_layer_point(&text, "semi_active").replace("duration = 4.0", "duration = 2.0");
    let mut deck = model.clone();
    for (tag, dt, every) in [("1", "5e-4", 4), ("2", "2.5e-4", 8), ("4", "1.25e-4", 16)] {
        for mode in ["load", "matrix"] {
            let a = semi
                .replace("dt = 5e-4", &format!("dt = {dt}"))
                .replace("output_every = 4", &format!("output_every = {every}"))
                .replacen(
                    "name = \"semi_active\"",
                    &format!("name = \"{mode}_{tag}\"\nlayer_change = \"{mode}\""),
                    1,
                );
            deck += &format!("[[analysis]]{a}");
        }
    }
    let (_, out) = run("layer_change_matrix", &deck);
    let mut misfits = Vec::new();
    for tag in ["1", "2", "4"] {
        let file = |mode: &str| history(&out.join(format!("{mode}_{tag}_history.csv")));
        let (a, b) = (file("load"), file("matrix"));
        // the displacements' largest difference over their largest value
        let misfit = ["mid_upper_uz_m", "mid_lower_uz_m"]
            .iter()
            .map(|col| {
                let peak = a[*col].iter().fold(0.0f64, |m, v| m.max(v.abs()));
                let d = a[*col]
                    .iter()
                    .zip(&b[*col])
                    .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
                d / peak
            })
            .fold(0.0f64, f64::max);
        misfits.push(misfit);
        let (worst, checked, [k, ..]) = layer_force_misfit(&out, &format!("matrix_{tag}"), "q_mid");
        assert!(
            worst <= 1e-9 && checked > 100,
            "{tag}: {worst:e} over {checked} rows"
        );
        let changes = k.windows(2).filter(|w| w[0] != w[1]).count();
        assert!(changes > 10, "{tag}: the layer changes ({changes} times)");
    }
    assert!(misfits[0] < 1e-2, "{misfits:?}");
    assert!(
        misfits[0] > 1.5 * misfits[1] && misfits[1] > 1.5 * misfits[2],
        "{misfits:?}"
    );
}
