//! Benchmark (issue 6): trains crossing the 32 m three-layer (rail, slab, girder) bridge
//! at 100 m/s, Hertz contacts, class 6 irregularity, Δt = 1e-4 s: the seed's three
//! trains of one CRH5 car each (Ch. 7, 30 m apart) and an 8-car CRH5 unit (25 m car
//! spacing). The whole analysis as `vbi run` does it. Run with `cargo bench --bench
//! train`; the model sizes are printed first. Steps per second = steps / time.

use vbi::deck;

mod common;

fn deck_of(case: &str) -> deck::Deck {
    let (trains, rigid_before, rigid_after, duration) = match case {
        "three_trains" => (
            (0..3)
                .map(|i| format!("[[train]]\nname = \"t{i}\"\nvehicle = \"crh5\"\nspeed = 100.0\nstart = {}\n", -25.0 - 30.0 * i as f64))
                .collect::<String>(),
            100.0,
            50.0,
            1.34,
        ),
        _ => (
            "[[train]]\nname = \"unit\"\nvehicle = \"crh5\"\ncars = 8\ncar_spacing = 25.0\nspeed = 100.0\nstart = -25.0\n".to_string(),
            200.0,
            200.0,
            2.49,
        ),
    };
    let names = if case == "three_trains" {
        "[\"t0\", \"t1\", \"t2\"]"
    } else {
        "[\"unit\"]"
    };
    let text = common::three_layer_text(30.0, rigid_before, rigid_after)
        + &trains
        + &format!(
            r#"
[[analysis]]
name = "t"
type = "transient"
dt = 1e-4
duration = {duration}
trains = {names}
output_every = 10
rayleigh = {{ f1_hz = 5.0, zeta1 = 0.02, f2_hz = 50.0, zeta2 = 0.02 }}
points = [{{ name = "girder_mid", beam = "girder", x = 16.0 }}, {{ name = "slab_mid", beam = "slab", x = 16.0 }}]
"#
        );
    deck::parse(&text, "three_layer.toml").expect("valid benchmark deck")
}

const CASES: [&str; 2] = ["three_trains", "eight_car_unit"];

fn main() {
    for c in CASES {
        let d = deck_of(c);
        let name = d.analysis[0].name().to_string();
        common::print_train_size(c, &d, &name);
    }
    divan::main();
}

#[divan::bench(args = CASES, sample_count = 3, sample_size = 1)]
fn crossing_100_m_s(bencher: divan::Bencher, case: &str) {
    let d = deck_of(case);
    let out = std::env::temp_dir().join(format!("vbi-bench-train-{case}"));
    std::fs::create_dir_all(&out).unwrap();
    bencher.bench_local(|| vbi::analysis::run_one(&d, &d.analysis[0], Some(&out)).unwrap());
}
