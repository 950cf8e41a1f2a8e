//! How the DIARC law obtains `theta^`: the indirect least-squares estimator (34)-(37) of the
//! paper, the direct gradient law of the ARC baseline, or no adaptation (deterministic robust).

use serde::{Deserialize, Serialize};

use crate::control::least_squares::{LeastSquares, LeastSquaresSettings};
use crate::control::projection::{ParamBox, project};
use crate::control::rate_limit::saturate_rate;
use crate::control::regression::{FilteredRegressor, RegressionInputs};
use crate::error::{ModelError, check_positive};
use crate::{ParamMatrix, ParamVector};

/// Gains of the direct (gradient) adaptation `theta^' = Proj(sat(Gamma phi2^T z2))`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GradientSettings {
    /// Diagonal of `Gamma` in physical units: `[kg^2/(N m s) ... , (N m)^2 ...]`, i.e. the rate
    /// (kg/s, N m/s) per unit of `phi2^T z2`.
    pub gamma: [f64; 4],
}

impl Default for GradientSettings {
    fn default() -> Self {
        // Tuned on paper-constant: a sweep from diag(1, 10, 10, 10) to diag(200, 2e4, 2e4, 2e4)
        // gave the smallest max |z1| here; larger gains make the estimates wander to the bounds.
        Self {
            gamma: [5.0, 50.0, 50.0, 50.0],
        }
    }
}

impl GradientSettings {
    /// Check the gains; errors name `path.gamma[i]`.
    pub fn validate(&self, path: &str) -> Result<(), ModelError> {
        for (i, g) in self.gamma.iter().enumerate() {
            check_positive(&format!("{path}.gamma[{i}]"), *g)?;
        }
        Ok(())
    }
}

/// The direct gradient adaptation state.
#[derive(Debug, Clone)]
pub(crate) struct GradientAdaptation {
    pub gamma: ParamMatrix,
    pub theta: ParamVector,
    pub rate: ParamVector,
    pub bounds: ParamBox,
    pub scale: ParamVector,
    pub rate_limit: f64,
}

/// What one adaptation update reports.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct AdaptationReport {
    pub gamma_min_eigenvalue: f64,
    pub gamma_max_eigenvalue: f64,
    pub resets: u64,
    pub projection_active: bool,
    pub rate_limited: bool,
}

/// The adaptation in use. Held by value (not boxed) so the controller is one flat,
/// allocation-free struct; only one exists per controller.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub(crate) enum Adaptation {
    /// Indirect: filtered regression + least squares (35)-(37).
    LeastSquares {
        regressor: FilteredRegressor,
        estimator: LeastSquares,
    },
    /// Direct: gradient of the step-1 Lyapunov function.
    Gradient(GradientAdaptation),
    /// None: `theta^` fixed at its initial value.
    Fixed { theta: ParamVector },
}

impl Adaptation {
    pub fn gradient(settings: &GradientSettings, estimator: &LeastSquaresSettings) -> Self {
        Self::Gradient(GradientAdaptation {
            gamma: ParamMatrix::from_diagonal(&ParamVector::from(settings.gamma)),
            theta: estimator.theta0,
            rate: ParamVector::zeros(),
            bounds: estimator.bounds,
            scale: estimator.scale,
            rate_limit: estimator.rate_limit,
        })
    }

    /// Current estimate and its rate.
    pub fn estimate(&self) -> (ParamVector, ParamVector) {
        match self {
            Self::LeastSquares { estimator, .. } => {
                (estimator.theta_hat(), estimator.theta_hat_rate())
            }
            Self::Gradient(g) => (g.theta, g.rate),
            Self::Fixed { theta } => (*theta, ParamVector::zeros()),
        }
    }

    /// The indirect update, run before the control law at every sample.
    pub fn update_indirect(&mut self, inputs: &RegressionInputs, dt: f64) -> AdaptationReport {
        match self {
            Self::LeastSquares {
                regressor,
                estimator,
            } => {
                let (y, psi) = regressor.update(inputs, dt);
                let d = estimator.update(&y, &psi, dt);
                AdaptationReport {
                    gamma_min_eigenvalue: d.gamma_min_eigenvalue,
                    gamma_max_eigenvalue: d.gamma_max_eigenvalue,
                    resets: d.resets,
                    projection_active: d.projection_active,
                    rate_limited: d.rate_limited,
                }
            }
            Self::Gradient(g) => {
                let e = g.gamma.diagonal();
                AdaptationReport {
                    gamma_min_eigenvalue: e.min(),
                    gamma_max_eigenvalue: e.max(),
                    ..Default::default()
                }
            }
            Self::Fixed { .. } => AdaptationReport::default(),
        }
    }

    /// The direct update from the step-1 adaptation function `tau = phi2^T z2`, run after the
    /// control law (its rate enters the next sample's `(I PLd')c`). No-op for the others.
    pub fn update_direct(&mut self, tau: &ParamVector, dt: f64, report: &mut AdaptationReport) {
        if let Self::Gradient(g) = self {
            let sat = saturate_rate(&(g.gamma * tau), &g.scale, g.rate_limit);
            let proj = project(&g.bounds, &g.theta, &sat.rate, &g.gamma);
            g.rate = proj.rate;
            g.theta = g.bounds.clamp(&(g.theta + proj.rate * dt));
            report.projection_active = proj.active;
            report.rate_limited = sat.limited;
        }
    }
}
