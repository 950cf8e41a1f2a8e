//! The `diarc.Model` class: an immutable, validated arm model (`diarc_core::arm::ArmModel`).

use std::path::PathBuf;

use diarc_core::arm::{ArmModel, DEFAULT_ARM_URDF};
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::convert::vec3_to_py;
use crate::errors::model_error;

/// A validated 3-DOF arm (swing, boom, stick) with a payload frame, loaded from URDF.
///
/// Immutable (and so shareable between threads); build it with `Model.default()`,
/// `Model.from_urdf(text)` or `Model.from_urdf_file(path)`.
#[pyclass(frozen, module = "diarc", name = "Model")]
#[derive(Debug, Clone)]
pub struct Model {
    pub(crate) inner: ArmModel,
}

impl Model {
    /// The wrapped core model.
    pub(crate) fn arm(&self) -> &ArmModel {
        &self.inner
    }
}

#[pymethods]
impl Model {
    /// The default arm of the paper (a scaled-down backhoe), payload frame `stick_tip`.
    #[staticmethod]
    fn default() -> Self {
        Self {
            inner: ArmModel::default_arm(),
        }
    }

    /// Build a model from URDF text; `payload_frame` names the link carrying the payload.
    #[staticmethod]
    #[pyo3(signature = (text, payload_frame = "stick_tip"))]
    fn from_urdf(py: Python<'_>, text: &str, payload_frame: &str) -> PyResult<Self> {
        ArmModel::from_urdf_str(text, payload_frame)
            .map(|inner| Self { inner })
            .map_err(|e| model_error(py, &e))
    }

    /// Build a model from a URDF file (`str` or `os.PathLike`).
    #[staticmethod]
    #[pyo3(signature = (path, payload_frame = "stick_tip"))]
    fn from_urdf_file(py: Python<'_>, path: PathBuf, payload_frame: &str) -> PyResult<Self> {
        let text = std::fs::read_to_string(&path)?;
        Self::from_urdf(py, &text, payload_frame)
    }

    /// The URDF text of the default arm.
    #[staticmethod]
    fn default_urdf() -> &'static str {
        DEFAULT_ARM_URDF
    }

    /// The URDF robot name.
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// Joint names, base outwards: `("swing", "boom", "stick")` for the default arm.
    #[getter]
    fn joint_names(&self) -> (&str, &str, &str) {
        let [a, b, c] = self.inner.joint_names();
        (a, b, c)
    }

    /// The payload frame (URDF link name).
    #[getter]
    fn payload_frame(&self) -> &str {
        &self.inner.payload.name
    }

    /// Lower joint limits, shape (3,) [rad].
    #[getter]
    fn lower_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec3_to_py(py, &self.inner.lower_limits())
    }

    /// Upper joint limits, shape (3,) [rad].
    #[getter]
    fn upper_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec3_to_py(py, &self.inner.upper_limits())
    }

    /// Gravity acceleration in the base frame, shape (3,) [m/s^2].
    #[getter]
    fn gravity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec3_to_py(py, &self.inner.gravity)
    }

    /// Total mass of the moving links, payload excluded [kg].
    #[getter]
    fn link_mass(&self) -> f64 {
        self.inner.link_mass()
    }

    fn __repr__(&self) -> String {
        let [a, b, c] = self.inner.joint_names();
        format!(
            "Model(name={:?}, joints=({a:?}, {b:?}, {c:?}), payload_frame={:?})",
            self.inner.name, self.inner.payload.name
        )
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Model>()
            .is_ok_and(|o| o.get().inner == self.inner)
    }
}
