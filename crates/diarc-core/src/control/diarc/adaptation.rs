//! How the DIARC law obtains `theta^`: the indirect least-squares estimator (34)-(37) of the
//! paper, the direct gradient law of the ARC baseline (on the overparametrised `beta` (23)), or
//! no adaptation (deterministic robust); for `N` joints and an estimate of `P` entries: `theta`
//! itself (`N + 1`), or with rod friction coefficients after it for the least squares and the
//! fixed estimate ([`crate::control::friction`]; the gradient law's `beta` has no friction terms,
//! so it is built with `P = N + 1` only).

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use super::beta::{
    BetaBox, BetaVector, adj_degree, beta_len, beta_of_theta, beta_scale, block_start, det_degree,
    theta_part,
};
use crate::control::least_squares::{LeastSquares, LeastSquaresSettings};
use crate::control::regression::{FilteredRegressor, RegressionInputs};
use crate::error::{ModelError, check_positive};
use crate::sizes::{EstimateSize, Joints};

/// Gains of the direct (gradient) adaptation of the overparametrised `beta` (23),
/// `beta^' = Proj(sat(Gamma tau))` with `tau = E phi2^T z2 + phi3^T z3` (17), (31).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default, bound(deserialize = ""))]
pub struct GradientSettings<const P: usize = 4> {
    /// Gains of the entries of `beta` that are `theta` itself, `[mL, Tn1, .., TnN]`, in
    /// physical units (the rate, kg/s or N m/s, per unit of the adaptation function). An entry
    /// `theta1^k x` of `beta` (x = `mL` or a `Tn_i`, k >= 1) carries `x`'s gain times
    /// `s1^(2 k)` (`s1 = estimator.scale[0]`, kg): the same gain in normalised units.
    #[serde(with = "crate::control::serde_array")]
    pub gamma: [f64; P],
}

impl<const P: usize> Default for GradientSettings<P> {
    fn default() -> Self {
        // Swept on paper-constant (docs/controller.md, "The direct-ARC gain sweep"): from 1 down to 1e-8 times this the
        // rate limit (12) acts on (nearly) every sample and the figures do not change; from
        // 1e-9 down to 1e-10 times it the law runs on Gamma tau itself (rate limit on ~1 % of
        // the samples) with max |z1| within 4 % of these; below, tracking degrades. The
        // estimates miss the truth by 70-120 % across the whole sweep.
        // The same gains for every joint count: 5 for mL, 50 for each Tn_i.
        Self {
            gamma: std::array::from_fn(|i| if i == 0 { 5.0 } else { 50.0 }),
        }
    }
}

impl<const P: usize> GradientSettings<P> {
    /// Check the gains; errors name `path.gamma[i]`.
    pub fn validate(&self, path: &str) -> Result<(), ModelError> {
        for (i, g) in self.gamma.iter().enumerate() {
            check_positive(&format!("{path}.gamma[{i}]"), *g)?;
        }
        Ok(())
    }
}

/// The direct gradient adaptation state: `beta^` and its rate, a diagonal `Gamma` (entries past
/// `beta`'s length zero, their scale 1).
#[derive(Debug, Clone)]
pub(crate) struct GradientAdaptation {
    pub gamma: BetaVector,
    pub beta: BetaVector,
    pub rate: BetaVector,
    pub bounds: BetaBox,
    /// Scale of `beta` for the rate limit (12), from the scale of `theta`.
    pub scale: BetaVector,
    pub rate_limit: f64,
}

impl GradientAdaptation {
    fn new<const P: usize>(
        settings: &GradientSettings<P>,
        estimator: &LeastSquaresSettings<P>,
    ) -> Self {
        let n = P - 1;
        let s1 = estimator.scale[0];
        let g = settings.gamma;
        let mut gamma = BetaVector::zeros();
        // theta1^(k + 1) carries mL's gain, theta1^m Tn_i Tn_i's, times s1^(2 k) and s1^(2 m).
        for k in 0..det_degree(n) {
            gamma[k] = g[0] * s1.powi(2 * k as i32);
        }
        for m in 0..=adj_degree(n) {
            let f = s1.powi(2 * m as i32);
            for i in 0..n {
                gamma[block_start(n, m) + i] = g[1 + i] * f;
            }
        }
        let bounds = BetaBox::from_theta_box(&estimator.bounds.min, &estimator.bounds.max);
        Self {
            gamma,
            beta: bounds.clamp(&beta_of_theta(&estimator.theta0)),
            rate: BetaVector::zeros(),
            bounds,
            scale: beta_scale(&estimator.scale),
            rate_limit: estimator.rate_limit,
        }
    }
}

/// What one adaptation update reports.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct AdaptationReport {
    pub gamma_min_eigenvalue: f64,
    pub gamma_max_eigenvalue: f64,
    pub resets: u64,
    /// Change alarms so far and the size of the last change (kg).
    pub change_detections: u64,
    pub change_size: f64,
    pub projection_active: bool,
    pub rate_limited: bool,
    /// The update overflowed and was discarded (the estimate held).
    pub non_finite_update: bool,
}

/// The adaptation in use. Held by value (not boxed) so the controller is one flat,
/// allocation-free struct; only one exists per controller.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub(crate) enum Adaptation<const N: usize = 3, const P: usize = 4> {
    /// Indirect: filtered regression + least squares (35)-(37).
    LeastSquares {
        regressor: FilteredRegressor<N, P>,
        estimator: LeastSquares<N, P>,
    },
    /// Direct: gradient of the step-2 Lyapunov function in the overparametrised `beta`.
    Gradient(GradientAdaptation),
    /// None: `theta^` fixed at its initial value.
    Fixed { theta: SVector<f64, P> },
}

