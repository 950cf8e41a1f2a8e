//! The exception tree of the Python package: `diarc.DiarcError` (base of every diarc error),
//! `diarc.ModelError(DiarcError, ValueError)` for invalid models and parameters,
//! `diarc.ScenarioError(DiarcError, ValueError)` for scenarios that cannot be read or are
//! invalid, and `diarc.SimulationError(DiarcError)` for runs that did not complete (divergence,
//! with the time attached). Bad argument shapes and types raise the built-in `ValueError` /
//! `TypeError`.

use diarc_core::ModelError;
use diarc_sim::SimError;
use diarc_sim::divergence_cause::DivergenceCause;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};

pyo3::create_exception!(
    diarc,
    DiarcError,
    PyException,
    "Base class of every error raised by diarc."
);

const MODEL_ERROR_DOC: &str = "An invalid model or parameter set (a broken URDF, a value out of \
range).\n\nAlso a ``ValueError``. ``field`` names the offending field (a dotted path such as \
``joint[boom].limit``) or is ``None`` when the error concerns the whole document.";

const SCENARIO_ERROR_DOC: &str = "A scenario that cannot be used: an unknown built-in name, \
malformed TOML or JSON, an unknown key, a value of the wrong type or out of range.\n\nAlso a \
``ValueError``. ``field`` names the offending key as a dotted path (``controller.gains.k2``) \
or is ``None`` when the error concerns the whole document.";

pyo3::create_exception!(
    diarc,
    SimulationError,
    DiarcError,
    "A run that did not complete: it diverged (a state, pressure or stroke left its bounds) or \
was stopped. ``time`` is the simulated time of detection [s], ``quantity`` what left its \
bounds (in words), ``value`` its value, ``cause`` the divergence as a dict (``joint``, \
``quantity``, ``value``, ``bound``; ``None`` for a stopped run), ``result`` the partial \
:class:`Result` (recorded up to ``time``)."
);

static MODEL_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static SCENARIO_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();

/// `type(name, (DiarcError, ValueError), {...})`: `create_exception!` allows a single base only.
fn value_error_type<'py>(
    py: Python<'py>,
    cell: &'static PyOnceLock<Py<PyType>>,
    name: &str,
    doc: &str,
) -> PyResult<&'py Bound<'py, PyType>> {
    let ty = cell.get_or_try_init(py, || -> PyResult<Py<PyType>> {
        let bases = PyTuple::new(
            py,
            [py.get_type::<DiarcError>(), py.get_type::<PyValueError>()],
        )?;
        let namespace = PyDict::new(py);
        namespace.set_item("__module__", "diarc")?;
        namespace.set_item("__doc__", doc)?;
        namespace.set_item("field", py.None())?;
        let ty = py.get_type::<PyType>().call1((name, bases, namespace))?;
        Ok(ty.cast_into::<PyType>()?.unbind())
    })?;
    Ok(ty.bind(py))
}

