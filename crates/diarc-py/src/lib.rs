//! # diarc-py
//!
//! Python bindings (pyo3 + numpy) for diarc, built by maturin as the native module
//! `diarc._diarc` under the pure-Python package `diarc` (`crates/diarc-py/python/diarc`).
//!
//! * [`model`]: the immutable `diarc.Model` (a validated URDF arm).
//! * [`dynamics`]: model-first functions of equation (1), Pinocchio style:
//!   `diarc.mass_matrix(model, q, payload_mass=0.0)`, ...
//! * [`payload`]: the payload split (2) and determinant/adjugate coefficients (3)-(4).
//! * [`errors`]: `diarc.DiarcError` and `diarc.ModelError(DiarcError, ValueError)`.
//! * [`convert`]: joint vectors in (array-likes of shape `(3,)`), float64 arrays out.

pub mod convert;
pub mod dynamics;
pub mod errors;
pub mod model;
pub mod payload;

use pyo3::prelude::*;

/// The native module `diarc._diarc`; the package `diarc` re-exports it.
#[pymodule]
fn _diarc(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("DiarcError", py.get_type::<errors::DiarcError>())?;
    m.add("ModelError", errors::model_error_type(py)?)?;
    m.add_class::<model::Model>()?;
    m.add_function(wrap_pyfunction!(dynamics::mass_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::coriolis_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::gravity_torque, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::nonlinear_effects, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::forward_dynamics, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::inverse_dynamics, m)?)?;
    m.add_function(wrap_pyfunction!(payload::payload_split, m)?)?;
    m.add_function(wrap_pyfunction!(payload::determinant_coefficients, m)?)?;
    m.add_function(wrap_pyfunction!(payload::adjugate_coefficients, m)?)?;
    Ok(())
}
