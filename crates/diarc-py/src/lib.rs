//! # diarc-py
//!
//! Python bindings (pyo3 + numpy) for diarc, built by maturin as the native module
//! `diarc._diarc` under the pure-Python package `diarc` (`crates/diarc-py/python/diarc`).
//!
//! * [`model`]: the immutable `diarc.Model` (a validated URDF arm).
//! * [`dynamics`]: model-first functions of equation (1), Pinocchio style:
//!   `diarc.mass_matrix(model, q, payload_mass=0.0)`, ...
//! * [`payload`]: the payload split (2) and determinant/adjugate coefficients (3)-(4).
//! * [`scenario`]: scenario arguments (built-in name, path, dict; any arm) and overrides;
//!   `diarc.scenarios()`, `diarc.default_scenario()`, `diarc.load_scenario(path)`.
//! * [`run`]: `diarc.run(scenario, **overrides)`, the whole run of a scenario of any joint
//!   count with the GIL released, returning `diarc.Result` (pure Python,
//!   `python/diarc/_result.py`) over the native record of [`run_data`].
//! * [`sweep`]: the natives of `diarc.sweep` (validate a sweep, run a batch of points).
//! * [`mcap_io`]: `diarc.read_mcap(path)`, MCAP logs of any joint count ([`run_data`]:
//!   `Result.write_mcap(path)`).
//! * [`plant`]: `diarc.Plant` (the true plant `x' = f(t, x, u, T)` of a scenario or of a
//!   model of any joint count) and the cylinder kinematics.
//! * [`controller`]: `diarc.Controller` (any controller of any joint count, stepped from
//!   Python) and `diarc.ControlStep`.
//! * [`errors`]: `diarc.DiarcError`, `ModelError`, `ScenarioError`, `SimulationError`.
//! * `diarc.CONTROLLER_KINDS`: the names of `controller.kind` (`ControllerKind::ALL`).
//! * `diarc.SIGNALS`: the recorded signals (`diarc_sim::signals::SIGNALS`), the arrays of a
//!   `Result`.
//! * [`convert`]: joint vectors in (array-likes of shape `(N,)`), float64 arrays out.

mod any_controller;
mod any_n;
mod any_plant;
mod control_step;
pub mod controller;
mod controller_build;
pub mod convert;
pub mod dynamics;
pub mod errors;
pub mod interrupt;
pub mod mcap_io;
pub mod model;
pub mod payload;
pub mod plant;
mod plant_build;
pub mod run;
pub mod run_data;
pub mod scenario;
mod settings_dict;
pub mod sweep;

use diarc_core::control::ControllerKind;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// The native module `diarc._diarc`; the package `diarc` re-exports it.
#[pymodule]
fn _diarc(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("DiarcError", py.get_type::<errors::DiarcError>())?;
    m.add("ModelError", errors::model_error_type(py)?)?;
    m.add("ScenarioError", errors::scenario_error_type(py)?)?;
    m.add("SimulationError", py.get_type::<errors::SimulationError>())?;
    m.add(
        "CONTROLLER_KINDS",
        PyTuple::new(py, ControllerKind::ALL.map(ControllerKind::name))?,
    )?;
    m.add("SIGNALS", run::signal_table(py)?)?;
    m.add_class::<model::Model>()?;
    m.add_class::<plant::Plant>()?;
    m.add_class::<controller::Controller>()?;
    m.add_class::<control_step::ControlStep>()?;
    m.add_class::<run_data::RunData>()?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_plan, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_run, m)?)?;
    m.add_function(wrap_pyfunction!(mcap_io::read_mcap, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::scenarios, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::default_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::load_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(plant::plant_derivative, m)?)?;
    m.add_function(wrap_pyfunction!(plant::cylinder_kinematics, m)?)?;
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
