//! Time histories on fine meshes against the exact modal solution of the same discrete
//! equations (issue 26): the seed's SS–SS double beam under the harmonic midspan force,
//! and a moving force over a finely meshed beam.

mod common;
use common::discrete_beam::{newmark_mode, HermiteBeam};
use common::*;

/// The seed §2.5.2 double beam (E = 1e10 Pa, I = 4e-4 m⁴, ρ = 2000 kg/m³, A = 0.05 m²,
/// L = 10 m, layer k = 1e5 N/m²) with `n` elements per beam, 1e4 sin(37.68 t) N at the
/// upper midspan, Newmark average acceleration, Δt = 1e-4 s over 2 s, every step written.
fn double_beam_deck(n: usize) -> String {
    format!(
        r#"[[section]]
name = "s"
E = 1e10
I = 4e-4
rho = 2000
A = 0.05
[[beam]]
name = "upper"
section = "s"
length = 10.0
elements = {n}
start = "simply_supported"
end = "simply_supported"
[[beam]]
name = "lower"
section = "s"
length = 10.0
elements = {n}
start = "simply_supported"
end = "simply_supported"
[[layer]]
name = "layer"
upper = "upper"
lower = "lower"
k = 1e5
[[load]]
type = "point"
beam = "upper"
x = 5.0
fz = 1e4
time = {{ type = "harmonic", omega = 37.68 }}
[[analysis]]
name = "forced"
type = "transient"
dt = 1e-4
duration = 2.0
output_every = 1
points = [
  {{ name = "mid_upper", beam = "upper", x = 5.0 }},
  {{ name = "mid_lower", beam = "lower", x = 5.0 }},
]
"#
    )
}

/// The exact discrete midspan deflections (upper, lower) of [`double_beam_deck`] at
/// every step: in-phase modes (λ, 2μ) and anti-phase modes (λ + 2k/ρA, 2μ) of the
/// beam's discrete modes, each stepped by Newmark's rule.
fn double_beam_reference(n: usize) -> (Vec<f64>, Vec<f64>) {
    let (rho_a, k, f, omega, dt, steps) = (100.0, 1e5, 1e4, 37.68, 1e-4, 20_000);
    let beam = HermiteBeam {
        elements: n,
        length: 10.0,
        ei: 4e6,
        rho_a,
    };
    let load: Vec<f64> = (0..=steps)
        .map(|i| (omega * (i as f64 * dt)).sin())
        .collect();
    let (mut in_phase, mut anti) = (vec![0.0; steps + 1], vec![0.0; steps + 1]);
    for mode in beam.modes() {
        let phi = beam.deflection(&mode, 5.0);
        if phi.abs() <= 1e-12 * mode.w.abs() {
            // even n: a node of the mode at midspan
            continue;
        }
        let scale = f * phi * phi / (2.0 * mode.mass);
        newmark_mode(mode.lambda, dt, |i| load[i], scale, &mut in_phase);
        newmark_mode(
            mode.lambda + 2.0 * k / rho_a,
            dt,
            |i| load[i],
            scale,
            &mut anti,
        );
    }
    let upper = in_phase.iter().zip(&anti).map(|(a, b)| a + b).collect();
    let lower = in_phase.iter().zip(&anti).map(|(a, b)| a - b).collect();
    (upper, lower)
}

/// The worst |vbi − exact| over the run of each beam's midspan deflection, over the
/// exact peak.
fn double_beam_misfit(n: usize) -> [f64; 2] {
    let (_, out) = run(&format!("roundoff_db_{n}"), &double_beam_deck(n));
    let h = history(&out.join("forced_history.csv"));
    let (upper, lower) = double_beam_reference(n);
    let mut worst = [0.0; 2];
    for (k, (col, exact)) in [("mid_upper_uz_m", upper), ("mid_lower_uz_m", lower)]
        .into_iter()
        .enumerate()
    {
        let w = &h[col];
        assert_eq!(w.len(), exact.len());
        let peak = exact.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let err = w
            .iter()
            .zip(&exact)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        worst[k] = err / peak;
    }
    eprintln!("{n} elements per beam: misfit {worst:?}");
    worst
}

