//! Recursive least squares (37) with exponential forgetting, covariance resetting, freezing,
//! parameter scaling, rate limit (12) and projection (11):
//! `theta^' = Proj(sat(Gamma tau_a))`, `tau_a = Psi (y - Psi^T theta^) / (1 + nu tr(Psi^T Gamma Psi))`,
//! `Gamma' = alpha Gamma - Gamma Psi Psi^T Gamma / (1 + nu tr(Psi^T Gamma Psi))`.
//!
//! Everything runs in normalised units `theta_n = D^-1 theta` (so `Psi_n = D Psi`), where `rho0 I`,
//! `rho1`, `rhoM` and `thetaM` mean the same for the mass and the torques.
//!
//! # Discretisation (one update per controller sample `dt`, `y` and `Psi` held over the sample)
//! * **Covariance, information form.** With `Pi = Gamma^-1` the covariance law is linear,
//!   `Pi' = -alpha Pi + Psi Psi^T / den`, and is integrated exactly over the sample:
//!   `Pi+ = e^{-alpha dt} Pi + c Psi Psi^T / den`, `c = (1 - e^{-alpha dt})/alpha` (`dt` if alpha = 0),
//!   `Gamma+ = (Pi+)^-1` by a stack Cholesky factorisation, symmetrised. A sum of an SPD and a
//!   PSD matrix, so `Gamma` stays symmetric positive definite whatever the step. (Explicit Euler
//!   on `Gamma` does not: it needs `dt lambda_max(Psi^T Gamma Psi) < 1`, and at the defaults
//!   `lambda(Psi_n^T Psi_n)` reaches 1e5, i.e. 100 at 1 ms.)
//! * **Estimate, RLS gain.** The unprojected rate uses the end-of-sample gain,
//!   `xi = Gamma+ Psi_n (y - Psi_n^T theta_n) c / (dt den)`: `dt xi` is the discrete RLS correction,
//!   whose gain `Gamma+ c Psi Psi^T` has eigenvalues in `[0, 1)`, so the step never overshoots
//!   (explicit Euler on `Gamma tau_a` would oscillate for the same stiffness reason). With an
//!   instrument ([`crate::control::instrument`]) the step matrix is `Gamma+ c Zeta Psi^T / den`,
//!   not symmetric: its eigenvalues stay in `[0, 1)` only while `Zeta` is close to `Psi`
//!   (good tracking); far apart (a large tracking error right after a reset) they may leave it. As `dt -> 0`,
//!   `xi -> Gamma tau_a` of (37). Then `sat` (12), `Proj` (11) with the gain `Gamma+`, an Euler
//!   step, and a clamp to the box against the step that crosses a face.
//! * **Freeze.** The covariance update is dropped (`Gamma' = 0`) when the rate limit acts, or when
//!   it would take `lambda_max(Gamma)` above `rhoM` (and not lower than it was): the discrete form
//!   of "update while `lambda_max <= rhoM`", which still lets excitation shrink a large `Gamma`.
//! * **Reset.** After the update, `lambda_min(Gamma) <= rho1` resets `Gamma = rho0 I`.
//!
//! For `N` joints the estimate has `P = N + 1` parameters `theta = [mL, Tn_1..Tn_N]`
//! (`Joints<N>: ParamSize<P>`, [`crate::sizes`]), or `2 N + 1` / `3 N + 1` with rod friction
//! coefficients after them ([`crate::control::friction`]; `Joints<N>: EstimateSize<P>`).
//!
//! The update allocates nothing (P x P stack Cholesky and symmetric eigenvalues) and cannot fail;
//! health comes back as [`EstimatorDiagnostics`].

pub mod change_detection;
mod change_response;
mod settings;

pub use change_detection::{ChangeDetectionSettings, ChangeResponse};
pub use settings::{LeastSquaresSettings, SCALE_SPREAD};

use change_detection::ChangeDetector;

use super::projection::{ParamBox, project};
use super::rate_limit::saturate_rate;
use super::regression::Regressor;
use crate::error::ModelError;
use crate::sizes::{EstimateSize, Joints};
use nalgebra::{SMatrix, SVector};

