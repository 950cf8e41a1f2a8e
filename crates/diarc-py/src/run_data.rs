//! The native record behind a `diarc.Result` (`diarc._diarc._RunData`), of an arm of any
//! joint count: the scenario, the samples, the outcome and the metrics, in an enum over
//! `N = 1..6` (`crate::any_n`) since a pyclass cannot be generic. `Result.write_mcap` logs
//! it through the simulator's [`McapLogger`] (the samples as recorded, no re-run).

use std::path::{Path, PathBuf};

use diarc_core::sizes::{Joints, ParamSize};
use diarc_sim::log::McapLogger;
use diarc_sim::{Metrics, Outcome, Record, RunObserver, Scenario, SimError};
use pyo3::exceptions::PyOSError;
use pyo3::prelude::*;

use crate::any_n::{any_n_enum, with_n};
use crate::errors::{DiarcError, sim_error};

/// A run of an arm of `N` joints: what a `Result` holds natively. `metrics` is `None` only
/// for a log whose metrics do not parse (e.g. a NaN metric) or an unfinished log.
#[derive(Debug)]
pub(crate) struct RunParts<const N: usize, const P: usize> {
    pub(crate) scenario: Scenario<N, P>,
    pub(crate) record: Record<N, P>,
    pub(crate) outcome: Outcome,
    pub(crate) metrics: Option<Metrics>,
}

any_n_enum! {
    /// A run of 1 to 6 joints (unboxed, as `diarc_sim::AnyScenario`: one per `Result`).
    #[derive(Debug)]
    #[allow(clippy::large_enum_variant)]
    pub(crate) enum AnyRunParts {
        J1(RunParts<1, 2>),
        J2(RunParts<2, 3>),
        J3(RunParts<3, 4>),
        J4(RunParts<4, 5>),
        J5(RunParts<5, 6>),
        J6(RunParts<6, 7>),
    }
}

impl AnyRunParts {
    /// The outcome.
    pub(crate) fn outcome(&self) -> &Outcome {
        with_n!(AnyRunParts, self, r => &r.outcome)
    }
}

/// What `Result.write_mcap` needs (see [`RunParts`]).
#[pyclass(frozen, module = "diarc._diarc", name = "_RunData")]
pub(crate) struct RunData {
    pub(crate) inner: AnyRunParts,
}

#[pymethods]
impl RunData {
    /// Write the run as an MCAP log at `path` (see `Result.write_mcap`).
    fn write_mcap(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        let written = with_n!(AnyRunParts, &self.inner, r => {
            let Some(metrics) = &r.metrics else {
                return Err(DiarcError::new_err(
                    "this result's metrics could not be read from its log; it cannot be \
                     re-written",
                ));
            };
            py.detach(|| write(&path, r, metrics))
        });
        written.map_err(|e| match e {
            SimError::Io { .. } => PyOSError::new_err(e.to_string()),
            e => sim_error(py, &e),
        })
    }
}

/// Log `run` at `path`, finished with its outcome and `metrics`.
fn write<const N: usize, const P: usize>(
    path: &Path,
    run: &RunParts<N, P>,
    metrics: &Metrics,
) -> Result<(), SimError>
where
    Joints<N>: ParamSize<P>,
{
    let mut logger = McapLogger::create(path, &run.scenario)?;
    logger.on_start(&run.scenario);
    for s in run.record.samples() {
        logger.on_sample(s)?;
    }
    logger.on_finish(&run.outcome, metrics);
    logger.close().map(|_| ())
}
