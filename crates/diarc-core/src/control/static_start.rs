//! Starting the estimate from the holding pressures: a regularised static least squares on the
//! first sample, for a machine that does not know its load.
//!
//! At rest (`q' = 0`, `q'' = 0`) the arm equation (1) reduces to `tau = G(q, mL) - Tn`, and with
//! the payload split (2), `G = Gc + mL GL`, the measured hydraulic torque
//! `tau = J^T (A1 P1 - A2 P2)` (N m) of an arm of `N` joints is linear in
//! `theta = [mL, Tn_1..Tn_N]` (`P = N + 1` parameters):
//!
//! `y = tau - Gc = A theta`, `A = [GL | -I]` (N x P).
//!
//! `N` equations cannot fix `N + 1` parameters (the payload mass and the torques are told apart
//! only by motion), so the start is the estimate closest to the prior `theta0` in the
//! parameter scale `D` that explains the holding torques to within a noise `sigma` (N m):
//!
//! `theta^(0) = argmin |y - A theta|^2 / sigma^2 + |D^-1 (theta - theta0)|^2`
//!
//! whose solution in normalised units `theta_n = D^-1 theta`, `A_n = A D`, is
//! `theta_n = theta0_n + A_n^T (A_n A_n^T + sigma^2 I)^-1 (y - A_n theta0_n)`, clamped to the
//! parameter box (a parameter pushed out is held at its bound and the rest fitted again). As
//! `sigma -> 0` the holding torques are matched exactly and `theta^(0)` is the
//! minimum-norm correction of `theta0`: the initial desired load force then equals the holding
//! force, so the first samples do not drive the valves against a wrong model. The covariance
//! `Gamma` is left at `rho0 I`: one sample at rest says nothing about the direction motion has
//! to identify, and the estimator must stay free to correct the split between mass and torques.

use serde::{Deserialize, Serialize};

use crate::control::least_squares::LeastSquaresSettings;
use crate::sizes::{EstimateSize, Joints};
use nalgebra::{SMatrix, SVector};

/// How the estimate `theta^` starts (`controller.estimator.start`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum EstimateStart {
    /// At `theta0`, as in the paper.
    #[default]
    Theta0,
    /// From the holding pressures of the first sample (the module doc), if the arm is at rest
    /// then (every `|q'_i|` at most [`REST_SPEED`]); at `theta0` otherwise.
    HoldingPressures,
}

/// The joint speed (rad/s) up to which the first sample counts as at rest for
/// [`EstimateStart::HoldingPressures`]: 0.01 rad/s.
pub const REST_SPEED: f64 = 0.01;

/// The upper bound on `controller.estimator.start_torque_noise` (N m): 1e8, the bound of the
/// disturbance torques.
pub const MAX_START_TORQUE_NOISE: f64 = 1e8;

/// The regularised static least-squares estimate (module doc) from the link gravity torque `gc`
/// (N m), the payload gravity per kilogram `gl` (N m/kg) and the measured hydraulic joint torque
/// (N m), with the prior, scale and box of `settings` and the noise
/// `settings.start_torque_noise` (N m). A parameter the fit pushes out of `settings.bounds` is
/// held at its bound and the others are fitted again (at most `P` rounds), so that an empty
/// bucket (`mL` at its lower bound 0) still has its holding torques explained by `Tn`.
pub fn static_estimate<const N: usize, const P: usize>(
    settings: &LeastSquaresSettings<P>,
    gc: &SVector<f64, N>,
    gl: &SVector<f64, N>,
    joint_torque: &SVector<f64, N>,
) -> SVector<f64, P>
where
    Joints<N>: EstimateSize<P>,
{
    let d = &settings.scale;
    let a_n = SMatrix::<f64, N, P>::from_fn(|r, c| match c {
        0 => gl[r] * d[0],
        _ if c == r + 1 => -d[c],
        _ => 0.0,
    });
    let bounds_n = settings.bounds.scaled_down(d);
    let y = joint_torque - gc;
    let sigma2 = settings.start_torque_noise * settings.start_torque_noise;
    let mut held = [false; P];
    let mut prior_n = settings.theta0.component_div(d);
    let mut theta_n = prior_n;
    for _ in 0..P {
        theta_n = regularised_fit(&a_n, &prior_n, &held, &y, sigma2);
        let inside = bounds_n.clamp(&theta_n);
        let mut changed = false;
        for i in 0..P {
            if !held[i] && inside[i] != theta_n[i] {
                (held[i], prior_n[i], changed) = (true, inside[i], true);
            }
        }
        if !changed {
            break;
        }
    }
    let theta = bounds_n.clamp(&theta_n).component_mul(d);
    if theta.iter().all(|v| v.is_finite()) {
        theta
    } else {
        settings.theta0
    }
}

/// `theta_n = prior_n + A_f^T (A_f A_f^T + sigma^2 I)^-1 (y - A_n prior_n)` with `A_f` the
/// columns of `a_n` not `held` (the held parameters stay at their prior).
fn regularised_fit<const N: usize, const P: usize>(
    a_n: &SMatrix<f64, N, P>,
    prior_n: &SVector<f64, P>,
    held: &[bool; P],
    y: &SVector<f64, N>,
    sigma2: f64,
) -> SVector<f64, P> {
    let free = SMatrix::<f64, N, P>::from_fn(|r, c| if held[c] { 0.0 } else { a_n[(r, c)] });
    let residual = y - a_n * prior_n;
    let normal = free * free.transpose() + SMatrix::<f64, N, N>::identity() * sigma2;
    // `sigma^2 I` alone makes `normal` positive definite; a failed factorisation (only from
    // overflowed input) keeps the prior.
    let correction = normal
        .cholesky()
        .map(|ch| free.transpose() * ch.solve(&residual))
        .unwrap_or_else(SVector::zeros);
    prior_n + correction
}

/// Whether every joint speed (rad/s) is at most [`REST_SPEED`].
pub fn at_rest<const N: usize>(q_dot: &SVector<f64, N>) -> bool {
    q_dot.iter().all(|v| v.abs() <= REST_SPEED)
}

#[cfg(test)]
mod tests;
