//! Model-first dynamics functions (Pinocchio style) for equation (1),
//! `M(q) q'' + C(q, q') q' + G(q) = tau`, with the payload mass `mL` (kg) of equation (2).
//!
//! Each call converts its inputs once, runs the allocation-free core function with the GIL
//! held (a few hundred nanoseconds: releasing the GIL would cost more) and builds one array.

use diarc_core::arm;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::convert::{mat3_to_py, vec3, vec3_to_py};
use crate::errors::model_error;
use crate::model::Model;

/// The `payload_mass` argument (kg): finite, else `ModelError` (a `ValueError`) with
/// `field == "payload_mass"`. Not range-checked: an adaptive estimate may be transiently
/// negative.
fn payload(py: Python<'_>, payload_mass: f64) -> PyResult<f64> {
    diarc_core::error::check_finite("payload_mass", payload_mass).map_err(|e| model_error(py, &e))
}

/// Joint-space mass matrix `M(q)`, shape (3, 3) [kg m^2].
#[pyfunction]
#[pyo3(signature = (model, q, payload_mass = 0.0))]
pub(crate) fn mass_matrix<'py>(
    model: &Bound<'py, Model>,
    q: &Bound<'py, PyAny>,
    payload_mass: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let payload_mass = payload(model.py(), payload_mass)?;
    let q = vec3(q, "q")?;
    let m = arm::mass_matrix(model.get().arm(), &q, payload_mass);
    Ok(mat3_to_py(model.py(), &m))
}

/// Christoffel-consistent Coriolis matrix `C(q, q')`, shape (3, 3) [kg m^2/s].
#[pyfunction]
#[pyo3(signature = (model, q, q_dot, payload_mass = 0.0))]
pub(crate) fn coriolis_matrix<'py>(
    model: &Bound<'py, Model>,
    q: &Bound<'py, PyAny>,
    q_dot: &Bound<'py, PyAny>,
    payload_mass: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let payload_mass = payload(model.py(), payload_mass)?;
    let q = vec3(q, "q")?;
    let q_dot = vec3(q_dot, "q_dot")?;
    let c = arm::coriolis_matrix(model.get().arm(), &q, &q_dot, payload_mass);
    Ok(mat3_to_py(model.py(), &c))
}

/// Gravity torque `G(q)`, shape (3,) [N m].
#[pyfunction]
#[pyo3(signature = (model, q, payload_mass = 0.0))]
pub(crate) fn gravity_torque<'py>(
    model: &Bound<'py, Model>,
    q: &Bound<'py, PyAny>,
    payload_mass: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let payload_mass = payload(model.py(), payload_mass)?;
    let q = vec3(q, "q")?;
    let g = arm::gravity_torque(model.get().arm(), &q, payload_mass);
    Ok(vec3_to_py(model.py(), &g))
}

/// Bias torque `C(q, q') q' + G(q)`, shape (3,) [N m].
#[pyfunction]
#[pyo3(signature = (model, q, q_dot, payload_mass = 0.0))]
pub(crate) fn nonlinear_effects<'py>(
    model: &Bound<'py, Model>,
    q: &Bound<'py, PyAny>,
    q_dot: &Bound<'py, PyAny>,
    payload_mass: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let payload_mass = payload(model.py(), payload_mass)?;
    let q = vec3(q, "q")?;
    let q_dot = vec3(q_dot, "q_dot")?;
    let h = arm::nonlinear_effects(model.get().arm(), &q, &q_dot, payload_mass);
    Ok(vec3_to_py(model.py(), &h))
}

/// Forward dynamics `q'' = M^-1 (tau - C q' - G)`, shape (3,) [rad/s^2].
#[pyfunction]
#[pyo3(signature = (model, q, q_dot, tau, payload_mass = 0.0))]
pub(crate) fn forward_dynamics<'py>(
    model: &Bound<'py, Model>,
    q: &Bound<'py, PyAny>,
    q_dot: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
    payload_mass: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let payload_mass = payload(model.py(), payload_mass)?;
    let q = vec3(q, "q")?;
    let q_dot = vec3(q_dot, "q_dot")?;
    let tau = vec3(tau, "tau")?;
    let qdd = arm::forward_dynamics(model.get().arm(), &q, &q_dot, &tau, payload_mass);
    Ok(vec3_to_py(model.py(), &qdd))
}

/// Inverse dynamics `tau = M q'' + C q' + G`, shape (3,) [N m].
#[pyfunction]
#[pyo3(signature = (model, q, q_dot, q_ddot, payload_mass = 0.0))]
pub(crate) fn inverse_dynamics<'py>(
    model: &Bound<'py, Model>,
    q: &Bound<'py, PyAny>,
    q_dot: &Bound<'py, PyAny>,
    q_ddot: &Bound<'py, PyAny>,
    payload_mass: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let payload_mass = payload(model.py(), payload_mass)?;
    let q = vec3(q, "q")?;
    let q_dot = vec3(q_dot, "q_dot")?;
    let q_ddot = vec3(q_ddot, "q_ddot")?;
    let tau = arm::inverse_dynamics(model.get().arm(), &q, &q_dot, &q_ddot, payload_mass);
    Ok(vec3_to_py(model.py(), &tau))
}
