//! Tests of the direct time integration: energy conservation, checkpoints, Newton.

use super::tests_support::{NoLoad, States};
use super::*;
use crate::eigen::test_problems::bar;

/// Records ½vᵀMv + ½uᵀKu, or u at one DOF.
struct Energy<'a> {
    k: &'a SpMat,
    m: &'a SpMat,
    e: Vec<f64>,
}
impl StepObserver for Energy<'_> {
    fn observe(
        &mut self,
        _s: usize,
        _t: f64,
        u: &[f64],
        v: &[f64],
        _a: &[f64],
    ) -> Result<(), String> {
        let mut buf = (vec![0.0; u.len()], vec![0.0; u.len()]);
        let e = crate::energy::energy((self.k, self.m), (u, v), (&mut buf.0, &mut buf.1));
        self.e.push(e);
        Ok(())
    }
}

/// The linear system (K, M, C), its products assembled.
fn linear_system<'a>(k: &'a SpMat, m: &'a SpMat, c: &'a SpMat) -> System<'a> {
    System {
        k,
        m,
        c,
        nonlinear: None,
        elementwise: None,
    }
}

#[test]
fn average_acceleration_conserves_energy_of_free_vibration() {
    // trapezoidal rule: discrete energy is an exact invariant of undamped linear
    // systems; round-off drift over 1e4 steps must stay below 1e-10 relative
    let (k, m, _) = bar(50);
    let c = k.clone() * faer::Scale(0.0);
    let n = 50;
    let u0: Vec<f64> = (0..n).map(|i| ((i + 1) as f64 * 0.37).sin()).collect();
    let v0 = vec![0.0; n];
    let mut obs = Energy {
        k: &k,
        m: &m,
        e: Vec::new(),
    };
    integrate(
        linear_system(&k, &m, &c),
        AlphaParams::newmark(0.25, 0.5),
        TimeGrid {
            dt: 1e-3,
            steps: 10_000,
        },
        &u0,
        &v0,
        &mut NoLoad,
        &mut obs,
    )
    .unwrap();
    let e0 = obs.e[0];
    let drift = obs
        .e
        .iter()
        .map(|e| (e - e0).abs() / e0)
        .fold(0.0, f64::max);
    assert!(drift < 1e-10, "energy drift {drift:e}");
}

/// A harmonic load on one DOF (the loop's f_old must come back from the checkpoint).
struct Shake;
impl LoadHistory for Shake {
    fn load_into(&mut self, t: f64, f: &mut [f64]) {
        f.fill(0.0);
        f[3] = (7.0 * t).sin();
    }
}

