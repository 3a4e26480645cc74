//! A train run by the modal path (`integrator = "modal"` with trains, issue 24): the
//! girder reduced to its lowest modes, stepped together with the vehicles by the same
//! Newmark rule as direct integration (`solvers::modal_superposition::
//! integrate_modal_coupled`). Against direct integration of crh5_32m_v100.toml (one CRH5
//! car at 100 m/s over FRA class 6 irregularity): the bridge's peak displacement and
//! acceleration at midspan and the car body's peak acceleration, with the convergence in
//! the number of modes and the summary's truncation estimate.

mod common;
use common::*;

/// crh5_32m_v100.toml, by the modal path with `modes` modes when given.
fn crh5_deck(modes: Option<usize>) -> String {
    let text = example("crh5_32m_v100.toml");
    match modes {
        None => text,
        Some(n) => text.replace(
            "trains = [\"crh5\"]\n",
            &format!("trains = [\"crh5\"]\nintegrator = \"modal\"\nmodes = {n}\n"),
        ),
    }
}

/// Midspan's peak |uz| and |az| and the car body's peak |az| of a run's summary.
fn peaks(s: &serde_json::Value) -> [f64; 3] {
    let a = &s["analyses"]["crossing"];
    let p = &a["points"]["midspan"];
    let body = &a["vehicle"]["bodies"]["crh5.1.car_body"];
    [
        p["uz_abs_max_m"].as_f64().unwrap(),
        p["az_abs_max_m_s2"].as_f64().unwrap(),
        body["az_abs_max_m_s2"].as_f64().unwrap(),
    ]
}

#[test]
fn a_train_run_by_modes_agrees_with_direct_integration_within_one_percent() {
    // Measured (misfit of |uz|, |az| at midspan, car body |az|): 10 modes (up to 520 Hz)
    // 5.8e-6, 3.7e-3, 1.9e-6; 20 modes 2.4e-6, 4.4e-4, 1.1e-7; 40 modes 6.1e-9, 3.2e-6,
    // 2.9e-8. The acceptance is issue 24's 1 %; the convergence is asserted below.
    let (sd, _) = run("modal_train_direct", &crh5_deck(None));
    let direct = peaks(&sd);
    let mut worst_of = Vec::new();
    for n in [10, 20, 40] {
        let (s, _) = run(&format!("modal_train_{n}"), &crh5_deck(Some(n)));
        let modal = &s["analyses"]["crossing"]["modal"];
        assert_eq!(modal["modes"], n, "{modal}");
        assert_eq!(modal["estimate_modes"], 2 * n, "{modal}");
        let misfit: Vec<f64> = peaks(&s)
            .iter()
            .zip(&direct)
            .map(|(m, d)| (m - d).abs() / d)
            .collect();
        for (what, e) in ["midspan |uz|", "midspan |az|", "car body |az|"]
            .iter()
            .zip(&misfit)
        {
            assert!(*e < 1e-2, "{n} modes, {what}: {e:e}");
        }
        // the estimate (the next n modes' share, one way) does not understate the error
        let estimate = modal["error_estimate_acceleration"].as_f64().unwrap();
        assert!(
            estimate >= misfit[1],
            "{n} modes: estimate {estimate:e} below the misfit {:e}",
            misfit[1]
        );
        worst_of.push(misfit[1]);
    }
    // the midspan acceleration converges as modes are added
    assert!(
        worst_of[2] < worst_of[1] && worst_of[1] < worst_of[0],
        "{worst_of:?}"
    );
}

#[test]
fn a_train_run_with_every_mode_is_direct_integration_in_other_coordinates() {
    // all 128 modes of the 64-element girder with Rayleigh damping: the same Newmark step
    // in modal coordinates; what remains is the eigenvectors' round-off (measured 5.4e-11
    // on |uz|, 1.1e-10 on |az|, 5.2e-12 on the car body; with 80 modes 4e-9 and 5e-6)
    let (sd, _) = run("modal_train_direct_all", &crh5_deck(None));
    let (s, _) = run("modal_train_all", &crh5_deck(Some(128)));
    let (m, d) = (peaks(&s), peaks(&sd));
    for (what, (a, b)) in ["midspan |uz|", "midspan |az|", "car body |az|"]
        .iter()
        .zip(m.iter().zip(&d))
    {
        assert!((a - b).abs() < 1e-8 * b, "{what}: {a} vs {b}");
    }
}

#[test]
fn a_train_sweep_by_modes_agrees_with_direct_integration_within_one_percent() {
    // crh5_32m_v100's car swept over 250–360 km/h; the modal path takes every mode up to
    // 6 × the EN cut-off max(30 Hz, 1.5 f1, f3) = 46.8 Hz (7 modes, to 255 Hz), the next
    // ones to twice that its estimate. Measured misfits against direct integration, worst
    // over the speeds: midspan |uz| 9.3e-5, filtered |az| 1.6e-3, car body |az| 2.4e-5,
    // wheel unloading and force 0 (their peaks are on the rigid track), unfiltered |az|
    // 9.7e-3 (its peak carries modes above 255 Hz). Asserted: 0.5 % for all but the
    // unfiltered |az|, which is held to issue 24's 1 %.
    let sweep = |keys: &str| {
        crh5_deck(None).replace(
            "trains = [\"crh5\"]\n",
            &format!("trains = [\"crh5\"]\nspeeds_kmh = [250, 360, 55]\nacceleration_cutoff_hz = 46.8\n{keys}"),
        )
    };
    let sweep = |keys: &str| sweep(keys).replace("duration = 0.62 ", "duration = 0.1 ");
    let (_, out_d) = run("modal_train_sweep_direct", &sweep(""));
    let (s, out_m) = run(
        "modal_train_sweep_modal",
        &sweep("integrator = \"modal\"\n"),
    );
    let modal = &s["analyses"]["crossing"]["modal"];
    assert_eq!(modal["modes"], 7, "{modal}");
    let (d, m) = (
        history(&out_d.join("crossing_envelope.csv")),
        history(&out_m.join("crossing_envelope.csv")),
    );
    assert_eq!(d["speed_kmh"], [250.0, 305.0, 360.0]);
    for (column, x) in &d {
        for (a, b) in x.iter().zip(&m[column]) {
            // (no filter: its column is empty in both)
            let tol = if column == "midspan_az_abs_max_m_s2" {
                1e-2
            } else {
                5e-3
            };
            let same = (a.is_nan() && b.is_nan()) || (a - b).abs() <= tol * a.abs();
            assert!(same, "{column}: {b} vs {a}");
        }
    }
    let estimate = modal["error_estimate"].as_f64().unwrap();
    assert!(estimate > 0.0 && estimate < 0.1, "{modal}");
}
