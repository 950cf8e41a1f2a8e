//! Detection of an abrupt change of the parameters (a payload picked up or put down) from the
//! estimator's own prediction error `e = y - Psi^T theta^` of the filtered regression (35)-(36),
//! and the estimator's response to it.
//!
//! # The test
//! A one-sided CUSUM (Page 1954; Basseville & Nikiforov 1993, "Detection of Abrupt Changes:
//! Theory and Application", section 2.2, and chapter 7 for additive changes in a vector) on the normalised squared residual
//! `s_k = |e_k / sigma_k|^2 / N`, `sigma_k^2 = max(EWMA(e^2), sigma_min^2)` per joint:
//! `g_k = max(0, g_{k-1} + s_k - 1 - drift)`, alarm when `g_k > threshold`. Under no change
//! `E[s_k] = 1` (`e / sigma` unit-variance by construction); the log-likelihood ratio of a
//! change of a Gaussian residual's variance from `sigma0^2` to `sigma1^2`, and the chi-square
//! statistic of a change of its mean in an unknown direction (B&N chapter 7), are both affine
//! in `s_k`, which is what `1 + drift` (the mean of `s_k` after the smallest change worth
//! detecting, halved) and `threshold` (the mean time between false alarms against the delay)
//! stand for. The noise estimate is an exponentially weighted mean of `e^2` with time
//! constant `noise_time_constant`, frozen while the detector holds off after an alarm; no
//! alarm is raised during the first `warm_up` seconds (the estimate's own convergence).
//!
//! # The size
//! After an alarm the detector holds off for `hold_off` seconds and estimates the size of the
//! jump of the payload, as a generalised likelihood-ratio test does (B&N section 2.4): the
//! least-squares mass change that explains the residual of the estimate held from before the
//! alarm, `dmL = sum psi_L . (y - Psi^T theta_before) / sum |psi_L|^2` over the hold-off
//! (`psi_L` the payload row of `Psi`, N m/kg), i.e. it takes the disturbance torques as
//! unchanged.
//!
//! # The responses ([`ChangeResponse`])
//! Covariance resetting on a detected change is the classical remedy (Goodwin & Sin 1984,
//! "Adaptive Filtering, Prediction and Control", chapter 3; Åström & Wittenmark 1995,
//! "Adaptive Control", 2nd ed., chapter 11, covariance resetting and variable forgetting): reset the payload direction of `Gamma` (prior: the load
//! changed, the disturbance torques did not), reset all of `Gamma`, or boost the forgetting
//! factor for a while.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use crate::control::regression::Regressor;
use crate::error::{ModelError, check_positive, check_range};

/// What the estimator does on a detected change.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ChangeResponse {
    /// Reset the payload row and column of `Gamma` to `rho0 e0 e0^T`, keeping the torques'
    /// block: the new information is put on the mass.
    #[default]
    PayloadReset,
    /// Reset all of `Gamma` to `rho0 I` (the covariance resetting of (37) on demand).
    FullReset,
    /// Run with the forgetting factor `boost_forgetting` for `boost_duration` seconds.
    ForgettingBoost,
}

/// Settings of the change detector (`[controller.estimator.change_detection]`); off by default.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ChangeDetectionSettings {
    /// Whether the detector runs.
    pub enabled: bool,
    /// CUSUM alarm threshold `h` on `g_k` (1, in samples of normalised squared residual), > 0.
    pub threshold: f64,
    /// CUSUM drift subtracted from `s_k - 1` per sample (1), >= 0.
    pub drift: f64,
    /// Time constant of the running noise estimate (s), > 0.
    pub noise_time_constant: f64,
    /// Floor `sigma_min` of the noise estimate per joint (N m), > 0.
    pub noise_floor: f64,
    /// No alarm before this time from the first sample (s), >= 0.
    pub warm_up: f64,
    /// After an alarm, no further alarm and no noise update for this long (s), > 0; the size
    /// of the change is estimated over it.
    pub hold_off: f64,
    /// The estimator's response.
    pub response: ChangeResponse,
    /// Forgetting factor during a boost (1/s), >= 0 ([`ChangeResponse::ForgettingBoost`]).
    pub boost_forgetting: f64,
    /// Length of a boost (s), > 0.
    pub boost_duration: f64,
    /// The rate limit `thetaM` (12) during the hold-off after an alarm (1/s, normalised like
    /// `rate_limit`), > 0; the larger of it and `rate_limit` applies.
    pub rate_limit_after_change: f64,
}

impl Default for ChangeDetectionSettings {
    /// Off; the values of docs/controller.md, "Payload changes", when turned on.
    fn default() -> Self {
        Self {
            enabled: false,
            threshold: 100.0,
            drift: 8.0,
            noise_time_constant: 0.5,
            noise_floor: 2.0,
            warm_up: 1.0,
            hold_off: 0.5,
            response: ChangeResponse::PayloadReset,
            boost_forgetting: 20.0,
            boost_duration: 0.2,
            rate_limit_after_change: 30.0,
        }
    }
}

/// The largest time setting accepted (s): a day.
const MAX_TIME: f64 = 86_400.0;
/// The largest threshold, drift, noise floor and forgetting accepted.
const MAX_LEVEL: f64 = 1e12;

