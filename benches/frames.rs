//! Benchmark (issue 22): assembly and the first 50 modes of spatial frame viaducts of
//! about 1e4, 1e5 and 1e6 DOFs, at a realistic element size, with the Sturm check.
//!
//! Model: a continuous box girder (C50: E = 34.5 GPa, G = 14.4 GPa, A = 8.9 m², I = 10.2
//! m⁴, I_z = 70 m⁴, J = 28 m⁴) as one frame line along x on 32 m spans, 0.5 m members,
//! on piers every 32 m (10 m of 2.5 m × 4 m C40 concrete, 10 members, clamped at the
//! base) through bearings: guided (u_y, u_z tied exactly) on every pier but the middle
//! one, which is fixed (u_x too); the ends on abutments holding u_y, u_z and the twist.
//! 22, 222 and 2222 spans (≈ 450 DOFs per span). Run with `cargo bench --bench frames`;
//! sizes (nodes, DOFs, non-zeros) are printed before the timings.

use std::fmt::Write as _;
use vbi::deck;

mod common;

const SPANS: [usize; 3] = [22, 222, 2222];

/// The deck of a frame viaduct of `spans` spans (module docs).
fn viaduct(spans: usize) -> deck::Deck {
    let mut t = String::from(
        "space = \"spatial\"\n\
         [[section]]\nname = \"girder\"\nE = 3.45e10\nG = 1.44e10\nrho = 2500.0\nA = 8.9\nI = 10.2\nIz = 70.0\nJ = 28.0\nIp = 80.2\n\
         [[section]]\nname = \"pier\"\nE = 3.25e10\nG = 1.354e10\nrho = 2500.0\nA = 10.0\nI = 5.2083\nIz = 13.333\nJ = 12.7\nIp = 18.54\n",
    );
    let mut line = Vec::new();
    for i in 0..=spans {
        let x = 32.0 * i as f64;
        let _ = write!(t, "[[node]]\nname = \"g{i}\"\nx = {x}\n");
        line.push(format!("\"g{i}\""));
        if i == 0 || i == spans {
            let _ = write!(
                t,
                "[[support]]\nnode = \"g{i}\"\nfixed = [\"uy\", \"uz\", \"rx\"]\n"
            );
            continue;
        }
        let kind = if i == spans / 2 { "fixed" } else { "guided" };
        let _ = write!(
            t,
            "[[node]]\nname = \"t{i}\"\nx = {x}\nz = -1.5\n[[node]]\nname = \"b{i}\"\nx = {x}\nz = -11.5\n\
             [[frame]]\nname = \"pier{i}\"\nsection = \"pier\"\nnodes = [\"b{i}\", \"t{i}\"]\nelements = 10\n\
             [[support]]\nnode = \"b{i}\"\nfixed = [\"ux\", \"uy\", \"uz\", \"rx\", \"ry\", \"rz\"]\n\
             [[bearing]]\nname = \"bearing{i}\"\nbelow = \"t{i}\"\nabove = \"g{i}\"\ntype = \"{kind}\"\n"
        );
    }
    let _ = write!(
        t,
        "[[frame]]\nname = \"girder\"\nsection = \"girder\"\nnodes = [{}]\nelement_size = 0.5\n\
         [[analysis]]\nname = \"modes\"\ntype = \"modal\"\nmodes = 50\n",
        line.join(", ")
    );
    deck::parse(&t, "frames.toml").expect("valid benchmark deck")
}

fn main() {
    common::print_sizes(SPANS.iter().map(|&s| (s, viaduct(s))));
    divan::main();
}

/// The deck built into the model (nodes, members, supports, bearings, constraints).
#[divan::bench(args = SPANS, sample_count = 3, sample_size = 1)]
fn build_model(bencher: divan::Bencher, spans: usize) {
    let d = viaduct(spans);
    bencher.bench_local(|| deck::build(&d, &Default::default()));
}

/// Pattern build (DOF map, symbolic pattern, scatter slots) plus K and M values.
#[divan::bench(args = SPANS, sample_count = 3, sample_size = 1)]
fn assemble_pattern_and_values(bencher: divan::Bencher, spans: usize) {
    let built = deck::build(&viaduct(spans), &Default::default());
    bencher.bench_local(|| common::assemble_pattern_and_values(&built));
}

/// Assembly plus the first 50 modes (block shift-invert Lanczos, Sturm-checked).
#[divan::bench(args = SPANS, sample_count = 2, sample_size = 1)]
fn assemble_and_first_50_modes(bencher: divan::Bencher, spans: usize) {
    let built = deck::build(&viaduct(spans), &Default::default());
    bencher.bench_local(|| common::assemble_and_modes(&built, 50));
}
