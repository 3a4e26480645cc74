//! Transient analyses: direct integration (with trains, a controller, checkpoints) or
//! modal superposition, streamed outputs, and the quasi-static reference of the DAF.

use super::{
    contact_warning, mass_and_damping, sampling_warnings, transient_failure, Failure, Outcome, Run,
    RunError, TransientResult,
};
use crate::deck::{Analysis, IntegratorSpec, LayerChange};
use crate::stream::StreamSpec;
use fe_core::Coeffs;
use solvers::eigen::{self, EigenOptions};

/// A transient analysis: the response history from rest under the deck's loads, trains
/// and controller.
pub(super) fn run(run: &Run, warnings: &mut Vec<String>) -> Result<Outcome, RunError> {
    let Analysis::Transient {
        dt,
        duration,
        integrator,
        beta,
        gamma,
        alpha,
        rho_inf,
        rayleigh,
        output_every,
        points,
        speed,
        daf,
        modes,
        modal_damping,
        static_correction,
        layer_points,
        train_ids,
        contact,
        controller_id,
        layer_change,
        moving_train,
        acceleration_cutoff_hz,
        spectra,
        ..
    } = run.a
    else {
        return Err(run.fail("not a transient analysis".into()));
    };
    let Run {
        d,
        built,
        dofs,
        asm,
        k,
        out,
        opts,
        ..
    } = run;
    let model = crate::deck::ModelView {
        deck: d,
        built,
        dofs,
    };
    let fail = |message: String| run.fail(message);

    use crate::transient::DeckLoads;
    use solvers::transient::{System, TimeGrid};
    let out = out.ok_or_else(|| fail("a transient analysis needs an output folder".into()))?;
    let direct = *integrator != IntegratorSpec::Modal;
    let Restart {
        checkpoint: ckpt,
        resume,
        streams,
    } = restart(run, out, direct && opts.restart, *dt)?;
    let (m, c, (a0, a1)) = mass_and_damping(asm, built, rayleigh.as_ref());
    let params = alpha_params(*integrator, (*beta, *gamma), *alpha, *rho_inf)
        .map_err(|e| fail(e.to_string()))?;
    if *integrator == IntegratorSpec::Modal {
        no_element_dashpots(run)?;
    }
    let steps = (duration / dt).round().max(1.0) as usize;
    let mut loads = DeckLoads::with_train(d, built, dofs, *speed, moving_train.as_deref());
    warnings.extend(load_warnings(d, (*dt, *duration), &loads, *daf));
    warnings.extend(unused_keys(run.a));
    if *static_correction && *integrator == IntegratorSpec::Modal && !train_ids.is_empty() {
        warnings.push("`static_correction` does not apply with trains: the modes carry the contacts and the next as many estimate what is left out (summary `modal.error_estimate`); it is ignored — raise `modes` instead".into());
    }
    if !train_ids.is_empty() {
        warnings.extend(crate::diagnostics::rail_resolution(d, built));
    }
    let outputs = HistoryOutputs {
        points,
        layer_points,
        every: *output_every as usize,
        cutoff_hz: *acceleration_cutoff_hz,
    };
    let mut watch = Watchers::create(run, out, outputs, (steps, *dt), loads.clone())?;
    warnings.extend(watch.reaction_warnings(run));
    // the members' forces from their deformations only where the assembled products
    // would lose digits (issue 26)
    let products = direct.then(|| product_roundoff(run, &m));
    let members = products.filter(|p| p.needs_elementwise()).map(|p| {
        let forces = fe_core::DeformationForces::selected(&built.model, asm, p.members_needing(&m));
        super::MemberForces::of(forces, asm, built, (a0, a1))
    });
    let sys = System {
        elementwise: members.as_ref().map(|f| f.elementwise()),
        nonlinear: Some(solvers::transient::Nonlinear {
            model: &built.model,
            asm,
            tol: 1e-10,
            max_iter: 25,
        }),
        k,
        m: &m,
        c: &c,
    };
    let mut roundoff = None;
    if let Some(products) = products {
        let solve = solvers::transient::SolveRoundoff::of(&sys, params, *dt);
        warnings.extend(crate::diagnostics::solve_roundoff(built, dofs, &solve, *dt));
        roundoff = Some(super::Roundoff {
            products,
            members: members.as_ref().map_or(0, |f| f.count()),
            solve,
        });
    }
    let grid = TimeGrid { dt: *dt, steps };
    let frames = watch.series.as_ref().and_then(|s| vehicle_frames(run, s));
    let wheels = watch.reactions.as_ref().map(|r| r.wheels());
    let mut obs = watch.observers();
    let parts = DirectParts {
        model,
        trains: crate::train::TrainRun {
            trains: train_ids,
            speed: *speed,
            duration: *duration,
            mode: *contact,
        },
        controller: *controller_id,
        layer_change: *layer_change,
        frames,
        checkpoint: &ckpt,
        resume: resume.as_ref().map(|r| r.1.as_slice()),
        out,
        every: *output_every as usize,
        wheels,
    };
    let integrated = match (integrator, modes) {
        (IntegratorSpec::Modal, Some(nm)) => {
            let spec = ModalSpec {
                modes: *nm as usize,
                damping: modal_damping.unwrap_or(0.0),
                rayleigh: (a0, a1),
                static_correction: *static_correction,
            };
            modal_superposition(run, &m, (spec, params, grid), (&mut loads, &mut obs), parts)?
        }
        _ => direct_integration(run, (sys, params, grid), &mut loads, &mut obs, parts)?,
    };
    drop(obs);
    let ended = Ended {
        out,
        restart: (ckpt, streams),
        spectra: *spectra,
        daf: daf.then_some(points.as_slice()),
    };
    let mut result = complete(run, watch, integrated, ended, &mut loads)?;
    result.roundoff = roundoff;
    if let Some(v) = &result.vehicle {
        warnings.extend(contact_warning(v, steps));
        let ends = rail_ends(run);
        let limits = (&d.diagnostics, *dt);
        warnings.extend(crate::diagnostics::train_warnings(v, &ends, limits));
    }
    Ok(Outcome::Transient(Box::new(result)))
}