/// The example's moving force (Frýba: P = −10 kN on the 10 m beam, EI = 4e6 N·m²,
/// 100 kg/m) at v (m/s) over `n` elements, Δt = 1e-4 s over the crossing, with its DAF.
fn moving_force_deck(n: usize, v: f64) -> String {
    let steps = (10.0 / v / 1e-4).floor();
    format!(
        "{}[[load]]\ntype = \"moving\"\nbeam = \"b\"\nfz = -1e4\nspeed = {v}\n[[analysis]]\nname = \"cross\"\ntype = \"transient\"\nspeed = {v}\ndt = 1e-4\nduration = {}\ndaf = true\npoints = [{{ name = \"mid\", beam = \"b\", x = 5.0 }}]\n",
        span_10m(n),
        steps * 1e-4
    )
}

/// The exact discrete DAF of [`moving_force_deck`]: the largest |w(L/2)| over the steps
/// of the modal solution (modal force P φ(vt), φ interpolated by the element's Hermite
/// functions, as the consistent load), over the largest static |w(L/2)| at the steps,
/// P x(3L² − 4x²)/48EI (the Hermite elements are nodally exact in statics).
fn moving_force_daf(n: usize, v: f64) -> f64 {
    let (p, l, ei, dt) = (-1e4, 10.0, 4e6, 1e-4);
    let beam = HermiteBeam {
        elements: n,
        length: l,
        ei,
        rho_a: 100.0,
    };
    let steps = (l / v / dt).floor() as usize;
    let x = |i: usize| v * (i as f64 * dt);
    let mut w = vec![0.0; steps + 1];
    for mode in beam.modes() {
        let phi = beam.deflection(&mode, l / 2.0);
        if phi.abs() <= 1e-12 * mode.w.abs() {
            continue;
        }
        let force = |i: usize| p * beam.deflection(&mode, x(i)) / mode.mass;
        newmark_mode(mode.lambda, dt, force, phi, &mut w);
    }
    let dynamic = w.iter().fold(0.0f64, |m, w| m.max(w.abs()));
    let stat = (0..=steps)
        .map(|i| {
            let a = x(i).min(l - x(i));
            (p * a * (3.0 * l * l - 4.0 * a * a) / (48.0 * ei)).abs()
        })
        .fold(0.0f64, f64::max);
    dynamic / stat
}

#[test]
fn history_at_300_elements_per_beam_is_within_1e_9_of_the_exact_discrete_one() {
    // issue 26: with the assembled K u the misfit was 1.3e-6 (ε κ(K) ∝ (L/h)⁴); with
    // the beams' forces from their deformations, 5.6e-12 (ε ρ_H = 3.8e-12: no refinement)
    for m in double_beam_misfit(300) {
        assert!(m < 1e-9, "misfit {m:e} of the peak");
    }
}

#[test]
fn history_at_3000_elements_per_beam_is_within_1e_6_of_the_exact_discrete_one() {
    // issue 26: 1.9e-3 before (assembled K u); 1.1e-12 measured (one refinement of each
    // step's solve, ε ρ_H = 3.8e-8)
    for m in double_beam_misfit(3000) {
        assert!(m < 1e-6, "misfit {m:e} of the peak");
    }
}

#[test]
#[ignore = "long: 7 minutes on 2 cores (issue 26's 30 000 elements per beam); README's longer checks, run by .ci/run"]
fn history_at_30000_elements_per_beam_is_within_1e_6_of_the_exact_discrete_one() {
    // measured 3.8e-11 (4 refinements of each step's solve); the assembled K u gave
    // peaks of 0.25–0.31 m against 0.03 m without a warning
    for m in double_beam_misfit(30_000) {
        assert!(m < 1e-6, "misfit {m:e} of the peak");
    }
}

