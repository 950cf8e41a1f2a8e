//! Scenarios at the Python boundary: what a `scenario` argument may be (`None`, a built-in
//! name, a path to a TOML/JSON file, or a dict of the scenario schema), of an arm of any joint
//! count ([`AnyScenario`]), and how overrides apply.
//!
//! Dicts pass through serde (`AnyScenario::from_json_str`): a partial dict is merged over its
//! arm's defaults table by table, exactly like a partial scenario file, and unknown keys are
//! rejected; there is no hand-mirrored settings class. Overrides are `(dotted.path, value)`
//! pairs applied with `Scenario::apply_overrides` (the CLI's `--set`), the value converted
//! from Python to a TOML value.

use std::path::PathBuf;

use diarc_core::sizes::{Joints, ParamSize};
use diarc_sim::{AnyScenario, Scenario};
use pyo3::exceptions::{PyFileNotFoundError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde_json::Value;

use crate::errors::{scenario_error, sim_error};

/// The default built-in scenario.
pub(crate) const DEFAULT_SCENARIO: &str = "paper-constant";

/// Resolve a `scenario` argument of any arm, then apply `overrides` (a mapping of dotted
/// paths to values) and `settings` (keyword arguments, `__` standing for `.`), in that order.
pub(crate) fn resolve_any(
    scenario: Option<&Bound<'_, PyAny>>,
    overrides: Option<&Bound<'_, PyDict>>,
    settings: Option<&Bound<'_, PyDict>>,
) -> PyResult<AnyScenario> {
    let scenario = scenario.filter(|s| !s.is_none());
    let py = match scenario {
        Some(s) => s.py(),
        None => match overrides.or(settings) {
            Some(d) => d.py(),
            None => return Python::attach(default_scenario_of).map(AnyScenario::from),
        },
    };
    let mut s = match scenario {
        None => default_scenario_of(py)?.into(),
        Some(obj) => from_object(obj)?,
    };
    let mut pairs: Vec<(String, String)> = Vec::new();
    for (dict, dotted) in [(overrides, true), (settings, false)] {
        let Some(dict) = dict else { continue };
        for (key, value) in dict.iter() {
            let key: String = key
                .extract()
                .map_err(|_| PyTypeError::new_err("override keys must be strings"))?;
            let path = if dotted { key } else { key.replace("__", ".") };
            let text = toml_value_text(&value, &path)?;
            pairs.push((path, text));
        }
    }
    if !pairs.is_empty() {
        s.apply_overrides(pairs.iter().map(|(p, v)| (p.as_str(), v.as_str())))
            .map_err(|e| sim_error(py, &e))?;
    }
    Ok(s)
}

/// [`resolve_any`] for the calls that take a scenario of the paper's 3-joint arm
/// (`Plant(scenario)`, `Controller(scenario)`, `cylinder_kinematics`); another arm's raises
/// `diarc.ScenarioError` on `arm.urdf` naming its joint count.
pub(crate) fn resolve(
    scenario: Option<&Bound<'_, PyAny>>,
    overrides: Option<&Bound<'_, PyDict>>,
    settings: Option<&Bound<'_, PyDict>>,
) -> PyResult<Scenario> {
    match resolve_any(scenario, overrides, settings)? {
        AnyScenario::J3(s) => Ok(s),
        other => Err(Python::attach(|py| {
            let message = format!(
                "arm.urdf: scenario `{}` is of a {}-joint arm; this call takes a scenario of \
                 the paper's 3-joint arm (use Plant.from_model / Controller.from_model for \
                 an arm of any joint count, or diarc.run)",
                other.name(),
                other.joint_count()
            );
            scenario_error(py, &message, Some("arm.urdf"))
        })),
    }
}

/// The default scenario (`paper-constant`).
fn default_scenario_of(py: Python<'_>) -> PyResult<Scenario> {
    Scenario::<3>::builtin(DEFAULT_SCENARIO).map_err(|e| sim_error(py, &e))
}

/// A scenario from a name, a path or a dict, of any arm (a dict over its arm's defaults).
fn from_object(obj: &Bound<'_, PyAny>) -> PyResult<AnyScenario> {
    let py = obj.py();
    if obj.is_instance_of::<PyDict>() {
        let json = to_json(obj, "")?;
        return AnyScenario::from_json_str(&json.to_string()).map_err(|e| sim_error(py, &e));
    }
    if let Ok(name) = obj.cast::<PyString>() {
        let name = name.to_cow()?;
        let name: &str = &name;
        if diarc_sim::scenario::builtin_names().contains(&name) {
            return AnyScenario::builtin(name).map_err(|e| sim_error(py, &e));
        }
        let looks_like_path = name.contains(['/', '\\'])
            || name.ends_with(".toml")
            || name.ends_with(".json")
            || PathBuf::from(name).exists();
        if !looks_like_path {
            return AnyScenario::builtin(name).map_err(|e| sim_error(py, &e));
        }
    }
    let path: PathBuf = obj.extract().map_err(|_| {
        PyTypeError::new_err(format!(
            "scenario must be None, a built-in name, a path or a dict, got {}",
            obj.get_type()
                .qualname()
                .map(|n| n.to_string())
                .unwrap_or_default()
        ))
    })?;
    from_path(py, path)
}

/// A scenario file (`.json` as JSON, anything else as TOML) over its arm's defaults.
pub(crate) fn from_path(py: Python<'_>, path: PathBuf) -> PyResult<AnyScenario> {
    if !path.is_file() {
        return Err(PyFileNotFoundError::new_err((
            2,
            "No such scenario file",
            path.display().to_string(),
        )));
    }
    AnyScenario::from_file(&path).map_err(|e| sim_error(py, &e))
}

/// The complete scenario as a Python dict (through its JSON form).
pub(crate) fn to_dict<'py, const N: usize, const P: usize>(
    py: Python<'py>,
    s: &Scenario<N, P>,
) -> PyResult<Bound<'py, PyAny>>
where
    Joints<N>: ParamSize<P>,
{
    json_to_dict(py, s.to_json_string())
}