/// The observers of a run's steps: the history writer, the progress line, the Ctrl-C
/// check and the VTK series (when asked for); with the history file's name, the step
/// count and Δt (s).
struct Watchers {
    writer: crate::transient::HistoryWriter,
    envelopes: crate::envelope::BeamEnvelopes,
    forces: crate::envelope::PartForces,
    reactions: Option<crate::reactions::SupportReactions>,
    progress: crate::transient::Progress,
    stop: crate::interrupt::Check,
    series: Option<crate::vtk::Series>,
    file: String,
    grid: (usize, f64),
}

impl Watchers {
    /// The observers of a run of `steps` steps of `dt` (s) under `loads`, writing into
    /// `out`.
    fn create(
        run: &Run,
        out: &std::path::Path,
        outputs: HistoryOutputs,
        (steps, dt): (usize, f64),
        loads: crate::transient::DeckLoads,
    ) -> Result<Self, RunError> {
        let file = format!("{}_history.csv", run.name);
        let every = outputs.every;
        let writer = history_writer(run, &out.join(&file), outputs, dt)
            .map_err(|e| history_failed(run, out, &file, e))?;
        Ok(Watchers {
            writer,
            envelopes: crate::envelope::BeamEnvelopes::new(&run.built, &run.dofs),
            forces: crate::envelope::PartForces::new(run.d, &run.built, &run.dofs),
            reactions: crate::reactions::SupportReactions::new(&run.built, &run.dofs, Some(loads))
                .map_err(|e| run.fail(e))?
                .into_nonempty(),
            progress: match run.opts.quiet {
                true => crate::transient::Progress::hidden(),
                false => crate::transient::Progress::new(&run.name, steps),
            },
            stop: crate::interrupt::Check,
            series: vtk_series(run, out, (every, steps))?,
            file,
            grid: (steps, dt),
        })
    }

    /// What the support reactions leave out.
    fn reaction_warnings(&self, run: &Run) -> Vec<String> {
        let r = self.reactions.as_ref();
        r.map_or(vec![], |r| r.warnings(run.d, &run.built))
    }

    /// The observers, each called after every step.
    fn observers(&mut self) -> crate::transient::Observers<'_> {
        let mut list: Vec<&mut dyn solvers::transient::StepObserver> = vec![
            &mut self.writer,
            &mut self.envelopes,
            &mut self.forces,
            &mut self.progress,
            &mut self.stop,
        ];
        if let Some(r) = self.reactions.as_mut() {
            list.push(r);
        }
        if let Some(s) = self.series.as_mut() {
            list.push(s);
        }
        crate::transient::Observers(list)
    }
}