impl ChangeDetectionSettings {
    /// Whether these are the defaults (off): the section is then not serialised, so a
    /// scenario without it writes (and hashes) as before the detector existed.
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }

    /// Check every field; errors name `<path>.<field>`.
    pub fn validate(&self, path: &str) -> Result<(), ModelError> {
        let f = |name: &str| format!("{path}.{name}");
        check_positive(&f("threshold"), self.threshold)?;
        check_range(&f("threshold"), self.threshold, 0.0, MAX_LEVEL)?;
        check_range(&f("drift"), self.drift, 0.0, MAX_LEVEL)?;
        check_positive(&f("noise_time_constant"), self.noise_time_constant)?;
        check_range(
            &f("noise_time_constant"),
            self.noise_time_constant,
            0.0,
            MAX_TIME,
        )?;
        check_positive(&f("noise_floor"), self.noise_floor)?;
        check_range(&f("noise_floor"), self.noise_floor, 0.0, MAX_LEVEL)?;
        check_range(&f("warm_up"), self.warm_up, 0.0, MAX_TIME)?;
        check_positive(&f("hold_off"), self.hold_off)?;
        check_range(&f("hold_off"), self.hold_off, 0.0, MAX_TIME)?;
        check_range(
            &f("boost_forgetting"),
            self.boost_forgetting,
            0.0,
            MAX_LEVEL,
        )?;
        check_positive(&f("boost_duration"), self.boost_duration)?;
        check_range(&f("boost_duration"), self.boost_duration, 0.0, MAX_TIME)?;
        check_positive(&f("rate_limit_after_change"), self.rate_limit_after_change)?;
        check_range(
            &f("rate_limit_after_change"),
            self.rate_limit_after_change,
            0.0,
            MAX_LEVEL,
        )?;
        Ok(())
    }
}

/// The detector's state, inside [`super::LeastSquares`]; `Copy`, allocation-free.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct ChangeDetector<const N: usize, const P: usize> {
    /// Running mean of `e^2` per joint (N^2 m^2).
    noise_var: SVector<f64, N>,
    /// The CUSUM `g_k` (1).
    cusum: f64,
    /// Time since the first sample (s).
    elapsed: f64,
    /// Hold-off left after the last alarm (s).
    pub hold_left: f64,
    /// Forgetting boost left (s).
    pub boost_left: f64,
    /// The estimate before the last alarm (kg, N m).
    theta_before: SVector<f64, P>,
    /// Sums of `psi_L . e_before` (N^2 m^2/kg) and `|psi_L|^2` (N^2 m^2/kg^2) over the hold-off.
    window: (f64, f64),
    /// Alarms so far.
    pub detections: u64,
    /// The size of the last change (kg; 0 before the first).
    pub size: f64,
}

impl<const N: usize, const P: usize> ChangeDetector<N, P> {
    /// A detector before its first sample, the noise at its floor.
    pub fn new(settings: &ChangeDetectionSettings) -> Self {
        Self {
            noise_var: SVector::repeat(settings.noise_floor * settings.noise_floor),
            cusum: 0.0,
            elapsed: 0.0,
            hold_left: 0.0,
            boost_left: 0.0,
            theta_before: SVector::zeros(),
            window: (0.0, 0.0),
            detections: 0,
            size: 0.0,
        }
    }

    /// Take one sample: the residual `error = y - Psi^T theta` (N m) of the estimate `theta`
    /// (kg, N m) before this sample's update, `y` (N m) and `psi` (physical), `dt` (s) after
    /// the previous one. Returns whether this sample raised an alarm.
    pub fn observe(
        &mut self,
        s: &ChangeDetectionSettings,
        error: &SVector<f64, N>,
        y: &SVector<f64, N>,
        psi: &Regressor<N, P>,
        theta: &SVector<f64, P>,
        dt: f64,
    ) -> bool {
        self.elapsed += dt;
        self.boost_left = (self.boost_left - dt).max(0.0);
        if self.hold_left > 0.0 {
            self.hold_left -= dt;
            let before = y - psi.transpose() * self.theta_before;
            let row = psi.row(0);
            self.window.0 += (row * before)[0];
            self.window.1 += row.norm_squared();
            if self.window.1 > 0.0 {
                self.size = self.window.0 / self.window.1;
            }
            return false;
        }
        let floor = s.noise_floor * s.noise_floor;
        let sq = error.component_mul(error);
        let normalised = (0..N)
            .map(|i| sq[i] / self.noise_var[i].max(floor))
            .sum::<f64>();
        self.noise_var += (sq - self.noise_var) * (-(-dt / s.noise_time_constant).exp_m1());
        if self.elapsed < s.warm_up {
            return false;
        }
        self.cusum = (self.cusum + normalised / N as f64 - 1.0 - s.drift).max(0.0);
        if self.cusum <= s.threshold {
            return false;
        }
        self.cusum = 0.0;
        self.hold_left = s.hold_off;
        self.theta_before = *theta;
        self.window = (0.0, 0.0);
        self.detections += 1;
        if s.response == ChangeResponse::ForgettingBoost {
            self.boost_left = s.boost_duration;
        }
        true
    }
}
