//! Settings given as a Python dict, merged over a typed default value table by table (as a
//! partial scenario file is merged over the defaults), then read back through serde: unknown
//! keys and values of the wrong type are rejected, naming the section.

use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde::Serialize;
use serde::de::DeserializeOwned;
use serde_json::Value;

use crate::errors::scenario_error;
use crate::scenario::to_json;

/// `user` merged over `defaults`: tables merge key by key, anything else replaces.
fn merge(defaults: &mut Value, user: Value) {
    match (defaults, user) {
        (Value::Object(base), Value::Object(over)) => {
            for (key, value) in over {
                match base.get_mut(&key) {
                    Some(slot) => merge(slot, value),
                    None => {
                        base.insert(key, value);
                    }
                }
            }
        }
        (slot, value) => *slot = value,
    }
}

/// The settings `section` (e.g. `controller`): `defaults` with the entries of `dict` over
/// them. A key that is not a setting or a value of the wrong type raises
/// `diarc.ScenarioError` with `field` `section`.
pub(crate) fn from_dict<T: Serialize + DeserializeOwned>(
    defaults: &T,
    dict: Option<&Bound<'_, PyDict>>,
    section: &str,
) -> PyResult<T> {
    let Some(dict) = dict else {
        return serde_json::to_value(defaults)
            .and_then(serde_json::from_value)
            .map_err(|e| scenario_error_of(section, &e));
    };
    let mut value = serde_json::to_value(defaults).map_err(|e| scenario_error_of(section, &e))?;
    merge(&mut value, to_json(dict, section)?);
    serde_json::from_value(value).map_err(|e| scenario_error_of(section, &e))
}

fn scenario_error_of(section: &str, error: &serde_json::Error) -> PyErr {
    Python::attach(|py| scenario_error(py, &format!("{section}: {error}"), Some(section)))
}
