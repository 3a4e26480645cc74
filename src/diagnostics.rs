//! Plausibility diagnostics of a run's results: values a railway vehicle on a bridge
//! cannot reach are warned of, naming the quantity, where and when, the limit
//! (`[diagnostics]`, `deck::DiagnosticsSpec`) and what to do; `vbi run --strict` turns
//! them into errors. Each kind gives one warning: how many exceed the limit and the
//! worst of them.

use crate::deck::DiagnosticsSpec;
use crate::train::VehicleResult;

/// A rail end where the rigid track begins: the rail, which end, its x (m) and the
/// rail's static compliance there (m/N: its deflection under a unit vertical force;
/// zero where the end is held).
pub struct RailEnd {
    /// The rail beam's name.
    pub rail: String,
    /// "start" or "end".
    pub end: &'static str,
    /// Its x (m).
    pub x: f64,
    /// Its compliance (m/N).
    pub compliance: f64,
}

/// The fewest rail elements per shortest irregularity wavelength below which the rail
/// cannot follow the profile under the wheel (a cubic element spans at most half a wave).
const ELEMENTS_PER_WAVELENGTH: f64 = 2.0;

/// The warnings on the rails' mesh against the track's sampled irregularities: a rail
/// beam whose longest element exceeds λ_min/2 cannot take the shape of the shortest
/// waves the wheels are driven by, so the contact force of those waves is that of a
/// stiffer rail.
pub fn rail_resolution(d: &crate::deck::Deck, built: &crate::deck::Built) -> Vec<String> {
    let Some(t) = d.track.as_ref() else {
        return vec![];
    };
    let mut w = Vec::new();
    for (key, spec) in [
        ("irregularity", &t.irregularity),
        ("alignment", &t.alignment),
        ("cross_level", &t.cross_level),
    ] {
        let Some(lambda) = spec.as_ref().and_then(|s| s.lambda_min()) else {
            continue;
        };
        for &r in &t.rail_ids {
            let b = &built.beams[r];
            let h = b.mesh.x.windows(2).map(|p| p[1] - p[0]).fold(0.0, f64::max);
            if h * ELEMENTS_PER_WAVELENGTH > lambda {
                w.push(format!(
                    "rail mesh: rail \"{}\" has elements up to {h:.4} m long, more than half the shortest wavelength of track.{key} (lambda_min = {lambda} m): the rail cannot take the shape of those waves under the wheels, and their contact forces are those of a stiffer rail; give the rail element_size ≤ {:.4} m (a quarter wavelength) or raise lambda_min",
                    b.name,
                    lambda / 4.0
                ));
            }
        }
    }
    w
}

/// How far (m) from a rail end with a support step a wheel's largest force is said to
/// be caused by it.
const NEAR_STEP: f64 = 2.0;

/// The warnings on a train run of time step `dt` (s): rail ends that meet the rigid
/// track with a step in support stiffness, wheel forces above `wheel_force_ratio` ×
/// static, spells without contact longer than `contact_loss_s`, a time step too coarse
/// for the wheels' bounce on their contact springs, body accelerations above
/// `car_body_az` (car bodies) or `running_gear_az` (bogies, wheelsets).
pub fn train_warnings(
    v: &VehicleResult,
    ends: &[RailEnd],
    (l, dt): (&DiagnosticsSpec, f64),
) -> Vec<String> {
    let q0 = v.contacts.iter().map(|c| c.static_n).fold(0.0, f64::max);
    let steps: Vec<&RailEnd> = ends
        .iter()
        .filter(|e| e.compliance * q0 > l.support_step)
        .collect();
    let mut w: Vec<String> = steps.iter().map(|e| support_step(e, q0, l)).collect();
    w.extend(wheel_force(v, &steps, l));
    w.extend(contact_loss(v, l));
    w.extend(bounce_resolution(v, dt));
    for car_body in [true, false] {
        w.extend(body_acceleration(v, car_body, l));
    }
    w
}

