//! A Newton run (Duffing oscillator) resumed from its checkpoint.

use super::tests_support::*;
use super::*;

#[test]
fn a_newton_run_resumed_from_a_checkpoint_continues_bit_for_bit() {
    // the Duffing oscillator (Newton every step), 300 steps with checkpoints every
    // 100: resumed from the step-100 record, the states of steps 101..300 and the
    // Newton statistics equal the uninterrupted run's
    let duffing = Duffing::new(2000.0);
    let grid = TimeGrid {
        dt: 1e-3,
        steps: 300,
    };
    let mut records: Vec<Vec<u8>> = Vec::new();
    let mut sink = |_: usize, r: &[u8]| {
        records.push(r.to_vec());
        Ok(())
    };
    let (mut full, mut full_stats) = (States(Vec::new()), NewtonStats::default());
    duffing
        .run(
            (grid, 25),
            &mut full,
            Hooks {
                checkpoints: Some(Checkpoints {
                    every: 100,
                    sink: &mut sink,
                }),
                newton: Some(&mut full_stats),
                ..Default::default()
            },
        )
        .unwrap();
    assert_eq!(full_stats.steps, 300);
    assert!(full_stats.iterations_total >= 300, "{full_stats:?}");
    let mut resumed = States(full.0[..=100].to_vec());
    let mut stats = NewtonStats::default();
    duffing
        .run(
            (grid, 25),
            &mut resumed,
            Hooks {
                resume: Some(&records[0]),
                newton: Some(&mut stats),
                ..Default::default()
            },
        )
        .unwrap();
    assert_eq!(resumed.0.len(), full.0.len());
    for (a, b) in resumed.0.iter().zip(&full.0) {
        assert!(a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()));
    }
    assert_eq!(stats, full_stats);
}