/// A failure to write the history file `file` in `out`.
fn history_failed(run: &Run, out: &std::path::Path, file: &str, e: std::io::Error) -> RunError {
    run.failed((
        Failure::Output,
        format!("cannot write {}: {e}", out.join(file).display()),
    ))
}

/// What is done once the steps end in the output folder: the checkpoint and the streams set aside for a
/// restart (dropped when the run completed), whether to write the amplitude spectra, and
/// the output points of the quasi-static reference of the DAF, when asked for.
struct Ended<'a> {
    out: &'a std::path::Path,
    restart: (std::path::PathBuf, [String; 4]),
    spectra: bool,
    daf: Option<&'a [crate::deck::PointSpec]>,
}

/// The result of a run whose steps ended: the history closed (valid up to its last step
/// also when the integration failed, whose error then comes back); for a completed run
/// no checkpoint left, the spectra and the quasi-static peaks.
fn complete(
    run: &Run,
    watch: Watchers,
    integrated: DirectOutcome,
    ended: Ended,
    loads: &mut crate::transient::DeckLoads,
) -> Result<TransientResult, RunError> {
    let out = ended.out;
    let res = integrated
        .result
        .map_err(|e| run.failed(transient_failure(&run.built, &run.dofs, e)));
    let Watchers {
        writer,
        file,
        envelopes,
        forces,
        reactions,
        ..
    } = watch;
    let (steps, dt) = watch.grid;
    let (mut peaks, layer_peaks) = writer
        .finish()
        .map_err(|e| history_failed(run, out, &file, e))?;
    res?;
    // complete: no restart needed, nothing left aside
    let (ckpt, streams) = ended.restart;
    let _ = std::fs::remove_file(&ckpt);
    for f in &streams {
        crate::stream::drop_aside(&out.join(f));
    }
    let spectra = match ended.spectra {
        true => Some(
            crate::spectrum::write(out, &run.name, &out.join(&file)).map_err(|e| run.fail(e))?,
        ),
        false => None,
    };
    let write = |suffix: &str, e: &crate::envelope::BeamEnvelopes| {
        let name = format!("{}_{suffix}.csv", run.name);
        crate::output::write_atomic(&out.join(&name), &e.csv())
            .map(|_| (e.extremes(), name.clone()))
            .map_err(|err| history_failed(run, out, &name, err))
    };
    let mut static_envelopes = None;
    if let Some(points) = ended.daf {
        let mut quasi = crate::envelope::BeamEnvelopes::new(&run.built, &run.dofs);
        quasi_static_peaks(run, points, loads, (steps, dt), (&mut peaks, &mut quasi))?;
        static_envelopes = Some(write("static_envelopes", &quasi)?);
    }
    let part_forces = match forces.is_empty() {
        true => None,
        false => Some(part_forces(run, out, &forces)?),
    };
    let reactions = match reactions {
        None => None,
        Some(r) => {
            let name = format!("{}_reactions.csv", run.name);
            crate::output::write_atomic(&out.join(&name), &r.csv())
                .map_err(|e| history_failed(run, out, &name, e))?;
            Some((r.extremes(), name))
        }
    };
    Ok(TransientResult {
        reactions,
        part_forces,
        envelopes: write("envelopes", &envelopes)?,
        static_envelopes,
        steps,
        dt,
        history_csv: file,
        peaks,
        layer_peaks,
        vehicle: integrated.vehicle,
        control: integrated.control,
        spectra,
        newton: integrated.newton,
        modal: integrated.modal,
        roundoff: None,
    })
}