impl<const N: usize, const P: usize> Adaptation<N, P>
where
    Joints<N>: EstimateSize<P>,
{
    /// The gradient law of direct ARC, `P = N + 1` (its `beta` (23) is a function of `theta`
    /// alone).
    pub fn gradient(settings: &GradientSettings<P>, estimator: &LeastSquaresSettings<P>) -> Self {
        debug_assert_eq!(P, N + 1, "direct ARC has no friction terms");
        Self::Gradient(GradientAdaptation::new(settings, estimator))
    }

    /// `beta^` and its rate when `beta` is estimated on its own (direct ARC); `None` when it is
    /// computed from `theta^` (23).
    pub fn beta(&self) -> Option<(&BetaVector, &BetaVector)> {
        match self {
            Self::Gradient(g) => Some((&g.beta, &g.rate)),
            _ => None,
        }
    }

    /// Current estimate and its rate.
    pub fn estimate(&self) -> (SVector<f64, P>, SVector<f64, P>) {
        match self {
            Self::LeastSquares { estimator, .. } => {
                (estimator.theta_hat(), estimator.theta_hat_rate())
            }
            Self::Gradient(g) => (theta_part(&g.beta), theta_part(&g.rate)),
            Self::Fixed { theta } => (*theta, SVector::zeros()),
        }
    }

    /// Start the estimate at `theta` (kg, N m) with a zero rate: the least-squares estimate (its
    /// `Gamma` kept), the `theta` part of direct ARC's `beta` (with the monomials (23) of it),
    /// or the robust law's fixed estimate (taken as given: `static_estimate` returns it inside
    /// the box); the first two clamped to their boxes.
    pub fn start_at(&mut self, theta: &SVector<f64, P>) {
        match self {
            Self::LeastSquares { estimator, .. } => estimator.restart_at(theta),
            Self::Gradient(g) => {
                g.beta = g.bounds.clamp(&beta_of_theta(theta));
                g.rate = BetaVector::zeros();
            }
            Self::Fixed { theta: fixed } => *fixed = *theta,
        }
    }

    /// The indirect update, run before the control law at every sample.
    pub fn update_indirect(&mut self, inputs: &RegressionInputs<N>, dt: f64) -> AdaptationReport {
        match self {
            Self::LeastSquares {
                regressor,
                estimator,
            } => {
                // A finite but extreme measurement can overflow the filters or the update:
                // keep the previous regressor and estimator state rather than a NaN.
                let (saved_regressor, saved_estimator) = (regressor.clone(), estimator.clone());
                let (y, psi) = regressor.update(inputs, dt);
                let d = estimator.update_instrumented(&y, &psi, regressor.instrument(), dt);
                if !(estimator.is_finite() && regressor.is_finite()) {
                    *regressor = saved_regressor;
                    *estimator = saved_estimator;
                    return AdaptationReport {
                        gamma_min_eigenvalue: d.gamma_min_eigenvalue,
                        gamma_max_eigenvalue: d.gamma_max_eigenvalue,
                        resets: d.resets,
                        change_detections: d.change_detections,
                        change_size: d.change_size,
                        non_finite_update: true,
                        ..Default::default()
                    };
                }
                AdaptationReport {
                    gamma_min_eigenvalue: d.gamma_min_eigenvalue,
                    gamma_max_eigenvalue: d.gamma_max_eigenvalue,
                    resets: d.resets,
                    change_detections: d.change_detections,
                    change_size: d.change_size,
                    projection_active: d.projection_active,
                    rate_limited: d.rate_limited,
                    non_finite_update: false,
                }
            }
            Self::Gradient(g) => {
                let e = g.gamma.rows(0, beta_len(N));
                AdaptationReport {
                    gamma_min_eigenvalue: e.min(),
                    gamma_max_eigenvalue: e.max(),
                    ..Default::default()
                }
            }
            Self::Fixed { .. } => AdaptationReport::default(),
        }
    }

    /// The direct update `beta^' = Proj(sat(Gamma tau))` from the adaptation function `tau`
    /// (in `beta` coordinates), run after the control law: its rate enters the next sample's
    /// `(I PLd')c` and `phi3` (a one-sample lag that breaks the algebraic loop
    /// `tau -> beta^' -> (I PLd')c -> QLd -> tau`). The rate limit (12) acts on the norm scaled
    /// by `beta`'s scale; the projection (11) is the diagonal-`Gamma` one. No-op for the others.
    pub fn update_direct(&mut self, tau: &BetaVector, dt: f64, report: &mut AdaptationReport) {
        if let Self::Gradient(g) = self {
            let mut rate = g.gamma.component_mul(tau);
            // The scaled norm over `beta`'s own entries (the others are zero).
            let norm = rate.component_div(&g.scale).rows(0, beta_len(N)).norm();
            report.rate_limited = norm > g.rate_limit || !norm.is_finite();
            if !norm.is_finite() {
                // An overflowed adaptation function: hold the estimate (NaN * 0 is NaN).
                rate = BetaVector::zeros();
                report.non_finite_update = true;
            } else if report.rate_limited {
                rate *= g.rate_limit / norm;
            }
            report.projection_active = g.bounds.project(&g.beta, &mut rate);
            g.rate = rate;
            g.beta = g.bounds.clamp(&(g.beta + rate * dt));
        }
    }
}
