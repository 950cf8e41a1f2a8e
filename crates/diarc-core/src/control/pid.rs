//! The industrial baseline: an independent PID per joint on the valve command,
//! `u = Kp e + Ki int(e) + Kd e' + Kff qd'`, `e = qd - q` (rad), with anti-windup by
//! conditional integration (the integrator holds while the command saturates outward). The
//! command of each joint is multiplied by the sign of its moment arm `dxL/dq`, so a positive
//! error always drives the joint forward (the default stick cylinder extends as `q3` falls).

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use super::interface::{
    ControlDiagnostics, ControlOutput, Controller, Measurement, non_finite_output,
    reference_is_finite,
};
use super::trajectory::Reference;
use crate::error::{ModelError, check_range};
use crate::sizes::{Joints, ParamSize};

/// PID gains per joint, for `N` joints.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default, bound(deserialize = ""))]
pub struct PidGains<const N: usize = 3> {
    /// Proportional gain (V/rad).
    #[serde(with = "crate::control::serde_array")]
    pub kp: [f64; N],
    /// Integral gain (V/(rad s)).
    #[serde(with = "crate::control::serde_array")]
    pub ki: [f64; N],
    /// Derivative gain (V s/rad).
    #[serde(with = "crate::control::serde_array")]
    pub kd: [f64; N],
    /// Velocity feedforward (V s/rad): about the inverse of the valve-to-joint-rate gain.
    #[serde(with = "crate::control::serde_array")]
    pub kff: [f64; N],
}

/// Defaults tuned on paper-constant: higher `kp`/`ki` excite the lowest hydraulic mode
/// (about 20 rad/s) into a saturated limit cycle. The same for every joint, at any `N`.
impl<const N: usize> Default for PidGains<N> {
    fn default() -> Self {
        Self {
            kp: [40.0; N],
            ki: [200.0; N],
            kd: [0.0; N],
            kff: [5.0; N],
        }
    }
}

impl<const N: usize> PidGains<N> {
    /// Check the gains (finite, non-negative); errors name `path.field[i]`.
    pub fn validate(&self, path: &str) -> Result<(), ModelError> {
        for (name, v) in [
            ("kp", &self.kp),
            ("ki", &self.ki),
            ("kd", &self.kd),
            ("kff", &self.kff),
        ] {
            for (i, x) in v.iter().enumerate() {
                check_range(&format!("{path}.{name}[{i}]"), *x, 0.0, 1e9)?;
            }
        }
        Ok(())
    }
}

/// The per-joint PID controller of an arm of `N` joints.
#[derive(Debug, Clone)]
pub struct PidController<const N: usize = 3> {
    gains: PidGains<N>,
    sample_time: f64,
    u_max: f64,
    direction: SVector<f64, N>,
    integral: SVector<f64, N>,
}

impl<const N: usize> PidController<N> {
    /// A PID sampled every `sample_time` (s), saturating at `u_max` (V); `direction[i]` is the
    /// sign (+1 or -1) of joint i's moment arm.
    pub fn new(
        gains: PidGains<N>,
        sample_time: f64,
        u_max: f64,
        direction: SVector<f64, N>,
    ) -> Self {
        Self {
            gains,
            sample_time,
            u_max,
            direction,
            integral: SVector::zeros(),
        }
    }
}

/// `P = N + 1`: the PID has no parameter estimate (its `theta_hat` reads zero).
impl<const N: usize, const P: usize> Controller<N, P> for PidController<N>
where
    Joints<N>: ParamSize<P>,
{
    fn step(&mut self, m: &Measurement<N>, r: &Reference<N>, _t: f64) -> ControlOutput<N, P> {
        if !m.is_finite() || !reference_is_finite(r) {
            return non_finite_output();
        }
        let g = &self.gains;
        let e = (r.qd - m.q).component_mul(&self.direction);
        let e_dot = (r.qd_dot - m.q_dot).component_mul(&self.direction);
        let mut raw = SVector::<f64, N>::zeros();
        let mut command = SVector::<f64, N>::zeros();
        let mut integral = self.integral;
        let mut saturated = false;
        for i in 0..N {
            let without_i =
                g.kp[i] * e[i] + g.kd[i] * e_dot[i] + g.kff[i] * r.qd_dot[i] * self.direction[i];
            let trial = integral[i] + e[i] * self.sample_time;
            let u = without_i + g.ki[i] * trial;
            // Conditional integration: do not integrate further into saturation.
            if u.abs() < self.u_max || u.signum() != e[i].signum() {
                integral[i] = trial;
            }
            raw[i] = without_i + g.ki[i] * integral[i];
            command[i] = raw[i].clamp(-self.u_max, self.u_max);
            saturated |= raw[i].abs() >= self.u_max;
        }
        if !raw.iter().all(|u| u.is_finite()) {
            // Finite but extreme inputs can still overflow (0 * inf in the D term, found by
            // fuzzing): close the valves and keep the integrator as it was.
            return non_finite_output();
        }
        self.integral = integral;
        ControlOutput {
            command,
            diagnostics: ControlDiagnostics {
                z1: -e,
                z2: -e_dot,
                command_unsaturated: raw,
                saturated,
                ..Default::default()
            },
        }
    }

    fn reset(&mut self) {
        self.integral = SVector::zeros();
    }
}