/// The ends of the track's rails where the rigid track begins, with the rail's static
/// compliance there (the vertical deflection under a unit force, from K; zero where the
/// end's uz is fixed). None when K cannot be factored (a structure held by its mass
/// alone): no compliance to judge.
fn rail_ends(run: &Run) -> Vec<crate::diagnostics::RailEnd> {
    use fe_core::{Dof, NodeDof};
    let Some(track) = run.d.track.as_ref() else {
        return vec![];
    };
    let mut ends = Vec::new();
    for &r in &track.rail_ids {
        let b = &run.built.beams[r];
        for (end, s, rigid) in [
            ("start", 0, track.rigid_before),
            ("end", b.nodes.len() - 1, track.rigid_after),
        ] {
            if rigid > 0.0 {
                let eq = run.dofs.eq(NodeDof::new(b.nodes[s], Dof::Uz));
                ends.push((b.name.clone(), end, b.mesh.x[s], eq));
            }
        }
    }
    let mut fac = ends
        .iter()
        .any(|e| e.3.is_some())
        .then(|| {
            let mut fac = solvers::SymmetricFactor::analyze(run.k.symbolic()).ok()?;
            fac.factor(run.k.as_ref()).ok()?;
            Some(fac)
        })
        .flatten();
    let n = run.dofs.n_eq();
    let mut compliance = |eq: usize| {
        let fac = fac.as_mut()?;
        let mut u = vec![0.0; n];
        u[eq] = 1.0;
        fac.solve_in_place(faer::MatMut::from_column_major_slice_mut(&mut u, n, 1));
        Some(u[eq])
    };
    ends.into_iter()
        .filter_map(|(rail, end, x, eq)| {
            Some(crate::diagnostics::RailEnd {
                rail,
                end,
                x,
                compliance: match eq {
                    Some(eq) => compliance(eq)?,
                    None => 0.0,
                },
            })
        })
        .collect()
}

/// Modal superposition needs proportional damping: a model with element dashpots is
/// refused.
fn no_element_dashpots(run: &Run) -> Result<(), RunError> {
    let c = run.asm.assemble(&run.built.model, Coeffs::DAMPING);
    if c.val().iter().any(|&v| v != 0.0) {
        return Err(run.fail(
            "the model has element dashpots (non-proportional damping): modal superposition covers modal and Rayleigh damping only; use a direct integrator".into(),
        ));
    }
    Ok(())
}

/// The warnings on the loads of a run of Δt and duration (s): loads the time step
/// cannot follow, moving loads still on the structure at the end.
fn load_warnings(
    d: &crate::deck::Deck,
    (dt, duration): (f64, f64),
    loads: &crate::transient::DeckLoads,
    daf: bool,
) -> Vec<String> {
    let mut w = sampling_warnings(d, dt, loads);
    let left = loads.crossing_time();
    if loads.has_moving() && left > duration + 0.5 * dt {
        w.push(format!(
            "the moving loads leave the structure at t = {left:.4} s, after the end of the run ({duration} s){}; run to duration ≥ {left:.4} s",
            if daf {
                ": the peaks and the DAF are those of a crossing cut short, not of the crossing"
            } else {
                ": the peaks are those of a crossing cut short"
            }
        ));
    }
    w
}

/// The keys of a transient analysis that its integrator does not read: each named
/// (they would otherwise be ignored in silence).
fn unused_keys(a: &Analysis) -> Vec<String> {
    let Analysis::Transient {
        integrator,
        modes,
        modal_damping,
        static_correction,
        beta,
        gamma,
        alpha,
        rho_inf,
        ..
    } = a
    else {
        return vec![];
    };
    use IntegratorSpec::{GeneralizedAlpha, Hht, Modal, Newmark};
    let applies: [(&str, bool, &[IntegratorSpec]); 7] = [
        ("beta", beta.is_some(), &[Newmark, Modal]),
        ("gamma", gamma.is_some(), &[Newmark, Modal]),
        ("alpha", alpha.is_some(), &[Hht]),
        ("rho_inf", rho_inf.is_some(), &[GeneralizedAlpha]),
        ("modes", modes.is_some(), &[Modal]),
        ("modal_damping", modal_damping.is_some(), &[Modal]),
        ("static_correction", *static_correction, &[Modal]),
    ];
    applies
        .iter()
        .filter(|(_, given, members)| *given && !members.contains(integrator))
        .map(|(key, _, members)| {
            let names: Vec<&str> = members.iter().map(|m| m.name()).collect();
            format!(
                "`{key}` does not apply to integrator = \"{}\" (only to {}): it is ignored; remove it or choose that integrator",
                integrator.name(),
                names.join(", ")
            )
        })
        .collect()
}

