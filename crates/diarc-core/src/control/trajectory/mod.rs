//! Reference trajectories `qd(t)` with the three derivatives the DIARC law needs: qd', qd'' for
//! the virtual control (14) and qd''' for `dPLd/dt` in the calculable part (27), for an arm of
//! `N` joints (default 3).
//!
//! Every kind is evaluated in closed form, so [`Trajectory::reference`] is a pure,
//! allocation-free function of time. Parameters are data (serde, `deny_unknown_fields`);
//! [`Trajectory::validate`] (or each kind's constructor) rejects bad values with a typed error.

mod pulse_train;
mod quintic;
mod sinusoid;
mod spline;

pub use pulse_train::PulseTrain;
pub use quintic::Quintic;
pub use sinusoid::Sinusoid;
pub use spline::{SampledTrajectory, SplineBoundary};

use crate::error::{ModelError, Num};
use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// The desired motion at one instant: position and its first three time derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference<const N: usize = 3> {
    /// Desired joint angles `qd` (rad).
    pub qd: SVector<f64, N>,
    /// `qd'` (rad/s).
    pub qd_dot: SVector<f64, N>,
    /// `qd''` (rad/s^2).
    pub qd_ddot: SVector<f64, N>,
    /// `qd'''` (rad/s^3).
    pub qd_dddot: SVector<f64, N>,
}

impl<const N: usize> Reference<N> {
    /// Standing still at `q` (all derivatives zero).
    pub fn at_rest(q: SVector<f64, N>) -> Self {
        Self {
            qd: q,
            qd_dot: SVector::zeros(),
            qd_ddot: SVector::zeros(),
            qd_dddot: SVector::zeros(),
        }
    }
}

/// A reference trajectory: one of the built-in kinds, tagged by `kind` in scenario files.
///
/// Every joint vector of a trajectory of `N` joints reads from a TOML array of exactly `N`
/// numbers. The default (three joints) is the paper's pulse train through `w^3/(s+w)^3`
/// ([`PulseTrain::default`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Trajectory<const N: usize = 3> {
    /// Unit pulse train through a third-order filter (the paper's scenario).
    PulseTrain(PulseTrain<N>),
    /// Rest-to-rest quintic between two joint vectors, then hold.
    Quintic(Quintic<N>),
    /// `q0 + A sin(2 pi f t + phase)` per joint.
    Sinusoid(Sinusoid<N>),
    /// Cubic spline through user-supplied samples.
    Sampled(SampledTrajectory<N>),
}

impl Default for Trajectory<3> {
    fn default() -> Self {
        Self::PulseTrain(PulseTrain::default())
    }
}

impl<const N: usize> Trajectory<N> {
    /// The reference at time `t` (s). Pure and allocation-free.
    pub fn reference(&self, t: f64) -> Reference<N> {
        match self {
            Self::PulseTrain(p) => p.reference(t),
            Self::Quintic(p) => p.reference(t),
            Self::Sinusoid(p) => p.reference(t),
            Self::Sampled(p) => p.reference(t),
        }
    }

    /// The parameter that sets how fast joint `joint` moves near time `t` (s), as `(field,
    /// value with its unit)`, for errors about the reference's rates: a sinusoid's frequency
    /// (Hz), a quintic's duration (s), a pulse train's filter bandwidth (rad/s), a sampled
    /// trajectory's sample time ending the segment of `t` (s).
    pub fn rate_parameter(&self, joint: usize, t: f64) -> (String, String) {
        match self {
            Self::PulseTrain(p) => (
                "trajectory.pulse_train.bandwidth".to_string(),
                format!("{} rad/s", Num(p.bandwidth)),
            ),
            Self::Quintic(p) => (
                "trajectory.quintic.duration".to_string(),
                format!("{} s", Num(p.duration)),
            ),
            Self::Sinusoid(p) => (
                format!("trajectory.sinusoid.frequency[{joint}]"),
                format!("{} Hz", Num(p.frequency[joint])),
            ),
            Self::Sampled(p) => {
                let times = p.times();
                let k = times.partition_point(|&x| x < t).clamp(1, times.len() - 1);
                (
                    format!("trajectory.sampled.times[{k}]"),
                    format!(
                        "{} s (after times[{}] = {} s)",
                        Num(times[k]),
                        k - 1,
                        Num(times[k - 1])
                    ),
                )
            }
        }
    }

