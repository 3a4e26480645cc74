//! Benchmark (issue 7): the wheel–rail contact evaluation of the time loop, per wheelset
//! (two wheels) and step: the contact table lookup at y (LM wheel, seed rail, ±12 mm in
//! 0.1 mm rows), the Hertz ellipse and Kalker coefficients at each wheel, the linear
//! creep forces and their Shen–Hedrick–Elkins saturation. Divide by two for the cost per
//! wheel. Run with `cargo bench --bench contact`.

use vehicle::creep::{
    creep_coefficients, hertz_ellipse, kalker_linear, shen_hedrick_elkins, Creepage, FRICTION,
};
use vehicle::wheel_rail::TrackGeometry;

fn main() {
    divan::main();
}

#[divan::bench(sample_count = 50, sample_size = 1000)]
fn wheelset_contact(bencher: divan::Bencher) {
    let table = TrackGeometry::seed().table(0.012, 1e-4).unwrap();
    let mut k = 0u64;
    bencher.bench_local(|| {
        // a new lateral position each call (a sweep over ±8 mm)
        k = k.wrapping_add(1);
        let y = ((k % 1601) as f64 - 800.0) * 1e-5;
        let c = table.at(divan::black_box(y));
        let mut total = 0.0;
        for p in [&c.left, &c.right] {
            let n = 93.88e3 / p.angle.cos();
            let e = hertz_ellipse(n, p.radius, p.wheel_curvature, p.rail_curvature).unwrap();
            let f = creep_coefficients(e);
            let creep = Creepage {
                x: 1.0 - p.radius / 0.445,
                y: 1e-4,
                spin: -p.angle.sin() / p.radius,
            };
            let s = shen_hedrick_elkins(kalker_linear(&f, creep), FRICTION, n);
            total += s.fx + s.fy + s.mz;
        }
        divan::black_box(total)
    });
}
