//! Benchmark (issues 2, 11): assembly and the first 20 and 50 modes of double-beam viaducts of about
//! 1e4, 1e5 and 1e6 DOFs, at a realistic element size.
//!
//! Model: a floating slab (E = 34.5 GPa, I = 0.0093 m⁴, ρA = 2275 kg/m) on a layer
//! k = 1e7 N/m² over a continuous box girder (I = 8 m⁴, ρA = 20 000 kg/m) on 32 m spans,
//! 64 elements (0.5 m) per span; 39, 390 and 3906 spans. Run with `cargo bench --bench
//! modal`; sizes (nodes, DOFs, non-zeros) are printed before the timings.

use fe_core::{Assembler, Coeffs, DofMap};
use vbi::deck;

mod common;

const SPANS: [usize; 3] = [39, 390, 3906];

fn viaduct(spans: usize) -> deck::Deck {
    let text = common::viaduct_text(spans)
        + "[[analysis]]\nname = \"modes\"\ntype = \"modal\"\nmodes = 20\n";
    deck::parse(&text, "viaduct.toml").expect("valid benchmark deck")
}

fn main() {
    common::print_sizes(SPANS.iter().map(|&s| (s, viaduct(s))));
    divan::main();
}

/// Pattern build (DOF map, symbolic pattern, scatter slots) plus K and M values.
#[divan::bench(args = SPANS, sample_count = 3, sample_size = 1)]
fn assemble_pattern_and_values(bencher: divan::Bencher, spans: usize) {
    let built = deck::build(&viaduct(spans), &Default::default());
    bencher.bench_local(|| common::assemble_pattern_and_values(&built));
}

/// Re-assembly of K on the existing pattern (values only).
#[divan::bench(args = SPANS, sample_count = 5, sample_size = 1)]
fn reassemble_values(bencher: divan::Bencher, spans: usize) {
    let built = deck::build(&viaduct(spans), &Default::default());
    let dofs = DofMap::build(&built.model).unwrap();
    let asm = Assembler::new(&built.model, &dofs).unwrap();
    let mut k = asm.new_matrix();
    bencher.bench_local(|| asm.assemble_into(&built.model, Coeffs::STIFFNESS, &mut k));
}

/// Assembly plus the first `count` modes (block shift-invert Lanczos, Sturm-checked).
fn assemble_and_modes(bencher: divan::Bencher, spans: usize, count: usize) {
    let built = deck::build(&viaduct(spans), &Default::default());
    bencher.bench_local(|| common::assemble_and_modes(&built, count));
}

#[divan::bench(args = SPANS, sample_count = 2, sample_size = 1)]
fn assemble_and_first_20_modes(bencher: divan::Bencher, spans: usize) {
    assemble_and_modes(bencher, spans, 20);
}

#[divan::bench(args = SPANS, sample_count = 2, sample_size = 1)]
fn assemble_and_first_50_modes(bencher: divan::Bencher, spans: usize) {
    assemble_and_modes(bencher, spans, 50);
}
