//! Complex modes of the FE model (dense state space) against the exact viscoelastic
//! double-beam solution (seed Ch. 3): every exact mode followed from the six lowest
//! undamped ones is found among the FE modes with the same damped frequency and damping
//! ratio to 1e-5 (100 elements per beam; FE error O(h⁴)).

mod common;
use common::*;
use vbi::analysis::{run_one, Outcome};

#[test]
fn fe_damped_modes_match_the_exact_complex_frequencies() {
    let d = vbi::deck::parse(&example("ch3_damped_case2.toml"), "d.toml").unwrap();
    for (a, c) in d.analysis.iter().zip([0.0, 1e2, 1e3, 1e4]) {
        let r = run_one(&d, a, None).unwrap();
        let Outcome::DampedModal(fe) = r.outcome else {
            panic!()
        };
        let exact = ch3_case2_exact(c);
        let w0 = exact.elastic.natural_frequencies(130.0, &[]).unwrap();
        for m in exact
            .complex_frequencies(&w0[..6])
            .unwrap()
            .iter()
            .filter(|m| !m.over_damped())
        {
            let hit = fe.iter().filter(|f| !f.over_damped()).any(|f| {
                (f.damped_frequency() - m.damped_frequency()).abs() < 1e-5 * m.damped_frequency()
                    && (f.damping_ratio() - m.damping_ratio()).abs() < 1e-5
            });
            assert!(
                hit,
                "C = {c}: exact ω_D {} ξ {} not among FE {:?}",
                m.damped_frequency(),
                m.damping_ratio(),
                fe
            );
        }
    }
}
