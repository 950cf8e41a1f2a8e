//! The paper's reference: a unit pulse train through a third-order filter,
//! `qd = q0 + A F(s)[p(t)]`, `F(s) = w^3/(s+w)^3`, `p = 1` on `[kT, kT + T/2)`, `0` on
//! `[kT + T/2, (k+1)T)`, `p = 0` for `t < 0`.
//!
//! Evaluated exactly: `F[p]` is the signed sum of the filter's step response
//! `s(r) = 1 - e^{-wr}(1 + wr + (wr)^2/2)` at each edge (`r` = time since the edge), with
//! `s' = w^3 r^2 e^{-wr}/2`, `s'' = w^3 e^{-wr}(r - w r^2/2)`, `s''' = w^3 e^{-wr}(1 - 2wr + (wr)^2/2)`.
//! Edges older than `60/w` have settled to 1 within 1e-23 and are summed as a level, so one
//! evaluation costs a bounded number of terms however long the run.
//!
//! Smoothness: qd, qd', qd'' are continuous; qd''' jumps by `+-A w^3` at every edge (including
//! `t = 0`, the right-continuous value is returned). The reference starts at rest: qd(0) = q0.

use super::{Reference, check_finite_vector};
use crate::JointVector;
use crate::control::serde_matrix::vector;
use crate::error::{ModelError, check_positive};
use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// Edges older than this many filter time constants `1/w` are treated as settled.
const SETTLED: f64 = 60.0;

/// Pulse train through `w^3/(s+w)^3` (the paper's trajectory; defaults in docs/model.md).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PulseTrain<const N: usize = 3> {
    /// Rest position `q0` (rad).
    #[serde(with = "vector")]
    pub offset: SVector<f64, N>,
    /// Pulse amplitude `A` per joint (rad).
    #[serde(with = "vector")]
    pub amplitude: SVector<f64, N>,
    /// Pulse period `T` (s); the pulse is high for the first half of each period.
    pub period: f64,
    /// Filter bandwidth `w` (rad/s) of `w^3/(s+w)^3`.
    pub bandwidth: f64,
}

impl Default for PulseTrain<3> {
    /// `q0 = [0, 0.35, -1.4]` rad, `A = [0.2, 0.15, 0.2]` rad, `T = 8` s, `w = 3` rad/s.
    fn default() -> Self {
        Self {
            offset: JointVector::new(0.0, 0.35, -1.4),
            amplitude: JointVector::new(0.2, 0.15, 0.2),
            period: 8.0,
            bandwidth: 3.0,
        }
    }
}

/// Step response of `w^3/(s+w)^3` and its first three derivatives at `r >= 0` s after the step.
fn step_response(w: f64, r: f64) -> [f64; 4] {
    let wr = w * r;
    let e = (-wr).exp();
    let w3 = w * w * w;
    [
        1.0 - e * (1.0 + wr + 0.5 * wr * wr),
        0.5 * w3 * r * r * e,
        w3 * e * r * (1.0 - 0.5 * wr),
        w3 * e * (1.0 - 2.0 * wr + 0.5 * wr * wr),
    ]
}

impl<const N: usize> PulseTrain<N> {
    /// Build and validate.
    pub fn new(
        offset: SVector<f64, N>,
        amplitude: SVector<f64, N>,
        period: f64,
        bandwidth: f64,
    ) -> Result<Self, ModelError> {
        let p = Self {
            offset,
            amplitude,
            period,
            bandwidth,
        };
        p.validate()?;
        Ok(p)
    }

    /// Finite offset and amplitude, `T > 0`, `w > 0`.
    pub fn validate(&self) -> Result<(), ModelError> {
        check_finite_vector("trajectory.pulse_train.offset", &self.offset)?;
        check_finite_vector("trajectory.pulse_train.amplitude", &self.amplitude)?;
        check_positive("trajectory.pulse_train.period", self.period)?;
        check_positive("trajectory.pulse_train.bandwidth", self.bandwidth)?;
        Ok(())
    }

    /// `F[p](t)` and its three derivatives (dimensionless, 1/s, 1/s^2, 1/s^3).
    pub fn filtered_pulse(&self, t: f64) -> [f64; 4] {
        let mut out = [0.0; 4];
        if t < 0.0 {
            return out;
        }
        let half = 0.5 * self.period;
        // Edge k sits at k T/2: rising for even k, falling for odd k.
        let last = (t / half).floor() as u64;
        let first = ((t - SETTLED / self.bandwidth) / half).ceil().max(0.0) as u64;
        // Edges 0..first have settled: together they contribute the pulse level (1 after an odd
        // number of them, i.e. when the last settled edge was a rising one).
        out[0] = (first % 2) as f64;
        for k in first..=last {
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            let s = step_response(self.bandwidth, t - k as f64 * half);
            for (o, v) in out.iter_mut().zip(s) {
                *o += sign * v;
            }
        }
        out
    }

