//! Benchmark (issues 9, 11): the seed's Chapter 7 run — three CRH5 trains at 100 m/s over
//! the 32 m floating-slab bridge (examples/decks/ch7_v100.toml: rail on pads, slab, MRN
//! layer, girder, embankments), Hertz contacts, FRA class 6 irregularity, vertical-plane
//! vehicles — passive and with the semi-active MRN layer. The whole analysis as `vbi run`
//! does it, with its history, vehicle and control CSVs but without VTK and plots. Run
//! with `cargo bench --bench floating_slab`; the model size is printed first.

use vbi::deck;

fn deck() -> deck::Deck {
    let path = "examples/decks/ch7_v100.toml";
    let text = std::fs::read_to_string(path).expect("example deck");
    let mut d = deck::parse(&text, path).expect("valid deck");
    d.output = None;
    d
}

fn main() {
    let d = deck();
    let b = deck::build(&d, &Default::default());
    let dofs = fe_core::DofMap::build(&b.model).unwrap();
    let asm = fe_core::Assembler::new(&b.model, &dofs).unwrap();
    if let Some(deck::Analysis::Transient {
        dt,
        duration,
        trains,
        ..
    }) = d.analysis.iter().find(|a| a.name() == "passive")
    {
        let fleet = vehicle::Fleet::new(&vbi::train::trains(&d, trains, None)).unwrap();
        eprintln!(
            "ch7_v100: structure {} nodes, {} DOFs, {} non-zeros of K; vehicles {} DOFs, {} contacts; {} steps",
            b.model.nodes.len(),
            dofs.n_eq(),
            asm.nnz(),
            fleet.dofs(),
            fleet.contacts(),
            (duration / dt).round()
        );
    }
    divan::main();
}

#[divan::bench(args = ["passive", "semi_active", "semi_active_lag"], sample_count = 5, sample_size = 1)]
fn ch7_v100(bencher: divan::Bencher, analysis: &str) {
    let d = deck();
    let a = d
        .analysis
        .iter()
        .find(|a| a.name() == analysis)
        .expect("analysis");
    let out = std::env::temp_dir().join("vbi-bench-floating-slab");
    std::fs::create_dir_all(&out).unwrap();
    bencher.bench_local(|| vbi::analysis::run_one(&d, a, Some(&out)).unwrap());
}
