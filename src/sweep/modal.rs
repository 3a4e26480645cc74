//! The modal path of a speed sweep of moving loads (`integrator = "modal"`, no trains):
//! the bridge's modes up to the cut-off are computed once for every speed; each speed is
//! stepped in modal coordinates only (`solvers::modal_superposition::ModalStepper`,
//! exact for loads linear over a step, Chopra 2012 §5.2), and the output points are read
//! from the modes with the static correction of the mode-acceleration method (Chopra
//! 2012 §12.12): u_p = Σ_j φ_j(p) q_j + g_p·f − Σ_j φ_j(p) p_j/ω_j², where K g_p = b_p
//! is the point's influence vector (b_p its interpolation row; g_p·f is the static
//! response at p by reciprocity, K symmetric), which also gives the DAF's quasi-static
//! reference. The modes are the deck's `modes` lowest, or every mode up to
//! [`USED_FACTOR`] times the acceleration cut-off (EN 1991-2 6.4.6.3.3 and EN 1990
//! A2.4.4.2.1: max(30 Hz, 1.5 f₁, f₃)): the filter lets part of the modes above its
//! cut-off through, and the unfiltered peaks hold them all. Measured on hslm_32m's
//! girder (HSLM-A1, 150–420 km/h) against direct integration at Δt = 1e-4 s: modes up to
//! 1× the cut-off leave 1.1 % in the filtered and 5 % in the unfiltered peak |az|, 3× 0.4 %
//! and 1.7 %, 6× 0.3 % and 0.4 % (the direct path's own error at that Δt); |uz| and the
//! DAF agree to 4e-5 from 1×. Twice as many modes run alongside (the next ones, or those
//! up to twice the frequency), and the change of the peaks when they are added is the
//! summary's error estimate. Modes damped at or above critical by the Rayleigh term are
//! left to the static correction. A case writes no files of its own: the sweep's envelope
//! holds its peaks.

use crate::deck::{Analysis, Built};
use crate::transient::{DeckLoads, Peaks, Probe};
use fe_core::{Coeffs, DofMap};
use solvers::filter::LowPass;
use solvers::modal_superposition::ModalStepper;

/// What every speed of a modal sweep shares: the modes, their damping, the output
/// points in modal space and their influence vectors.
pub(super) struct Basis {
    /// ω_j (rad/s) of every mode computed (up to twice the cut-off).
    omega: Vec<f64>,
    /// ζ_j: the modal damping plus Rayleigh's a₀/(2ω) + a₁ω/2.
    zeta: Vec<f64>,
    /// The mode shapes by equation: row i holds φ_j(i) of every mode j (n × modes).
    by_dof: Vec<f64>,
    /// The modes up to the cut-off: the response; the rest only estimates its error.
    used: usize,
    /// The cut-off (Hz) of the modes used, when set by frequency.
    cutoff_hz: Option<f64>,
    points: Vec<PointBasis>,
}

/// An output point in modal space: its name, uz and M of every mode and their static
/// shares (φ_j(p)/ω_j², zero for a rigid mode), and the influence vectors of uz and M
/// (K g = b).
struct PointBasis {
    name: String,
    uz: Vec<f64>,
    my: Vec<f64>,
    uz_static: Vec<f64>,
    my_static: Vec<f64>,
    g_uz: Vec<f64>,
    g_my: Vec<f64>,
}

/// The modes used are those up to this many times the acceleration cut-off.
pub(super) const USED_FACTOR: f64 = 6.0;

/// The choice of modes of a modal sweep: the deck's count, or every mode up to
/// [`USED_FACTOR`] times the acceleration cut-off (Hz).
#[derive(Copy, Clone)]
pub(super) enum Cut {
    /// The `modes` lowest.
    Count(usize),
    /// Every mode up to [`USED_FACTOR`] times this acceleration cut-off (Hz).
    Frequency(f64),
}

