//! Linear statics against beam theory: the Hermite beam is nodally exact for
//! Euler–Bernoulli beams with consistent loads (Tong 1969), so the closed forms hold to
//! round-off (1e-9 relative); the double beam on its layer converges to the series
//! solution (1e-6 relative on 200 elements).

mod common;
use common::*;

const EI: f64 = 4e6; // N m²

fn deck(beam: &str, loads: &str) -> String {
    format!(
        "[[section]]\nname = \"s\"\nEI = {EI}\nm = 100.0\n\n[[beam]]\nname = \"b\"\nsection = \"s\"\n{beam}\n\n{loads}\n\n[[analysis]]\nname = \"st\"\ntype = \"static\"\n"
    )
}

#[test]
fn simply_supported_beam_under_uniform_load() {
    // midspan w = −5qL⁴/(384EI) (Timoshenko and Gere 1972, Table D.2.1)
    let (q, l): (f64, f64) = (-1e4, 10.0);
    let t = deck(
        "length = 10.0\nelements = 8\nstart = \"simply_supported\"\nend = \"simply_supported\"",
        &format!("[[load]]\ntype = \"distributed\"\nbeam = \"b\"\nq = {q}"),
    );
    let w = static_uz(&t, "b");
    let mid = w.iter().find(|p| (p.0 - 5.0).abs() < 1e-12).unwrap().1;
    let exact = 5.0 * q * l.powi(4) / (384.0 * EI);
    assert!((mid - exact).abs() < 1e-9 * exact.abs(), "{mid} vs {exact}");
    // end rotation qL³/(24EI) in magnitude
    assert!((w[0].2.abs() - (q * l.powi(3) / (24.0 * EI)).abs()).abs() < 1e-9 * w[0].2.abs());
}

#[test]
fn cantilever_under_tip_force_and_partial_load() {
    // tip force P: w = PL³/(3EI), θ = PL²/(2EI); plus q on [a, L]:
    // w_tip = q/(24EI)·(3L⁴ − 4a³L + a⁴) (superposition of Roark Table 8.1 cases)
    let (p, q, l, a): (f64, f64, f64, f64) = (-2e3, -500.0, 6.0, 2.5);
    let t = deck(
        "length = 6.0\nelements = 5\nstart = \"clamped\"\nend = \"free\"",
        &format!("[[load]]\ntype = \"point\"\nbeam = \"b\"\nx = 6.0\nfz = {p}\n\n[[load]]\ntype = \"distributed\"\nbeam = \"b\"\nq = {q}\nfrom = {a}"),
    );
    let w = static_uz(&t, "b");
    let tip = w.last().unwrap();
    let exact = p * l.powi(3) / (3.0 * EI)
        + q / (24.0 * EI) * (3.0 * l.powi(4) - 4.0 * a.powi(3) * l + a.powi(4));
    assert!(
        (tip.1 - exact).abs() < 1e-9 * exact.abs(),
        "{} vs {exact}",
        tip.1
    );
}

#[test]
fn two_span_continuous_beam() {
    // equal spans under uniform load: midspan w = qL⁴/(192EI) (each span is a propped cantilever)
    let (q, l): (f64, f64) = (-1e4, 8.0);
    let t = deck(
        "spans = [8.0, 8.0]\nelements = 4\nstart = \"simply_supported\"\nend = \"simply_supported\"",
        &format!("[[load]]\ntype = \"distributed\"\nbeam = \"b\"\nq = {q}"),
    );
    let w = static_uz(&t, "b");
    let mid = w.iter().find(|p| (p.0 - 4.0).abs() < 1e-12).unwrap().1;
    let exact = q * l.powi(4) / (192.0 * EI);
    assert!((mid - exact).abs() < 1e-9 * exact.abs(), "{mid} vs {exact}");
    assert_eq!(
        w.iter().find(|p| p.0 == 8.0).unwrap().1,
        0.0,
        "intermediate support"
    );
}

