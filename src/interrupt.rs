//! Ctrl-C: the first SIGINT asks every running time loop to stop at the end of its current
//! step (outputs flushed, summary and report written, exit status 130); a second one
//! ends the process at once.

use fe_core::{StateReader, StateWriter};
use solvers::transient::StepObserver;
use std::sync::atomic::{AtomicBool, Ordering};

static STOP: AtomicBool = AtomicBool::new(false);

/// The message of a run stopped by the user (recognised as [`Failure::Interrupted`]).
///
/// [`Failure::Interrupted`]: crate::analysis::Failure::Interrupted
pub const MESSAGE: &str = "interrupted by the user (Ctrl-C)";

/// Installs the SIGINT handler (once per process; later calls do nothing).
pub fn install() {
    let _ = ctrlc::set_handler(|| {
        if STOP.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
        eprintln!("\nvbi: stopping at the end of the current step (Ctrl-C again to quit now)");
    });
}

/// Asks every running time loop to stop at the end of its step, as Ctrl-C does (the
/// Python package, whose interpreter owns SIGINT, calls it on a KeyboardInterrupt).
pub fn request() {
    STOP.store(true, Ordering::SeqCst);
}

/// Forgets a stop asked for (before the next run in the same process).
pub fn clear() {
    STOP.store(false, Ordering::SeqCst);
}

/// Whether a stop was asked for.
pub fn requested() -> bool {
    STOP.load(Ordering::Relaxed)
}

/// A time-loop observer that stops the run once a stop was asked for.
pub struct Check;

impl StepObserver for Check {
    fn observe(&mut self, _: usize, _: f64, _: &[f64], _: &[f64], _: &[f64]) -> Result<(), String> {
        if requested() {
            Err(MESSAGE.into())
        } else {
            Ok(())
        }
    }

    fn save_state(&mut self, _: &mut StateWriter) -> Result<(), String> {
        Ok(())
    }

    fn restore_state(&mut self, _: &mut StateReader<'_>) -> Result<(), String> {
        Ok(())
    }
}