/// A rail end whose deflection under the static wheel load `q0` (N) exceeds
/// `support_step`: the wheels roll from rigid track onto a rail that gives way.
fn support_step(e: &RailEnd, q0: f64, l: &DiagnosticsSpec) -> String {
    format!(
        "rail \"{}\": its {} at x = {} m meets the rigid track, but under the static wheel load {q0:.4e} N it deflects {:.3e} m there while the rigid track does not (limit {} m, [diagnostics] support_step): a step in support stiffness that the wheels hit; hold the rail end (start/end = \"simply_supported\" or \"clamped\") or model the transition",
        e.rail,
        e.end,
        e.x,
        e.compliance * q0,
        l.support_step
    )
}

/// The wheels whose largest force exceeds `wheel_force_ratio` × static: the worst, and
/// the support step it is near, if any.
fn wheel_force(v: &VehicleResult, steps: &[&RailEnd], l: &DiagnosticsSpec) -> Option<String> {
    let ratio = |c: &crate::train::ContactPeaks| c.max.value / c.static_n;
    let over: Vec<_> = v
        .contacts
        .iter()
        .filter(|c| c.static_n > 0.0 && ratio(c) > l.wheel_force_ratio)
        .collect();
    let c = *over.iter().max_by(|a, b| ratio(a).total_cmp(&ratio(b)))?;
    let cause = steps
        .iter()
        .find(|e| (c.max.x - e.x).abs() < NEAR_STEP)
        .map_or(
            "look there for a step in the track's support (a rail end, an abrupt pad or layer stiffness) or elevation, an irregularity too rough for the speed, or a stiffness in the wrong unit".to_string(),
            |e| format!("it is {:.3} m from the {} of rail \"{}\" at x = {} m, where the support steps (see that warning)", (c.max.x - e.x).abs(), e.end, e.rail, e.x),
        );
    Some(format!(
        "wheel force: {} of {} wheels above {} times their static force ([diagnostics] wheel_force_ratio); the largest, wheel \"{}\", {:.4e} N at t = {:.5} s, x = {:.3} m along the track, {:.3e} times its static {:.4e} N: an impact, not a wheel load; {cause}",
        over.len(),
        v.contacts.len(),
        l.wheel_force_ratio,
        c.name,
        c.max.value,
        c.max.t,
        c.max.x,
        ratio(c),
        c.static_n
    ))
}

/// The wheels without contact longer than `contact_loss_s`: the longest spell.
fn contact_loss(v: &VehicleResult, l: &DiagnosticsSpec) -> Option<String> {
    let over: Vec<_> = v
        .contacts
        .iter()
        .filter_map(|c| Some((c, c.longest_loss?)))
        .filter(|(_, s)| s.duration > l.contact_loss_s)
        .collect();
    let (c, s) = over
        .iter()
        .max_by(|a, b| a.1.duration.total_cmp(&b.1.duration))?;
    Some(format!(
        "loss of contact: {} of {} wheels without contact longer than {} s ([diagnostics] contact_loss_s); the longest, wheel \"{}\", {:.4} s from t = {:.5} s, x = {:.3} m along the track: the wheel flies; check the track's support there and the irregularity (its class and shortest wavelength) against the speed",
        over.len(),
        v.contacts.len(),
        l.contact_loss_s,
        c.name,
        s.duration,
        s.t,
        s.x
    ))
}

/// The car bodies (or the running gear: bogies and wheelsets) whose |az| exceeds their
/// limit: the worst.
fn body_acceleration(v: &VehicleResult, car_body: bool, l: &DiagnosticsSpec) -> Option<String> {
    let (limit, key, what) = match car_body {
        true => (l.car_body_az, "car_body_az", "car bodies"),
        false => (l.running_gear_az, "running_gear_az", "bogies and wheelsets"),
    };
    let kind: Vec<_> = v.bodies.iter().filter(|b| b.car_body == car_body).collect();
    let over: Vec<_> = kind.iter().filter(|b| b.az_abs_max > limit).collect();
    let b = over
        .iter()
        .max_by(|a, b| a.az_abs_max.total_cmp(&b.az_abs_max))?;
    Some(format!(
        "body acceleration: {} of {} {what} above |az| = {limit} m/s² ([diagnostics] {key}); the largest, \"{}\", {:.4e} m/s² at t = {:.5} s: beyond what a running vehicle reaches; look for an impact of its wheels or a suspension stiffness in the wrong unit",
        over.len(),
        kind.len(),
        b.name,
        b.az_abs_max,
        b.t
    ))
}