/// What the history CSV records: the output points, the layer points, every how many
/// steps, and the cut-off (Hz) of the filtered accelerations.
struct HistoryOutputs<'a> {
    points: &'a [crate::deck::PointSpec],
    layer_points: &'a [crate::deck::LayerPointSpec],
    every: usize,
    cutoff_hz: Option<f64>,
}

/// The history writer of the analysis at `path`, its points interpolated by the beam
/// elements.
fn history_writer(
    run: &Run,
    path: &std::path::Path,
    o: HistoryOutputs,
    dt: f64,
) -> std::io::Result<crate::transient::HistoryWriter> {
    let (d, built, dofs) = (run.d, &run.built, &run.dofs);
    let probes = o
        .points
        .iter()
        .map(|p| crate::transient::Probe::new(built, dofs, p))
        .collect();
    let layer_probes = o
        .layer_points
        .iter()
        .map(|p| crate::transient::LayerProbe::new(d, built, dofs, p))
        .collect();
    let filter = o
        .cutoff_hz
        .and_then(|fc| solvers::filter::LowPass::new(fc, dt));
    crate::transient::HistoryWriter::create(path, probes, layer_probes, o.every, filter)
}

/// The vehicles' VTK frames of a series, at the rail beam's elevation.
fn vehicle_frames(run: &Run, s: &crate::vtk::Series) -> Option<crate::vtk::VehicleFrames> {
    let t = run.d.track.as_ref()?;
    let rail = &run.built.beams[t.rail_ids[0]];
    Some(crate::vtk::VehicleFrames::new(s, rail.z))
}

/// The most VTK frames a transient writes unless `vtk_every` asks for more.
const VTK_FRAMES: usize = 500;

/// The VTK series of the analysis when the deck asks for VTK: every `vtk_every` steps,
/// by default the least multiple of `output_every` that keeps a run of `steps` steps
/// within [`VTK_FRAMES`] frames.
fn vtk_series(
    run: &Run,
    out: &std::path::Path,
    (output_every, steps): (usize, usize),
) -> Result<Option<crate::vtk::Series>, RunError> {
    // by default a multiple of the history's stride that gives at most VTK_FRAMES frames
    let stride = output_every.max(1);
    let default = stride * steps.div_ceil(VTK_FRAMES * stride).max(1);
    let Some(every) = run
        .d
        .output
        .as_ref()
        .filter(|o| o.vtk)
        .map(|o| o.vtk_every.map_or(default, |e| e as usize))
    else {
        return Ok(None);
    };
    let geometry = crate::vtk::Geometry::new(&run.built, &run.dofs);
    crate::vtk::Series::create(geometry, out, &run.name, every)
        .map(Some)
        .map_err(|e| {
            run.failed((
                Failure::Output,
                format!("cannot write the VTK series in {}: {e}", out.display()),
            ))
        })
}

/// Modal superposition settings: the lowest `modes`, the modal damping ratio of each,
/// the Rayleigh coefficients (a₀, a₁) and the static correction.
struct ModalSpec {
    modes: usize,
    damping: f64,
    rayleigh: (f64, f64),
    static_correction: bool,
}

