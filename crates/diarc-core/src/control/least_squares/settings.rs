//! Settings of the least-squares estimator (37), with the defaults of docs/controller.md.

use super::change_detection::ChangeDetectionSettings;
use crate::control::projection::ParamBox;
use crate::control::serde_matrix::vector;
use crate::control::static_start::{EstimateStart, MAX_START_TORQUE_NOISE};
use crate::error::{ModelError, Num, check_positive, check_range};
use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// Settings of [`super::LeastSquares`]. `Gamma`, `rho0`, `rho1`, `rho_max` and `rate_limit` are in
/// normalised units (`theta_n = D^-1 theta`, `D = diag(scale)`); `bounds` and `theta0` are physical.
/// `P = N + 1` parameters for `N` joints (`theta = [mL, Tn_1..Tn_N]`); each vector reads from a
/// TOML array of exactly `P` numbers.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
// No inferred `Self: Default` bound: serde_derive cannot name a const-generic `Self` there
// (the impl below is for every size).
#[serde(deny_unknown_fields, default, bound(deserialize = ""))]
pub struct LeastSquaresSettings<const P: usize = 4> {
    /// Forgetting factor `alpha` (1/s), >= 0.
    pub alpha: f64,
    /// Normalisation `nu` of `1 + nu tr(Psi^T Gamma Psi)`, >= 0.
    pub nu: f64,
    /// Covariance after a reset, `Gamma = rho0 I`, and initially.
    pub rho0: f64,
    /// Reset threshold: `Gamma` is reset when `lambda_min(Gamma) <= rho1` (`0 < rho1 < rho0`).
    pub rho1: f64,
    /// Upper bound `rhoM` on `lambda_max(Gamma)` (`> rho0`): updates that would exceed it are frozen.
    pub rho_max: f64,
    /// Rate limit `thetaM` (1/s) on `|D^-1 theta^'|` (12).
    pub rate_limit: f64,
    /// Parameter scale `D` (kg, then N m per joint), each > 0.
    #[serde(with = "vector")]
    pub scale: SVector<f64, P>,
    /// The known parameter box `[theta_min, theta_max]` (kg, N m).
    pub bounds: ParamBox<P>,
    /// Initial estimate `theta^(0)` (kg, N m), inside `bounds`; the prior of the start from
    /// the holding pressures.
    #[serde(with = "vector")]
    pub theta0: SVector<f64, P>,
    /// How the estimate starts: at `theta0` (the paper's) or from the holding pressures of the
    /// first sample ([`crate::control::static_start`]).
    pub start: EstimateStart,
    /// The noise `sigma` (N m) of the holding torques in the start from the holding pressures:
    /// the static fit leaves a fraction of about `sigma^2 / (D_i^2 + sigma^2)` of the misfit of
    /// `theta0` unexplained.
    /// Positive, at most 1e8.
    pub start_torque_noise: f64,
    /// Detection of abrupt parameter changes and the response to them
    /// ([`super::change_detection`]); off by default (and then not written out).
    #[serde(skip_serializing_if = "ChangeDetectionSettings::is_default")]
    pub change_detection: ChangeDetectionSettings,
}

impl<const P: usize> Default for LeastSquaresSettings<P> {
    /// docs/controller.md, "Default gains and settings": alpha 0.5, nu 0, rho0 1, rho1 1e-7, rhoM 10, thetaM 10,
    /// D = diag(20, 30, 30, 30), theta1 in [0, 50] kg, theta2 in [-60, 60] N m, theta0 = [10, 0, 0, 0]
    /// (for three joints; every joint's torque `Tn_i` alike for `N` joints).
    fn default() -> Self {
        // The payload mass (kg) first, then one torque (N m) per joint.
        let per_param =
            |mass: f64, torque: f64| SVector::from_fn(|i, _| if i == 0 { mass } else { torque });
        Self {
            alpha: 0.5,
            nu: 0.0,
            rho0: 1.0,
            rho1: 1e-7,
            rho_max: 10.0,
            rate_limit: 10.0,
            scale: per_param(20.0, 30.0),
            bounds: ParamBox {
                min: per_param(0.0, -60.0),
                max: per_param(50.0, 60.0),
            },
            theta0: per_param(10.0, 0.0),
            start: EstimateStart::Theta0,
            start_torque_noise: 1.0,
            change_detection: ChangeDetectionSettings::default(),
        }
    }
}

/// How far the scale `D` may sit from the size of its parameter's box, either way: 1e9. The
/// normalised box `D^-1 [theta_min, theta_max]` then spans at most 1e9 and at least 1e-9 (the
/// default: 2.5 for the mass, 4 for the torques), so `D^-1 theta` and `D theta_n` stay far from
/// overflow and from the subnormal range.
pub const SCALE_SPREAD: f64 = 1e9;

impl<const P: usize> LeastSquaresSettings<P> {
    /// The accepted range of `scale[i]`: the largest bound magnitude of parameter `i` over and
    /// times [`SCALE_SPREAD`] (kg or N m).
    pub fn scale_range(&self, i: usize) -> (f64, f64) {
        let size = self.bounds.min[i].abs().max(self.bounds.max[i].abs());
        (size / SCALE_SPREAD, size * SCALE_SPREAD)
    }

    /// Check every field; errors name `least_squares.<field>`.
    pub fn validate(&self) -> Result<(), ModelError> {
        let f = |name: &str| format!("least_squares.{name}");
        check_range(&f("alpha"), self.alpha, 0.0, f64::MAX)?;
        check_range(&f("nu"), self.nu, 0.0, f64::MAX)?;
        check_positive(&f("rho0"), self.rho0)?;
        check_positive(&f("rho1"), self.rho1)?;
        if self.rho1 >= self.rho0 {
            return Err(ModelError::OutOfRange {
                field: f("rho1"),
                value: self.rho1,
                min: 0.0,
                max: self.rho0,
            });
        }
        check_range(&f("rho_max"), self.rho_max, self.rho0, f64::MAX)?;
        if self.rho_max == self.rho0 {
            return Err(ModelError::invalid(
                f("rho_max"),
                Num(self.rho_max),
                format!("greater than rho0 = {}", Num(self.rho0)),
            ));
        }
        check_positive(&f("rate_limit"), self.rate_limit)?;
        self.bounds.validate(&f("bounds"))?;
        for i in 0..P {
            let field = f(&format!("scale[{i}]"));
            check_positive(&field, self.scale[i])?;
            let (lo, hi) = self.scale_range(i);
            check_range(&field, self.scale[i], lo, hi)?;
        }
        check_positive(&f("start_torque_noise"), self.start_torque_noise)?;
        check_range(
            &f("start_torque_noise"),
            self.start_torque_noise,
            0.0,
            MAX_START_TORQUE_NOISE,
        )?;
        self.change_detection.validate(&f("change_detection"))?;
        for i in 0..P {
            check_range(
                &f(&format!("theta0[{i}]")),
                self.theta0[i],
                self.bounds.min[i],
                self.bounds.max[i],
            )?;
        }
        Ok(())
    }
}
