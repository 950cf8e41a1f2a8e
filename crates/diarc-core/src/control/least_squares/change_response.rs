//! The estimator's side of change detection ([`super::change_detection`]): run the detector
//! on the prediction error and respond to an alarm by resetting the payload direction of
//! `Gamma`, all of it, or by boosting the forgetting factor.

use nalgebra::{SMatrix, SVector};

use super::change_detection::ChangeResponse;
use super::{EstimatorDiagnostics, LeastSquares};
use crate::control::regression::Regressor;
use crate::sizes::{EstimateSize, Joints};

impl<const N: usize, const P: usize> LeastSquares<N, P>
where
    Joints<N>: EstimateSize<P>,
{
    /// Run the detector on this sample (`error = y - Psi^T theta^` before the update, N m),
    /// respond to an alarm, fill `diag`'s change fields, and return the forgetting factor
    /// (1/s: `alpha`, or the boost while one lasts) and the rate limit (1/s: `rate_limit`, or
    /// `rate_limit_after_change` during the hold-off) of this sample.
    pub(super) fn detect_change(
        &mut self,
        y: &SVector<f64, N>,
        psi: &Regressor<N, P>,
        error: &SVector<f64, N>,
        dt: f64,
        diag: &mut EstimatorDiagnostics<N>,
    ) -> (f64, f64) {
        let settings = &self.settings.change_detection;
        if !settings.enabled {
            return (self.settings.alpha, self.settings.rate_limit);
        }
        let theta = self.theta_hat();
        if self.detector.observe(settings, error, y, psi, &theta, dt) {
            diag.change_detected = true;
            match self.settings.change_detection.response {
                ChangeResponse::PayloadReset => self.reset_payload_direction(),
                ChangeResponse::FullReset => self.reset_covariance(),
                ChangeResponse::ForgettingBoost => {}
            }
        }
        diag.change_detections = self.detector.detections;
        diag.change_size = self.detector.size;
        let (s, d) = (&self.settings, &self.detector);
        let cd = &s.change_detection;
        (
            if d.boost_left > 0.0 {
                s.alpha.max(cd.boost_forgetting)
            } else {
                s.alpha
            },
            if d.hold_left > 0.0 {
                s.rate_limit.max(cd.rate_limit_after_change)
            } else {
                s.rate_limit
            },
        )
    }

    /// `Gamma = rho0 I` (and its information matrix).
    pub(super) fn reset_covariance(&mut self) {
        let rho0 = self.settings.rho0;
        self.information = SMatrix::identity() / rho0;
        self.gamma = SMatrix::identity() * rho0;
        self.eig_range = (rho0, rho0);
    }

    /// Reset the payload row and column of `Gamma` to `rho0 e0 e0^T`, keeping the torques'
    /// block: the mass is as uncertain as at the start and uncorrelated with the torques,
    /// which keep what they have learnt. Falls back to [`Self::reset_covariance`] if the
    /// result does not factorise (it does whenever `Gamma` is positive definite).
    pub(super) fn reset_payload_direction(&mut self) {
        let mut gamma = self.gamma;
        for j in 1..P {
            gamma[(0, j)] = 0.0;
            gamma[(j, 0)] = 0.0;
        }
        gamma[(0, 0)] = self.settings.rho0;
        match crate::spd::spd_inverse(&gamma) {
            Some(information) => {
                self.information = information;
                self.eig_range = crate::eigen::eigen_range(&gamma);
                self.gamma = gamma;
            }
            None => self.reset_covariance(),
        }
    }
}
