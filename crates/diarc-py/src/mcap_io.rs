//! MCAP logs from Python: `diarc.read_mcap(path)` reads a log of an arm of any joint count
//! (written by the CLI or by `Result.write_mcap`, [`crate::run_data`]) back with chunk CRCs
//! validated, into the same `diarc.Result`: the embedded scenario decides `N`
//! ([`AnyLoggedRun`]).
//!
//! Every field of a `Result` is in the log: the samples from `/arm/state`,
//! `/controller/internals` and `/estimator`, read by [`LoggedRun`] (every signal of
//! `Sample::<N, P>::SIGNALS` bit for bit), the scenario from the `scenario` metadata (TOML)
//! and the outcome and metrics from the `outcome` metadata. An unfinished log (a killed run: no footer, no `outcome` metadata) is rejected, or with
//! `partial=True` read up to its last complete record (see [`diarc_sim::log::prefix`]).

use std::path::{Path, PathBuf};

use diarc_core::sizes::{Joints, ParamSize};
use diarc_sim::log::prefix::complete_prefix;
use diarc_sim::log::read_any::AnyLoggedRun;
use diarc_sim::log::read_record::{LoggedRun, number_field};
use diarc_sim::{Metrics, Outcome, Record, Scenario};
use pyo3::exceptions::{PyFileNotFoundError, PyOSError};
use pyo3::prelude::*;
use serde_json::Value;

use crate::any_n::with_n;
use crate::errors::DiarcError;
use crate::run::{Finished, to_result};
use crate::run_data::{AnyRunParts, RunParts};

/// A read failure: the file is missing or unreadable, or not a valid diarc log.
enum ReadError {
    NotFound(String),
    Io(String),
    Invalid(String),
}

/// Read a diarc MCAP log (see `_diarc.pyi`).
#[pyfunction]
#[pyo3(signature = (path, *, partial = false))]
pub(crate) fn read_mcap<'py>(
    py: Python<'py>,
    path: PathBuf,
    partial: bool,
) -> PyResult<Bound<'py, PyAny>> {
    match py.detach(|| read(&path, partial)) {
        Ok(finished) => to_result(py, finished),
        Err(ReadError::NotFound(m)) => Err(PyFileNotFoundError::new_err(m)),
        Err(ReadError::Io(m)) => Err(PyOSError::new_err(m)),
        Err(ReadError::Invalid(m)) => Err(DiarcError::new_err(format!(
            "{}: not a valid diarc MCAP log: {m}",
            path.display()
        ))),
    }
}

fn read(path: &Path, partial: bool) -> Result<Finished, ReadError> {
    let bytes = std::fs::read(path).map_err(|e| {
        let m = format!("{}: {e}", path.display());
        if e.kind() == std::io::ErrorKind::NotFound {
            ReadError::NotFound(m)
        } else {
            ReadError::Io(m)
        }
    })?;
    parse(&bytes, partial).map_err(ReadError::Invalid)
}

fn parse(bytes: &[u8], partial: bool) -> Result<Finished, String> {
    if !partial && !complete_prefix(bytes)?.finished {
        return Err(
            "the file is unfinished (no footer; a killed run?): read it with partial=True"
                .to_string(),
        );
    }
    let run = AnyLoggedRun::from_bytes(bytes, partial).map_err(|e| e.to_string())?;
    with_n!(AnyLoggedRun, run, r => finished(r))
}

/// The result of a log read as an arm of `N` joints.
fn finished<const N: usize, const P: usize>(run: LoggedRun<N, P>) -> Result<Finished, String>
where
    Joints<N>: ParamSize<P>,
    AnyRunParts: From<RunParts<N, P>>,
{
    if let Some(ignored) = run.ignored_bytes {
        return unfinished(run.scenario, run.record, ignored);
    }
    let meta = |key: &str| -> Result<&String, String> {
        run.metadata
            .get("outcome")
            .and_then(|m| m.get(key))
            .ok_or_else(|| format!("no `{key}` in the `outcome` metadata"))
    };
    let outcome_json = meta("outcome")?.clone();
    let outcome = parse_outcome(&outcome_json)?;
    let summary = meta("metrics")?.clone();
    let metrics = serde_json::from_str::<Metrics>(&summary).ok();
    let parts = RunParts {
        scenario: run.scenario,
        record: run.record,
        outcome,
        metrics,
    };
    Ok(Finished::from_parts(parts, summary, outcome_json))
}

/// The result of an unfinished log: its samples; the outcome `aborted` at the last recovered
/// sample (s) with the reason; a summary without metrics (never written): `scenario`,
/// `joint_names`, `truncated`, `ignored_bytes` and `samples`.
fn unfinished<const N: usize, const P: usize>(
    scenario: Scenario<N, P>,
    record: Record<N, P>,
    ignored: usize,
) -> Result<Finished, String>
where
    Joints<N>: ParamSize<P>,
    AnyRunParts: From<RunParts<N, P>>,
{
    let outcome = Outcome::Aborted {
        time: record.last().map_or(0.0, |s| s.t),
        reason: format!(
            "the log is unfinished (no footer): {ignored} bytes after the last complete record ignored"
        ),
    };
    let summary = serde_json::json!({
        "scenario": scenario.name,
        "joint_names": scenario.joint_names(),
        "truncated": true,
        "ignored_bytes": ignored,
        "samples": record.len(),
    });
    let outcome_json = serde_json::to_string(&outcome).expect("outcomes serialise");
    let parts = RunParts {
        scenario,
        record,
        outcome,
        metrics: None,
    };
    Ok(Finished::from_parts(
        parts,
        summary.to_string(),
        outcome_json,
    ))
}

/// The outcome from its JSON (a `null` time or value, i.e. NaN, reads as NaN).
fn parse_outcome(text: &str) -> Result<Outcome, String> {
    let v: Value = serde_json::from_str(text).map_err(|e| format!("outcome: {e}"))?;
    let text_of = |key: &str| {
        v.get(key)
            .and_then(Value::as_str)
            .map(str::to_string)
            .ok_or_else(|| format!("outcome: no `{key}`"))
    };
    match v.get("status").and_then(Value::as_str) {
        Some("completed") => Ok(Outcome::Completed),
        Some("diverged") => Ok(Outcome::Diverged {
            time: number_field(&v, "time")?,
            cause: v
                .get("cause")
                .map(|c| serde_json::from_value(c.clone()))
                .ok_or("outcome: no `cause`")?
                .map_err(|e| format!("outcome: cause: {e}"))?,
        }),
        Some("aborted") => Ok(Outcome::Aborted {
            time: number_field(&v, "time")?,
            reason: text_of("reason")?,
        }),
        _ => Err(format!("outcome: unknown status in {text}")),
    }
}
