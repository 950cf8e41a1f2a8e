//! Minimal controllers for testing the simulator itself (not for controlling the arm well):
//! a closed valve and a decoupled PD on the valve command.

use diarc_core::JointVector;
use diarc_core::control::{ControlDiagnostics, ControlOutput, Controller, Measurement, Reference};
use diarc_core::hydraulics::moment_arms;
use diarc_core::plant::Plant;

/// Always `u = 0` (valves closed).
#[derive(Debug, Clone, Copy, Default)]
pub struct ClosedValve;

impl Controller for ClosedValve {
    fn step(&mut self, m: &Measurement, r: &Reference, _t: f64) -> ControlOutput {
        ControlOutput {
            command: JointVector::zeros(),
            diagnostics: ControlDiagnostics {
                z1: m.q - r.qd,
                non_finite_input: !m.is_finite(),
                ..Default::default()
            },
        }
    }
    fn reset(&mut self) {}
}

/// `u_i = s_i (kp e_i + kd e_i') + kf s_i qd_i'`, saturated at `u_max`, with `e = qd - q` and
/// `s_i` the sign of the cylinder's moment arm (a positive command extends the rod).
/// Closes a valve-to-velocity loop of bandwidth about `kp` times the valve's velocity gain.
#[derive(Debug, Clone, Copy)]
pub struct ValvePd {
    /// Proportional gain (V/rad).
    pub kp: f64,
    /// Derivative gain (V s/rad).
    pub kd: f64,
    /// Velocity feedforward (V s/rad).
    pub kf: f64,
    /// Sign of each cylinder's moment arm.
    pub direction: JointVector,
    /// Valve limit (V).
    pub u_max: f64,
}

impl ValvePd {
    /// For `plant` around `q0` (rad): moment-arm signs taken there.
    pub fn for_plant(plant: &Plant, q0: &JointVector, kp: f64, kd: f64, kf: f64) -> Self {
        let j = moment_arms(&plant.hydraulics.geometry(), q0);
        Self {
            kp,
            kd,
            kf,
            direction: j.map(f64::signum),
            u_max: plant.hydraulics.input_saturation,
        }
    }
}

impl Controller for ValvePd {
    fn step(&mut self, m: &Measurement, r: &Reference, _t: f64) -> ControlOutput {
        if !m.is_finite() {
            return ControlOutput {
                command: JointVector::zeros(),
                diagnostics: ControlDiagnostics {
                    non_finite_input: true,
                    ..Default::default()
                },
            };
        }
        let e = r.qd - m.q;
        let raw = (e * self.kp + (r.qd_dot - m.q_dot) * self.kd + r.qd_dot * self.kf)
            .component_mul(&self.direction);
        let command = raw.map(|v| v.clamp(-self.u_max, self.u_max));
        ControlOutput {
            command,
            diagnostics: ControlDiagnostics {
                z1: -e,
                command_unsaturated: raw,
                saturated: raw.iter().any(|v| v.abs() > self.u_max),
                ..Default::default()
            },
        }
    }
    fn reset(&mut self) {}
}
