//! `diarc.ControlStep`: the frozen result of one control step (command and diagnostics) of a
//! controller of any joint count `N`: joint-space arrays of shape `(N,)`, the parameter
//! estimate `theta = [mL, Tn_1..Tn_N]` of shape `(N + 1,)` (9)-(10).

use diarc_core::control::ControlOutput;
use nalgebra::SVector;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::any_n::{any_n_enum, with_n};
use crate::convert::vector_to_py;

/// One step's desired angles and output, for `N` joints and `P = N + 1` parameters.
#[derive(Debug, Clone)]
pub(crate) struct StepData<const N: usize, const P: usize> {
    pub(crate) qd: SVector<f64, N>,
    pub(crate) output: ControlOutput<N, P>,
}

any_n_enum! {
    /// The step of a controller of 1 to 6 joints.
    #[derive(Debug, Clone)]
    pub(crate) enum AnyStep {
        J1(StepData<1, 2>),
        J2(StepData<2, 3>),
        J3(StepData<3, 4>),
        J4(StepData<4, 5>),
        J5(StepData<5, 6>),
        J6(StepData<6, 7>),
    }
}

/// The result of one control step: the valve command and the controller's diagnostics.
///
/// Frozen; each array attribute is a new array built on access.
#[pyclass(frozen, module = "diarc", name = "ControlStep")]
#[derive(Debug, Clone)]
pub struct ControlStep {
    pub(crate) t: f64,
    pub(crate) inner: AnyStep,
}

/// The `#[pymethods]` of `ControlStep`: for each `name => field.path;` the getter of that
/// joint-space (or parameter) vector of the step, then the other methods as written.
macro_rules! control_step_methods {
    (getters { $($(#[$doc:meta])* $name:ident => $($field:ident).+;)+ } rest { $($rest:tt)* }) => {
        #[pymethods]
        impl ControlStep {
            $(
                $(#[$doc])*
                #[getter]
                fn $name<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
                    with_n!(AnyStep, &self.inner, s => vector_to_py(py, &s.$($field).+))
                }
            )+
            $($rest)*
        }
    };
}

control_step_methods! {
    getters {
        /// Valve command `u`, saturated, shape (N,) [V].
        command => output.command;
        /// Valve command before saturation, shape (N,) [V].
        command_unsaturated => output.diagnostics.command_unsaturated;
        /// Tracking error `z1 = q - qd`, shape (N,) [rad].
        z1 => output.diagnostics.z1;
        /// `z2 = q' - qr'` (13), shape (N,) [rad/s].
        z2 => output.diagnostics.z2;
        /// `z3 = PL - PLd`, shape (N,) [N].
        z3 => output.diagnostics.z3;
        /// Desired load force `PLd` (14), shape (N,) [N].
        pld => output.diagnostics.pld;
        /// Robust part of `PLd`, shape (N,) [N].
        pld_robust => output.diagnostics.pld_robust;
        /// Desired load flow `QLd` (29), shape (N,) [m^2/s].
        qld => output.diagnostics.qld;
        /// Robust part of `QLd`, shape (N,) [m^2/s].
        qld_robust => output.diagnostics.qld_robust;
        /// The desired joint angles used, shape (N,) [rad].
        qd => qd;
        /// Parameter estimate `[mL (kg), Tn_1..Tn_N (N m)]` in use, shape (N + 1,).
        theta_hat => output.diagnostics.theta_hat;
        /// Its rate, shape (N + 1,) [kg/s, N m/s].
        theta_hat_rate => output.diagnostics.theta_hat_rate;
        /// Estimated viscous rod friction per cylinder, shape (N,) [N s/m] (zeros without
        /// friction in the design model).
        viscous_hat => output.diagnostics.viscous_hat;
        /// Estimated Coulomb rod friction per cylinder, shape (N,) [N] (zeros likewise).
        coulomb_hat => output.diagnostics.coulomb_hat;
    }
    rest {
        /// The time of the step [s].
        #[getter]
        fn t(&self) -> f64 {
            self.t
        }

        /// Smallest eigenvalue of the adaptation gain / covariance.
        #[getter]
        fn gamma_min_eigenvalue(&self) -> f64 {
            with_n!(AnyStep, &self.inner, s => s.output.diagnostics.gamma_min_eigenvalue)
        }

        /// Largest eigenvalue of the adaptation gain / covariance.
        #[getter]
        fn gamma_max_eigenvalue(&self) -> f64 {
            with_n!(AnyStep, &self.inner, s => s.output.diagnostics.gamma_max_eigenvalue)
        }

        /// Covariance resets so far.
        #[getter]
        fn resets(&self) -> u64 {
            with_n!(AnyStep, &self.inner, s => s.output.diagnostics.resets)
        }

        /// Whether a valve command hit the saturation.
        #[getter]
        fn saturated(&self) -> bool {
            with_n!(AnyStep, &self.inner, s => s.output.diagnostics.saturated)
        }

        /// Whether the parameter projection (11) acted.
        #[getter]
        fn projection_active(&self) -> bool {
            with_n!(AnyStep, &self.inner, s => s.output.diagnostics.projection_active)
        }

        /// Whether the rate limit (12) acted.
        #[getter]
        fn rate_limited(&self) -> bool {
            with_n!(AnyStep, &self.inner, s => s.output.diagnostics.rate_limited)
        }

        /// Whether the input had a NaN or infinity (the command is then 0).
        #[getter]
        fn non_finite_input(&self) -> bool {
            with_n!(AnyStep, &self.inner, s => s.output.diagnostics.non_finite_input)
        }

        /// Every field as a dict (arrays for the vectors).
        fn to_dict<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyDict>> {
            let out = PyDict::new(slf.py());
            for name in FIELDS {
                out.set_item(name, slf.getattr(name)?)?;
            }
            Ok(out)
        }

        fn __repr__(&self) -> String {
            let u: Vec<String> = with_n!(AnyStep, &self.inner, s =>
                s.output.command.iter().map(f64::to_string).collect());
            format!(
                "ControlStep(t={}, command=[{}], saturated={})",
                self.t,
                u.join(", "),
                self.saturated()
            )
        }
    }
}

/// The attribute names of a `ControlStep` (in `to_dict` order).
const FIELDS: [&str; 22] = [
    "t",
    "qd",
    "command",
    "command_unsaturated",
    "z1",
    "z2",
    "z3",
    "pld",
    "pld_robust",
    "qld",
    "qld_robust",
    "theta_hat",
    "theta_hat_rate",
    "viscous_hat",
    "coulomb_hat",
    "gamma_min_eigenvalue",
    "gamma_max_eigenvalue",
    "resets",
    "saturated",
    "projection_active",
    "rate_limited",
    "non_finite_input",
];
