//! Benchmark (issue 24): the EN 1991-2 HSLM check of examples/decks/hslm_32m.toml — a
//! 32 m girder (128 DOFs), the ten HSLM-A trains at 150–420 km/h in 5 km/h steps (550
//! crossings, Δt = 5e-4 s), DAF, the EN 1990 deck-acceleration and 6.4.6.5 checks — as
//! `vbi run` does it (summary, envelopes, report; no plots), by the modal path
//! (`integrator = "modal"`: every mode up to 6 × the 46.8 Hz cut-off, computed once) and
//! by direct integration (Newmark, each case with its files), in one run for the ratio.
//! Run with `cargo bench --bench en_sweep`.

const DECK: &str = "examples/decks/hslm_32m.toml";

fn main() {
    divan::main();
}

fn run(modal: bool, bencher: divan::Bencher) {
    let text = vbi::bench::hslm_text(modal);
    let d = vbi::deck::parse(&text, DECK).expect("valid deck");
    let out = std::env::temp_dir().join(format!("vbi-bench-en-sweep-{modal}"));
    let opts = vbi::analysis::RunOptions {
        quiet: true,
        ..Default::default()
    };
    let r = vbi::run::DeckRun {
        deck: &d,
        deck_path: std::path::Path::new(DECK),
        deck_text: &text,
        out: &out,
        shard: None,
        opts: &opts,
    };
    bencher.bench_local(|| {
        let mut said = vbi::run::Collected::default();
        assert_eq!(
            vbi::run::run_deck(&r, &mut said).code,
            0,
            "{:?}",
            said.errors
        );
    });
}

#[divan::bench(sample_count = 5, sample_size = 1)]
fn hslm_32m_modal(bencher: divan::Bencher) {
    run(true, bencher);
}

#[divan::bench(sample_count = 1, sample_size = 1)]
fn hslm_32m_direct(bencher: divan::Bencher) {
    run(false, bencher);
}