impl Basis {
    /// The modes of sweep `a`'s structure (`built`, numbered by `dofs`) as `cut` chooses
    /// them and as many again for the estimate, their damping (modal ratio `zeta0` plus
    /// Rayleigh (a₀, a₁)), and the output points of `a`.
    pub(super) fn new(
        a: &Analysis,
        (built, dofs): (&Built, &DofMap),
        cut: Cut,
        damping: (f64, (f64, f64)),
    ) -> Result<Self, String> {
        let asm = fe_core::Assembler::new(&built.model, dofs).map_err(|e| e.to_string())?;
        let k = asm.assemble(&built.model, Coeffs::STIFFNESS);
        let m = asm.assemble(&built.model, Coeffs::MASS);
        let dashpots = asm.assemble(&built.model, Coeffs::DAMPING);
        if dashpots.val().iter().any(|c| *c != 0.0) {
            return Err("the model has element dashpots (non-proportional damping): the modal path covers modal and Rayleigh damping only; use a direct integrator".into());
        }
        let n = dofs.n_eq();
        let request = match cut {
            Cut::Count(c) => solvers::eigen::ModeRequest::Lowest((2 * c).min(n)),
            Cut::Frequency(fc) => solvers::eigen::ModeRequest::Band {
                f_lo: 0.0,
                f_hi: 2.0 * USED_FACTOR * fc,
            },
        };
        let modes = solvers::eigen::solve(&k, &m, request, &Default::default())
            .map_err(|e| format!("the modes of the modal path: {e}"))?;
        let (kept, omega, zeta) = below_critical(&modes, damping);
        let used = match cut {
            Cut::Count(c) => c.min(omega.len()),
            Cut::Frequency(fc) => {
                let top = USED_FACTOR * fc * std::f64::consts::TAU;
                omega.iter().filter(|w| **w <= top).count()
            }
        };
        if used == 0 {
            return Err(
                "no mode below the cut-off of the modal path (below critical damping)".into(),
            );
        }
        // the kept modes column by column, and row by row (one equation's modal values)
        let phi = &modes.shapes;
        let shapes: Vec<Vec<f64>> = kept
            .iter()
            .map(|&j| (0..n).map(|i| phi[(i, j)]).collect())
            .collect();
        let by_dof = (0..n)
            .flat_map(|i| kept.iter().map(move |&j| (i, j)))
            .map(|(i, j)| phi[(i, j)])
            .collect();
        let mut fac = solvers::SymmetricFactor::analyze(k.symbolic()).map_err(|e| e.to_string())?;
        fac.factor(k.as_ref()).map_err(|e| e.to_string())?;
        let Analysis::Transient { points, .. } = a else {
            unreachable!("validated: sweeps are transient")
        };
        let points = points
            .iter()
            .map(|p| PointBasis::new(&Probe::new(built, dofs, p), (&shapes, &omega), &mut fac))
            .collect();
        Ok(Basis {
            omega,
            zeta,
            by_dof,
            used,
            cutoff_hz: match cut {
                Cut::Frequency(fc) => Some(fc),
                Cut::Count(_) => None,
            },
            points,
        })
    }

    /// The modes used (the response's; the rest estimate its error).
    pub(super) fn used(&self) -> usize {
        self.used
    }

    /// The summary's account of the modes: how many and which were used, the cut-off,
    /// how many the estimate added and the estimate (`error`: the largest relative change
    /// of a point's peak |uz| or filtered |az| over the cases; with `trains`, the largest
    /// share of the estimating modes, `solvers::modal_superposition::TruncationEstimate`).
    pub(super) fn json(&self, error: f64, trains: bool) -> serde_json::Value {
        let hz: Vec<f64> = self
            .omega
            .iter()
            .map(|w| w / std::f64::consts::TAU)
            .collect();
        serde_json::json!({
            "method": match trains {
                false => "modal superposition, exact per step, static correction",
                true => "modal superposition coupled to the vehicles, generalized-α",
            },
            "modes": self.used,
            "freq_hz": hz[..self.used],
            "acceleration_cutoff_hz": self.cutoff_hz,
            "modes_up_to_hz": self.cutoff_hz.map(|fc| USED_FACTOR * fc),
            "estimate_modes": self.omega.len(),
            "estimate_freq_hz": hz[self.used..],
            "error_estimate": error,
        })
    }
}

