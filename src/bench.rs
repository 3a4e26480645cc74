//! `vbi bench`: what the solver kernels and whole analyses cost on this machine, on the
//! double-beam viaduct of the benchmarks (`cargo bench`): a floating slab (E = 34.5 GPa,
//! I = 0.0093 m⁴, ρA = 2275 kg/m) on a layer k = 1e7 N/m², c = 2e4 N·s/m² over a continuous
//! box girder (I = 8 m⁴, ρA = 20 000 kg/m) on 32 m spans, 64 elements (0.5 m) per span:
//! about 255 DOFs per span, a realistic element size (the condition number of K then
//! grows with the length, not with N⁴ of a refined short beam).
//!
//! Per model: assembly (pattern and values of K and M), factorisation of the Newmark
//! effective matrix, the per-step floor (one forward/back substitution with that factor
//! plus one sparse K·x), a linear Newmark transient under a 170 kN axle at 80 m/s
//! (Δt = 1e-4 s) as `vbi run` does it, its steps per second, DOF·steps per second and
//! its cost per step as a multiple of the floor, and the first 20 modes (shift-invert
//! Lanczos with the Sturm check).

use crate::deck::{self, Deck};
use fe_core::{Assembler, Coeffs, DofMap, SpMat};
use solvers::SymmetricFactor;
use std::io::Write;
use std::time::Instant;

/// The model part of the viaduct deck (no analyses) for `spans` spans.
pub fn viaduct_text(spans: usize) -> String {
    let list = vec!["32.0"; spans].join(", ");
    format!(
        r#"
[[section]]
name = "slab"
E = 3.45e10
I = 0.0093
rho = 2500
A = 0.91
[[section]]
name = "girder"
E = 3.45e10
I = 8.0
rho = 2500
A = 8.0
[[beam]]
name = "slab"
section = "slab"
spans = [{list}]
elements = 64
z = 1.0
start = "free"
end = "free"
supports = "free"
[[beam]]
name = "girder"
section = "girder"
spans = [{list}]
elements = 64
start = "simply_supported"
end = "simply_supported"
[[layer]]
name = "pad"
upper = "slab"
lower = "girder"
k = 1e7
c = 2e4
"#
    )
}

/// The viaduct with a moving 170 kN axle at 80 m/s over `steps` steps of 1e-4 s
/// (Newmark average acceleration) and a modal analysis of the first `modes` modes.
pub fn viaduct(spans: usize, steps: usize, modes: usize) -> Deck {
    let text = viaduct_text(spans)
        + &format!(
            r#"
[[load]]
type = "moving"
beam = "slab"
fz = -1.7e5
speed = 80.0
[[analysis]]
name = "transient"
type = "transient"
dt = 1e-4
duration = {}
output_every = 100
points = [{{ name = "mid1", beam = "girder", x = 16.0 }}]
[[analysis]]
name = "modes"
type = "modal"
modes = {modes}
method = "lanczos"
"#,
            steps as f64 / 1e4
        );
    deck::parse(&text, "viaduct.toml").expect("valid benchmark deck")
}

/// The Newmark effective matrix H = M + γΔt C + βΔt² K (γ = 1/2, β = 1/4) of a deck,
/// factored, and its order.
pub fn effective_factor(d: &Deck, dt: f64) -> (SymmetricFactor, usize) {
    let b = deck::build(d, &Default::default());
    let dofs = DofMap::build(&b.model).expect("valid model");
    let asm = Assembler::new(&b.model, &dofs).expect("valid model");
    let h = asm.assemble(
        &b.model,
        Coeffs {
            m: 1.0,
            c: 0.5 * dt,
            k: 0.25 * dt * dt,
        },
    );
    let mut fac = SymmetricFactor::analyze(h.symbolic()).expect("symbolic factorisation");
    fac.factor(h.as_ref()).expect("positive definite H");
    (fac, dofs.n_eq())
}

/// The stiffness matrix of a deck.
pub fn stiffness(d: &Deck) -> SpMat {
    let b = deck::build(d, &Default::default());
    let dofs = DofMap::build(&b.model).expect("valid model");
    let asm = Assembler::new(&b.model, &dofs).expect("valid model");
    asm.assemble(&b.model, Coeffs::STIFFNESS)
}

/// y = K x (sequential).
pub fn matvec(k: &SpMat, x: &[f64], y: &mut [f64]) {
    let n = x.len();
    faer::sparse::linalg::matmul::sparse_dense_matmul(
        faer::MatMut::from_column_major_slice_mut(y, n, 1),
        faer::Accum::Replace,
        k.as_ref(),
        faer::MatRef::from_column_major_slice(x, n, 1),
        1.0,
        faer::Par::Seq,
    );
}