/// Fewest time steps per period of the vehicles' highest frequency on their contact
/// springs below which the contact forces are not resolved.
const STEPS_PER_BOUNCE: f64 = 10.0;

/// A time step `dt` (s) that gives the wheels' bounce on their contact springs (the
/// vehicles' highest frequency on rigid rails) fewer than [`STEPS_PER_BOUNCE`] steps per
/// period.
fn bounce_resolution(v: &VehicleResult, dt: f64) -> Option<String> {
    let w = v.bounce_omega?;
    let steps = std::f64::consts::TAU / (w * dt);
    (steps < STEPS_PER_BOUNCE).then(|| {
        format!(
            "time step: the vehicles' highest frequency on their contact springs (the wheels' bounce, {:.4} Hz) gets {steps:.3} steps of dt = {dt} s per period (fewer than {STEPS_PER_BOUNCE}): the wheel–rail forces are not resolved (a dissipative integrator filters them out); use dt ≤ {:.3e} s",
            w / std::f64::consts::TAU,
            std::f64::consts::TAU / (w * STEPS_PER_BOUNCE)
        )
    })
}

/// The fewest significant digits a time history may carry without a warning.
pub const HISTORY_DIGITS: f64 = 6.0;

/// The warning on the round-off of a direct integration's steps (issue 26): each
/// step's solve with H loses about ε ρ_H of the response (`solvers::transient::
/// SolveRoundoff`; ρ_H = 1 + βΔt²ω²_max of the stiffest element against its mass,
/// growing like Δt²/h⁴ on a beam). The loop refines the solve where that matters;
/// when even the refinements leave fewer than [`HISTORY_DIGITS`] digits, the warning
/// names the equation's place, its element length and the way out: longer elements or
/// a shorter time step (ρ_H falls like h⁻⁴ and Δt²).
pub fn solve_roundoff(
    built: &crate::deck::Built,
    dofs: &fe_core::DofMap,
    r: &solvers::transient::SolveRoundoff,
    dt: f64,
) -> Option<String> {
    let left = r.remaining();
    if left <= 10f64.powf(-HISTORY_DIGITS) {
        return None;
    }
    let node = dofs.dofs()[r.equation].node;
    let place = built.beams.iter().find_map(|b| {
        let i = b.nodes.iter().position(|n| *n == node)?;
        let x = &b.mesh.x;
        let h = if i + 1 < x.len() {
            x[i + 1] - x[i]
        } else {
            x[i] - x[i - 1]
        };
        Some((format!("beam \"{}\" at x = {:.3} m", b.name, x[i]), h))
    });
    // the ρ_H at which the refinements would leave HISTORY_DIGITS digits
    let target = 10f64.powf(-HISTORY_DIGITS / (solvers::transient::MAX_REFINEMENTS + 1) as f64)
        / f64::EPSILON;
    let shrink = r.ratio / target;
    let (at, advice) = match place {
        Some((at, h)) => (
            format!("{at}, element length {h:.4} m"),
            format!(
                "use elements of at least {:.4} m there, or a time step of at most {:.3e} s",
                h * shrink.powf(0.25),
                dt / shrink.sqrt()
            ),
        ),
        None => (
            format!("equation {}", r.equation),
            format!("use a time step of at most {:.3e} s", dt / shrink.sqrt()),
        ),
    };
    Some(format!(
        "time integration round-off: the step's solve loses about {:.1} digits (ρ_H = {:.3e}: the stiffness βΔt²K against the mass of the DOF at {at}); refined {} times per step, the history carries about {:.1} significant digits, fewer than {HISTORY_DIGITS}: {advice}",
        r.ratio.log10(),
        r.ratio,
        r.refinements,
        (-left.log10()).max(0.0)
    ))
}
