//! What every controller takes and returns, so the simulator, the Python bindings and a real
//! machine drive any of them the same way.
//!
//! A step cannot fail: it returns the valve command and its health as data. Non-finite input
//! gives a closed valve (`u = 0`) and the `non_finite_input` flag, and leaves the controller's
//! internal state untouched.

use super::trajectory::Reference;
use crate::{JointVector, ParamVector};

/// What a controller measures at each sample (no acceleration measurement).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// Joint angles `q` (rad).
    pub q: JointVector,
    /// Joint rates `q'` (rad/s).
    pub q_dot: JointVector,
    /// Cap-chamber pressures `P1` (Pa).
    pub p_cap: JointVector,
    /// Rod-chamber pressures `P2` (Pa).
    pub p_rod: JointVector,
}

impl Measurement {
    /// Whether every entry is finite.
    pub fn is_finite(&self) -> bool {
        [self.q, self.q_dot, self.p_cap, self.p_rod]
            .iter()
            .all(|v| v.iter().all(|x| x.is_finite()))
    }
}

/// Internal signals of one control step (zero where a controller has no such signal).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ControlDiagnostics {
    /// Tracking error `z1 = q - qd` (rad).
    pub z1: JointVector,
    /// `z2 = q' - qr'` (rad/s), (13).
    pub z2: JointVector,
    /// `z3 = PL - PLd` (N), the pressure-force error.
    pub z3: JointVector,
    /// Desired load force `PLd` (N), (14).
    pub pld: JointVector,
    /// Robust part `PLds` of `PLd` (N).
    pub pld_robust: JointVector,
    /// Desired load flow `QLd` (m^2/s, flow over volume times area), (29).
    pub qld: JointVector,
    /// Robust part `QLds` of `QLd` (m^2/s).
    pub qld_robust: JointVector,
    /// Valve command before saturation (V).
    pub command_unsaturated: JointVector,
    /// Parameter estimate `theta^ = [mL (kg), Tn (N m)]` in use this step.
    pub theta_hat: ParamVector,
    /// Its rate `theta^'` (kg/s, N m/s).
    pub theta_hat_rate: ParamVector,
    /// Smallest eigenvalue of the adaptation gain / covariance (normalised units).
    pub gamma_min_eigenvalue: f64,
    /// Largest eigenvalue of the adaptation gain / covariance (normalised units).
    pub gamma_max_eigenvalue: f64,
    /// Covariance resets so far.
    pub resets: u64,
    /// Whether any valve command hit the saturation this step.
    pub saturated: bool,
    /// Whether the parameter projection (11) acted this step.
    pub projection_active: bool,
    /// Whether the rate limit (12) acted this step.
    pub rate_limited: bool,
    /// Whether the measurement or reference had a NaN or infinity (the command is then 0).
    pub non_finite_input: bool,
}

/// The result of one control step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ControlOutput {
    /// Valve command `u` (V), saturated to the valve's range.
    pub command: JointVector,
    /// Internal signals.
    pub diagnostics: ControlDiagnostics,
}

/// A sampled-data controller of the arm.
pub trait Controller {
    /// One control step at time `t` (s), sample period fixed at construction.
    fn step(&mut self, measurement: &Measurement, reference: &Reference, t: f64) -> ControlOutput;
    /// Return to the initial state (estimates, filters, integrators).
    fn reset(&mut self);
}

/// The closed-valve output for a non-finite input.
pub(crate) fn non_finite_output() -> ControlOutput {
    ControlOutput {
        command: JointVector::zeros(),
        diagnostics: ControlDiagnostics {
            non_finite_input: true,
            ..Default::default()
        },
    }
}

/// Whether a reference is finite.
pub(crate) fn reference_is_finite(r: &Reference) -> bool {
    [r.qd, r.qd_dot, r.qd_ddot, r.qd_dddot]
        .iter()
        .all(|v| v.iter().all(|x| x.is_finite()))
}
