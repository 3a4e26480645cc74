//! Modal analyses: the lowest (or a band of) natural modes, and the complex modes of the
//! damped system.

use super::{Failure, Outcome, Run, RunError};
use crate::deck::{Analysis, MethodSpec};
use fe_core::Coeffs;
use solvers::eigen::{self, EigenMethod, EigenOptions, ModeRequest};

/// The complex modes of the damped system: the first `modes` oscillating ones and the
/// over-damped (real) eigenvalues below them.
pub(super) fn damped(run: &Run, warnings: &mut Vec<String>) -> Result<Outcome, RunError> {
    let Analysis::Modal {
        modes: Some(n),
        damped: true,
        ..
    } = run.a
    else {
        return Err(run.fail("not a damped modal analysis".into()));
    };
    let (asm, model) = (&run.asm, &run.built.model);
    let m = asm.assemble(model, Coeffs::MASS);
    let c = asm.assemble(model, Coeffs::DAMPING);
    let all = eigen::damped::damped_modes(&run.k, &m, &c).map_err(|e| run.solve_failed(e))?;
    let n = *n as usize;
    let last = all
        .iter()
        .filter(|d| !d.over_damped())
        .nth(n.saturating_sub(1))
        .map_or(f64::INFINITY, |d| d.omega());
    let kept: Vec<_> = all.into_iter().filter(|d| d.omega() <= last).collect();
    if kept.iter().filter(|d| !d.over_damped()).count() < n {
        warnings.push(format!(
            "fewer than {n} oscillating modes: the others are over-damped"
        ));
    }
    Ok(Outcome::DampedModal(kept))
}

/// The lowest `modes` natural modes (or those in `band_hz`), with their VTK shapes.
pub(super) fn undamped(run: &Run, warnings: &mut Vec<String>) -> Result<Outcome, RunError> {
    let Analysis::Modal {
        modes,
        band_hz,
        method,
        shift,
        ..
    } = run.a
    else {
        return Err(run.fail("not a modal analysis".into()));
    };
    let Run {
        d,
        built,
        dofs,
        asm,
        k,
        out,
        name,
        ..
    } = run;
    let fail = |message: String| run.fail(message);
    let failed = |e: (Failure, String)| run.failed(e);

    let m = asm.assemble(&built.model, Coeffs::MASS);
    let req = match (modes, band_hz) {
        (Some(n), _) => ModeRequest::Lowest(*n as usize),
        (None, Some(b)) => ModeRequest::Band {
            f_lo: b[0],
            f_hi: b[1],
        },
        (None, None) => unreachable!("validated: modes or band_hz"),
    };
    let mut opts = EigenOptions {
        method: match method {
            MethodSpec::Auto => EigenMethod::Auto,
            MethodSpec::Dense => EigenMethod::Dense,
            MethodSpec::Lanczos => EigenMethod::Lanczos,
        },
        ..Default::default()
    };
    if let Some(s) = shift {
        opts.shift = *s;
        opts.auto_shift = false;
    }
    let modes = match pencil(run, &m)? {
        Some((kc, mc)) => eigen::solve(&kc, &mc, req, &opts),
        None => eigen::solve(k, &m, req, &opts),
    }
    .map_err(|e| run.solve_failed(e))?;
    if modes.is_empty() {
        return Err(fail(
            "no natural frequency lies in the requested band".into(),
        ));
    }
    warnings.extend(mechanisms(&modes, built, dofs));
    if modes.condition_estimate > eigen::ILL_CONDITIONED {
        warnings.push(format!(
                "ill-conditioned model: ω²_max/ω²_min ≈ {:.2e}; the lowest frequencies carry a relative round-off error of about {:.0e}. {}",
                modes.condition_estimate,
                modes.condition_estimate * f64::EPSILON,
                super::conditioning_advice(built)
            ));
    }
    if let (Some(out), true) = (out, d.output.as_ref().is_some_and(|o| o.vtk)) {
        // the structure's part of the shapes (the trains' DOFs follow it)
        let n = dofs.n_eq();
        let shapes: Vec<(f64, Vec<f64>)> = modes
            .omega()
            .into_iter()
            .enumerate()
            .map(|(j, w)| (w, modes.shapes.col(j).iter().take(n).copied().collect()))
            .collect();
        crate::vtk::write_modes(&crate::vtk::Geometry::new(built, dofs), out, name, &shapes)
            .map_err(|e| {
                failed((
                    Failure::Output,
                    format!(
                        "cannot write the mode shapes' VTK in {}: {e}",
                        out.display()
                    ),
                ))
            })?;
    }
    Ok(Outcome::Modal(modes))
}

/// A natural frequency below this (Hz) is a free motion, not a vibration: no structure
/// vbi models has a period of a thousand seconds, while the computed ω of a rigid-body
/// mode is its round-off (10⁻⁶ Hz for the NAFEMS cross left free to slide). A bound on
/// the frequency, not on ω² against K_ii/M_ii: an over-refined or very stiff model puts
/// a true lowest mode below ε max K_ii/M_ii, where the ratio cannot tell the two apart.
const MECHANISM_HZ: f64 = 1e-3;

/// A warning for each mode that is a mechanism (f below [`MECHANISM_HZ`]): the structure
/// moves freely; named by the DOF and node its shape moves most.
fn mechanisms(
    modes: &eigen::Modes,
    built: &crate::deck::Built,
    dofs: &fe_core::DofMap,
) -> Vec<String> {
    let n = dofs.n_eq();
    let mut out = Vec::new();
    for (j, w2) in modes.omega2.iter().enumerate() {
        let f = w2.max(0.0).sqrt() / std::f64::consts::TAU;
        if f >= MECHANISM_HZ {
            continue;
        }
        let shape = modes.shapes.col(j);
        let top = (0..n).max_by(|&a, &b| shape[a].abs().total_cmp(&shape[b].abs()));
        let Some(top) = top else { continue };
        let nd = dofs.dofs()[top];
        let p = built.model.nodes[nd.node.0];
        out.push(format!(
            "mode {} ({f:.3e} Hz, ω² = {w2:.3e} rad²/s²) is a mechanism: the structure moves freely, most in {} of the node at ({}, {}, {}) m; hold it with a support, a bearing or a constraint",
            j + 1,
            nd.dof.name(),
            p.x,
            p.y,
            p.z
        ));
    }
    out
}

/// With `trains`: the pencil of the structure with the trains standing at their start in
/// static equilibrium, each contact its tangent there
/// ([`solvers::coupled::coupled_pencil`]); none without trains.
fn pencil(
    run: &Run,
    m: &fe_core::SpMat,
) -> Result<Option<(fe_core::SpMat, fe_core::SpMat)>, RunError> {
    let Analysis::Modal { train_ids, .. } = run.a else {
        return Ok(None);
    };
    if train_ids.is_empty() {
        return Ok(None);
    }
    let model = crate::deck::ModelView {
        deck: run.d,
        built: &run.built,
        dofs: &run.dofs,
    };
    let trains = crate::train::TrainRun {
        trains: train_ids,
        speed: None,
        duration: 0.0,
        mode: None,
    };
    let fail = |e: String| run.fail(format!("the trains standing on the track: {e}"));
    let mut cp = crate::train::standing(model, &trains).map_err(fail)?;
    let f = vec![0.0; run.dofs.n_eq()];
    solvers::coupled::static_state(&run.k, &f, &mut cp).map_err(|e| run.solve_failed(e))?;
    solvers::coupled::coupled_pencil((&run.k, m), &cp, 0.0)
        .map(Some)
        .map_err(fail)
}
