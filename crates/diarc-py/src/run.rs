//! `diarc.run`: a whole closed-loop run of a scenario of any joint count `N` with the GIL
//! released, its record turned into time-major NumPy arrays once, one per signal of
//! `Sample::<N, P>::SIGNALS` under its name, `(T,)`, `(T, N)` or `(T, N + 1)` (the column
//! buffers are built outside the GIL and handed to NumPy without a copy), and wrapped in the
//! pure-Python `diarc.Result`.

use std::panic::{AssertUnwindSafe, catch_unwind};

use diarc_sim::signals::{Access, SIGNALS, Shape, Signal, Sizes};
use diarc_sim::{
    AnyScenario, Record, RunResult, Sample, Scenario, SimError, Simulation, with_scenario,
};
use numpy::IntoPyArray;
use numpy::ndarray::{Array1, Array2};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};

use crate::any_n::with_n;
use crate::errors::{panic_error, panic_message, sim_error};
use crate::interrupt::PythonInterrupt;
use crate::run_data::{AnyRunParts, RunData, RunParts};
use crate::scenario::{resolve_any, to_dict};

/// One signal's values over a run, `(T,)` or `(T, len)`.
enum Column {
    Numbers(Array1<f64>),
    Rows(Array2<f64>),
    Flags(Array1<bool>),
    Counts(Array1<u64>),
}

impl Column {
    /// `signal`'s values in `record`, of an arm of `N` joints.
    fn of<const N: usize, const P: usize>(signal: &Signal<N, P>, record: &Record<N, P>) -> Self {
        let samples = record.samples();
        match signal.access {
            Access::Numbers { get, .. } if signal.shape == Shape::Scalar => {
                Column::Numbers(samples.iter().map(|s| get(s)[0]).collect())
            }
            Access::Numbers { .. } => {
                let sizes = Sizes {
                    joints: N,
                    params: P,
                };
                let shape = (samples.len(), signal.len(sizes));
                let rows = Array2::from_shape_vec(shape, signal.series(record));
                Column::Rows(rows.expect("T x len values"))
            }
            Access::Flag { get, .. } => Column::Flags(samples.iter().map(get).collect()),
            Access::Count { get, .. } => Column::Counts(samples.iter().map(get).collect()),
        }
    }