    /// Check every parameter; the error names the field (`trajectory.<kind>.<field>`).
    pub fn validate(&self) -> Result<(), ModelError> {
        match self {
            Self::PulseTrain(p) => p.validate(),
            Self::Quintic(p) => p.validate(),
            Self::Sinusoid(p) => p.validate(),
            // Built only through its validating constructor (also on deserialisation).
            Self::Sampled(_) => Ok(()),
        }
    }
}

/// Check that every component of `v` is finite; the error names `field[i]`.
pub(crate) fn check_finite_vector<const D: usize>(
    field: &str,
    v: &nalgebra::SVector<f64, D>,
) -> Result<(), ModelError> {
    for (i, x) in v.iter().enumerate() {
        crate::error::check_finite(&format!("{field}[{i}]"), *x)?;
    }
    Ok(())
}

#[cfg(test)]
pub(crate) mod test_support {
    use super::*;

    /// Each derivative agrees with a central finite difference of the one below it, at `t`.
    /// `h` is the difference step (s); the tolerance is relative to the derivative's size.
    pub fn assert_derivatives_match_finite_differences<const N: usize>(
        traj: &Trajectory<N>,
        t: f64,
        h: f64,
        tol: f64,
    ) {
        let (a, b) = (traj.reference(t - h), traj.reference(t + h));
        let here = traj.reference(t);
        let pairs = [
            ("qd_dot", (b.qd - a.qd) / (2.0 * h), here.qd_dot),
            ("qd_ddot", (b.qd_dot - a.qd_dot) / (2.0 * h), here.qd_ddot),
            (
                "qd_dddot",
                (b.qd_ddot - a.qd_ddot) / (2.0 * h),
                here.qd_dddot,
            ),
        ];
        for (name, fd, exact) in pairs {
            let err = (fd - exact).amax();
            assert!(
                err <= tol * (1.0 + exact.amax()),
                "{name} at t = {t}: fd {fd:?} vs exact {exact:?} (err {err:e})"
            );
        }
    }

    /// No jump in qd, qd', qd'' across `t` (qd''' may jump at pulse edges, knots and ends).
    pub fn assert_c2_at<const N: usize>(traj: &Trajectory<N>, t: f64, tol: f64) {
        let (a, b) = (traj.reference(t - 1e-9), traj.reference(t + 1e-9));
        for (name, x, y) in [
            ("qd", a.qd, b.qd),
            ("qd_dot", a.qd_dot, b.qd_dot),
            ("qd_ddot", a.qd_ddot, b.qd_ddot),
        ] {
            assert!(
                (x - y).amax() <= tol,
                "{name} jumps at t = {t}: {x:?} vs {y:?}"
            );
        }
    }
}

#[cfg(test)]
mod n_joint_tests;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_the_paper_pulse_train_and_round_trips_through_toml() {
        let t = Trajectory::default();
        assert!(matches!(t, Trajectory::PulseTrain(_)));
        let text = toml::to_string(&t).unwrap();
        assert!(text.contains("kind = \"pulse_train\""), "{text}");
        let back: Trajectory = toml::from_str(&text).unwrap();
        assert_eq!(back, t);
    }

    #[test]
    fn unknown_fields_are_rejected() {
        let text = "kind = \"sinusoid\"\noffset = [0.0, 0.0, 0.0]\namplitude = [0.1, 0.1, 0.1]\n\
                    frequency = [0.5, 0.5, 0.5]\nphase = [0.0, 0.0, 0.0]\nspeed = 3.0\n";
        assert!(toml::from_str::<Trajectory>(text).is_err());
        let ok = text.replace("speed = 3.0\n", "");
        assert!(
            toml::from_str::<Trajectory>(&ok)
                .unwrap()
                .validate()
                .is_ok()
        );
    }
}
