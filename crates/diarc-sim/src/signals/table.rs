//! [`SIGNALS`]: every recorded signal, once (`Sample::<N, P>::SIGNALS` for an arm of `N`
//! joints: the same rows, with accessors into that sample type). The order is the field order of each channel's
//! messages and schema. The descriptions are the schemas' (they are in every log, so a change
//! here changes the log's bytes).

use super::Shape::{PerJoint, PerParameter, Scalar};
use super::{Access, DataChannel, Signal};
use crate::record::Sample;

/// The accessor of the floating-point field `$field` of a sample: a vector (`numbers!(q)`) or,
/// with `scalar`, one number (`numbers!(scalar t)`).
macro_rules! numbers {
    ($($field:ident).+) => {
        Access::Numbers {
            get: |s| s.$($field).+.as_slice(),
            get_mut: |s| s.$($field).+.as_mut_slice(),
        }
    };
    (scalar $($field:ident).+) => {
        Access::Numbers {
            get: |s| std::slice::from_ref(&s.$($field).+),
            get_mut: |s| std::slice::from_mut(&mut s.$($field).+),
        }
    };
}

/// The accessor of the flag `$field` of a sample's diagnostics.
macro_rules! flag {
    ($field:ident) => {
        Access::Flag {
            get: |s| s.diagnostics.$field,
            get_mut: |s| &mut s.diagnostics.$field,
        }
    };
}

/// One table row: the signal `$name` on `$channel`, read through `$access`.
macro_rules! row {
    ($channel:ident, $name:ident, $shape:expr, $unit:literal, $description:literal, $access:expr) => {
        Signal {
            name: stringify!($name),
            channel: DataChannel::$channel,
            shape: $shape,
            unit: $unit,
            description: $description,
            access: $access,
        }
    };
}

/// A per-joint signal on `/arm/state`, the sample's field `$name`.
macro_rules! arm {
    ($name:ident, $unit:literal, $description:literal) => {
        row!(
            ArmState,
            $name,
            PerJoint,
            $unit,
            $description,
            numbers!($name)
        )
    };
}

/// A per-joint signal on `/controller/internals`, the diagnostics' field `$name`.
macro_rules! internal {
    ($name:ident, $unit:literal, $description:literal) => {
        row!(
            ControllerInternals,
            $name,
            PerJoint,
            $unit,
            $description,
            numbers!(diagnostics.$name)
        )
    };
}

/// A flag on `/controller/internals`, the diagnostics' field `$name`.
macro_rules! health {
    ($name:ident, $description:literal) => {
        row!(
            ControllerInternals,
            $name,
            Scalar,
            "-",
            $description,
            flag!($name)
        )
    };
}

/// A signal on `/estimator` of shape `$shape` read through `$access`.
macro_rules! estimator {
    ($name:ident, $shape:expr, $unit:literal, $description:literal, $access:expr) => {
        row!(Estimator, $name, $shape, $unit, $description, $access)
    };
}

/// Every recorded signal of the paper's arm, in channel order, then field order within its
/// channel ([`Sample::SIGNALS`] for any joint count).
pub const SIGNALS: [Signal; SIGNAL_COUNT] = Sample::<3, 4>::SIGNALS;

/// How many signals there are.
pub const SIGNAL_COUNT: usize = 30;

impl<const N: usize, const P: usize> Sample<N, P> {
    /// Every recorded signal of an arm of `N` joints, in channel order, then field order within
    /// its channel.
    pub const SIGNALS: [Signal<N, P>; SIGNAL_COUNT] = [
        row!(
            ArmState,
            t,
            Scalar,
            "s",
            "Simulated time (s)",
            numbers!(scalar t)
        ),
        arm!(q, "rad", "Joint angles (rad)"),
        arm!(q_dot, "rad/s", "Joint rates (rad/s)"),
        arm!(qd, "rad", "Desired joint angles (rad)"),
        arm!(z1, "rad", "Tracking error q - qd (rad)"),
        arm!(p_cap, "Pa", "Cap-chamber pressures P1 (Pa)"),
        arm!(p_rod, "Pa", "Rod-chamber pressures P2 (Pa)"),
        arm!(u, "V", "Valve commands (V)"),
        arm!(disturbance, "N m", "Disturbance torques (N m)"),
        internal!(z2, "rad/s", "z2 = q' - qr' (rad/s)"),
        internal!(z3, "N", "z3 = PL - PLd (N)"),
        internal!(pld, "N", "Desired load force PLd (N)"),
        internal!(pld_robust, "N", "Robust part of PLd (N)"),
        internal!(qld, "m^2/s", "Desired load flow QLd (m^2/s)"),
        internal!(qld_robust, "m^2/s", "Robust part of QLd (m^2/s)"),
        internal!(
            command_unsaturated,
            "V",
            "Valve command before saturation (V)"
        ),
        health!(saturated, "A valve command hit the saturation"),
        health!(projection_active, "The parameter projection acted"),
        health!(rate_limited, "The adaptation rate limit acted"),
        health!(
            non_finite_input,
            "The controller saw a NaN or infinite input"
        ),
        estimator!(
            theta_hat,
            PerParameter,
            "kg, N m",
            "Estimate [mL (kg), Tn (N m)]",
            numbers!(diagnostics.theta_hat)
        ),
        estimator!(
            theta_true,
            PerParameter,
            "kg, N m",
            "True [mL (kg), Tn (N m)]",
            numbers!(theta_true)
        ),
        estimator!(
            theta_hat_rate,
            PerParameter,
            "kg/s, N m/s",
            "Estimate rate (kg/s, N m/s)",
            numbers!(diagnostics.theta_hat_rate)
        ),
        estimator!(
            viscous_hat,
            PerJoint,
            "N s/m",
            "Estimated viscous rod friction per cylinder (N s/m), 0 without friction in the model",
            numbers!(diagnostics.viscous_hat)
        ),
        estimator!(
            coulomb_hat,
            PerJoint,
            "N",
            "Estimated Coulomb rod friction per cylinder (N), 0 without friction in the model",
            numbers!(diagnostics.coulomb_hat)
        ),
        estimator!(
            gamma_min_eigenvalue,
            Scalar,
            "1",
            "Smallest eigenvalue of the adaptation gain",
            numbers!(scalar diagnostics.gamma_min_eigenvalue)
        ),
        estimator!(
            gamma_max_eigenvalue,
            Scalar,
            "1",
            "Largest eigenvalue of the adaptation gain",
            numbers!(scalar diagnostics.gamma_max_eigenvalue)
        ),
        estimator!(
            resets,
            Scalar,
            "-",
            "Covariance resets so far",
            Access::Count {
                get: |s| s.diagnostics.resets,
                get_mut: |s| &mut s.diagnostics.resets,
            }
        ),
        estimator!(
            change_detections,
            Scalar,
            "-",
            "Abrupt parameter changes detected so far",
            Access::Count {
                get: |s| s.diagnostics.change_detections,
                get_mut: |s| &mut s.diagnostics.change_detections,
            }
        ),
        estimator!(
            change_size,
            Scalar,
            "kg",
            "Estimated size of the last detected payload change (kg)",
            numbers!(scalar diagnostics.change_size)
        ),
    ];
}
