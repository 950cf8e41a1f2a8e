//! The checks of a scenario that need its arm: the reference trajectory and the initial joint
//! angles must stay inside the URDF joint ranges, and each cylinder must keep a moment arm of
//! one sign there (a triangle that goes flat makes the joint uncontrollable by its cylinder).

use diarc_core::arm::ArmModel;
use diarc_core::error::ModelError;
use diarc_core::hydraulics::HydraulicParams;

/// The smallest moment arm `|dxL/dq|` accepted along the run (m/rad); the default arm's are
/// 0.1-0.3 m/rad.
pub const MIN_MOMENT_ARM: f64 = 1e-4;

/// Check that each cylinder of `h` has a moment arm of the sign it has at the middle of the
/// joint range and at least [`MIN_MOMENT_ARM`] at `q` (rad, time `t` in s for the message).
fn check_moment_arms(
    path: &str,
    h: &HydraulicParams,
    arm: &ArmModel,
    q: &[f64; 3],
    t: f64,
) -> Result<(), ModelError> {
    for (i, (c, j)) in h.cylinders.iter().zip(&arm.joints).enumerate() {
        let sign = c.geometry.moment_arm(0.5 * (j.lower + j.upper)).signum();
        let r = c.geometry.moment_arm(q[i]);
        if r.is_nan() || r * sign < MIN_MOMENT_ARM {
            return Err(ModelError::invalid(
                format!("{path}.cylinder.{}.geometry", j.name),
                format!(
                    "moment arm dxL/dq = {r} m/rad at q = {} rad (t = {t} s)",
                    q[i]
                ),
                format!(
                    "a moment arm of one sign and at least {MIN_MOMENT_ARM} m/rad wherever the \
                     run goes (a, b, offset give a triangle that does not go flat)"
                ),
            ));
        }
    }
    Ok(())
}

use super::Scenario;

impl Scenario {
    /// Check `initial.q0` and `qd(t)` at every control sample `t = k Ts`, `k = 0 ..= N`,
    /// against the joint ranges `lower ..= upper` (rad) of `arm`. The error names the field,
    /// the joint, the first offending time (s) and value (rad), and the range.
    pub fn check_reach(&self, arm: &ArmModel) -> Result<(), ModelError> {
        if let Some(q0) = self.initial.q0 {
            for (i, (q, j)) in q0.iter().zip(&arm.joints).enumerate() {
                if !(j.lower..=j.upper).contains(q) {
                    return Err(ModelError::OutOfRange {
                        field: format!("initial.q0[{i}]"),
                        value: *q,
                        min: j.lower,
                        max: j.upper,
                    });
                }
            }
        }
        let mut models = vec![("hydraulics", &self.hydraulics)];
        if let Some(h) = &self.controller_model.hydraulics {
            models.push(("controller_model.hydraulics", h));
        }
        let ts = self.control_period();
        for k in 0..=self.control_steps() {
            let t = k as f64 * ts;
            let qd = self.trajectory.reference(t).qd;
            for (i, j) in arm.joints.iter().enumerate() {
                if !(j.lower..=j.upper).contains(&qd[i]) {
                    return Err(ModelError::invalid(
                        "trajectory",
                        format!("qd[{i}] = {} rad (joint {}) at t = {t} s", qd[i], j.name),
                        format!(
                            "a reference inside the joint range {} ..= {} rad over the whole run",
                            j.lower, j.upper
                        ),
                    ));
                }
            }
        }
        // Then the cylinders, where the run goes (inside the joint ranges by now).
        let q0 = self.initial_q();
        for (path, h) in &models {
            check_moment_arms(path, h, arm, &[q0[0], q0[1], q0[2]], 0.0)?;
            for k in 0..=self.control_steps() {
                let t = k as f64 * ts;
                let qd = self.trajectory.reference(t).qd;
                check_moment_arms(path, h, arm, &[qd[0], qd[1], qd[2]], t)?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trajectory_and_q0_outside_the_joint_range_are_rejected() {
        let arm = ArmModel::default_arm();
        let s = Scenario::default();
        s.check_reach(&arm).unwrap();
        let boom = &arm.joints[1];
        // Push the boom pulse past its upper limit: offset + amplitude > upper.
        let amplitude = boom.upper - 0.35 + 0.05;
        let mut far = s.clone();
        far.apply_override("trajectory.amplitude.1", &amplitude.to_string())
            .unwrap();
        let e = far.check_reach(&arm).unwrap_err().to_string();
        assert!(
            e.starts_with("trajectory = qd[1] = ")
                && e.contains("(joint boom)")
                && e.contains(&boom.upper.to_string()),
            "{e}"
        );
        let mut q0 = s.clone();
        let below = arm.joints[2].lower - 0.1;
        q0.apply_override("initial.q0", &format!("[0.0, 0.35, {below}]"))
            .unwrap();
        let e = q0.check_reach(&arm).unwrap_err().to_string();
        assert!(
            e.contains("initial.q0[2]") && e.contains(&below.to_string()),
            "{e}"
        );
        // A swing triangle that goes flat at q = 0: angle(0) = sign 0 + offset = 0.
        let mut flat = s.clone();
        flat.hydraulics.cylinders[0].geometry.offset = 0.0;
        let r: f64 = flat.hydraulics.cylinders[0].geometry.moment_arm(0.0);
        assert!(r.abs() < MIN_MOMENT_ARM, "{r}");
        let e = flat.check_reach(&arm).unwrap_err().to_string();
        assert!(
            e.starts_with("hydraulics.cylinder.swing.geometry = moment arm"),
            "{e}"
        );
    }
}