    /// The reference at `t` (s): `qd = q0 + A F[p]`, derivatives `A F[p]^(n)`.
    pub fn reference(&self, t: f64) -> Reference<N> {
        let [f, f1, f2, f3] = self.filtered_pulse(t);
        Reference {
            qd: self.offset + self.amplitude * f,
            qd_dot: self.amplitude * f1,
            qd_ddot: self.amplitude * f2,
            qd_dddot: self.amplitude * f3,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::Trajectory;
    use super::super::test_support::*;
    use super::*;

    #[test]
    fn starts_at_rest_at_the_offset() {
        let p = PulseTrain::default();
        for t in [-1.0, 0.0] {
            let r = p.reference(t);
            assert_eq!(r.qd, p.offset);
            assert_eq!(r.qd_dot, JointVector::zeros());
            assert_eq!(r.qd_ddot, JointVector::zeros());
        }
        // qd''' jumps to A w^3 at the first rising edge.
        assert!((p.reference(0.0).qd_dddot - p.amplitude * 27.0).amax() < 1e-12);
    }

    #[test]
    fn settles_at_offset_plus_amplitude_after_the_rising_edge_and_back_after_the_falling_one() {
        let p = PulseTrain::default();
        let high = p.reference(3.999);
        // Residual of the triple pole after 4 s: e^{-12}(1 + 12 + 72) = 5.2e-4.
        assert!((high.qd - (p.offset + p.amplitude)).amax() < 6e-4 * p.amplitude.amax());
        assert!(high.qd_dot.amax() < 1e-3);
        let low = p.reference(7.999);
        assert!((low.qd - p.offset).amax() < 6e-4 * p.amplitude.amax());
        // A slow filter settles fully: the closed form reaches q0 + A to rounding.
        let slow = PulseTrain {
            period: 400.0,
            ..PulseTrain::default()
        };
        assert!((slow.reference(199.0).qd - (p.offset + p.amplitude)).amax() < 1e-14);
    }

    #[test]
    fn matches_a_fine_rk4_simulation_of_the_filter_cascade() {
        // Three first-order lags w/(s+w) in series, driven by p(t), integrated with RK4.
        let p = PulseTrain::default();
        let w = p.bandwidth;
        let h = 1e-4;
        let pulse = |t: f64| {
            if t.rem_euclid(p.period) < 0.5 * p.period {
                1.0
            } else {
                0.0
            }
        };
        let f = |x: [f64; 3], u: f64| [w * (u - x[0]), w * (x[0] - x[1]), w * (x[1] - x[2])];
        let mut x = [0.0; 3];
        let steps = 100_000; // 10 s; the edges at 0, 4, 8 s fall on step boundaries
        for k in 0..steps {
            let t = k as f64 * h;
            let u = pulse(t + 0.5 * h); // constant over the step
            let k1 = f(x, u);
            let k2 = f(std::array::from_fn(|i| x[i] + 0.5 * h * k1[i]), u);
            let k3 = f(std::array::from_fn(|i| x[i] + 0.5 * h * k2[i]), u);
            let k4 = f(std::array::from_fn(|i| x[i] + h * k3[i]), u);
            x = std::array::from_fn(|i| {
                x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            });
            if (k + 1) % 1000 == 0 {
                let exact = p.filtered_pulse((k + 1) as f64 * h);
                assert!(
                    (x[2] - exact[0]).abs() < 1e-12,
                    "t = {}: rk4 {} vs {}",
                    (k + 1) as f64 * h,
                    x[2],
                    exact[0]
                );
            }
        }
    }

    #[test]
    fn derivatives_match_finite_differences_and_qd_is_c2() {
        let traj = Trajectory::PulseTrain(PulseTrain::default());
        for i in 0..200 {
            let t = 0.05 + i as f64 * 0.0997;
            if (t / 4.0 - (t / 4.0).round()).abs() * 4.0 < 1e-3 {
                continue; // qd''' jumps at the edges; FD of qd'' is checked away from them
            }
            assert_derivatives_match_finite_differences(&traj, t, 1e-5, 1e-7);
        }
        for edge in [4.0, 8.0, 12.0] {
            assert_c2_at(&traj, edge, 1e-7);
        }
    }

    #[test]
    fn long_runs_use_the_settled_level_without_drift() {
        let p = PulseTrain::default();
        // Far into the run the pattern repeats exactly, period by period.
        for t in [1.3, 2.0, 5.5, 7.9] {
            let (a, b) = (p.reference(t + 8.0 * 10.0), p.reference(t + 8.0 * 10_000.0));
            assert!((a.qd - b.qd).amax() < 1e-12 && (a.qd_dddot - b.qd_dddot).amax() < 1e-7);
        }
    }

    #[test]
    fn invalid_parameters_are_named() {
        let e = PulseTrain::new(JointVector::zeros(), JointVector::zeros(), 8.0, 0.0).unwrap_err();
        assert!(
            e.to_string().contains("trajectory.pulse_train.bandwidth"),
            "{e}"
        );
        let e = PulseTrain::new(
            JointVector::new(0.0, f64::NAN, 0.0),
            JointVector::zeros(),
            8.0,
            3.0,
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("trajectory.pulse_train.offset[1]"),
            "{e}"
        );
        assert!(
            PulseTrain {
                period: -1.0,
                ..PulseTrain::default()
            }
            .validate()
            .is_err()
        );
    }
}
