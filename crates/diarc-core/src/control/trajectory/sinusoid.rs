//! Sinusoidal reference per joint: `qd_i = q0_i + A_i sin(2 pi f_i t + phi_i)`.
//!
//! Smooth everywhere; note it does not start at rest unless `A_i cos(phi_i) f_i = 0`.

use super::{Reference, check_finite_vector};
use crate::control::serde_matrix::vector;
use crate::error::{ModelError, check_range};
use nalgebra::SVector;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// `q0 + A sin(2 pi f t + phase)`, all per joint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sinusoid<const N: usize = 3> {
    /// Centre `q0` (rad).
    #[serde(with = "vector")]
    pub offset: SVector<f64, N>,
    /// Amplitude `A` (rad).
    #[serde(with = "vector")]
    pub amplitude: SVector<f64, N>,
    /// Frequency `f` (Hz), >= 0.
    #[serde(with = "vector")]
    pub frequency: SVector<f64, N>,
    /// Phase `phi` (rad).
    #[serde(with = "vector")]
    pub phase: SVector<f64, N>,
}

impl<const N: usize> Sinusoid<N> {
    /// Build and validate.
    pub fn new(
        offset: SVector<f64, N>,
        amplitude: SVector<f64, N>,
        frequency: SVector<f64, N>,
        phase: SVector<f64, N>,
    ) -> Result<Self, ModelError> {
        let s = Self {
            offset,
            amplitude,
            frequency,
            phase,
        };
        s.validate()?;
        Ok(s)
    }

    /// Finite values, non-negative frequencies.
    pub fn validate(&self) -> Result<(), ModelError> {
        check_finite_vector("trajectory.sinusoid.offset", &self.offset)?;
        check_finite_vector("trajectory.sinusoid.amplitude", &self.amplitude)?;
        check_finite_vector("trajectory.sinusoid.phase", &self.phase)?;
        for (i, f) in self.frequency.iter().enumerate() {
            check_range(
                &format!("trajectory.sinusoid.frequency[{i}]"),
                *f,
                0.0,
                f64::MAX,
            )?;
        }
        Ok(())
    }

    /// The reference at `t` (s).
    pub fn reference(&self, t: f64) -> Reference<N> {
        let w = self.frequency * TAU;
        let arg = (w * t) + self.phase;
        let (s, c) = (arg.map(f64::sin), arg.map(f64::cos));
        let a = &self.amplitude;
        Reference {
            qd: self.offset + a.component_mul(&s),
            qd_dot: a.component_mul(&w).component_mul(&c),
            qd_ddot: -a.component_mul(&w).component_mul(&w).component_mul(&s),
            qd_dddot: -a
                .component_mul(&w)
                .component_mul(&w)
                .component_mul(&w)
                .component_mul(&c),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::Trajectory;
    use super::super::test_support::*;
    use super::*;
    use crate::JointVector;

    #[test]
    fn derivatives_match_finite_differences() {
        let s = Sinusoid::new(
            JointVector::new(0.0, 0.35, -1.4),
            JointVector::new(0.1, 0.05, 0.2),
            JointVector::new(0.5, 1.0, 0.25),
            JointVector::new(0.0, 1.0, -2.0),
        )
        .unwrap();
        let traj = Trajectory::Sinusoid(s.clone());
        for i in 0..100 {
            assert_derivatives_match_finite_differences(&traj, i as f64 * 0.073, 1e-5, 1e-7);
        }
        assert!(
            (s.reference(0.0).qd - (s.offset + s.amplitude.component_mul(&s.phase.map(f64::sin))))
                .amax()
                < 1e-15
        );
    }

    #[test]
    fn negative_frequency_is_rejected() {
        let e = Sinusoid::new(
            JointVector::zeros(),
            JointVector::zeros(),
            JointVector::new(1.0, -1.0, 0.0),
            JointVector::zeros(),
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("trajectory.sinusoid.frequency[1]"),
            "{e}"
        );
    }
}