/// The modes damped below critical by ζ(ω) = ζ₀ + a₀/(2ω) + a₁ω/2 (Chopra 2012, Eq.
/// 11.4.6; the others are quasi-static, left to the static correction): their indices,
/// ω (rad/s) and ζ.
fn below_critical(
    modes: &solvers::eigen::Modes,
    (zeta0, (a0, a1)): (f64, (f64, f64)),
) -> (Vec<usize>, Vec<f64>, Vec<f64>) {
    let zeta = |w: f64| {
        zeta0
            + if w > 0.0 {
                a0 / (2.0 * w) + a1 * w / 2.0
            } else {
                0.0
            }
    };
    let all = modes.omega();
    let kept: Vec<usize> = (0..all.len()).filter(|&j| zeta(all[j]) < 1.0).collect();
    let omega: Vec<f64> = kept.iter().map(|&j| all[j]).collect();
    let damping = omega.iter().map(|&w| zeta(w)).collect();
    (kept, omega, damping)
}

impl PointBasis {
    /// The point of `probe` in the modal space of `shapes` (ω = `omega`), its influence
    /// vectors solved with the factored K.
    fn new(
        probe: &Probe,
        (shapes, omega): (&[Vec<f64>], &[f64]),
        fac: &mut solvers::SymmetricFactor,
    ) -> Self {
        let n = shapes.first().map_or(0, Vec::len);
        let mut influence = |add: &dyn Fn(&mut [f64])| {
            let mut g = vec![0.0; n];
            add(&mut g);
            fac.solve_in_place(faer::MatMut::from_column_major_slice_mut(&mut g, n, 1));
            g
        };
        let uz: Vec<f64> = shapes.iter().map(|s| probe.value(s)).collect();
        let my: Vec<f64> = shapes.iter().map(|s| probe.bending_moment(s)).collect();
        let statics = |row: &[f64]| -> Vec<f64> {
            row.iter()
                .zip(omega)
                .map(|(r, &w)| if w > 0.0 { r / (w * w) } else { 0.0 })
                .collect()
        };
        PointBasis {
            name: probe.name.clone(),
            uz_static: statics(&uz),
            my_static: statics(&my),
            uz,
            my,
            g_uz: influence(&|g| probe.add_force(1.0, g)),
            g_my: influence(&|g| probe.add_moment_row(1.0, g)),
        }
    }
}

/// A point's response over one case: the peaks of the modes used, and the peaks with
/// every mode computed for the estimate (|uz|, the low-pass filter's state, filtered
/// |az|); the static responses at the step.
struct Tracked {
    peaks: Peaks,
    squares: [f64; 3],
    filter: Option<LowPass>,
    all: (f64, Option<LowPass>, f64),
    statics: (f64, f64),
}

/// The response of one speed: the points' peaks, the error estimate (largest relative
/// change of a peak |uz| or filtered |az| when the modes computed beyond those used are
/// added), for the loads `loads` over `steps` steps of `dt`, the accelerations
/// low-passed by `filter` and the quasi-static reference kept when `daf`.
pub(super) fn run_case(
    b: &Basis,
    loads: DeckLoads,
    (dt, steps): (f64, usize),
    (filter, daf): (Option<LowPass>, bool),
) -> Result<(Vec<Peaks>, f64), String> {
    let nm = b.omega.len();
    let mut p = vec![0.0; nm];
    let mut tracked: Vec<Tracked> = b
        .points
        .iter()
        .map(|pt| Tracked {
            peaks: Peaks::start(&pt.name, (filter.is_some(), daf)),
            squares: [0.0; 3],
            filter: filter.clone(),
            all: (0.0, filter.clone(), 0.0),
            statics: (0.0, 0.0),
        })
        .collect();
    b.loads_at(&loads, 0.0, &mut p, &mut tracked);
    let mut modal = ModalStepper::new(&b.omega, &b.zeta, dt, &p).map_err(|e| e.to_string())?;
    for step in 0..=steps {
        let t = step as f64 * dt;
        if step > 0 {
            b.loads_at(&loads, t, &mut p, &mut tracked);
            modal.step(&p);
        }
        let state = modal.state();
        for (pt, tr) in b.points.iter().zip(&mut tracked) {
            record(b, (pt, tr), t, state);
        }
    }
    let mut error = 0.0f64;
    let n = (steps + 1) as f64;
    let mut peaks = Vec::with_capacity(tracked.len());
    for mut tr in tracked {
        let [u2, v2, a2] = tr.squares;
        tr.peaks.rms = ((u2 / n).sqrt(), (v2 / n).sqrt(), (a2 / n).sqrt());
        let (uz_all, _, az_all) = tr.all;
        let change = |used: f64, all: f64| match all > 0.0 {
            true => (used - all).abs() / all,
            false => 0.0,
        };
        error = error.max(change(tr.peaks.uz_abs_max(), uz_all));
        if let Some(az) = tr.peaks.az_filtered_abs_max {
            error = error.max(change(az, az_all));
        }
        if !tr.peaks.uz_abs_max().is_finite() {
            return Err(format!(
                "point \"{}\": the response is not finite",
                tr.peaks.name
            ));
        }
        peaks.push(tr.peaks);
    }
    Ok((peaks, error))
}

