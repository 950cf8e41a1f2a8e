//! What every controller takes and returns, so the simulator, the Python bindings and a real
//! machine drive any of them the same way.
//!
//! A step cannot fail: it returns the valve command and its health as data. Non-finite input
//! gives a closed valve (`u = 0`) and the `non_finite_input` flag, and leaves the controller's
//! internal state untouched.
//!
//! Sized by the joint count `N` and the parameter count `P = N + 1` (`theta = [mL, Tn_1..Tn_N]`),
//! 3 and 4 by default (the paper's arm).

use nalgebra::SVector;

use super::trajectory::Reference;

/// What a controller measures at each sample (no acceleration measurement), for `N` joints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement<const N: usize = 3> {
    /// Joint angles `q` (rad).
    pub q: SVector<f64, N>,
    /// Joint rates `q'` (rad/s).
    pub q_dot: SVector<f64, N>,
    /// Cap-chamber pressures `P1` (Pa).
    pub p_cap: SVector<f64, N>,
    /// Rod-chamber pressures `P2` (Pa).
    pub p_rod: SVector<f64, N>,
}

impl<const N: usize> Measurement<N> {
    /// Whether every entry is finite.
    pub fn is_finite(&self) -> bool {
        [self.q, self.q_dot, self.p_cap, self.p_rod]
            .iter()
            .all(|v| v.iter().all(|x| x.is_finite()))
    }
}

/// Internal signals of one control step (zero where a controller has no such signal), for `N`
/// joints and `P = N + 1` parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlDiagnostics<const N: usize = 3, const P: usize = 4> {
    /// Tracking error `z1 = q - qd` (rad).
    pub z1: SVector<f64, N>,
    /// `z2 = q' - qr'` (rad/s), (13).
    pub z2: SVector<f64, N>,
    /// `z3 = PL - PLd` (N), the pressure-force error.
    pub z3: SVector<f64, N>,
    /// Desired load force `PLd` (N), (14).
    pub pld: SVector<f64, N>,
    /// Robust part `PLds` of `PLd` (N).
    pub pld_robust: SVector<f64, N>,
    /// Desired load flow `QLd` (m^2/s, flow over volume times area), (29).
    pub qld: SVector<f64, N>,
    /// Robust part `QLds` of `QLd` (m^2/s).
    pub qld_robust: SVector<f64, N>,
    /// Valve command before saturation (V).
    pub command_unsaturated: SVector<f64, N>,
    /// Parameter estimate `theta^ = [mL (kg), Tn (N m)]` in use this step.
    pub theta_hat: SVector<f64, P>,
    /// Its rate `theta^'` (kg/s, N m/s).
    pub theta_hat_rate: SVector<f64, P>,
    /// Estimated viscous rod friction `b^_i` per cylinder (N s/m; 0 when the design model has
    /// none, `controller.friction`).
    pub viscous_hat: SVector<f64, N>,
    /// Estimated Coulomb rod friction `Fc^_i` per cylinder (N; 0 when the model has none).
    pub coulomb_hat: SVector<f64, N>,
    /// Smallest eigenvalue of the adaptation gain / covariance (normalised units).
    pub gamma_min_eigenvalue: f64,
    /// Largest eigenvalue of the adaptation gain / covariance (normalised units).
    pub gamma_max_eigenvalue: f64,
    /// Covariance resets so far.
    pub resets: u64,
    /// Abrupt parameter changes detected so far (the change detector of the least squares,
    /// `estimator.change_detection`; 0 when it is off).
    pub change_detections: u64,
    /// Estimated size of the last detected payload change (kg; 0 before the first).
    pub change_size: f64,
    /// Whether any valve command hit the saturation this step.
    pub saturated: bool,
    /// Whether the parameter projection (11) acted this step.
    pub projection_active: bool,
    /// Whether the rate limit (12) acted this step.
    pub rate_limited: bool,
    /// Whether the measurement or reference had a NaN or infinity (the command is then 0).
    pub non_finite_input: bool,
}

/// All zero and false (what [`Default`] derives for fixed sizes, for every `N` and `P`).
impl<const N: usize, const P: usize> Default for ControlDiagnostics<N, P> {
    fn default() -> Self {
        let zero = SVector::zeros();
        Self {
            z1: zero,
            z2: zero,
            z3: zero,
            pld: zero,
            pld_robust: zero,
            qld: zero,
            qld_robust: zero,
            command_unsaturated: zero,
            theta_hat: SVector::zeros(),
            theta_hat_rate: SVector::zeros(),
            viscous_hat: zero,
            coulomb_hat: zero,
            gamma_min_eigenvalue: 0.0,
            gamma_max_eigenvalue: 0.0,
            resets: 0,
            change_detections: 0,
            change_size: 0.0,
            saturated: false,
            projection_active: false,
            rate_limited: false,
            non_finite_input: false,
        }
    }
}

/// The result of one control step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlOutput<const N: usize = 3, const P: usize = 4> {
    /// Valve command `u` (V), saturated to the valve's range.
    pub command: SVector<f64, N>,
    /// Internal signals.
    pub diagnostics: ControlDiagnostics<N, P>,
}

/// A closed valve and zero diagnostics.
impl<const N: usize, const P: usize> Default for ControlOutput<N, P> {
    fn default() -> Self {
        Self {
            command: SVector::zeros(),
            diagnostics: ControlDiagnostics::default(),
        }
    }
}

/// A sampled-data controller of an arm of `N` joints (`P = N + 1` parameters).
pub trait Controller<const N: usize = 3, const P: usize = 4> {
    /// One control step at time `t` (s), sample period fixed at construction.
    fn step(
        &mut self,
        measurement: &Measurement<N>,
        reference: &Reference<N>,
        t: f64,
    ) -> ControlOutput<N, P>;
    /// Return to the initial state (estimates, filters, integrators).
    fn reset(&mut self);
}

/// The closed-valve output for a non-finite input.
pub(crate) fn non_finite_output<const N: usize, const P: usize>() -> ControlOutput<N, P> {
    ControlOutput {
        command: SVector::zeros(),
        diagnostics: ControlDiagnostics {
            non_finite_input: true,
            ..Default::default()
        },
    }
}

/// Whether a reference is finite.
pub(crate) fn reference_is_finite<const N: usize>(r: &Reference<N>) -> bool {
    [r.qd, r.qd_dot, r.qd_ddot, r.qd_dddot]
        .iter()
        .all(|v| v.iter().all(|x| x.is_finite()))
}
