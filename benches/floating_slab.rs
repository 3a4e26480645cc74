//! Benchmark (issues 9, 11): the seed's Chapter 7 run — three CRH5 trains at 100 m/s over
//! the 32 m floating-slab bridge, Hertz contacts, FRA class 6 irregularity — passive and
//! with the semi-active MRN layer: vertical-plane vehicles on the plane model
//! (examples/decks/ch7_v100.toml: rail on pads, slab, MRN layer, girder, embankments),
//! spatial vehicles with creep on the same plane model (ch7_v100_spatial_cars.toml: a
//! laterally rigid track, alignment and cross-level too) and on the spatial model
//! (ch7_v100_spatial.toml: two rails with lateral and torsional slab and girder). The whole analysis as `vbi run` does it, with its
//! history, vehicle and control CSVs but without VTK and plots. Run with
//! `cargo bench --bench floating_slab`; the model sizes are printed first. The per-step
//! floor of each structure: one forward/back substitution with its factored effective
//! matrix and one K·x (`floor_*`).

use vbi::deck;

mod common;

fn deck(path: &str) -> deck::Deck {
    let text = std::fs::read_to_string(path).expect("example deck");
    let mut d = deck::parse(&text, path).expect("valid deck");
    d.output = None;
    d
}

const PLANE: &str = "examples/decks/ch7_v100.toml";
const SPATIAL_CARS: &str = "examples/decks/ch7_v100_spatial_cars.toml";
const SPATIAL: &str = "examples/decks/ch7_v100_spatial.toml";

fn main() {
    for path in [PLANE, SPATIAL_CARS, SPATIAL] {
        common::print_train_size(path, &deck(path), "passive");
    }
    divan::main();
}

fn run(path: &str, analysis: &str, bencher: divan::Bencher) {
    let d = deck(path);
    let a = d
        .analysis
        .iter()
        .find(|a| a.name() == analysis)
        .expect("analysis");
    let out = std::env::temp_dir().join("vbi-bench-floating-slab");
    std::fs::create_dir_all(&out).unwrap();
    bencher.bench_local(|| vbi::analysis::run_one(&d, a, Some(&out)).unwrap());
}

#[divan::bench(args = ["passive", "semi_active", "semi_active_lag"], sample_count = 5, sample_size = 1)]
fn ch7_v100(bencher: divan::Bencher, analysis: &str) {
    run(PLANE, analysis, bencher);
}

#[divan::bench(args = ["passive", "semi_active"], sample_count = 5, sample_size = 1)]
fn ch7_v100_spatial_cars(bencher: divan::Bencher, analysis: &str) {
    run(SPATIAL_CARS, analysis, bencher);
}

#[divan::bench(args = ["passive", "semi_active"], sample_count = 3, sample_size = 1)]
fn ch7_v100_spatial(bencher: divan::Bencher, analysis: &str) {
    run(SPATIAL, analysis, bencher);
}

fn model(name: &str) -> deck::Deck {
    deck(if name == "plane" { PLANE } else { SPATIAL })
}

/// One forward/back substitution with the factored H = M + γΔt C + βΔt² K of each model.
#[divan::bench(args = ["plane", "spatial"], sample_count = 20, sample_size = 20)]
fn floor_substitution(bencher: divan::Bencher, name: &str) {
    common::bench_substitution(bencher, &model(name));
}

/// One sparse product y = K x of each model.
#[divan::bench(args = ["plane", "spatial"], sample_count = 20, sample_size = 20)]
fn floor_matvec(bencher: divan::Bencher, name: &str) {
    common::bench_matvec(bencher, &model(name));
}
