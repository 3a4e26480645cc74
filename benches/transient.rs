//! Benchmark (issue 4): a 2 s linear transient at Δt = 1e-4 s (20 000 steps, Newmark
//! average acceleration) of double-beam viaducts of about 1e3, 1e4 and 1e5 DOFs under a
//! 170 kN axle at 80 m/s, with the per-step floor: one forward/back substitution with the
//! factored effective matrix and one sparse K·x product of the same model.
//!
//! Run with `cargo bench --bench transient`; sizes are printed before the timings. Steps
//! per second = 20 000 / time; DOF·steps per second = DOFs × that.

use vbi::deck;

mod common;

const SPANS: [usize; 3] = [4, 39, 390];

/// The viaduct of `vbi bench` with its 2 s transient (its first analysis).
fn deck_of(spans: usize) -> deck::Deck {
    vbi::bench::viaduct(spans, 20_000, 20)
}

fn main() {
    common::print_sizes(SPANS.iter().map(|&s| (s, deck_of(s))));
    divan::main();
}

/// The whole analysis as `vbi run` does it (assembly, factorisation, 20 000 steps, CSV).
#[divan::bench(args = SPANS, sample_count = 1, sample_size = 1)]
fn transient_2s(bencher: divan::Bencher, spans: usize) {
    let d = deck_of(spans);
    let out = std::env::temp_dir().join(format!("vbi-bench-transient-{spans}"));
    std::fs::create_dir_all(&out).unwrap();
    bencher.bench_local(|| vbi::analysis::run_one(&d, &d.analysis[0], Some(&out)).unwrap());
}

/// One forward/back substitution with the factored H = M + γΔt C + βΔt² K.
#[divan::bench(args = SPANS, sample_count = 20, sample_size = 10)]
fn floor_substitution(bencher: divan::Bencher, spans: usize) {
    common::bench_substitution(bencher, &deck_of(spans));
}

/// One sparse product y = K x.
#[divan::bench(args = SPANS, sample_count = 20, sample_size = 10)]
fn floor_matvec(bencher: divan::Bencher, spans: usize) {
    common::bench_matvec(bencher, &deck_of(spans));
}