/// What one [`LeastSquares::update`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimatorDiagnostics<const N: usize = 3> {
    /// Smallest eigenvalue of `Gamma` (normalised units) after the update.
    pub gamma_min_eigenvalue: f64,
    /// Largest eigenvalue of `Gamma` after the update.
    pub gamma_max_eigenvalue: f64,
    /// Covariance resets so far.
    pub resets: u64,
    /// Whether this update reset `Gamma` to `rho0 I`.
    pub reset: bool,
    /// Whether the projection (11) changed the rate.
    pub projection_active: bool,
    /// Whether the rate limit (12) acted.
    pub rate_limited: bool,
    /// Whether the covariance update was dropped (rate limited or at `rhoM`).
    pub frozen: bool,
    /// Prediction error `y - Psi^T theta^` before the update (N m).
    pub prediction_error: SVector<f64, N>,
    /// Whether this sample raised a change alarm ([`change_detection`]).
    pub change_detected: bool,
    /// Change alarms so far.
    pub change_detections: u64,
    /// The estimated size of the last detected change of the payload (kg; 0 before the first).
    pub change_size: f64,
}

/// The estimator state: `theta^`, `Gamma` and its information matrix. `Clone`, allocation-free.
#[derive(Debug, Clone, PartialEq)]
pub struct LeastSquares<const N: usize = 3, const P: usize = 4> {
    settings: LeastSquaresSettings<P>,
    /// The box in normalised units.
    bounds_n: ParamBox<P>,
    theta_n: SVector<f64, P>,
    rate_n: SVector<f64, P>,
    /// The information matrix `Pi = Gamma^-1` (normalised).
    information: SMatrix<f64, P, P>,
    gamma: SMatrix<f64, P, P>,
    eig_range: (f64, f64),
    resets: u64,
    /// The change detector (idle unless `settings.change_detection.enabled`).
    detector: ChangeDetector<N, P>,
}

fn symmetrise<const P: usize>(m: &SMatrix<f64, P, P>) -> SMatrix<f64, P, P> {
    (m + m.transpose()) * 0.5
}

