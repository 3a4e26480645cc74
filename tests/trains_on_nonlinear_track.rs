//! Trains on a nonlinear structure (issue 19, point 2): a CRH5 car crossing a track slab
//! on tensionless pads. The vehicles and the structure's Newton iterations share each
//! step (the vehicles tried again on every tangent), so a bilinear or tensionless
//! element can carry a train.

mod common;
use common::*;

/// A 30 m track slab (EI = 1.94e8 N·m², 2000 kg/m, 0.5 m elements, pinned at both
/// ends so that the rigid track meets it level) on pads every 0.5 m (`pads`: the pad
/// keys), under its dead load `q` (N/m, constant: part of the static state at t = 0), and
/// one CRH5 car at 50 m/s entering from 40 m of rigid track over FRA class 6
/// irregularity; 0.9 s at Δt = 1e-4 s.
fn slab_deck(pads: &str, q: f64, extra: &str) -> String {
    format!(
        r#"[[section]]
name = "slab"
EI = 1.94e8
m = 2000.0
[[beam]]
name = "slab"
section = "slab"
length = 30.0
elements = 60
start = "simply_supported"
end = "simply_supported"
[[spring]]
beam = "slab"
x = 0.5
x_end = 29.5
spacing = 0.5
{pads}
[[load]]
type = "distributed"
beam = "slab"
q = {q:?}
[[vehicle]]
name = "crh5"
preset = "crh5"
[[train]]
name = "crh5"
vehicle = "crh5"
speed = 50.0
start = -5.0
[track]
rail = "slab"
rigid_before = 40.0
rigid_after = 20.0
[track.irregularity]
type = "fra"
class = 6
k = 0.25
lambda_min = 1.0
lambda_max = 80.0
terms = 1000
seed = 2015
[[analysis]]
type = "transient"
name = "crossing"
dt = 1e-4
duration = 0.9
trains = ["crh5"]
output_every = 5
points = [{{ name = "mid", beam = "slab", x = 15.0 }}]
{extra}"#
    )
}

/// The slab's dead load (N/m): 2000 kg/m.
const DEAD_LOAD: f64 = -19620.0;

#[test]
fn tensionless_pads_that_stay_compressed_under_a_train_give_the_linear_run() {
    // pads of 2e7 N/m under the dead load (0.49 mm of compression): the car's uplift of
    // the slab ahead of and between its wheels never undoes it, so the tensionless pads
    // (Newton iterations with the vehicles in the step) give the linear pads' structure
    // and vehicle histories within 1e-9, with no correction in any step
    let (_, linear) = run(
        "pads_under_train_linear",
        &slab_deck("k = 2e7", DEAD_LOAD, ""),
    );
    let (s, tensionless) = run(
        "pads_under_train_tensionless",
        &slab_deck("k = 2e7\nk_tension = 0.0", DEAD_LOAD, ""),
    );
    for file in ["crossing_history.csv", "crossing_vehicle.csv"] {
        let misfit = history_misfit(&linear.join(file), &tensionless.join(file));
        assert!(misfit < 1e-9, "{file}: {misfit:e}");
    }
    let n = &s["analyses"]["crossing"]["newton"];
    assert_eq!(
        (n["steps"].as_u64(), n["iterations_total"].as_u64()),
        (Some(9000), Some(0)),
        "{n}"
    );
    assert!(
        n["converged_residual_max"].as_f64().unwrap() <= 1e-10,
        "{n}"
    );
}

#[test]
fn a_train_lifting_tensionless_pads_matches_moving_loads_through_newton() {
    // without the dead load the pads carry the car only where it presses the slab down;
    // the slab lifts off the others (Newton corrections in most steps). The study's
    // moving-load check reruns the crossing with every wheel force held at its static
    // value through the coupled solution and compares it with moving loads of those
    // forces (no vehicles, the structure's own Newton path): both follow the pads' branches
    // alike, so the peaks agree within 1e-9
    let study = "[study]\nmoving_load_check = { analysis = \"crossing\", points = [\"mid\"], limit = 1e-9 }\n";
    let (s, _) = run(
        "pads_lifting_under_train",
        &slab_deck("k = 5e7\nk_tension = 0.0", 0.0, study),
    );
    let n = &s["analyses"]["crossing"]["newton"];
    assert_eq!(n["steps"], 9000, "{n}");
    assert!(n["iterations_total"].as_u64().unwrap() > 1000, "{n}");
    assert!(
        n["converged_residual_max"].as_f64().unwrap() <= 1e-10,
        "{n}"
    );
    let m = &s["study"]["moving_load_check"];
    assert_eq!(m["holds"], true, "{m}");
    for q in ["uz_abs_max_m", "az_abs_max_m_s2"] {
        let d = m["points"]["mid"][q]["difference"].as_f64().unwrap();
        assert!(d < 1e-9, "{q}: {d:e}");
    }
    // the branches matter: linear pads hold the slab down, its peak is less than half
    let (lin, _) = run("pads_lifting_linear", &slab_deck("k = 5e7", 0.0, ""));
    let peak = |s: &serde_json::Value| {
        s["analyses"]["crossing"]["points"]["mid"]["uz_abs_max_m"]
            .as_f64()
            .unwrap()
    };
    assert!(peak(&s) > 2.0 * peak(&lin), "{} {}", peak(&s), peak(&lin));
}

#[test]
fn a_train_standing_on_stretched_pads_at_the_start_is_refused() {
    // the car starts on the slab: its static state (solved with the pads' compression
    // stiffness) lifts the slab off pads away from the wheels; the run says so and how
    // to avoid it instead of starting from a wrong equilibrium
    let deck = slab_deck("k = 5e7\nk_tension = 0.0", 0.0, "")
        .replace("start = -5.0", "start = 25.0")
        .replace("duration = 0.9", "duration = 0.1");
    let (code, err, _) = run_text("pads_stretched_at_rest", &deck);
    assert_ne!(code, 0, "{err}");
    assert!(err.contains("stretches bilinear springs"), "{err}");
    assert!(err.contains("rigid track"), "{err}");
}