/// The timings of one model (s).
#[derive(Clone, Debug)]
pub struct Row {
    /// Spans of the viaduct.
    pub spans: usize,
    /// Nodes, DOFs and non-zeros of K.
    pub size: (usize, usize, usize),
    /// DOF map, pattern and values of K and M.
    pub assembly: f64,
    /// Symbolic and numeric factorisation of H.
    pub factor: f64,
    /// One forward/back substitution (median of repetitions).
    pub substitution: f64,
    /// One K·x (median of repetitions).
    pub matvec: f64,
    /// The whole transient analysis and its steps.
    pub transient: (f64, usize),
    /// The modal analysis.
    pub modes: f64,
}

impl Row {
    /// Wall time per step of the transient over the floor (substitution + K·x).
    pub fn floor_multiple(&self) -> f64 {
        self.transient.0 / self.transient.1 as f64 / (self.substitution + self.matvec)
    }
}

fn median(mut f: impl FnMut(), reps: usize) -> f64 {
    let mut t: Vec<f64> = (0..reps)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64()
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[reps / 2]
}

/// Times one viaduct of `spans` spans; the analyses write into `out`.
pub fn measure(spans: usize, steps: usize, modes: usize, out: &std::path::Path) -> Row {
    let d = viaduct(spans, steps, modes);
    let b = deck::build(&d, &Default::default());
    let t = Instant::now();
    let dofs = DofMap::build(&b.model).expect("valid model");
    let asm = Assembler::new(&b.model, &dofs).expect("valid model");
    let (_k, _m) = (
        asm.assemble(&b.model, Coeffs::STIFFNESS),
        asm.assemble(&b.model, Coeffs::MASS),
    );
    let assembly = t.elapsed().as_secs_f64();
    let size = (b.model.nodes.len(), dofs.n_eq(), asm.nnz());
    let t = Instant::now();
    let (mut fac, n) = effective_factor(&d, 1e-4);
    let factor = t.elapsed().as_secs_f64();
    let mut x = vec![1.0; n];
    let substitution = median(
        || fac.solve_in_place(faer::MatMut::from_column_major_slice_mut(&mut x, n, 1)),
        21,
    );
    let k = stiffness(&d);
    let (xs, mut y) = (vec![1.0; n], vec![0.0; n]);
    let mv = median(|| matvec(&k, &xs, &mut y), 21);
    let run = |name: &str| {
        let a = d
            .analysis
            .iter()
            .find(|a| a.name() == name)
            .expect("analysis");
        let t = Instant::now();
        crate::analysis::run_one(&d, a, Some(out)).expect("benchmark analysis");
        t.elapsed().as_secs_f64()
    };
    Row {
        spans,
        size,
        assembly,
        factor,
        substitution,
        matvec: mv,
        transient: (run("transient"), steps),
        modes: run("modes"),
    }
}

/// Writes the table of rows (Markdown).
pub fn table(rows: &[Row], modes: usize, w: &mut impl Write) -> std::io::Result<()> {
    writeln!(
        w,
        "| spans | nodes | DOFs | nnz(K) | assembly (ms) | factor (ms) | substitution (µs) | K·x (µs) | transient steps | steps/s | DOF·steps/s | per step / floor | {modes} modes (s) |"
    )?;
    writeln!(w, "|---|---|---|---|---|---|---|---|---|---|---|---|---|")?;
    for r in rows {
        let (t, steps) = r.transient;
        writeln!(
            w,
            "| {} | {} | {} | {} | {:.1} | {:.1} | {:.1} | {:.1} | {} | {:.0} | {:.3e} | {:.2} | {:.2} |",
            r.spans,
            r.size.0,
            r.size.1,
            r.size.2,
            r.assembly * 1e3,
            r.factor * 1e3,
            r.substitution * 1e6,
            r.matvec * 1e6,
            steps,
            steps as f64 / t,
            r.size.1 as f64 * steps as f64 / t,
            r.floor_multiple(),
            r.modes
        )?;
    }
    Ok(())
}

/// The deck of the EN sweep measured by [`en_sweep`]: examples/decks/hslm_32m.toml.
const HSLM_DECK: &str = include_str!("../examples/decks/hslm_32m.toml");

/// The text of examples/decks/hslm_32m.toml without its plots and, for `modal`, with
/// every analysis by the modal path (`integrator = "modal"`).
pub fn hslm_text(modal: bool) -> String {
    let text = HSLM_DECK.replace("[output]\nplots = true", "");
    match modal {
        true => text.replace(
            "type = \"transient\"\n",
            "type = \"transient\"\nintegrator = \"modal\"\n",
        ),
        false => text,
    }
}

