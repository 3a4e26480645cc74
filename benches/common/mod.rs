//! The benchmark models shared by the benches: the double-beam viaduct of `vbi bench`
//! ([`vbi::bench::viaduct_text`]) and a three-layer track–bridge model.
#![allow(dead_code)]
//!
//! A floating slab (E = 34.5 GPa, I = 0.0093 m⁴, ρA = 2275 kg/m) on a layer k = 1e7 N/m²
//! (c = 2e4 N·s/m²) over a continuous box girder (I = 8 m⁴, ρA = 20 000 kg/m) on 32 m
//! spans, 64 elements (0.5 m) per span: about 255 DOFs per span.

#[allow(unused_imports)]
pub use vbi::bench::viaduct_text;

/// Pattern build (DOF map, symbolic pattern, scatter slots) plus K and M values of a
/// built model, as the modal benches time it.
pub fn assemble_pattern_and_values(built: &vbi::deck::Built) -> (fe_core::SpMat, fe_core::SpMat) {
    let dofs = fe_core::DofMap::build(&built.model).unwrap();
    let asm = fe_core::Assembler::new(&built.model, &dofs).unwrap();
    (
        asm.assemble(&built.model, fe_core::Coeffs::STIFFNESS),
        asm.assemble(&built.model, fe_core::Coeffs::MASS),
    )
}

/// Assembly plus the first `count` modes (block shift-invert Lanczos), the Sturm check
/// asserted.
pub fn assemble_and_modes(built: &vbi::deck::Built, count: usize) -> solvers::eigen::Modes {
    use solvers::eigen::{self, EigenMethod, EigenOptions, ModeRequest};
    let opts = EigenOptions {
        method: EigenMethod::Lanczos,
        ..Default::default()
    };
    let (k, m) = assemble_pattern_and_values(built);
    let modes = eigen::solve(&k, &m, ModeRequest::Lowest(count), &opts).unwrap();
    assert_eq!(modes.sturm.map(|s| s.count == s.found), Some(true));
    modes
}

/// Prints nodes, DOFs and non-zeros of K of each benchmark model.
pub fn print_sizes(models: impl Iterator<Item = (usize, vbi::deck::Deck)>) {
    for (spans, d) in models {
        let b = vbi::deck::build(&d, &Default::default());
        let dofs = fe_core::DofMap::build(&b.model).unwrap();
        let asm = fe_core::Assembler::new(&b.model, &dofs).unwrap();
        eprintln!(
            "viaduct {spans} spans: {} nodes, {} DOFs, {} non-zeros of K",
            b.model.nodes.len(),
            dofs.n_eq(),
            asm.nnz()
        );
    }
}

/// A three-layer track–bridge model: rail (both 60 kg/m rails as one beam, EI = 1.215e7
/// N·m², 120.4 kg/m) on discrete pads every 0.64 m (k = 1.25e8 N/m, c = 7.5e4 N·s/m per
/// pad position), over a 32 m floating slab (2.5 m × 0.3 m concrete) on a layer
/// (k = 1e7 N/m², c = 3.5e4 N·s/m²) on a 32 m simply supported box girder (I = 10 m⁴,
/// 30 t/m); the rail continues `approach` m on pads on rigid ground at both ends.
/// Elements of 0.32 m; FRA class 6 vertical irregularity (λ 1–80 m).
pub fn three_layer_text(approach: f64, rigid_before: f64, rigid_after: f64) -> String {
    let h = 0.32;
    let n_app = (approach / h).round() as usize;
    let mut s = format!(
        r#"
[[section]]
name = "rail"
EI = 1.215e7
m = 120.4
[[section]]
name = "slab"
E = 3.45e10
I = 5.625e-3
rho = 2500
A = 0.75
[[section]]
name = "girder"
E = 3.45e10
I = 10.0
rho = 2500
A = 12.0
[[beam]]
name = "rail"
section = "rail"
x0 = {x0}
length = {lr}
elements = {er}
z = 1.0
start = "free"
end = "free"
[[beam]]
name = "slab"
section = "slab"
length = 32.0
elements = 100
z = 0.6
start = "free"
end = "free"
[[beam]]
name = "girder"
section = "girder"
length = 32.0
elements = 100
start = "simply_supported"
end = "simply_supported"
[[layer]]
name = "mrn"
upper = "slab"
lower = "girder"
k = 1e7
c = 3.5e4
[[vehicle]]
name = "crh5"
preset = "crh5"
[track]
rail = "rail"
rigid_before = {rigid_before}
rigid_after = {rigid_after}
[track.irregularity]
type = "fra"
class = 6
lambda_min = 1.0
lambda_max = 80.0
seed = 7
"#,
        x0 = -(n_app as f64) * h,
        lr = 32.0 + 2.0 * n_app as f64 * h,
        er = 100 + 2 * n_app,
    );
    let pads = (32.0 + 2.0 * n_app as f64 * h) / (2.0 * h);
    for i in 0..=pads.round() as usize {
        let x = -(n_app as f64) * h + 2.0 * h * i as f64;
        let to = if (-1e-9..=32.0 + 1e-9).contains(&x) {
            "to = \"slab\"\n"
        } else {
            ""
        };
        s += &format!("[[spring]]\nbeam = \"rail\"\nx = {x}\n{to}k = 1.25e8\nc = 7.5e4\n");
    }
    s
}

/// Benchmarks one forward/back substitution with the factored Newmark effective matrix
/// of a deck (Δt = 1e-4 s): the first half of the per-step floor.
pub fn bench_substitution(bencher: divan::Bencher, d: &vbi::deck::Deck) {
    let (mut fac, n) = vbi::bench::effective_factor(d, 1e-4);
    let mut x = vec![1.0; n];
    bencher.bench_local(|| {
        fac.solve_in_place(faer::MatMut::from_column_major_slice_mut(&mut x, n, 1))
    });
}

/// Benchmarks one sparse product y = K x of a deck: the second half of the floor.
pub fn bench_matvec(bencher: divan::Bencher, d: &vbi::deck::Deck) {
    let k = vbi::bench::stiffness(d);
    let n = k.nrows();
    let (x, mut y) = (vec![1.0; n], vec![0.0; n]);
    bencher.bench_local(|| vbi::bench::matvec(&k, &x, &mut y));
}

/// Prints the structure (nodes, DOFs, non-zeros of K) and vehicle (DOFs, contacts) sizes
/// and the steps of a deck's transient train analysis `analysis`.
pub fn print_train_size(label: &str, d: &vbi::deck::Deck, analysis: &str) {
    let b = vbi::deck::build(d, &Default::default());
    let dofs = fe_core::DofMap::build(&b.model).unwrap();
    let asm = fe_core::Assembler::new(&b.model, &dofs).unwrap();
    let Some(vbi::deck::Analysis::Transient {
        dt,
        duration,
        train_ids,
        ..
    }) = d.analysis.iter().find(|a| a.name() == analysis)
    else {
        panic!("{label}: no transient analysis \"{analysis}\"")
    };
    let fleet = vehicle::Fleet::new(&d.parts.trains(train_ids, None)).unwrap();
    eprintln!(
        "{label}: structure {} nodes, {} DOFs, {} non-zeros of K; vehicles {} DOFs, {} wheel contacts; {} steps",
        b.model.nodes.len(),
        dofs.n_eq(),
        asm.nnz(),
        fleet.dofs(),
        fleet.contacts(),
        (duration / dt).round()
    );
}
