//! Property tests of the deck entry points (issue 12), the same ones the fuzz target
//! (fuzz/fuzz_targets/deck.rs) drives: `deck::parse` (TOML, schema, validation) and the
//! model build and assembly that follow it.
//!
//! - Random valid decks (beams with random sections, spans, meshes and end conditions,
//!   layers, springs, point masses) parse, and assemble a symmetric positive
//!   semi-definite K (symmetry to 1e-12 of max|K|; K + 1e-9·max|K|·I has a Cholesky
//!   factor) and a positive definite M (Cholesky factor): the energy statements every
//!   element must satisfy.
//! - The same decks with one positive quantity made zero, negative, NaN or infinite are
//!   rejected with an error naming that key, never a panic.
//! - Arbitrary edits of a valid deck's text (bytes replaced, inserted, cut) give Ok or an
//!   error, never a panic.

use faer::Side;
use proptest::prelude::*;
use vbi::deck;

/// A beam of the generated deck.
#[derive(Clone, Debug)]
struct BeamGen {
    e: f64,
    i: f64,
    rho: f64,
    a: f64,
    start: usize,
    end: usize,
}

/// A generated deck: beams over one length with one mesh, layers between consecutive
/// beams, springs and masses at nodes.
#[derive(Clone, Debug)]
struct DeckGen {
    length: f64,
    elements: usize,
    beams: Vec<BeamGen>,
    layers: Vec<(usize, f64, f64)>,
    springs: Vec<(usize, usize, Option<usize>, f64, f64)>,
    masses: Vec<(usize, usize, f64, f64)>,
}

const ENDS: [&str; 5] = [
    "\"simply_supported\"",
    "\"clamped\"",
    "\"free\"",
    "{ type = \"elastic\", kz = 1e7, kr = 1e5 }",
    "{ type = \"elastic\", kz = 3e8 }",
];

fn beam() -> impl Strategy<Value = BeamGen> {
    (
        1e9..3e11f64,
        1e-4..10.0f64,
        1e3..8e3f64,
        1e-2..10.0f64,
        0..ENDS.len(),
        0..ENDS.len(),
    )
        .prop_map(|(e, i, rho, a, start, end)| BeamGen {
            e,
            i,
            rho,
            a,
            start,
            end,
        })
}

fn deck_gen() -> impl Strategy<Value = DeckGen> {
    (
        1.0..40.0f64,
        1..12usize,
        prop::collection::vec(beam(), 1..4),
    )
        .prop_flat_map(|(length, elements, beams)| {
            let nb = beams.len();
            (
                Just(length),
                Just(elements),
                Just(beams),
                prop::collection::vec((0..nb.max(2) - 1, 0.0..1e8f64, 0.0..1e5f64), 0..nb),
                prop::collection::vec(
                    (
                        0..nb,
                        0..=elements,
                        prop::option::of(0..nb),
                        0.0..1e9f64,
                        0.0..1e5f64,
                    ),
                    0..4,
                ),
                prop::collection::vec((0..nb, 0..=elements, 1.0..1e4f64, 0.0..100.0f64), 0..3),
            )
                .prop_map(move |(length, elements, beams, layers, springs, masses)| {
                    DeckGen {
                        length,
                        elements,
                        beams,
                        layers: layers.into_iter().filter(|l| l.0 + 1 < nb).collect(),
                        springs: springs.into_iter().filter(|s| s.2 != Some(s.0)).collect(),
                        masses,
                    }
                })
        })
}

impl DeckGen {
    fn node_x(&self, i: usize) -> f64 {
        self.length * i as f64 / self.elements as f64
    }

    fn text(&self) -> String {
        let mut t = String::from("title = \"generated\"\n");
        for (j, b) in self.beams.iter().enumerate() {
            t += &format!(
                "\n[[section]]\nname = \"s{j}\"\nE = {:e}\nI = {:e}\nrho = {:e}\nA = {:e}\n",
                b.e, b.i, b.rho, b.a
            );
        }
        for (j, b) in self.beams.iter().enumerate() {
            t += &format!(
                "\n[[beam]]\nname = \"b{j}\"\nsection = \"s{j}\"\nlength = {:e}\nelements = {}\nz = {j}\nstart = {}\nend = {}\n",
                self.length, self.elements, ENDS[b.start], ENDS[b.end]
            );
        }
        for (n, (j, k, c)) in self.layers.iter().enumerate() {
            t += &format!(
                "\n[[layer]]\nname = \"l{n}\"\nupper = \"b{}\"\nlower = \"b{j}\"\nk = {k:e}\nc = {c:e}\n",
                j + 1
            );
        }
        for (j, node, to, k, c) in &self.springs {
            t += &format!(
                "\n[[spring]]\nbeam = \"b{j}\"\nx = {:e}\nk = {k:e}\nc = {c:e}\n",
                self.node_x(*node)
            );
            if let Some(o) = to {
                t += &format!("to = \"b{o}\"\n");
            }
        }
        for (j, node, m, jj) in &self.masses {
            t += &format!(
                "\n[[mass]]\nbeam = \"b{j}\"\nx = {:e}\nm = {m:e}\nJ = {jj:e}\n",
                self.node_x(*node)
            );
        }
        t + "\n[[analysis]]\ntype = \"modal\"\nname = \"m\"\nmodes = 1\n"
    }
}