impl<const N: usize, const P: usize> LeastSquares<N, P>
where
    Joints<N>: EstimateSize<P>,
{
    /// Whether the estimate, its rate and the information matrix are all finite.
    pub fn is_finite(&self) -> bool {
        // `v * 0` is 0 for a finite `v` and NaN otherwise: one pass per array, no branch per entry.
        let zero = |m: &[f64]| m.iter().fold(0.0, |acc, v| acc + v * 0.0) == 0.0;
        zero(self.theta_n.as_slice())
            && zero(self.rate_n.as_slice())
            && zero(self.information.as_slice())
            && zero(self.gamma.as_slice())
    }

    /// An estimator at `theta0` with `Gamma = rho0 I`; fails on invalid settings.
    pub fn new(settings: LeastSquaresSettings<P>) -> Result<Self, ModelError> {
        settings.validate()?;
        let rho0 = settings.rho0;
        Ok(Self {
            bounds_n: settings.bounds.scaled_down(&settings.scale),
            theta_n: settings.theta0.component_div(&settings.scale),
            rate_n: SVector::zeros(),
            information: SMatrix::identity() / rho0,
            gamma: SMatrix::identity() * rho0,
            eig_range: (rho0, rho0),
            resets: 0,
            detector: ChangeDetector::new(&settings.change_detection),
            settings,
        })
    }

    /// The settings in use.
    pub fn settings(&self) -> &LeastSquaresSettings<P> {
        &self.settings
    }

    /// Current estimate `theta^ = [mL (kg), Tn_1..Tn_N (N m)]`.
    pub fn theta_hat(&self) -> SVector<f64, P> {
        self.theta_n.component_mul(&self.settings.scale)
    }

    /// The rate `theta^'` applied in the last update (kg/s, N m/s); the DIARC law's (27) uses it.
    pub fn theta_hat_rate(&self) -> SVector<f64, P> {
        self.rate_n.component_mul(&self.settings.scale)
    }

    /// Move the estimate to `theta` (kg, N m; clamped to the box) with a zero rate, keeping
    /// `Gamma`: the start from the holding pressures ([`crate::control::static_start`]).
    pub fn restart_at(&mut self, theta: &SVector<f64, P>) {
        self.theta_n = self
            .bounds_n
            .clamp(&theta.component_div(&self.settings.scale));
        self.rate_n = SVector::zeros();
    }

    /// `Gamma` in normalised units.
    pub fn gamma(&self) -> &SMatrix<f64, P, P> {
        &self.gamma
    }

    /// `Gamma` in physical units, `D Gamma_n D`.
    pub fn gamma_physical(&self) -> SMatrix<f64, P, P> {
        let d = SMatrix::from_diagonal(&self.settings.scale);
        d * self.gamma * d
    }

    /// Covariance resets so far.
    pub fn resets(&self) -> u64 {
        self.resets
    }

    /// One estimator update with the regression sample `y = Psi^T theta` (`y` in N m, `Psi` from
    /// [`super::FilteredRegressor`]) over the sample time `dt` (s). A non-positive or non-finite
    /// `dt` leaves the state unchanged.
    pub fn update(
        &mut self,
        y: &SVector<f64, N>,
        psi: &Regressor<N, P>,
        dt: f64,
    ) -> EstimatorDiagnostics<N> {
        self.update_instrumented(y, psi, psi, dt)
    }

    /// [`Self::update`] with the instrument `zeta` ([`crate::control::instrument`]) as the gain
    /// direction: the information matrix accumulates `Zeta Zeta^T` and the correction is
    /// `Gamma Zeta (y - Psi^T theta^)`. With `zeta = psi` this is (37) itself.
    pub fn update_instrumented(
        &mut self,
        y: &SVector<f64, N>,
        psi: &Regressor<N, P>,
        zeta: &Regressor<N, P>,
        dt: f64,
    ) -> EstimatorDiagnostics<N> {
        let scale = &self.settings.scale;
        let psi_n = Regressor::<N, P>::from_fn(|i, j| scale[i] * psi[(i, j)]);
        let error = y - psi_n.transpose() * self.theta_n;
        let zeta_n = Regressor::<N, P>::from_fn(|i, j| scale[i] * zeta[(i, j)]);
        let mut diag = EstimatorDiagnostics {
            gamma_min_eigenvalue: self.eig_range.0,
            gamma_max_eigenvalue: self.eig_range.1,
            resets: self.resets,
            reset: false,
            projection_active: false,
            rate_limited: false,
            frozen: true,
            prediction_error: error,
            change_detected: false,
            change_detections: 0,
            change_size: 0.0,
        };
        if !(dt > 0.0 && dt.is_finite()) {
            return diag;
        }
        // The forgetting factor and rate limit of this sample (raised after a detected change).
        let (alpha, rate_limit) = self.detect_change(y, psi, &error, dt, &mut diag);
        let s = &self.settings;
        // Zeta Zeta^T once, for the information update and for the normalisation
        // tr(Zeta^T Gamma Zeta) = <Gamma, Zeta Zeta^T> (Frobenius).
        let outer = zeta_n * zeta_n.transpose();
        let den = 1.0 + s.nu * self.gamma.dot(&outer);
        let decay = (-alpha * dt).exp();
        let c = if alpha > 0.0 {
            -(-alpha * dt).exp_m1() / alpha
        } else {
            dt
        };
        let info_next = symmetrise(&(self.information * decay + outer * (c / den)));
        let gamma_next = crate::spd::spd_inverse(&info_next);
        // Gain for this sample: the end-of-sample one (falls back to the current on a failed factorisation).
        let gain = gamma_next.unwrap_or(self.gamma);
        let xi = gain * (zeta_n * (error * (c / (dt * den))));
        let sat = saturate_rate(&xi, &SVector::repeat(1.0), rate_limit);
        diag.rate_limited = sat.limited;
        if let Some(g) = gamma_next
            && !sat.limited
        {
            let range = crate::eigen::eigen_range(&g);
            if range.0 > 0.0 && (range.1 <= s.rho_max || range.1 <= self.eig_range.1) {
                (self.information, self.gamma, self.eig_range) = (info_next, g, range);
                diag.frozen = false;
            }
        }
        let proj = project(&self.bounds_n, &self.theta_n, &sat.rate, &gain);
        diag.projection_active = proj.active;
        self.rate_n = proj.rate;
        self.theta_n = self.bounds_n.clamp(&(self.theta_n + proj.rate * dt));
        if self.eig_range.0 <= s.rho1 {
            self.reset_covariance();
            self.resets += 1;
            diag.reset = true;
        }
        (
            diag.gamma_min_eigenvalue,
            diag.gamma_max_eigenvalue,
            diag.resets,
        ) = (self.eig_range.0, self.eig_range.1, self.resets);
        diag
    }
}

#[cfg(test)]
mod change_detection_tests;
#[cfg(test)]
mod convergence_tests;
#[cfg(test)]
mod instrument_tests;
#[cfg(test)]
mod n_joint_tests;
#[cfg(test)]
mod safeguards_tests;
#[cfg(test)]
mod settings_tests;
#[cfg(test)]
mod test_signals;
