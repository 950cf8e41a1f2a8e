//! `diarc.run`: a whole closed-loop run with the GIL released, its record turned into
//! time-major NumPy arrays once (the column buffers are built outside the GIL and handed to
//! NumPy without a copy), and wrapped in the pure-Python `diarc.Result`.

use std::panic::{AssertUnwindSafe, catch_unwind};

use diarc_core::{JointVector, ParamVector};
use diarc_sim::{Metrics, Outcome, Record, RunObserver, RunResult, Scenario, SimError, Simulation};
use numpy::IntoPyArray;
use numpy::ndarray::{Array1, Array2};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyType};

use crate::errors::{panic_error, panic_message, sim_error};
use crate::interrupt::PythonInterrupt;
use crate::mcap_io::RunData;
use crate::scenario::{resolve, to_dict};

type JointSignal = fn(&diarc_sim::Sample) -> JointVector;
type ParamSignal = fn(&diarc_sim::Sample) -> ParamVector;
type ScalarSignal = fn(&diarc_sim::Sample) -> f64;
type FlagSignal = fn(&diarc_sim::Sample) -> bool;

/// The (T, 3) signals of a result, by name.
const JOINT_SIGNALS: [(&str, JointSignal); 15] = [
    ("q", |s| s.q),
    ("q_dot", |s| s.q_dot),
    ("qd", |s| s.qd),
    ("z1", |s| s.z1),
    ("z2", |s| s.diagnostics.z2),
    ("z3", |s| s.diagnostics.z3),
    ("u", |s| s.u),
    ("u_unsaturated", |s| s.diagnostics.command_unsaturated),
    ("p_cap", |s| s.p_cap),
    ("p_rod", |s| s.p_rod),
    ("pld", |s| s.diagnostics.pld),
    ("pld_robust", |s| s.diagnostics.pld_robust),
    ("qld", |s| s.diagnostics.qld),
    ("qld_robust", |s| s.diagnostics.qld_robust),
    ("disturbance", |s| s.disturbance),
];

/// The (T, 4) signals of a result, by name.
const PARAM_SIGNALS: [(&str, ParamSignal); 3] = [
    ("theta_hat", |s| s.diagnostics.theta_hat),
    ("theta_hat_rate", |s| s.diagnostics.theta_hat_rate),
    ("theta_true", |s| s.theta_true),
];

/// The (T,) float signals.
const SCALAR_SIGNALS: [(&str, ScalarSignal); 3] = [
    ("t", |s| s.t),
    ("gamma_min_eigenvalue", |s| {
        s.diagnostics.gamma_min_eigenvalue
    }),
    ("gamma_max_eigenvalue", |s| {
        s.diagnostics.gamma_max_eigenvalue
    }),
];

/// The (T,) boolean signals.
const FLAG_SIGNALS: [(&str, FlagSignal); 4] = [
    ("saturated", |s| s.diagnostics.saturated),
    ("projection_active", |s| s.diagnostics.projection_active),
    ("rate_limited", |s| s.diagnostics.rate_limited),
    ("non_finite_input", |s| s.diagnostics.non_finite_input),
];

/// A finished run with its record laid out column by column (built without the GIL).
pub(crate) struct Finished {
    data: RunData,
    /// The metrics and the outcome as JSON.
    summary: String,
    outcome: String,
    joint: Vec<Array2<f64>>,
    param: Vec<Array2<f64>>,
    scalar: Vec<Array1<f64>>,
    flags: Vec<Array1<bool>>,
    resets: Array1<u64>,
}

impl Finished {
    fn new(scenario: Scenario, run: RunResult) -> Self {
        let summary = serde_json::to_string(&run.metrics).expect("metrics serialise");
        let outcome = serde_json::to_string(&run.outcome).expect("outcomes serialise");
        Self::from_parts(
            scenario,
            run.record,
            run.outcome,
            Some(run.metrics),
            summary,
            outcome,
        )
    }

    /// From the parts of a run (`summary` and `outcome` as JSON), e.g. read from a log.
    pub(crate) fn from_parts(
        scenario: Scenario,
        record: Record,
        outcome_value: Outcome,
        metrics: Option<Metrics>,
        summary: String,
        outcome: String,
    ) -> Self {
        let samples = record.samples();
        let n = samples.len();
        let joint = JOINT_SIGNALS
            .iter()
            .map(|(_, f)| {
                let flat = samples.iter().flat_map(|s| <[f64; 3]>::from(f(s)));
                Array2::from_shape_vec((n, 3), flat.collect()).expect("n x 3 values")
            })
            .collect();
        let param = PARAM_SIGNALS
            .iter()
            .map(|(_, f)| {
                let flat = samples.iter().flat_map(|s| <[f64; 4]>::from(f(s)));
                Array2::from_shape_vec((n, 4), flat.collect()).expect("n x 4 values")
            })
            .collect();
        let scalar = SCALAR_SIGNALS
            .iter()
            .map(|(_, f)| samples.iter().map(f).collect())
            .collect();
        let flags = FLAG_SIGNALS
            .iter()
            .map(|(_, f)| samples.iter().map(f).collect())
            .collect();
        let resets = samples.iter().map(|s| s.diagnostics.resets).collect();
        Self {
            data: RunData {
                scenario,
                record,
                outcome: outcome_value,
                metrics,
            },
            summary,
            outcome,
            joint,
            param,
            scalar,
            flags,
            resets,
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
        for ((name, _), a) in JOINT_SIGNALS.iter().zip(self.joint) {
            out.set_item(name, freeze(a.into_pyarray(py).into_any())?)?;
        }
        for ((name, _), a) in PARAM_SIGNALS.iter().zip(self.param) {
            out.set_item(name, freeze(a.into_pyarray(py).into_any())?)?;
        }
        for ((name, _), a) in SCALAR_SIGNALS.iter().zip(self.scalar) {
            out.set_item(name, freeze(a.into_pyarray(py).into_any())?)?;
        }
        for ((name, _), a) in FLAG_SIGNALS.iter().zip(self.flags) {
            out.set_item(name, freeze(a.into_pyarray(py).into_any())?)?;
        }
        out.set_item("resets", freeze(self.resets.into_pyarray(py).into_any())?)?;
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
    data: RunData,
    summary: String,
    outcome: String,
}

/// Build the simulation and run it to the end, observed by `observer`; catches panics (a
/// diarc bug) as errors.
pub(crate) fn simulate(
    scenario: Scenario,
    observer: &mut dyn RunObserver,
) -> Result<Result<Finished, SimError>, String> {
    catch_unwind(AssertUnwindSafe(move || {
        let sim = Simulation::new(scenario)?;
        let run = sim.run_scenario(observer)?;
        Ok(Finished::new(sim.scenario().clone(), run))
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
    let message = rest.data.outcome.to_string();
    let scenario = to_dict(py, &rest.data.scenario)?;
    result_type(py)?.call1((
        arrays,
        summary,
        outcome_details,
        message,
        scenario,
        Bound::new(py, rest.data)?,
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
    let scenario = resolve(scenario, overrides, settings)?;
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