/// K and M of a parsed deck, dense; `None` when the supports fix every DOF (a valid
/// deck whose analyses then fail with "no free DOF", an error and not a panic).
fn k_and_m(d: &deck::Deck) -> Option<(faer::Mat<f64>, faer::Mat<f64>)> {
    let b = deck::build(d, &Default::default());
    let dofs = match fe_core::DofMap::build(&b.model) {
        Err(fe_core::FeError::NoFreeDof) => return None,
        r => r.unwrap(),
    };
    let asm = fe_core::Assembler::new(&b.model, &dofs).unwrap();
    Some((
        asm.assemble(&b.model, fe_core::Coeffs::STIFFNESS)
            .to_dense(),
        asm.assemble(&b.model, fe_core::Coeffs::MASS).to_dense(),
    ))
}

proptest! {
    // a fixed seed: the same 200 cases on every run (a new failure is found by changing
    // it, never by chance in CI)
    #![proptest_config(ProptestConfig {
        cases: 200,
        rng_seed: proptest::test_runner::RngSeed::Fixed(2026),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn valid_decks_assemble_symmetric_semidefinite_k_and_definite_m(g in deck_gen()) {
        let text = g.text();
        let d = deck::parse(&text, "generated.toml");
        prop_assert!(d.is_ok(), "{}\n{}", d.err().map(|e| e.to_string()).unwrap_or_default(), text);
        let Some((k, m)) = k_and_m(&d.unwrap()) else {
            return Ok(());
        };
        let n = k.nrows();
        let kmax = (0..n).flat_map(|i| (0..n).map(move |j| (i, j)))
            .map(|(i, j)| k[(i, j)].abs()).fold(0.0f64, f64::max);
        for i in 0..n {
            for j in 0..i {
                prop_assert!((k[(i, j)] - k[(j, i)]).abs() <= 1e-12 * kmax, "K not symmetric at ({i}, {j})");
                prop_assert!((m[(i, j)] - m[(j, i)]).abs() <= 1e-12 * m[(i, i)].abs().max(m[(j, j)].abs()), "M not symmetric");
            }
        }
        let shifted = faer::Mat::<f64>::from_fn(n, n, |i, j| k[(i, j)] + if i == j { 1e-9 * kmax } else { 0.0 });
        prop_assert!(shifted.llt(Side::Lower).is_ok(), "K has a negative eigenvalue below -1e-9 max|K|\n{text}");
        prop_assert!(m.llt(Side::Lower).is_ok(), "M is not positive definite\n{text}");
    }

    #[test]
    fn a_bad_positive_quantity_is_rejected_by_name(
        g in deck_gen(),
        which in 0..4usize,
        bad in prop::sample::select(vec!["0.0", "-1.0", "nan", "inf", "-inf"]),
    ) {
        let text = g.text();
        let key = ["E", "I", "rho", "A"][which];
        // the first section's quantity (a positive one: Pa, m^4, kg/m^3, m^2)
        let at = text.find(&format!("\n{key} = ")).unwrap() + 1;
        let end = at + text[at..].find('\n').unwrap();
        let broken = format!("{}{key} = {bad}{}", &text[..at], &text[end..]);
        match deck::parse(&broken, "broken.toml") {
            Ok(_) => prop_assert!(false, "accepted {key} = {bad}"),
            Err(e) => {
                let msg = e.to_string();
                prop_assert!(msg.contains(&format!("section[0].{key}")), "{msg}");
            }
        }
    }

    #[test]
    fn arbitrary_edits_never_panic(
        g in deck_gen(),
        edits in prop::collection::vec((any::<prop::sample::Index>(), 0..3usize, any::<char>()), 1..8),
    ) {
        let mut text: Vec<char> = g.text().chars().collect();
        for (at, kind, c) in edits {
            let i = at.index(text.len().max(1));
            match kind {
                0 if i < text.len() => text[i] = c,
                1 => text.insert(i.min(text.len()), c),
                _ if i < text.len() => { text.truncate(i); }
                _ => {}
            }
        }
        let s: String = text.into_iter().collect();
        if let Ok(d) = deck::parse(&s, "edited.toml") {
            // a deck that passes validation must build and assemble
            let total: f64 = d.beam.iter().flat_map(|b| b.element_counts()).sum();
            if total < 5_000.0 {
                let _ = k_and_m(&d);
            }
        }
    }
}
