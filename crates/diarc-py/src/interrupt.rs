//! Ctrl-C in Python during `diarc.run`: the run holds no GIL, so Python cannot deliver the
//! `KeyboardInterrupt` by itself. [`PythonInterrupt`] is the run's observer: at its progress
//! calls (every 64 control samples) it looks at the clock, and at most every [`CHECK_PERIOD`]
//! it takes the GIL for `check_signals`. A pending
//! `KeyboardInterrupt` (or any exception a signal handler raised) stops the run, and `diarc.run`
//! raises it. Signals reach only the main thread, so a run in a worker thread is not stopped.

use std::time::{Duration, Instant};

use diarc_sim::{RunObserver, SimError};
use pyo3::prelude::*;

/// Wall time between two signal checks (s): the delay of a Ctrl-C.
pub const CHECK_PERIOD: Duration = Duration::from_millis(50);

/// The run's observer that stops it on a pending Python signal exception.
pub struct PythonInterrupt {
    last: Instant,
    /// The exception a signal handler raised, to be raised by `diarc.run`.
    pub raised: Option<PyErr>,
}

impl PythonInterrupt {
    /// Start counting now.
    pub fn new() -> Self {
        Self {
            last: Instant::now(),
            raised: None,
        }
    }

    fn check(&mut self) -> Result<(), SimError> {
        if self.last.elapsed() < CHECK_PERIOD {
            return Ok(());
        }
        self.last = Instant::now();
        match Python::attach(|py| py.check_signals()) {
            Ok(()) => Ok(()),
            Err(e) => {
                self.raised = Some(e);
                Err(SimError::Observer(
                    "interrupted (Python signal)".to_string(),
                ))
            }
        }
    }
}

impl Default for PythonInterrupt {
    fn default() -> Self {
        Self::new()
    }
}

impl<const N: usize, const P: usize> RunObserver<N, P> for PythonInterrupt {
    fn on_progress(&mut self, _t: f64) -> Result<(), SimError> {
        self.check()
    }
}
