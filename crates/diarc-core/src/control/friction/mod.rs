//! Rod friction in the design model: per cylinder, a viscous coefficient `b_i` (N s/m) and a
//! Coulomb level `Fc_i` (N) with the smooth sign `tanh(xL'_i / v_s)`, the force
//! `F_i = b_i xL'_i + Fc_i tanh(xL'_i / v_s)` against the rod velocity `xL'_i = J_i q'_i` (m/s),
//! the model the plant uses (`PlantOptions`, [`crate::hydraulics::friction_force`]).
//!
//! **Rod space, not joint space.** A cylinder's friction acts on its rod, so `b_i` and `Fc_i`
//! are constants of the cylinder; seen at the joint they become `J_i^2 b_i` and `J_i Fc_i`,
//! which change with the moment arm `J_i(q)` along the motion (by 20-40 % over the paper arm's
//! stroke), so constant joint-space coefficients would be a wrong model, and the estimates
//! would mean nothing a maintenance engineer can check. The coefficients still enter the
//! design model (34) linearly, as the paper's `theta2` does:
//! `M q'' + C q' + G = J^T PL - J^T F(xL') + Tn`, so the step-1 regressor (17) and the filtered
//! regression (35)-(36) gain one row per coefficient, `-Hf[J_i xL'_i]` (viscous) and
//! `-Hf[J_i tanh(xL'_i / v_s)]` (Coulomb), in column `i`.
//!
//! The estimate then is `[theta, b_1..b_N, Fc_1..Fc_N]` (`A = 3 N + 1` entries; `2 N + 1`
//! with [`FrictionModel::Viscous`]), and everything the estimator has (forgetting, resetting,
//! projection with the full `Gamma`, the rate limit on the scaled rate, the change detector)
//! acts on the whole vector; [`FrictionSettings::extend`] builds its settings. The law
//! compensates `F^` at the measured rod velocity in `PLd` (14), whose total derivative the
//! dual pass of (27) takes as for every other term.

mod law;
mod rows;
mod settings;

pub use law::FrictionLaw;
pub(crate) use law::build_friction_law;
pub(crate) use rows::FrictionRows;
pub use settings::{FrictionModel, FrictionParameter, FrictionSettings, MAX_SMOOTHING_VELOCITY};

use nalgebra::SVector;

use crate::scalar::Scalar;

/// The friction force `F_i = b_i v_i + Fc_i tanh(v_i / v_s)` (N) of each rod at rod velocities
/// `v` (m/s), for the coefficients at `estimate[1 + N..]` (`terms` per joint: viscous, then
/// Coulomb); zero without terms.
#[inline(always)]
pub(crate) fn rod_friction<T: Scalar, const N: usize, const A: usize>(
    estimate: &SVector<T, A>,
    rod_velocity: &SVector<T, N>,
    smoothing_velocity: f64,
) -> SVector<T, N> {
    let terms = crate::sizes::friction_terms(N, A);
    SVector::from_fn(|i, _| {
        let v = rod_velocity[i];
        let mut force = T::zero();
        if terms >= 1 {
            force = estimate[1 + N + i] * v;
        }
        if terms >= 2 {
            force += estimate[1 + 2 * N + i] * (v / T::c(smoothing_velocity)).tanh();
        }
        force
    })
}

#[cfg(test)]
mod tests;