/// The response by modal superposition over the lowest modes of (K, M), with
/// ζ_j = ζ_modal + a₀/(2ω_j) + a₁ω_j/2 (Rayleigh, Chopra 2012, Eq. 11.4.6); with trains,
/// the modes and the vehicles stepped together by the generalized-α rule `params`
/// (`solvers::modal_superposition::integrate_modal_coupled`).
fn modal_superposition(
    run: &Run,
    m: &fe_core::SpMat,
    (spec, params, grid): (
        ModalSpec,
        solvers::transient::AlphaParams,
        solvers::transient::TimeGrid,
    ),
    (loads, obs): (
        &mut crate::transient::DeckLoads,
        &mut crate::transient::Observers,
    ),
    mut parts: DirectParts,
) -> Result<DirectOutcome, RunError> {
    let n = run.dofs.n_eq();
    let trains = !parts.trains.trains.is_empty();
    // with trains, as many modes again estimate the truncation
    let wanted = if trains { 2 * spec.modes } else { spec.modes };
    let req = eigen::ModeRequest::Lowest(wanted.min(n));
    let md =
        eigen::solve(&run.k, m, req, &EigenOptions::default()).map_err(|e| run.solve_failed(e))?;
    let (a0, a1) = spec.rayleigh;
    let zeta: Vec<f64> = md
        .omega()
        .iter()
        .map(|&w| {
            spec.damping
                + if w > 0.0 {
                    a0 / (2.0 * w) + a1 * w / 2.0
                } else {
                    0.0
                }
        })
        .collect();
    let used = spec.modes.min(md.len());
    let mut account = super::ModalUse {
        freq_hz: md.freq_hz()[..used].to_vec(),
        static_correction: spec.static_correction && !trains,
        estimate: None,
    };
    use solvers::modal_superposition::{integrate_modal, integrate_modal_coupled, ModalStructure};
    let Some(mut tc) = train_coupling(run, &mut parts)? else {
        let corr = spec.static_correction.then_some(&run.k);
        return Ok(DirectOutcome {
            result: integrate_modal(&md, &zeta, grid, loads, corr, obs),
            vehicle: None,
            control: None,
            newton: None,
            modal: Some(account),
        });
    };
    let structure = ModalStructure {
        modes: &md,
        zeta: &zeta,
        coupled: used,
    };
    let result = integrate_modal_coupled(structure, (params, grid), loads, &mut tc, obs);
    let result = result.map(|e| {
        account.estimate = Some((e, md.len()));
        grid.steps
    });
    Ok(DirectOutcome {
        result,
        vehicle: Some(tc.finish().map_err(|e| output_failed(run, parts.out, e))?),
        control: None,
        newton: None,
        modal: Some(account),
    })
}

/// What a direct integration runs besides the structure: the trains on their track, the
/// layer controller, the VTK frames of the vehicles, the checkpoint file, the record to
/// resume from and the output folder.
struct DirectParts<'a> {
    model: crate::deck::ModelView<'a>,
    trains: crate::train::TrainRun<'a>,
    controller: Option<usize>,
    layer_change: LayerChange,
    frames: Option<crate::vtk::VehicleFrames>,
    checkpoint: &'a std::path::Path,
    resume: Option<&'a [u8]>,
    out: &'a std::path::Path,
    /// Steps between written rows of the streamed files.
    every: usize,
    /// The wheels' shares on the support reactions, when the beams have supports.
    wheels: Option<crate::reactions::SharedShares>,
}

/// The integration's outcome with the vehicles' and the controller's results and the
/// Newton iterations.
struct DirectOutcome {
    result: Result<usize, solvers::transient::TransientError>,
    vehicle: Option<crate::train::VehicleResult>,
    control: Option<crate::control::ControlResult>,
    newton: Option<solvers::transient::NewtonStats>,
    modal: Option<super::ModalUse>,
}

/// Direct integration by the generalized-α family, with the deck's trains, controller
/// and checkpoints.
fn direct_integration(
    run: &Run,
    (sys, params, grid): (
        solvers::transient::System,
        solvers::transient::AlphaParams,
        solvers::transient::TimeGrid,
    ),
    loads: &mut crate::transient::DeckLoads,
    obs: &mut crate::transient::Observers,
    mut parts: DirectParts,
) -> Result<DirectOutcome, RunError> {
    let (out, name, every) = (parts.out, &run.name, parts.every);
    let mut tc = train_coupling(run, &mut parts)?;
    let mut ctl = match parts.controller {
        None => None,
        Some(c) => {
            let cfile = format!("{name}_control.csv");
            let controller = crate::control::LayerController::new(
                parts.model,
                c,
                (sys.k, sys.m),
                (parts.layer_change == LayerChange::Matrix).then_some(&run.asm),
                StreamSpec {
                    path: &out.join(&cfile),
                    file: cfile.clone(),
                    every,
                },
            );
            Some(controller.map_err(|e| run.fail(e))?)
        }
    };
    let mut sink = |step: usize, record: &[u8]| {
        crate::checkpoint::write(parts.checkpoint, &run.opts.deck_hash, name, step, record)
    };
    let zeros = vec![0.0; run.dofs.n_eq()];
    let mut newton = run
        .asm
        .has_nonlinear()
        .then(solvers::transient::NewtonStats::default);
    let hooks = solvers::transient::Hooks {
        coupling: tc
            .as_mut()
            .map(|t| t as &mut dyn solvers::coupled::PointCoupling),
        controller: ctl
            .as_mut()
            .map(|c| c as &mut dyn solvers::transient::Controller),
        checkpoints: run
            .opts
            .checkpoint_every
            .map(|every| solvers::transient::Checkpoints {
                every: every.max(1),
                sink: &mut sink,
            }),
        resume: parts.resume,
        newton: newton.as_mut(),
    };
    let r = solvers::transient::integrate_coupled(
        sys,
        params,
        grid,
        (&zeros, &zeros),
        loads,
        obs,
        hooks,
    );
    let io = |e: std::io::Error| output_failed(run, out, e);
    let vehicle = tc.map(|t| t.finish()).transpose().map_err(io)?;
    let control = ctl.map(|c| c.finish()).transpose().map_err(io)?;
    Ok(DirectOutcome {
        result: r,
        vehicle,
        control,
        newton,
        modal: None,
    })
}

