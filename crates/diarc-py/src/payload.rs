//! The payload-mass parametrisation of the dynamics: the split of equation (2) and the
//! determinant/adjugate coefficients of equations (3)-(4).

use diarc_core::arm;
use nalgebra::Vector3;
use numpy::{PyArray1, PyArray3};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{array1_to_py, mat3_stack_to_py, mat3_to_py, vec3, vec3_to_py};
use crate::model::Model;

/// The split `M = mc + mL ml`, `C = cc + mL cl`, `G = gc + mL gl` as a dict of arrays.
#[pyfunction]
pub(crate) fn payload_split<'py>(
    model: &Bound<'py, Model>,
    q: &Bound<'py, PyAny>,
    q_dot: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let py = model.py();
    let q = vec3(q, "q")?;
    let q_dot = vec3(q_dot, "q_dot")?;
    let s = arm::payload_split(model.get().arm(), &q, &q_dot);
    let out = PyDict::new(py);
    out.set_item("mc", mat3_to_py(py, &s.mc))?;
    out.set_item("ml", mat3_to_py(py, &s.ml))?;
    out.set_item("cc", mat3_to_py(py, &s.cc))?;
    out.set_item("cl", mat3_to_py(py, &s.cl))?;
    out.set_item("gc", vec3_to_py(py, &s.gc))?;
    out.set_item("gl", vec3_to_py(py, &s.gl))?;
    Ok(out)
}

/// `Mc(q)` and `ML(q)`: the only parts of the split the coefficients need.
fn mass_split(model: &Model, q: &Vector3<f64>) -> arm::PayloadSplit {
    arm::payload_split(model.arm(), q, &Vector3::zeros())
}

/// `[Ic, Is1, Is2, Is3]` with `|M| = Ic + Is1 mL + Is2 mL^2 + Is3 mL^3`, shape (4,).
#[pyfunction]
pub(crate) fn determinant_coefficients<'py>(
    model: &Bound<'py, Model>,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let q = vec3(q, "q")?;
    let s = mass_split(model.get(), &q);
    let d = arm::determinant_coefficients(&s.mc, &s.ml);
    Ok(array1_to_py(model.py(), &[d.ic, d.is1, d.is2, d.is3]))
}

/// `out[k]` is the coefficient of `mL^k` in `adj(M) = adj(Mc) + adjM1 mL + adjM2 mL^2`,
/// shape (3, 3, 3).
#[pyfunction]
pub(crate) fn adjugate_coefficients<'py>(
    model: &Bound<'py, Model>,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let q = vec3(q, "q")?;
    let s = mass_split(model.get(), &q);
    let a = arm::adjugate_coefficients(&s.mc, &s.ml);
    Ok(mat3_stack_to_py(
        model.py(),
        [&a.adj_mc, &a.adj_m1, &a.adj_m2],
    ))
}