/// The `diarc.ModelError` type, created on first use.
pub(crate) fn model_error_type(py: Python<'_>) -> PyResult<&Bound<'_, PyType>> {
    value_error_type(py, &MODEL_ERROR, "ModelError", MODEL_ERROR_DOC)
}

/// The `diarc.ScenarioError` type, created on first use.
pub(crate) fn scenario_error_type(py: Python<'_>) -> PyResult<&Bound<'_, PyType>> {
    value_error_type(py, &SCENARIO_ERROR, "ScenarioError", SCENARIO_ERROR_DOC)
}

/// The dotted field path a [`ModelError`] names, if any.
fn field_of(error: &ModelError) -> Option<&str> {
    match error {
        ModelError::UrdfParse { .. } => None,
        ModelError::DataParse { source_name, .. } => Some(source_name),
        ModelError::OutOfRange { field, .. }
        | ModelError::NotFinite { field, .. }
        | ModelError::Invalid { field, .. } => Some(field),
    }
}

/// Convert a core [`ModelError`] into a `diarc.ModelError` carrying the message and `field`.
pub(crate) fn model_error(py: Python<'_>, error: &ModelError) -> PyErr {
    let build = || -> PyResult<PyErr> {
        let instance = model_error_type(py)?.call1((error.to_string(),))?;
        instance.setattr("field", field_of(error))?;
        Ok(PyErr::from_value(instance))
    };
    build().unwrap_or_else(|e| e)
}

/// A `diarc.ScenarioError` with `message` and `field`.
pub(crate) fn scenario_error(py: Python<'_>, message: &str, field: Option<&str>) -> PyErr {
    let build = || -> PyResult<PyErr> {
        let instance = scenario_error_type(py)?.call1((message,))?;
        instance.setattr("field", field)?;
        Ok(PyErr::from_value(instance))
    };
    build().unwrap_or_else(|e| e)
}

/// Convert a simulator error: setup errors become `diarc.ScenarioError` (naming the field), a
/// divergence or a stopped run `diarc.SimulationError` (with `time`, `quantity`, `value`,
/// `cause`; `result` is `None` here: the run functions attach it).
pub(crate) fn sim_error(py: Python<'_>, error: &SimError) -> PyErr {
    let mut message = error.to_string();
    if let Some(rest) = message.strip_prefix("--set ") {
        message = format!("override {rest}");
    }
    match error {
        // "initial.p_cap[boom] (holding force 48426.6 N)" names the field "initial.p_cap[boom]".
        SimError::Model(e) => scenario_error(
            py,
            &message,
            field_of(e).map(|f| f.split(" (").next().unwrap_or(f)),
        ),
        SimError::Parse { location, .. } => scenario_error(
            py,
            &message,
            (!location.is_empty() && !location.starts_with("line ")).then_some(location.as_str()),
        ),
        SimError::Override { path, .. } => scenario_error(py, &message, Some(path)),
        SimError::UnknownScenario { .. } | SimError::Io { .. } => {
            scenario_error(py, &message, None)
        }
        SimError::Diverged { time, cause } => simulation_error(py, &message, *time, Some(cause)),
        SimError::Observer(_) => simulation_error(py, &message, f64::NAN, None),
    }
}

/// A `diarc.SimulationError` with its attributes (`result` set to `None`); a stopped run
/// (no `cause`) has `quantity` `"observer"` and a NaN `value`.
pub(crate) fn simulation_error(
    py: Python<'_>,
    message: &str,
    time: f64,
    cause: Option<&DivergenceCause>,
) -> PyErr {
    let err = SimulationError::new_err(message.to_string());
    let value_obj = err.value(py);
    let set = || -> PyResult<()> {
        value_obj.setattr("time", time)?;
        let (quantity, value) = cause.map_or(("observer".to_string(), f64::NAN), |c| {
            (c.to_string(), c.value)
        });
        value_obj.setattr("quantity", quantity)?;
        value_obj.setattr("value", value)?;
        let cause = cause.map(|c| cause_dict(py, c)).transpose()?;
        value_obj.setattr("cause", cause)?;
        value_obj.setattr("result", py.None())
    };
    match set() {
        Ok(()) => err,
        Err(e) => e,
    }
}

/// A `diarc.DiarcError` for a Rust panic caught at the boundary (a bug in diarc).
pub(crate) fn panic_error(what: &str) -> PyErr {
    DiarcError::new_err(format!(
        "internal error in diarc (please report it): {what}"
    ))
}

/// The message of a caught panic.
pub(crate) fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_string())
}

/// `ValueError("q must have shape (3,), got (4,)")`.
pub(crate) fn shape_error(name: &str, expected: &[usize], got: &[usize]) -> PyErr {
    PyValueError::new_err(format!(
        "{name} must have shape {}, got {}",
        shape_repr(expected),
        shape_repr(got)
    ))
}

/// A shape written as Python writes a tuple: `()`, `(3,)`, `(3, 1)`.
pub(crate) fn shape_repr(shape: &[usize]) -> String {
    match shape {
        [] => "()".to_string(),
        [n] => format!("({n},)"),
        _ => {
            let parts: Vec<String> = shape.iter().map(usize::to_string).collect();
            format!("({})", parts.join(", "))
        }
    }
}

/// A divergence cause as the dict `outcome_details["cause"]` holds (`joint`, `quantity`,
/// `value`, `bound`), from its JSON, with a non-finite `value` kept (JSON writes it `null`).
pub(crate) fn cause_dict<'py>(
    py: Python<'py>,
    cause: &DivergenceCause,
) -> PyResult<Bound<'py, PyAny>> {
    let json = serde_json::to_string(cause).expect("causes serialise");
    let dict = py.import("json")?.call_method1("loads", (json,))?;
    dict.set_item("value", cause.value)?;
    Ok(dict)
}