/// A scenario's JSON text as a Python dict.
fn json_to_dict(py: Python<'_>, json: String) -> PyResult<Bound<'_, PyAny>> {
    py.import("json")?.call_method1("loads", (json,))
}

/// A Python value (dict, list, tuple, str, bool, int, float, NumPy array or scalar) as JSON;
/// `path` (dotted) names it in errors.
pub(crate) fn to_json(obj: &Bound<'_, PyAny>, path: &str) -> PyResult<Value> {
    let py = obj.py();
    let here = |p: &str| if p.is_empty() { "scenario" } else { p }.to_string();
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut map = serde_json::Map::new();
        for (k, v) in d.iter() {
            let Ok(k) = k.extract::<String>() else {
                return Err(scenario_error(
                    py,
                    &format!("{}: keys must be strings, got {k:?}", here(path)),
                    Some(&here(path)),
                ));
            };
            let child = if path.is_empty() {
                k.clone()
            } else {
                format!("{path}.{k}")
            };
            map.insert(k, to_json(&v, &child)?);
        }
        return Ok(Value::Object(map));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let items = obj
            .try_iter()?
            .enumerate()
            .map(|(i, v)| to_json(&v?, &format!("{}.{i}", here(path))))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(Value::Array(items));
    }
    if obj.is_instance_of::<PyBool>() {
        return Ok(Value::Bool(obj.extract()?));
    }
    if obj.is_instance_of::<PyInt>() {
        if let Ok(i) = obj.extract::<i64>() {
            return Ok(Value::from(i));
        }
        if let Ok(u) = obj.extract::<u64>() {
            return Ok(Value::from(u));
        }
        return Err(scenario_error(
            py,
            &format!("{}: integer {obj} is out of range", here(path)),
            Some(&here(path)),
        ));
    }
    if obj.is_instance_of::<PyFloat>() {
        let x: f64 = obj.extract()?;
        return serde_json::Number::from_f64(x)
            .map(Value::Number)
            .ok_or_else(|| {
                scenario_error(
                    py,
                    &format!("{}: {x} is not a finite number", here(path)),
                    Some(&here(path)),
                )
            });
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(Value::String(s.to_cow()?.into_owned()));
    }
    if obj.is_none() {
        return Err(scenario_error(
            py,
            &format!(
                "{}: None is not a scenario value (leave the key out for its default)",
                here(path)
            ),
            Some(&here(path)),
        ));
    }
    // NumPy arrays and scalars (and anything else offering `tolist`/`item`).
    let numpy = py.import("numpy")?;
    if obj.is_instance(&numpy.getattr("ndarray")?)? {
        return to_json(&obj.call_method0("tolist")?, path);
    }
    if obj.is_instance(&numpy.getattr("generic")?)? {
        return to_json(&obj.call_method0("item")?, path);
    }
    Err(PyTypeError::new_err(format!(
        "{}: cannot use a {} as a scenario value",
        here(path),
        obj.get_type()
            .qualname()
            .map(|n| n.to_string())
            .unwrap_or_default()
    )))
}

/// A Python value as the text of a TOML value (what `--set path=value` takes).
fn toml_value_text(obj: &Bound<'_, PyAny>, path: &str) -> PyResult<String> {
    let json = to_json(obj, path)?;
    let value = toml::Value::try_from(json).map_err(|e| {
        scenario_error(
            obj.py(),
            &format!("{path}: not a scenario value: {e}"),
            Some(path),
        )
    })?;
    Ok(value.to_string())
}

/// `diarc.scenarios()`: the names of the built-in scenarios of every arm, the default
/// (`paper-constant`) first.
#[pyfunction]
pub(crate) fn scenarios() -> Vec<&'static str> {
    diarc_sim::scenario::builtin_names().to_vec()
}

/// `diarc.default_scenario()`: the complete default scenario (`paper-constant`) as a dict.
#[pyfunction]
pub(crate) fn default_scenario(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    to_dict(py, &default_scenario_of(py)?)
}

/// `diarc.load_scenario(path_or_name)`: a scenario file (or built-in name, or dict) of any
/// arm, completed with its arm's defaults and validated, as a dict.
#[pyfunction]
#[pyo3(signature = (scenario, *, overrides = None, **settings))]
pub(crate) fn load_scenario<'py>(
    scenario: &Bound<'py, PyAny>,
    overrides: Option<&Bound<'py, PyDict>>,
    settings: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let s = resolve_any(Some(scenario), overrides, settings)?;
    json_to_dict(scenario.py(), s.to_json_string())
}