#[test]
fn moving_force_daf_on_fine_meshes_is_the_exact_discrete_daf() {
    // issue 26: at 4 000 elements the dynamic peak and its static reference were both
    // 2.6e-3 high with the assembled K (DAF 1.170424 against 1.170484: they nearly
    // cancel); 8e-14 now. 40 elements as the control (1e-11 before)
    for (n, tol) in [(40, 1e-10), (4000, 1e-6)] {
        let (s, _) = run(&format!("roundoff_daf_{n}"), &moving_force_deck(n, 10.0));
        let daf = s["analyses"]["cross"]["points"]["mid"]["daf"]
            .as_f64()
            .unwrap();
        let exact = moving_force_daf(n, 10.0);
        assert!(
            (daf - exact).abs() < tol * exact,
            "{n} elements: DAF {daf} against the exact discrete {exact}"
        );
    }
}

#[test]
fn a_step_whose_solve_cannot_keep_six_digits_warns_and_fails_under_strict() {
    // 3 000 elements on 10 m with Δt = 0.5 s: ρ_H = 1 + βΔt²ω²_max ≈ 8.5e15, beyond what
    // refinements can recover (ε ρ_H > ½): the run warns with the element length and
    // what to do, and --strict fails it
    let deck = span_10m(3000)
        + "[[load]]\ntype = \"point\"\nbeam = \"b\"\nx = 5.0\nfz = 1e4\ntime = { type = \"harmonic\", omega = 37.68 }\n[[analysis]]\nname = \"coarse_step\"\ntype = \"transient\"\ndt = 0.5\nduration = 2.0\npoints = [{ name = \"mid\", beam = \"b\", x = 5.0 }]\n";
    let dir = scratch("roundoff_warning");
    let path = dir.join("deck.toml");
    std::fs::write(&path, deck).unwrap();
    let (p, out) = (path.to_str().unwrap(), dir.join("out"));
    let (code, _, err) = vbi(&["run", p, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("time integration round-off") && err.contains("element length 0.0033 m"),
        "{err}"
    );
    assert!(err.contains("use elements of at least"), "{err}");
    let (code, _, err) = vbi(&["run", p, "--out", out.to_str().unwrap(), "--strict"]);
    assert_ne!(code, 0, "--strict passed: {err}");
}

#[test]
fn the_loop_keeps_assembled_products_only_where_they_keep_seven_digits() {
    // ε κ, κ = max K_ii/M_ii over ω₁² (solvers::transient::ProductRoundoff): about 1.5e-10
    // at 20 elements per beam and 9.5e-8 at 100 by hand (docs/time-integration.md), both
    // within ASSEMBLED_UP_TO = 1e-7, so the assembled products run (measured misfit
    // 7.7e-11 and 6.5e-8 of the peak); at 300, 7.7e-6: the forces from deformations
    let round_off = |n: usize| {
        let short = double_beam_deck(n).replace("duration = 2.0", "duration = 0.01");
        let (s, _) = run(&format!("round_off_{n}"), &short);
        s["analyses"]["forced"]["round_off"].clone()
    };
    // (every one of the 2 × 300 members: an interior element's share, ε (K_e)_ii/M_ii/ω₁²,
    // is about half the end element's, still above the limit)
    for (n, form, members, lo, hi) in [
        (20, "assembled", 0, 1e-11, 1e-9),
        (100, "assembled", 0, 1e-8, 1e-7),
        (300, "members from their deformations", 600, 1e-6, 1e-4),
    ] {
        let r = round_off(n);
        assert_eq!(r["products"], form, "{n} elements: {r}");
        assert_eq!(r["members_from_deformations"], members, "{n} elements: {r}");
        let loss = r["products_loss_estimate"].as_f64().unwrap();
        assert!(lo < loss && loss < hi, "{n} elements: {r}");
    }
}
