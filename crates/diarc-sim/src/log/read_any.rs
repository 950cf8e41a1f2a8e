//! A log of an arm of any joint count read back: the `scenario` metadata decides `N` (as
//! [`AnyScenario`](crate::AnyScenario) reads it), then the samples are read as `Sample<N, N + 1>`.

use std::collections::BTreeMap;

use super::read_error::LogReadError;
use super::read_record::{LoggedRun, RawLog};
use crate::with_scenario;

/// The run of a log of 1 to 6 joints (`Jn` holds a `LoggedRun<n, n + 1>`), as
/// [`crate::AnyScenario`] holds a scenario (unboxed, as it is: one is held per log read).
#[derive(Debug, Clone, PartialEq)]
#[allow(missing_docs, clippy::large_enum_variant)]
pub enum AnyLoggedRun {
    J1(LoggedRun<1, 2>),
    J2(LoggedRun<2, 3>),
    J3(LoggedRun<3, 4>),
    J4(LoggedRun<4, 5>),
    J5(LoggedRun<5, 6>),
    J6(LoggedRun<6, 7>),
}

/// `From<LoggedRun<n, n + 1>>` for each variant.
macro_rules! from_logged_run {
    ($($variant:ident($n:literal, $p:literal)),+) => {
        $(
            impl From<LoggedRun<$n, $p>> for AnyLoggedRun {
                fn from(run: LoggedRun<$n, $p>) -> Self {
                    Self::$variant(run)
                }
            }
        )+
    };
}
from_logged_run!(J1(1, 2), J2(2, 3), J3(3, 4), J4(4, 5), J5(5, 6), J6(6, 7));

/// `$body` with `$r` bound to the run inside an [`AnyLoggedRun`], for each joint count.
macro_rules! with_run {
    ($any:expr, $r:ident => $body:expr) => {
        match $any {
            AnyLoggedRun::J1($r) => $body,
            AnyLoggedRun::J2($r) => $body,
            AnyLoggedRun::J3($r) => $body,
            AnyLoggedRun::J4($r) => $body,
            AnyLoggedRun::J5($r) => $body,
            AnyLoggedRun::J6($r) => $body,
        }
    };
}

impl AnyLoggedRun {
    /// Read a log held in memory, of whatever arm its embedded scenario names. An unfinished
    /// one (no footer) is an error unless `partial`; a message whose arrays are not sized for
    /// that arm is [`LogReadError::WrongSize`] (naming the sample, channel, field and both
    /// sizes).
    ///
    /// ```
    /// use diarc_sim::log::McapLogger;
    /// use diarc_sim::log::read_any::AnyLoggedRun;
    /// use diarc_sim::{Scenario, Simulation};
    ///
    /// let dir = tempfile::tempdir()?;
    /// let path = dir.path().join("excavator.mcap");
    /// let mut s = Scenario::<4, 5>::builtin("excavator-constant")?;
    /// s.apply_overrides([("duration", "0.01")])?;
    /// let sim = Simulation::new(s)?;
    /// let mut log = McapLogger::create(&path, sim.scenario())?;
    /// let run = sim.run_scenario(&mut log)?;
    /// log.close()?;
    /// let read = AnyLoggedRun::from_bytes(&std::fs::read(&path)?, false)?;
    /// assert_eq!(read.joint_count(), 4);
    /// let AnyLoggedRun::J4(read) = read else { unreachable!() };
    /// assert_eq!(read.record.len(), run.record.len());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn from_bytes(bytes: &[u8], partial: bool) -> Result<Self, LogReadError> {
        let raw = RawLog::from_bytes(bytes, partial)?;
        with_scenario!(raw.any_scenario()?, s => LoggedRun::from_raw(s, raw).map(Self::from))
    }

    /// The arm's joint count `N`.
    pub fn joint_count(&self) -> usize {
        with_run!(self, r => r.scenario.joint_names().len())
    }

    /// Every metadata record by name.
    pub fn metadata(&self) -> &BTreeMap<String, BTreeMap<String, String>> {
        with_run!(self, r => &r.metadata)
    }

    /// For an unfinished log read with `partial`, the bytes after its last complete record.
    pub fn ignored_bytes(&self) -> Option<usize> {
        with_run!(self, r => r.ignored_bytes)
    }

    /// Samples read.
    pub fn len(&self) -> usize {
        with_run!(self, r => r.record.len())
    }

    /// Whether no sample was read.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}
