//! Why a log cannot be read back as a run ([`super::read_record`]).

use thiserror::Error;

/// A log that cannot be read back as a run.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum LogReadError {
    /// An array of a data message does not have the size its signal has on the arm of the
    /// log's scenario (`N` values per joint signal, `N + 1` per parameter signal): the
    /// messages were written for an arm of another joint count, or damaged.
    #[error(
        "sample {sample}: `{field}` on {channel} has {found} values, but the log's scenario \
         is of a {joints}-joint arm, which gives it {expected}"
    )]
    WrongSize {
        /// The data channel's topic (`/arm/state`, ...).
        channel: &'static str,
        /// The sample (message) index on the channel, from 0.
        sample: usize,
        /// The message field (the signal's name).
        field: &'static str,
        /// Values in the message.
        found: usize,
        /// Values the scenario's arm gives the signal.
        expected: usize,
        /// The scenario's joint count `N`.
        joints: usize,
    },
    /// The log's scenario is of an arm of another joint count than the one asked for
    /// ([`super::read_record::LoggedRun::from_bytes`] of a fixed `N`; read a log of any arm
    /// with [`super::read_any::AnyLoggedRun`]).
    #[error("the log's scenario `{scenario}` is of a {found}-joint arm, not {expected}")]
    JointCount {
        /// The embedded scenario's name.
        scenario: String,
        /// Its arm's joint count.
        found: usize,
        /// The joint count asked for.
        expected: usize,
    },
    /// Not a readable diarc log (the text says why, naming the field).
    #[error("{0}")]
    Invalid(String),
}

impl LogReadError {
    /// The error as met in sample `k` (its index in [`Self::WrongSize`], a `sample k: `
    /// prefix otherwise).
    pub(super) fn at_sample(self, k: usize) -> Self {
        match self {
            Self::WrongSize {
                channel,
                field,
                found,
                expected,
                joints,
                ..
            } => Self::WrongSize {
                channel,
                sample: k,
                field,
                found,
                expected,
                joints,
            },
            Self::Invalid(m) => Self::Invalid(format!("sample {k}: {m}")),
            e => e,
        }
    }
}

impl From<String> for LogReadError {
    fn from(message: String) -> Self {
        Self::Invalid(message)
    }
}

impl From<&str> for LogReadError {
    fn from(message: &str) -> Self {
        Self::Invalid(message.to_string())
    }
}
