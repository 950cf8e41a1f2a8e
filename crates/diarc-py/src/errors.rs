//! The exception tree of the Python package: `diarc.DiarcError` (base of every diarc error) and
//! `diarc.ModelError(DiarcError, ValueError)` for invalid models and parameters. Bad argument
//! shapes and types raise the built-in `ValueError` / `TypeError`.

use diarc_core::ModelError;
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

static MODEL_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();

/// The `diarc.ModelError` type, created on first use as `type("ModelError", (DiarcError,
/// ValueError), ...)`: `create_exception!` allows a single base only.
pub(crate) fn model_error_type(py: Python<'_>) -> PyResult<&Bound<'_, PyType>> {
    let ty = MODEL_ERROR.get_or_try_init(py, || -> PyResult<Py<PyType>> {
        let bases = PyTuple::new(
            py,
            [py.get_type::<DiarcError>(), py.get_type::<PyValueError>()],
        )?;
        let namespace = PyDict::new(py);
        namespace.set_item("__module__", "diarc")?;
        namespace.set_item("__doc__", MODEL_ERROR_DOC)?;
        let ty = py
            .get_type::<PyType>()
            .call1(("ModelError", bases, namespace))?;
        Ok(ty.cast_into::<PyType>()?.unbind())
    })?;
    Ok(ty.bind(py))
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shape_repr_matches_python_tuples() {
        assert_eq!(shape_repr(&[]), "()");
        assert_eq!(shape_repr(&[4]), "(4,)");
        assert_eq!(shape_repr(&[3, 1]), "(3, 1)");
    }

    #[test]
    fn model_error_is_a_diarc_error_and_a_value_error_with_field() {
        Python::initialize();
        Python::attach(|py| {
            let err = model_error(
                py,
                &ModelError::invalid("joint[boom].limit", "missing", "a <limit> element"),
            );
            assert!(err.is_instance_of::<DiarcError>(py));
            assert!(err.is_instance_of::<PyValueError>(py));
            let value = err.value(py);
            let field: String = value.getattr("field").unwrap().extract().unwrap();
            assert_eq!(field, "joint[boom].limit");
            assert!(
                value
                    .str()
                    .unwrap()
                    .to_string()
                    .contains("joint[boom].limit")
            );
            let name: String = value
                .get_type()
                .getattr("__qualname__")
                .unwrap()
                .extract()
                .unwrap();
            assert_eq!(name, "ModelError");
        });
    }
}