/// What [`en_sweep`] measured: the cases (trains × speeds), the modes used and the wall
/// time (s).
pub struct EnSweep {
    /// Crossings run (10 HSLM-A trains × 55 speeds).
    pub cases: usize,
    /// Modes used.
    pub modes: u64,
    /// Wall time of the whole run (s).
    pub seconds: f64,
}

/// Times the EN HSLM check of examples/decks/hslm_32m.toml (32 m girder, 10 HSLM-A
/// trains at 150–420 km/h in 5 km/h steps, DAF and the EN checks) by the modal path
/// (`integrator = "modal"` in every analysis), as `vbi run` does it without plots; the
/// files go into `out`.
pub fn en_sweep(out: &std::path::Path) -> Result<EnSweep, String> {
    let text = hslm_text(true);
    let d = deck::parse(&text, "hslm_32m.toml").map_err(|e| e.to_string())?;
    let opts = crate::analysis::RunOptions {
        quiet: true,
        ..Default::default()
    };
    let r = crate::run::DeckRun {
        deck: &d,
        deck_path: std::path::Path::new("hslm_32m.toml"),
        deck_text: &text,
        out,
        shard: None,
        opts: &opts,
    };
    let mut said = crate::run::Collected::default();
    let t = Instant::now();
    let outcome = crate::run::run_deck(&r, &mut said);
    let seconds = t.elapsed().as_secs_f64();
    if outcome.code != 0 {
        return Err(said.errors.join("; "));
    }
    let analyses = outcome.summary["analyses"]
        .as_object()
        .cloned()
        .unwrap_or_default();
    Ok(EnSweep {
        cases: analyses
            .values()
            .filter_map(|a| a["speeds"].as_u64())
            .sum::<u64>() as usize,
        modes: analyses
            .values()
            .filter_map(|a| a["modal"]["modes"].as_u64())
            .max()
            .unwrap_or(0),
        seconds,
    })
}

/// The template of [`batch`]: examples/batch/hslm_template.toml.
const BATCH_TEMPLATE: &str = include_str!("../examples/batch/hslm_template.toml");

/// `n` single-span simply supported bridges as a `vbi batch` table: spans 10, 11, …,
/// 50 m in turn, mass 8 t/m + 0.7 t/m per metre of span, f₁ the geometric mean of the
/// limits of EN 1991-2 Fig. 6.10 (upper 94.76 L^−0.748; lower 80/L to 20 m, 23.58
/// L^−0.592 beyond) and ζ of Table 6.6 for prestressed concrete (1 % + 0.07 %/m below
/// 20 m).
pub fn bridges_csv(n: usize) -> String {
    let mut text = String::from("name,span_m,mass_kg_m,f1_hz,zeta\n");
    for k in 0..n {
        let l = 10.0 + (k % 41) as f64;
        let upper = 94.76 * l.powf(-0.748);
        let lower = if l <= 20.0 {
            80.0 / l
        } else {
            23.58 * l.powf(-0.592)
        };
        let zeta = 0.01 + 0.0007 * (20.0 - l).max(0.0);
        text.push_str(&format!(
            "B{k:04},{l},{},{:.4},{zeta:.5}\n",
            8000.0 + 700.0 * l,
            (upper * lower).sqrt()
        ));
    }
    text
}

/// What [`batch`] measured: the bridges, the table's rows and the wall time (s).
pub struct BatchTiming {
    /// Bridges run.
    pub bridges: usize,
    /// Rows of the table (bridges × trains × points).
    pub rows: usize,
    /// Wall time of the batch (s).
    pub seconds: f64,
}

/// Times `vbi batch` of [`bridges_csv`]`(n)` through examples/batch/hslm_template.toml
/// (10 HSLM-A trains × 55 speeds each by the modal path), the files in `out`.
pub fn batch(out: &std::path::Path, n: usize) -> Result<BatchTiming, String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let (template, bridges) = (out.join("hslm_template.toml"), out.join("bridges.csv"));
    let write = |p: &std::path::Path, t: &str| {
        std::fs::write(p, t).map_err(|e| format!("{}: {e}", p.display()))
    };
    write(&template, BATCH_TEMPLATE)?;
    write(&bridges, &bridges_csv(n))?;
    let opts = crate::analysis::RunOptions::default();
    let r = crate::batch::BatchRun {
        template: &template,
        bridges: &bridges,
        out: &out.join("out"),
        shard: None,
        opts: &opts,
    };
    let t = Instant::now();
    let o = crate::batch::run(&r)?;
    let seconds = t.elapsed().as_secs_f64();
    if o.code != 0 {
        return Err(format!("the batch failed (exit status {})", o.code));
    }
    Ok(BatchTiming {
        bridges: o.bridges,
        rows: o.rows.len(),
        seconds,
    })
}