#[test]
fn a_run_resumed_from_a_checkpoint_continues_bit_for_bit() {
    // HHT (αf ≠ 0 needs the previous load), 400 steps with checkpoints every 100:
    // resuming from the step-200 record gives the states of steps 201..400 of the
    // uninterrupted run exactly
    let (k, m, _) = bar(12);
    let c = m.clone() * faer::Scale(0.3);
    let sys = linear_system(&k, &m, &c);
    let p = AlphaParams::hht(-0.1).unwrap();
    let grid = TimeGrid {
        dt: 2e-3,
        steps: 400,
    };
    let zeros = vec![0.0; 12];
    let mut records: Vec<(usize, Vec<u8>)> = Vec::new();
    let mut sink = |step: usize, r: &[u8]| {
        records.push((step, r.to_vec()));
        Ok(())
    };
    let mut full = States(Vec::new());
    integrate_coupled(
        sys,
        p,
        grid,
        (&zeros, &zeros),
        &mut Shake,
        &mut full,
        Hooks {
            checkpoints: Some(Checkpoints {
                every: 100,
                sink: &mut sink,
            }),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(
        records.iter().map(|r| r.0).collect::<Vec<_>>(),
        [100, 200, 300],
        "no checkpoint at the last step"
    );
    let mut resumed = States(full.0.clone());
    integrate_coupled(
        sys,
        p,
        grid,
        (&zeros, &zeros),
        &mut Shake,
        &mut resumed,
        Hooks {
            resume: Some(&records[1].1),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(resumed.0.len(), full.0.len());
    for (a, b) in resumed.0.iter().zip(&full.0) {
        assert!(a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()));
    }
    // a record of another model is refused
    let (k2, m2, _) = bar(10);
    let c2 = m2.clone() * faer::Scale(0.3);
    let err = integrate_coupled(
        linear_system(&k2, &m2, &c2),
        p,
        grid,
        (&zeros[..10], &zeros[..10]),
        &mut NoLoad,
        &mut States(Vec::new()),
        Hooks {
            resume: Some(&records[1].1),
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(err.to_string().contains("not from this deck"), "{err}");
}

struct Tip(Vec<f64>, usize);
impl StepObserver for Tip {
    fn observe(
        &mut self,
        _s: usize,
        _t: f64,
        u: &[f64],
        _v: &[f64],
        _a: &[f64],
    ) -> Result<(), String> {
        self.0.push(u[self.1]);
        Ok(())
    }
}

#[test]
fn second_order_convergence_in_the_time_step() {
    // SDOF-like: the bar started in its first mode vibrates as u = φ cos ω₁t. Error at
    // t = 1.37 s for Δt = T/40, T/80, T/160: observed order in [1.9, 2.1] for Newmark
    // (average acceleration), HHT (α = −0.1) and generalized-α (ρ∞ = 0.6)
    let (k, m, exact) = bar(20);
    let c = k.clone() * faer::Scale(0.0);
    let n = 20;
    let w1 = exact[0].sqrt();
    let h = 1.0 / 21.0;
    let phi: Vec<f64> = (0..n)
        .map(|i| ((i + 1) as f64 * std::f64::consts::PI * h).sin())
        .collect();
    let t_end = 1.37; // not at an extremum of cos ω₁t, where the phase error would not show
    for params in [
        AlphaParams::newmark(0.25, 0.5),
        AlphaParams::hht(-0.1).unwrap(),
        AlphaParams::generalized_alpha(0.6).unwrap(),
    ] {
        let mut errs = Vec::new();
        for div in [40.0, 80.0, 160.0] {
            let dt0 = 2.0 * std::f64::consts::PI / w1 / div;
            let steps = (t_end / dt0).round() as usize;
            let dt = t_end / steps as f64;
            let mut obs = Tip(Vec::new(), n / 2);
            integrate(
                linear_system(&k, &m, &c),
                params,
                TimeGrid { dt, steps },
                &phi,
                &vec![0.0; n],
                &mut NoLoad,
                &mut obs,
            )
            .unwrap();
            let exact_u = phi[n / 2] * (w1 * t_end).cos();
            errs.push((obs.0.last().unwrap() - exact_u).abs());
        }
        for p in errs.windows(2) {
            let order = (p[0] / p[1]).log2();
            assert!(
                (1.9..=2.1).contains(&order),
                "{params:?}: order {order} ({errs:?})"
            );
        }
    }
}

#[test]
fn divergence_is_reported_with_step_and_time() {
    // Newmark with γ = ½, β = 0 (explicit central difference in a) beyond Δt = 2/ω_max
    let (k, m, exact) = bar(30);
    let c = k.clone() * faer::Scale(0.0);
    let dt = 2.0 / exact.last().unwrap().sqrt() * 1.5;
    let u0: Vec<f64> = (0..30)
        .map(|i| if i % 2 == 0 { 1.0 } else { -1.0 })
        .collect();
    let mut obs = Tip(Vec::new(), 3);
    let e = integrate(
        linear_system(&k, &m, &c),
        AlphaParams::newmark(0.0, 0.5),
        TimeGrid { dt, steps: 100_000 },
        &u0,
        &vec![0.0; 30],
        &mut NoLoad,
        &mut obs,
    )
    .unwrap_err();
    match e {
        TransientError::NotFinite { step, time } | TransientError::Diverged { step, time, .. } => {
            assert!(step > 1 && (time - step as f64 * dt).abs() < 1e-12)
        }
        e => panic!("{e}"),
    }
}

/// A harmonic load at the lowest mode of the 30-node bar, on every DOF.
struct Resonant(f64);
impl LoadHistory for Resonant {
    fn load_into(&mut self, t: f64, f: &mut [f64]) {
        f.fill((self.0 * t).sin());
    }
}

fn run_bar(p: AlphaParams, dt: f64, steps: usize) -> (Result<usize, TransientError>, Vec<f64>) {
    let (k, m, exact) = bar(30);
    let c = k.clone() * faer::Scale(0.0);
    let mut obs = Energy {
        k: &k,
        m: &m,
        e: Vec::new(),
    };
    let sys = linear_system(&k, &m, &c);
    let grid = TimeGrid { dt, steps };
    let zero = vec![0.0; 30];
    let mut load = Resonant(exact[0].sqrt());
    let r = integrate(sys, p, grid, &zero, &zero, &mut load, &mut obs);
    (r, obs.e)
}

#[test]
fn a_resonant_run_stays_within_the_energy_its_load_supplies() {
    // undamped resonance: E grows like t² (40 cycles of ω₁ = 3.14 rad/s, 8000 steps),
    // and the trapezoidal rule keeps E = W exactly, so the bound never fires
    let (r, e) = run_bar(AlphaParams::newmark(0.25, 0.5), 0.01, 8000);
    assert_eq!(r.unwrap(), 8000);
    assert!(
        e.last().unwrap() > &(1e3 * e[100]),
        "{} {}",
        e[100],
        e.last().unwrap()
    );
    for p in [
        AlphaParams::hht(-0.3).unwrap(),
        AlphaParams::generalized_alpha(0.0).unwrap(),
    ] {
        assert_eq!(run_bar(p, 0.01, 8000).0.unwrap(), 8000);
    }
}

#[test]
fn an_unstable_member_is_stopped_by_its_energy_long_before_overflow() {
    // issue 25: Newmark γ = 0.45 (negative numerical damping) ran 2 s of a forced
    // double beam to |u| = 1e65 m with exit 0. Here E exceeds 10× the supplied energy
    // and the run stops at an evaluation while E is still finite and moderate.
    let (r, e) = run_bar(AlphaParams::newmark(0.25, 0.45), 0.01, 8000);
    match r.unwrap_err() {
        TransientError::Diverged { step, message, .. } => {
            assert!(
                step % crate::energy::ENERGY_EVERY == 0 && step < 8000,
                "{step}"
            );
            assert!(message.contains("unstable"), "{message}");
            let last = e[step - 1];
            assert!(last.is_finite() && last < 1e30, "{last}");
        }
        e => panic!("{e}"),
    }
}

/// u'' + (k u + k₃u³)/m = 0 by RK4 (the reference).
fn duffing_rk4(k: f64, k3: f64, m: f64, u0: f64, t: f64, steps: usize) -> f64 {
    let h = t / steps as f64;
    let f = |u: f64, v: f64| (v, -(k * u + k3 * u * u * u) / m);
    let (mut u, mut v) = (u0, 0.0);
    for _ in 0..steps {
        let (a1, b1) = f(u, v);
        let (a2, b2) = f(u + 0.5 * h * a1, v + 0.5 * h * b1);
        let (a3, b3) = f(u + 0.5 * h * a2, v + 0.5 * h * b2);
        let (a4, b4) = f(u + h * a3, v + h * b3);
        u += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
        v += h / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4);
    }
    u
}

fn duffing(k3: f64, dt: f64, steps: usize, max_iter: usize) -> Result<Vec<f64>, TransientError> {
    let mut states = States(Vec::new());
    let grid = TimeGrid { dt, steps };
    super::tests_support::Duffing::new(k3).run((grid, max_iter), &mut states, Hooks::default())?;
    Ok(states.0.iter().map(|s| s[0]).collect())
}

#[test]
fn newton_solves_a_duffing_oscillator_at_second_order() {
    // m = 2, k = 50, k₃ = 2000 (the cubic force is 3.6× the linear one at u = 0.3):
    // Newmark with Newton against RK4 (1e5 steps) at t = 1.37 s; order in Δt over
    // Δt = 2e-3, 1e-3, 5e-4 in [1.9, 2.1]
    let (t_end, k3) = (1.37, 2000.0);
    let reference = duffing_rk4(50.0, k3, 2.0, 0.3, t_end, 100_000);
    let errs: Vec<f64> = [2e-3, 1e-3, 5e-4]
        .iter()
        .map(|&dt| {
            let steps = (t_end / dt).round() as usize;
            (duffing(k3, dt, steps, 25).unwrap().last().unwrap() - reference).abs()
        })
        .collect();
    for p in errs.windows(2) {
        let order = (p[0] / p[1]).log2();
        assert!((1.9..=2.1).contains(&order), "order {order} ({errs:?})");
    }
}

#[test]
fn newton_failure_names_step_time_and_residual() {
    match duffing(2000.0, 1e-3, 100, 0) {
        Err(TransientError::NewtonFailed {
            step,
            time,
            residual,
            ..
        }) => {
            assert_eq!(step, 1);
            assert!((time - 1e-3).abs() < 1e-15 && residual > 1e-12);
        }
        other => panic!("{other:?}"),
    }
}

/// A controller that changes K and C through the matrices from the first step on:
/// K + 0.3 L, C + 0.2 L with L = the bar's K.
struct Stiffen {
    unit: Vec<f64>,
}
impl Controller for Stiffen {
    fn control(
        &mut self,
        _: usize,
        _: f64,
        _: (&[f64], &[f64]),
        _: (&[f64], &[f64]),
        _: &mut [f64],
    ) -> Result<(), ControlFailure> {
        Ok(())
    }

    fn needs_predictors(&self) -> bool {
        false
    }

    fn matrix_change(&self) -> Option<MatrixChange<'_>> {
        Some(MatrixChange {
            dk: 0.3,
            dc: 0.2,
            unit: &self.unit,
        })
    }
}

#[test]
fn a_matrix_change_from_the_first_step_is_the_run_on_the_changed_matrices() {
    // from rest under a load that starts at zero (so a₀ = 0 either way), K + 0.3 K and
    // 0.2 K put in force by re-valuing H at step 1 must give the run assembled with
    // 1.3 K and C = 0.2 K from the start; the matrices differ only by rounding
    // (k + 0.3 k against 1.3 k), so 1e-12 relative to the largest displacement
    let (k, m, _) = bar(20);
    let zero = k.clone() * faer::Scale(0.0);
    let (k1, c1) = (k.clone() * faer::Scale(1.3), k.clone() * faer::Scale(0.2));
    let grid = TimeGrid {
        dt: 1e-3,
        steps: 2000,
    };
    let p = AlphaParams::newmark(0.25, 0.5);
    let n = 20;
    let (u0, v0) = (vec![0.0; n], vec![0.0; n]);
    let mut changed = States(Vec::new());
    let mut ctl = Stiffen {
        unit: k.val().to_vec(),
    };
    let hooks = Hooks {
        controller: Some(&mut ctl),
        ..Default::default()
    };
    let sys = |k, c| System {
        k,
        m: &m,
        c,
        nonlinear: None,
        elementwise: None,
    };
    integrate_coupled(
        sys(&k, &zero),
        p,
        grid,
        (&u0, &v0),
        &mut Shake,
        &mut changed,
        hooks,
    )
    .unwrap();
    let mut reference = States(Vec::new());
    integrate(sys(&k1, &c1), p, grid, &u0, &v0, &mut Shake, &mut reference).unwrap();
    let largest = reference
        .0
        .iter()
        .flat_map(|s| s[..n].iter())
        .fold(0.0f64, |a, x| a.max(x.abs()));
    assert!(largest > 0.0);
    let worst = changed
        .0
        .iter()
        .zip(&reference.0)
        .flat_map(|(a, b)| a[..n].iter().zip(&b[..n]).map(|(x, y)| (x - y).abs()))
        .fold(0.0f64, f64::max);
    assert!(worst < 1e-12 * largest, "{worst:e} against {largest:e}");
}

#[test]
fn the_solve_is_refined_where_its_round_off_calls_for_it() {
    // ρ_H = max H_ii/M_ii: the bar's stiffest DOF against its mass; the refinements are
    // the fewest k with (ε ρ_H)^(k+1) ≤ 1e-13, none below ε ρ_H = 1e-12 and none where
    // corrections cannot converge (ε ρ_H ≥ ½)
    let (k, m, _) = bar(50);
    let c = k.clone() * faer::Scale(0.0);
    let sys = linear_system(&k, &m, &c);
    let p = AlphaParams::newmark(0.25, 0.5);
    let diag = |a: &SpMat, i: usize| a.get(i, i).copied().unwrap_or(0.0);
    let ratio = |dt: f64| {
        (0..50)
            .map(|i| (diag(&m, i) + 0.25 * dt * dt * diag(&k, i)) / diag(&m, i))
            .fold(1.0f64, f64::max)
    };
    for dt in [1e-3, 1e2, 1e4, 1e6, 1e9] {
        let r = SolveRoundoff::of(&sys, p, dt);
        assert!((r.ratio - ratio(dt)).abs() < 1e-12 * r.ratio);
        let loss = f64::EPSILON * r.ratio;
        let expected = match loss {
            l if l <= REFINE_ABOVE || l >= 0.5 => 0,
            l => (1..=MAX_REFINEMENTS)
                .find(|k| l.powi(*k as i32 + 1) <= REFINED_TO)
                .unwrap_or(MAX_REFINEMENTS),
        };
        assert_eq!(r.refinements, expected, "Δt = {dt}: ε ρ_H = {loss:e}");
    }
}