    fn into_py(self, py: Python<'_>) -> Bound<'_, PyAny> {
        match self {
            Column::Numbers(a) => a.into_pyarray(py).into_any(),
            Column::Rows(a) => a.into_pyarray(py).into_any(),
            Column::Flags(a) => a.into_pyarray(py).into_any(),
            Column::Counts(a) => a.into_pyarray(py).into_any(),
        }
    }
}

/// The signal table for Python (`diarc._diarc.SIGNALS`): per signal, in table order,
/// `(name, shape, unit, dtype, topic, description)` with `shape` the per-sample size symbols
/// (`()`, `("N",)` or `("P",)`).
pub(crate) fn signal_table(py: Python<'_>) -> PyResult<Bound<'_, PyTuple>> {
    let rows = SIGNALS.iter().map(|s| {
        let shape: Vec<&str> = match s.shape {
            Shape::Scalar => vec![],
            shape => vec![shape.symbol()],
        };
        (
            s.name,
            PyTuple::new(py, shape).expect("a tuple of strings"),
            s.unit,
            s.dtype(),
            s.channel.topic(),
            s.description,
        )
    });
    PyTuple::new(py, rows)
}

/// A finished run with its record laid out column by column (built without the GIL).
pub(crate) struct Finished {
    data: AnyRunParts,
    /// The metrics and the outcome as JSON.
    summary: String,
    outcome: String,
    /// One column per signal of `SIGNALS`, in order, sized for the run's arm.
    columns: Vec<Column>,
}

impl Finished {
    fn new<const N: usize, const P: usize>(scenario: Scenario<N, P>, run: RunResult<N, P>) -> Self
    where
        AnyRunParts: From<RunParts<N, P>>,
    {
        let summary = serde_json::to_string(&run.metrics).expect("metrics serialise");
        let outcome = serde_json::to_string(&run.outcome).expect("outcomes serialise");
        let parts = RunParts {
            scenario,
            record: run.record,
            outcome: run.outcome,
            metrics: Some(run.metrics),
        };
        Self::from_parts(parts, summary, outcome)
    }

    /// From the parts of a run (`summary` and `outcome` as JSON), e.g. read from a log.
    pub(crate) fn from_parts<const N: usize, const P: usize>(
        parts: RunParts<N, P>,
        summary: String,
        outcome: String,
    ) -> Self
    where
        AnyRunParts: From<RunParts<N, P>>,
    {
        let columns = Sample::<N, P>::SIGNALS
            .iter()
            .map(|signal| Column::of(signal, &parts.record))
            .collect();
        Self {
            data: parts.into(),
            summary,
            outcome,
            columns,
        }
    }

    /// The arrays (read-only), by name.
    fn arrays<'py>(self, py: Python<'py>) -> PyResult<(Bound<'py, PyDict>, Handed)> {
        let out = PyDict::new(py);
        let freeze = |a: Bound<'py, PyAny>| -> PyResult<Bound<'py, PyAny>> {
            let kwargs = PyDict::new(py);
            kwargs.set_item("write", false)?;
            a.call_method("setflags", (), Some(&kwargs))?;
            Ok(a)
        };
        for (signal, column) in SIGNALS.iter().zip(self.columns) {
            out.set_item(signal.name, freeze(column.into_py(py))?)?;
        }
        Ok((
            out,
            Handed {
                data: self.data,
                summary: self.summary,
                outcome: self.outcome,
            },
        ))
    }
}

/// A finished run once its arrays are handed over.
struct Handed {
    data: AnyRunParts,
    summary: String,
    outcome: String,
}

/// Build the simulation of `scenario` (any joint count) and run it to the end, observed by
/// `observer`; catches panics (a diarc bug) as errors.
pub(crate) fn simulate(
    scenario: AnyScenario,
    observer: &mut PythonInterrupt,
) -> Result<Result<Finished, SimError>, String> {
    catch_unwind(AssertUnwindSafe(move || {
        with_scenario!(scenario, s => {
            let sim = Simulation::new(s)?;
            let run = sim.run_scenario(observer)?;
            Ok(Finished::new(sim.scenario().clone(), run))
        })
    }))
    .map_err(|payload| panic_message(payload.as_ref()))
}

static RESULT_TYPE: PyOnceLock<Py<PyType>> = PyOnceLock::new();

/// `diarc._result.Result`, imported once.
fn result_type(py: Python<'_>) -> PyResult<&Bound<'_, PyType>> {
    RESULT_TYPE.import(py, "diarc._result", "Result")
}

/// Wrap a finished run in a `diarc.Result`.
pub(crate) fn to_result<'py>(py: Python<'py>, finished: Finished) -> PyResult<Bound<'py, PyAny>> {
    let (arrays, rest) = finished.arrays(py)?;
    let json = py.import("json")?;
    let summary = json.call_method1("loads", (rest.summary,))?;
    let outcome_details = json.call_method1("loads", (rest.outcome,))?;
    let message = rest.data.outcome().to_string();
    let scenario = with_n!(AnyRunParts, &rest.data, r => to_dict(py, &r.scenario))?;
    result_type(py)?.call1((
        arrays,
        summary,
        outcome_details,
        message,
        scenario,
        Bound::new(py, RunData { inner: rest.data })?,
    ))
}

/// Run a scenario to its end with the GIL released.
///
/// See `_diarc.pyi` for the documentation.
#[pyfunction]
#[pyo3(signature = (scenario = None, *, overrides = None, **settings))]
pub(crate) fn run<'py>(
    py: Python<'py>,
    scenario: Option<&Bound<'py, PyAny>>,
    overrides: Option<&Bound<'py, PyDict>>,
    settings: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let scenario = resolve_any(scenario, overrides, settings)?;
    let mut interrupt = PythonInterrupt::new();
    let outcome = py.detach(|| simulate(scenario, &mut interrupt));
    if let Some(e) = interrupt.raised {
        return Err(e);
    }
    match outcome {
        Ok(Ok(finished)) => to_result(py, finished),
        Ok(Err(e)) => Err(sim_error(py, &e)),
        Err(panic) => Err(panic_error(&panic)),
    }
}