/// The round-off of the assembled products of the run's structure with mass `m`
/// (`solvers::transient::ProductRoundoff`), its lowest eigenvalue by the eigen solver (one
/// mode; Lanczos above 200 equations). A structure whose lowest mode cannot be found
/// (a mechanism) is taken as ill-conditioned: its members' forces come from their
/// deformations.
fn product_roundoff(run: &Run, m: &fe_core::SpMat) -> solvers::transient::ProductRoundoff {
    let opts = EigenOptions {
        dense_limit: 200,
        ..Default::default()
    };
    let lowest = eigen::solve(&run.k, m, eigen::ModeRequest::Lowest(1), &opts)
        .ok()
        .and_then(|md| md.omega2.first().copied());
    solvers::transient::ProductRoundoff::of(&run.k, m, lowest)
}

/// The deck's trains on their track as the coupling of a run (`None` without trains),
/// writing `<name>_vehicle.csv` and the wheels' shares of the support reactions.
fn train_coupling(
    run: &Run,
    parts: &mut DirectParts,
) -> Result<Option<crate::train::TrackCoupling>, RunError> {
    if parts.trains.trains.is_empty() {
        return Ok(None);
    }
    let vfile = format!("{}_vehicle.csv", run.name);
    let coupling = crate::train::TrackCoupling::new(
        parts.model,
        &parts.trains,
        StreamSpec {
            path: &parts.out.join(&vfile),
            file: vfile.clone(),
            every: parts.every,
        },
        parts.frames.take(),
    );
    let coupling = coupling.map_err(|e| run.fail(e))?;
    Ok(Some(match (parts.wheels.take(), run.d.track.as_ref()) {
        (Some(w), Some(t)) => coupling.with_wheel_shares(w, t.rail_ids.clone()),
        _ => coupling,
    }))
}

/// The failure of writing into the output folder `out`.
fn output_failed(run: &Run, out: &std::path::Path, e: std::io::Error) -> RunError {
    run.failed((
        Failure::Output,
        format!("cannot write in {}: {e}", out.display()),
    ))
}

/// The checkpoint file of an analysis, the state to resume from (when restarting) and
/// the streamed files set aside for the writers to take back.
struct Restart {
    checkpoint: std::path::PathBuf,
    resume: Option<(usize, Vec<u8>)>,
    streams: [String; 4],
}

/// A restart: the interrupted run's state (when `restarting`), its files set aside for
/// the writers.
fn restart(
    run: &Run,
    out: &std::path::Path,
    restarting: bool,
    dt: f64,
) -> Result<Restart, RunError> {
    let (name, opts) = (&run.name, run.opts);
    let failed = |e: (Failure, String)| run.failed(e);
    let ckpt = crate::checkpoint::path(out, name);
    let resume = match restarting {
        true => crate::checkpoint::read(&ckpt, &opts.deck_hash, name)
            .map_err(|e| failed((Failure::Output, e)))?,
        false => None,
    };
    let streams = [
        format!("{name}_history.csv"),
        format!("{name}_vehicle.csv"),
        format!("{name}_control.csv"),
        format!("{name}.pvd"),
    ];
    if let Some((step, _)) = &resume {
        // on the terminal only: the results equal an uninterrupted run's
        eprintln!(
            "analysis \"{name}\": resumed from its checkpoint at step {step} (t = {} s)",
            *step as f64 * dt
        );
        for f in &streams {
            crate::stream::set_aside(&out.join(f)).map_err(|e| {
                failed((
                    Failure::Output,
                    format!("cannot restart in {}: {e}", out.display()),
                ))
            })?;
        }
    }
    Ok(Restart {
        checkpoint: ckpt,
        resume,
        streams,
    })
}

