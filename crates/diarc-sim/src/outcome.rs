//! How a run ended, and everything it produced.

use serde::{Deserialize, Serialize};

use crate::error::SimError;
use crate::metrics::Metrics;
use crate::record::Record;

/// How a run ended. A run that did not complete still returns everything recorded up to then.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum Outcome {
    /// The run reached its duration.
    Completed,
    /// The state, a pressure, a stroke or the controller's input left its bounds at `time` (s).
    Diverged {
        /// Simulated time of detection (s).
        time: f64,
        /// What diverged (`p_cap[boom]`, `stroke[stick]`, `q_dot[swing]`, `controller input`).
        quantity: String,
        /// Its value (the unclamped value for a pressure; NaN if not finite).
        value: f64,
    },
    /// An observer failed at `time` (s) and the run was stopped.
    Aborted {
        /// Simulated time (s).
        time: f64,
        /// The observer's error.
        reason: String,
    },
}

impl Outcome {
    /// Whether the run reached its duration.
    pub fn is_completed(&self) -> bool {
        matches!(self, Self::Completed)
    }

    /// The outcome as a `Result` (`SimError::Diverged` / `SimError::Observer` otherwise).
    pub fn to_result(&self) -> Result<(), SimError> {
        match self {
            Self::Completed => Ok(()),
            Self::Diverged {
                time,
                quantity,
                value,
            } => Err(SimError::Diverged {
                time: *time,
                quantity: quantity.clone(),
                value: *value,
            }),
            Self::Aborted { time, reason } => {
                Err(SimError::Observer(format!("at t = {time:.6} s: {reason}")))
            }
        }
    }
}

impl std::fmt::Display for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.to_result() {
            Ok(()) => write!(f, "completed"),
            Err(e) => write!(f, "{e}"),
        }
    }
}

/// Everything a run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct RunResult {
    /// The recorded samples (empty when logging is disabled).
    pub record: Record,
    /// The run's metrics (over all control samples, not only the logged ones).
    pub metrics: Metrics,
    /// How it ended.
    pub outcome: Outcome,
}