impl Basis {
    /// The modal loads p_j = φ_jᵀ f(t) and each point's static uz and M (g·f), from the
    /// loads' nodal forces without forming f.
    fn loads_at(&self, loads: &DeckLoads, t: f64, p: &mut [f64], tracked: &mut [Tracked]) {
        let nm = p.len();
        p.fill(0.0);
        tracked.iter_mut().for_each(|tr| tr.statics = (0.0, 0.0));
        loads.each_nodal_force(t, |i, v| {
            let row = &self.by_dof[i * nm..(i + 1) * nm];
            p.iter_mut().zip(row).for_each(|(pj, phi)| *pj += phi * v);
            for (pt, tr) in self.points.iter().zip(tracked.iter_mut()) {
                tr.statics.0 += pt.g_uz[i] * v;
                tr.statics.1 += pt.g_my[i] * v;
            }
        });
    }
}

/// Adds the state at t (modal q, q̇, q̈, p; the point's static responses) to a point's
/// peaks.
fn record(
    b: &Basis,
    (pt, tr): (&PointBasis, &mut Tracked),
    t: f64,
    (q, qd, qdd, p): (&[f64], &[f64], &[f64], &[f64]),
) {
    // Σ_j φ_j(p) q_j − φ_j(p) p_j/ω_j² over the modes of `r` (the modes' part of the
    // static correction taken out)
    let dynamic = |(row, stat): (&[f64], &[f64]), r: std::ops::Range<usize>| -> f64 {
        r.map(|j| row[j] * q[j] - stat[j] * p[j]).sum()
    };
    let modal = |row: &[f64], x: &[f64], r: std::ops::Range<usize>| -> f64 {
        r.map(|j| row[j] * x[j]).sum()
    };
    let (u_st, m_st) = tr.statics;
    let (used, nm) = (b.used, b.omega.len());
    let uz = (&pt.uz[..], &pt.uz_static[..]);
    let w = dynamic(uz, 0..used) + u_st;
    let my = dynamic((&pt.my, &pt.my_static), 0..used) + m_st;
    let vz = modal(&pt.uz, qd, 0..used);
    let az = modal(&pt.uz, qdd, 0..used);
    let pk = &mut tr.peaks;
    if w > pk.uz_max.0 {
        pk.uz_max = (w, t);
    }
    if w < pk.uz_min.0 {
        pk.uz_min = (w, t);
    }
    pk.vz_abs_max = pk.vz_abs_max.max(vz.abs());
    pk.az_abs_max = pk.az_abs_max.max(az.abs());
    pk.my_abs_max = pk.my_abs_max.max(my.abs());
    pk.static_abs_max = pk.static_abs_max.map(|s| s.max(u_st.abs()));
    if let Some(fl) = tr.filter.as_mut() {
        let af = fl.step(az).abs();
        pk.az_filtered_abs_max = pk.az_filtered_abs_max.map(|m| m.max(af));
    }
    for (s, x) in tr.squares.iter_mut().zip([w, vz, az]) {
        *s += x * x;
    }
    // every mode computed, for the estimate
    let w_all = w + dynamic(uz, used..nm);
    let az_all = az + modal(&pt.uz, qdd, used..nm);
    tr.all.0 = tr.all.0.max(w_all.abs());
    if let Some(fl) = tr.all.1.as_mut() {
        tr.all.2 = tr.all.2.max(fl.step(az_all).abs());
    }
}