#[test]
fn elastic_end_support_carries_its_share() {
    // simply supported at x = 0, spring kz at x = L, point load P at L: w(L) = P/kz
    let (p, kz) = (-1e3, 5e5);
    let t = deck(
        &format!("length = 4.0\nelements = 3\nstart = \"simply_supported\"\nend = {{ type = \"elastic\", kz = {kz} }}"),
        &format!("[[load]]\ntype = \"point\"\nbeam = \"b\"\nx = 4.0\nfz = {p}\n"),
    );
    let w = static_uz(&t, "b");
    assert!((w.last().unwrap().1 - p / kz).abs() < 1e-12);
}

#[test]
fn double_beam_on_a_layer_under_uniform_load_converges_to_the_series() {
    // identical SS beams, q on the upper one. s = w1 + w2 solves e s'''' = q; d = w1 − w2
    // solves e d'''' + 2K d = q: d = Σ_odd 4q/(nπ) sin(nπx/L) / (e(nπ/L)⁴ + 2K).
    let (q, l, k): (f64, f64, f64) = (-1e4, 10.0, 1e5);
    let text = format!(
        "{}\n[[load]]\ntype = \"distributed\"\nbeam = \"upper\"\nq = {q}\n\n[[analysis]]\nname = \"st\"\ntype = \"static\"\n",
        model_part(&with_elements(&example("ch2_case1.toml"), 200))
    );
    let x = l / 2.0;
    let pi = std::f64::consts::PI;
    let d: f64 = (0..2000)
        .map(|i| 2 * i + 1)
        .map(|n| {
            let a = n as f64 * pi / l;
            4.0 * q / (n as f64 * pi) * (a * x).sin() / (EI * a.powi(4) + 2.0 * k)
        })
        .sum();
    let s = 5.0 * q * l.powi(4) / (384.0 * EI);
    let (w1, w2) = ((s + d) / 2.0, (s - d) / 2.0);
    let at = |b: &str| {
        static_uz(&text, b)
            .into_iter()
            .find(|p| (p.0 - x).abs() < 1e-12)
            .unwrap()
            .1
    };
    let (f1, f2) = (at("upper"), at("lower"));
    assert!((f1 - w1).abs() < 1e-6 * w1.abs(), "upper {f1} vs {w1}");
    assert!((f2 - w2).abs() < 1e-6 * w2.abs(), "lower {f2} vs {w2}");
}

#[test]
fn element_size_gives_each_span_its_own_count() {
    // `element_size = 1.0` on a 10 m span is `elements = 10`, to the bit; on spans of
    // 10 and 20 m `element_size = 2.5` cuts 4 and 8 elements (13 stations)
    let beam = |mesh: &str, spans: &str| {
        format!(
            "[[section]]\nname = \"s\"\nEI = 4e6\nm = 100.0\n[[beam]]\nname = \"b\"\nsection = \"s\"\n{spans}\n{mesh}\nstart = \"simply_supported\"\nend = \"simply_supported\"\n[[analysis]]\ntype = \"modal\"\nname = \"m\"\nmodes = 3\n"
        )
    };
    assert_eq!(
        modal_omegas(&beam("elements = 10", "length = 10.0")),
        modal_omegas(&beam("element_size = 1.0", "length = 10.0"))
    );
    let d = vbi::deck::parse(
        &beam("element_size = 2.5", "spans = [10.0, 20.0]"),
        "t.toml",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let r = vbi::analysis::run_one(&d, &d.analysis[0], None).unwrap();
    assert_eq!(r.built.beams[0].mesh.x.len(), 13);
    assert_eq!(r.built.beams[0].mesh.span_bounds, vec![0, 4, 12]);
    // both keys, or neither, is an error naming them
    let err = vbi::deck::parse(
        &beam("elements = 4\nelement_size = 2.5", "length = 10.0"),
        "t.toml",
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("exactly one of `elements` (per span) or `element_size` (m)"),
        "{err}"
    );
}