/// The generalized-α member of the deck's integrator with its defaults: Newmark
/// β = ¼, γ = ½ (also for modal superposition's reference), HHT α = −0.05,
/// generalized-α ρ∞ = 0.8.
fn alpha_params(
    integrator: IntegratorSpec,
    (beta, gamma): (Option<f64>, Option<f64>),
    alpha: Option<f64>,
    rho_inf: Option<f64>,
) -> Result<solvers::transient::AlphaParams, fe_core::FeError> {
    use solvers::transient::AlphaParams;
    match integrator {
        IntegratorSpec::Newmark | IntegratorSpec::Modal => Ok(AlphaParams::newmark(
            beta.unwrap_or(0.25),
            gamma.unwrap_or(0.5),
        )),
        IntegratorSpec::Hht => AlphaParams::hht(alpha.unwrap_or(-0.05)),
        IntegratorSpec::GeneralizedAlpha => AlphaParams::generalized_alpha(rho_inf.unwrap_or(0.8)),
    }
}

/// The pads' and layers' force extremes, their CSVs written into `out`.
fn part_forces(
    run: &Run,
    out: &std::path::Path,
    f: &crate::envelope::PartForces,
) -> Result<super::PartForcesResult, RunError> {
    let (pads, layers) = f.csv();
    let names = (
        format!("{}_pad_forces.csv", run.name),
        format!("{}_layer_forces.csv", run.name),
    );
    for (name, text) in [(&names.0, pads), (&names.1, layers)] {
        crate::output::write_atomic(&out.join(name), &text)
            .map_err(|e| history_failed(run, out, name, e))?;
    }
    let (pads, layers) = f.extremes();
    Ok(super::PartForcesResult {
        pads,
        layers,
        csv: names,
    })
}

/// The quasi-static response K u = f(t) at every step (0..=steps, Δt): each output
/// point's largest |u|, the reference of the DAF, into `peaks`, and its envelopes
/// along the beams.
fn quasi_static_peaks(
    run: &Run,
    points: &[crate::deck::PointSpec],
    loads: &mut crate::transient::DeckLoads,
    (steps, dt): (usize, f64),
    (peaks, envelopes): (
        &mut [crate::transient::Peaks],
        &mut crate::envelope::BeamEnvelopes,
    ),
) -> Result<(), RunError> {
    use crate::transient::Probe;
    use solvers::transient::LoadHistory;
    let (k, built, dofs) = (&run.k, &run.built, &run.dofs);
    let mut fac =
        solvers::SymmetricFactor::analyze(k.symbolic()).map_err(|e| run.fail(e.to_string()))?;
    fac.factor(k.as_ref()).map_err(|e| run.solve_failed(e))?;
    let probes: Vec<Probe> = points.iter().map(|p| Probe::new(built, dofs, p)).collect();
    let n = dofs.n_eq();
    let (mut f, mut u, mut r) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut max = vec![0.0f64; probes.len()];
    // refined against K u formed element by element while the first correction shows
    // round-off above the digits the time loop keeps with assembled products
    // (ASSEMBLED_UP_TO, issue 26): the conditioning is K's, the same at every step
    let members = super::MemberForces::new(&run.asm, built, (0.0, 0.0));
    let internal = members.elementwise().internal();
    let mut refine = true;
    for step in 0..=steps {
        loads.load_into(step as f64 * dt, &mut f);
        u.copy_from_slice(&f);
        fac.solve_in_place(faer::MatMut::from_column_major_slice_mut(&mut u, n, 1));
        if refine && u.iter().any(|x| *x != 0.0) {
            let first = internal.refine_static(&mut fac, &f, &mut u, &mut r);
            refine = first > solvers::transient::ASSEMBLED_UP_TO;
        }
        envelopes.record(&u);
        for (mx, p) in max.iter_mut().zip(&probes) {
            *mx = mx.max(p.value(&u).abs());
        }
    }
    for (pk, mx) in peaks.iter_mut().zip(max) {
        pk.static_abs_max = Some(mx);
    }
    Ok(())
}
