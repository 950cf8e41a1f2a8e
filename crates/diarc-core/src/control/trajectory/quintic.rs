//! Rest-to-rest quintic point-to-point motion: `qd = q_a + (q_b - q_a) s(sigma)`,
//! `s = 10 sigma^3 - 15 sigma^4 + 6 sigma^5`, `sigma = (t - t0)/D`, holding `q_a` before `t0` and
//! `q_b` after `t0 + D`.
//!
//! Smoothness: qd, qd', qd'' are continuous (velocity and acceleration vanish at both ends);
//! qd''' jumps by `60 (q_b - q_a)/D^3` at both ends.

use super::{Reference, check_finite_vector};
use crate::control::serde_matrix::vector;
use crate::error::{ModelError, check_finite, check_positive};
use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// Quintic from `start` to `end` over `duration` seconds beginning at `start_time`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Quintic<const N: usize = 3> {
    /// Initial joint angles (rad), held before `start_time`.
    #[serde(with = "vector")]
    pub start: SVector<f64, N>,
    /// Final joint angles (rad), held after `start_time + duration`.
    #[serde(with = "vector")]
    pub end: SVector<f64, N>,
    /// When the motion begins (s).
    pub start_time: f64,
    /// Length of the motion `D` (s), > 0.
    pub duration: f64,
}

impl<const N: usize> Quintic<N> {
    /// Build and validate.
    pub fn new(
        start: SVector<f64, N>,
        end: SVector<f64, N>,
        start_time: f64,
        duration: f64,
    ) -> Result<Self, ModelError> {
        let q = Self {
            start,
            end,
            start_time,
            duration,
        };
        q.validate()?;
        Ok(q)
    }

    /// Finite end points and start time, `duration > 0`.
    pub fn validate(&self) -> Result<(), ModelError> {
        check_finite_vector("trajectory.quintic.start", &self.start)?;
        check_finite_vector("trajectory.quintic.end", &self.end)?;
        check_finite("trajectory.quintic.start_time", self.start_time)?;
        check_positive("trajectory.quintic.duration", self.duration)?;
        Ok(())
    }

    /// The reference at `t` (s).
    pub fn reference(&self, t: f64) -> Reference<N> {
        let d = self.duration;
        let sigma = (t - self.start_time) / d;
        if sigma < 0.0 {
            return Reference::at_rest(self.start);
        }
        if sigma >= 1.0 {
            return Reference::at_rest(self.end);
        }
        let (s2, s3) = (sigma * sigma, sigma * sigma * sigma);
        let s = s3 * (10.0 - 15.0 * sigma + 6.0 * s2);
        let s1 = 30.0 * s2 * (1.0 - 2.0 * sigma + s2) / d;
        let s_2 = 60.0 * sigma * (1.0 - 3.0 * sigma + 2.0 * s2) / (d * d);
        let s_3 = 60.0 * (1.0 - 6.0 * sigma + 6.0 * s2) / (d * d * d);
        let delta = self.end - self.start;
        Reference {
            qd: self.start + delta * s,
            qd_dot: delta * s1,
            qd_ddot: delta * s_2,
            qd_dddot: delta * s_3,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::Trajectory;
    use super::super::test_support::*;
    use super::*;
    use crate::JointVector;

    fn example() -> Quintic {
        Quintic::new(
            JointVector::new(0.0, 0.35, -1.4),
            JointVector::new(0.3, 0.6, -1.0),
            0.5,
            2.0,
        )
        .unwrap()
    }

    #[test]
    fn goes_rest_to_rest_and_holds() {
        let q = example();
        assert_eq!(q.reference(0.0), Reference::at_rest(q.start));
        assert_eq!(q.reference(2.5), Reference::at_rest(q.end));
        assert_eq!(q.reference(100.0), Reference::at_rest(q.end));
        let mid = q.reference(1.5);
        assert!((mid.qd - 0.5 * (q.start + q.end)).amax() < 1e-15);
        // Peak speed 15/8 (q_b - q_a)/D at mid-motion.
        assert!((mid.qd_dot - (q.end - q.start) * (15.0 / 16.0)).amax() < 1e-14);
    }

    #[test]
    fn derivatives_match_finite_differences_and_ends_are_c2() {
        let traj = Trajectory::Quintic(example());
        for i in 1..100 {
            assert_derivatives_match_finite_differences(&traj, 0.5 + i as f64 * 0.02, 1e-5, 1e-7);
        }
        assert_c2_at(&traj, 0.5, 1e-7);
        assert_c2_at(&traj, 2.5, 1e-7);
    }

    #[test]
    fn zero_duration_is_rejected() {
        let e = Quintic::new(JointVector::zeros(), JointVector::zeros(), 0.0, 0.0).unwrap_err();
        assert!(e.to_string().contains("trajectory.quintic.duration"), "{e}");
    }
}
