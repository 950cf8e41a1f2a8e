//! The filtered regression (35)-(36) of the design model (34) without acceleration:
//! `y = Psi^T theta`, with `Hf = 1/(tau s + 1)`,
//! `y = Omega1 + OmegaCm + OmegaGm - OmegaT + Hf[B q']`, `Psi^T = [-(Omega2 + OmegaCp + OmegaGp), Hf[1] I_N]`,
//! for `N` joints and `P = N + 1` parameters `theta = [mL, Tn_1..Tn_N]` (`Psi` is P x N).
//! With rod friction in the model ([`super::friction`], [`FilteredRegressor::with_friction`])
//! `P` is `2 N + 1` or `3 N + 1` and `Psi` gains the rows `-Hf[J_i xL'_i]` (viscous `b_i`) and
//! `-Hf[J_i tanh(xL'_i / v_s)]` (Coulomb `Fc_i`) in column `i`, `xL'_i = J_i q'_i` (m/s).
//!
//! `Omega1 = Hf[Mc q'']` is formed from `q'` only (35): `tau Omega11' = -Omega11 - Mc q'/tau - Mc' q'`,
//! `Omega1 = Omega11 + Mc q'/tau`; `Omega2 = Hf[ML q'']` likewise. Because every filter is the same
//! linear `Hf`, the filters whose outputs are only ever summed share one state (linearity): one
//! N-vector state for `y` (input `-(Mc q'/tau + Mc' q') + Cc q' + Gc + B q' - J^T PL`), one for the
//! first row of `Psi` (input `-(ML q'/tau + ML' q') + CL q' + GL`), one for the instrument's
//! row (the same with the reference velocity in `ML q'/tau`, [`super::instrument`]) and a
//! scalar for `Hf[1]`.
//! Identical to filtering each signal of (35) separately and adding.
//!
//! Discretisation (exact for the chosen hold of the sampled input `u`, with `e = exp(-dt/tau)`):
//! * [`FilterHold::Linear`] (default; input linear between samples, first-order hold):
//!   `x_k = e x_{k-1} + (tau (1 - e)/dt - e) u_{k-1} + (1 - tau (1 - e)/dt) u_k`;
//! * [`FilterHold::Zero`] (input held from the previous sample, zero-order hold):
//!   `x_k = e x_{k-1} + (1 - e) u_{k-1}`.
//!
//! The linear hold is the default because the `q'/tau` feed-through makes `Omega1` the difference
//! of two large terms: a zero-order hold leaves an error of about `dt/(2 tau)` (5 % at 1 ms,
//! 10 ms) of `d(M q')/dt` in the regression, the linear hold about `(dt/tau)^2/12`
//! (measured in the tests below). Filter states start at zero at the first sample (signals zero
//! before it, so `Hf[1] = 1 - e^{-t/tau}` and `y = Psi^T theta` holds from the first sample on
//! up to the transient of `q'(0)`).

use super::friction::FrictionRows;
use super::instrument::Instrument;
use super::serde_matrix::matrix;
use crate::error::{ModelError, check_finite, check_positive};
use crate::sizes::{EstimateSize, Joints, friction_terms};
use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// The regressor `Psi` (P x N, `P = N + 1` rows for `theta = [mL, Tn_1..Tn_N]`, one column per
/// joint): `y = Psi^T theta` (N m). Row 0 in N m/kg, the torque rows dimensionless; the rod
/// friction rows, if any, in m^2/s (N m per N s/m, viscous) and m (N m per N, Coulomb).
pub type Regressor<const N: usize = 3, const P: usize = 4> = SMatrix<f64, P, N>;

/// How the sampled filter inputs are interpolated between samples (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FilterHold {
    /// Zero-order hold of the previous sample.
    Zero,
    /// Linear interpolation between the previous and the current sample (first-order hold).
    #[default]
    Linear,
}

/// Settings of the regression filter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
// No inferred `Self: Default` bound: serde_derive cannot name a const-generic `Self` there
// (the impl below is for every size).
#[serde(deny_unknown_fields, default, bound(deserialize = ""))]
pub struct RegressionSettings<const N: usize = 3> {
    /// Filter time constant `tau` of `Hf = 1/(tau s + 1)` (s). Default 0.01 s.
    pub time_constant: f64,
    /// Interpolation of the inputs between samples. Default linear.
    pub hold: FilterHold,
    /// Known viscous friction `B` (N m s/rad), entering (34) as `B q'`. Default zero.
    #[serde(with = "matrix")]
    pub viscous_friction: SMatrix<f64, N, N>,
    /// The least squares' gain direction: `Psi` (the paper's) or the instrument along the
    /// reference velocity ([`super::instrument`]). Default `Psi`.
    pub instrument: Instrument,
}

impl<const N: usize> Default for RegressionSettings<N> {
    fn default() -> Self {
        Self {
            time_constant: 0.01,
            hold: FilterHold::Linear,
            viscous_friction: SMatrix::zeros(),
            instrument: Instrument::None,
        }
    }
}

impl<const N: usize> RegressionSettings<N> {
    /// `tau > 0`, `B` finite; errors name `regression.<field>`.
    pub fn validate(&self) -> Result<(), ModelError> {
        check_positive("regression.time_constant", self.time_constant)?;
        for (k, b) in self.viscous_friction.iter().enumerate() {
            check_finite(
                &format!("regression.viscous_friction[{}][{}]", k % N, k / N),
                *b,
            )?;
        }
        Ok(())
    }
}

/// The measured and model signals of (34) at one sample, all along the current motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegressionInputs<const N: usize = 3> {
    /// Mass matrix without payload `Mc(q)` (kg m^2).
    pub mc: SMatrix<f64, N, N>,
    /// Payload part `ML(q)` of the mass matrix per kg of payload (m^2).
    pub ml: SMatrix<f64, N, N>,
    /// `Mc' = dMc/dt` along the motion (kg m^2/s; equals `Cc + Cc^T`).
    pub mc_dot: SMatrix<f64, N, N>,
    /// `ML'` along the motion (m^2/s).
    pub ml_dot: SMatrix<f64, N, N>,
    /// `Cc(q, q') q'` (N m).
    pub cc_qdot: SVector<f64, N>,
    /// `CL(q, q') q'` per kg of payload (N m/kg).
    pub cl_qdot: SVector<f64, N>,
    /// Gravity without payload `Gc(q)` (N m).
    pub gc: SVector<f64, N>,
    /// Payload gravity `GL(q)` per kg (N m/kg).
    pub gl: SVector<f64, N>,
    /// Actuator torque `J^T PL` (N m).
    pub joint_torque: SVector<f64, N>,
    /// The cylinders' moment arms `J = dxL/dq` (m/rad): the rod friction rows' (else unused).
    pub moment_arm: SVector<f64, N>,
    /// Joint velocities `q'` (rad/s).
    pub q_dot: SVector<f64, N>,
    /// The reference velocity `qd'` (rad/s): the instrument's ([`Instrument::Reference`]).
    pub reference_q_dot: SVector<f64, N>,
}

/// State of the filtered regression (35)-(36). Small and `Clone`; `update` does not allocate.
#[derive(Debug, Clone, PartialEq)]
pub struct FilteredRegressor<const N: usize = 3, const P: usize = 4> {
    settings: RegressionSettings<N>,
    /// State of `Hf` for `y` without its `Mc q'/tau` feed-through (N m).
    x_y: SVector<f64, N>,
    /// State of `Hf` for the first row of `-Psi` without its `ML q'/tau` feed-through (N m/kg).
    x_psi: SVector<f64, N>,
    /// State of `Hf` for the instrument's payload row, like `x_psi` along `qd'` (N m/kg).
    x_zeta: SVector<f64, N>,
    /// `Hf[1]`.
    x_one: f64,
    /// Filter inputs (`y`, `Psi` row, instrument row) at the previous sample (`None` before
    /// the first sample).
    previous: Option<[SVector<f64, N>; 3]>,
    /// The instrument `Zeta` at the last sample (`Psi` without an instrument).
    zeta: Regressor<N, P>,
    /// The rod friction rows' filters and stick-band gate (idle when `P = N + 1`).
    friction: FrictionRows<N>,
}

impl<const N: usize, const P: usize> FilteredRegressor<N, P>
where
    Joints<N>: EstimateSize<P>,
{
    /// Whether every filter state is finite.
    pub fn is_finite(&self) -> bool {
        let finite = |v: &SVector<f64, N>| v.iter().all(|x| x.is_finite());
        finite(&self.x_y)
            && finite(&self.x_psi)
            && finite(&self.x_zeta)
            && self.x_one.is_finite()
            && self.previous.is_none_or(|p| p.iter().all(finite))
            && self.friction.is_finite()
    }

    /// A regressor with zero filter states; fails on invalid settings.
    pub fn new(settings: RegressionSettings<N>) -> Result<Self, ModelError> {
        settings.validate()?;
        Ok(Self::at_zero(settings, FrictionRows::new(1e-3, 0.0)))
    }

    /// The same regressor with the rod friction rows' smoothing velocity `v_s` and stick band
    /// (m/s; [`super::friction::FrictionSettings`] checks them). Only used when `P > N + 1`.
    pub fn with_friction(self, smoothing_velocity: f64, stick_band: f64) -> Self {
        Self::at_zero(
            self.settings,
            FrictionRows::new(smoothing_velocity, stick_band),
        )
    }

    fn at_zero(settings: RegressionSettings<N>, friction: FrictionRows<N>) -> Self {
        Self {
            settings,
            x_y: SVector::zeros(),
            x_psi: SVector::zeros(),
            x_zeta: SVector::zeros(),
            x_one: 0.0,
            previous: None,
            zeta: Regressor::zeros(),
            friction: friction.restarted(),
        }
    }

    /// The settings in use.
    pub fn settings(&self) -> &RegressionSettings<N> {
        &self.settings
    }

    /// Forget the filter history (the next sample starts the filters from zero).
    pub fn reset(&mut self) {
        *self = Self::at_zero(self.settings, self.friction);
    }

    /// Take the sample `inputs` at `dt` (s) after the previous one and return `(y, Psi)` at this
    /// sample (`y` in N m). The first call ignores `dt`; a non-positive or non-finite `dt` does
    /// not advance the filters.
    pub fn update(
        &mut self,
        inputs: &RegressionInputs<N>,
        dt: f64,
    ) -> (SVector<f64, N>, Regressor<N, P>) {
        let tau = self.settings.time_constant;
        let qd = &inputs.q_dot;
        let feed_y = inputs.mc * qd / tau;
        let feed_psi = inputs.ml * qd / tau;
        let u_y = -(feed_y + inputs.mc_dot * qd)
            + inputs.cc_qdot
            + inputs.gc
            + self.settings.viscous_friction * qd
            - inputs.joint_torque;
        let u_psi = -(feed_psi + inputs.ml_dot * qd) + inputs.cl_qdot + inputs.gl;
        // The instrument's row: the same filter input along qd' (`Psi`'s own without one).
        let (feed_zeta, u_zeta) = match self.settings.instrument {
            Instrument::Reference => {
                let feed = inputs.ml * inputs.reference_q_dot / tau;
                let u = -(feed + inputs.ml_dot * qd) + inputs.cl_qdot + inputs.gl;
                (feed, u)
            }
            Instrument::None => (feed_psi, u_psi),
        };
        let has_friction = friction_terms(N, P) > 0;
        let u_friction = if has_friction {
            self.friction.inputs(inputs)
        } else {
            [SVector::zeros(); 2]
        };
        if let Some([prev_y, prev_psi, prev_zeta]) = self.previous
            && dt > 0.0
            && dt.is_finite()
        {
            let e = (-dt / tau).exp();
            let (b0, b1) = match self.settings.hold {
                FilterHold::Zero => (1.0 - e, 0.0),
                FilterHold::Linear => {
                    // tau (1 - e)/dt, with 1 - e from exp_m1 to keep digits when dt << tau.
                    let g = -tau * (-dt / tau).exp_m1() / dt;
                    (g - e, 1.0 - g)
                }
            };
            self.x_y = self.x_y * e + prev_y * b0 + u_y * b1;
            self.x_psi = self.x_psi * e + prev_psi * b0 + u_psi * b1;
            if self.settings.instrument == Instrument::Reference {
                self.x_zeta = self.x_zeta * e + prev_zeta * b0 + u_zeta * b1;
            }
            self.x_one = self.x_one * e + (b0 + b1);
            if has_friction {
                self.friction.advance(e, (b0, b1), &u_friction);
            }
        }
        self.previous = Some([u_y, u_psi, u_zeta]);
        if has_friction {
            self.friction
                .take(u_friction, inputs, dt, self.settings.time_constant);
        }
        let y = self.x_y + feed_y;
        let psi = self.regressor(&-(self.x_psi + feed_psi));
        // Without an instrument its filter would repeat Psi's: it is not run, Zeta is Psi.
        self.zeta = match self.settings.instrument {
            Instrument::Reference => self.regressor(&-(self.x_zeta + feed_zeta)),
            Instrument::None => psi,
        };
        if has_friction {
            self.friction.gate(&mut self.zeta);
        }
        (y, psi)
    }

    /// The regressor with payload row `row0`, torque rows `Hf[1] I` and the rod friction rows.
    fn regressor(&self, row0: &SVector<f64, N>) -> Regressor<N, P> {
        let mut psi = Regressor::<N, P>::zeros();
        psi.row_mut(0).copy_from(&row0.transpose());
        for i in 0..N {
            psi[(i + 1, i)] = self.x_one;
        }
        self.friction.fill_rows(&mut psi);
        psi
    }

    /// The instrument `Zeta` of the last [`Self::update`] ([`super::instrument`]): `Psi`
    /// itself unless the settings ask for [`Instrument::Reference`].
    pub fn instrument(&self) -> &Regressor<N, P> {
        &self.zeta
    }

    /// Current `Hf[1]` (0 at the first sample, tends to 1).
    pub fn hf_one(&self) -> f64 {
        self.x_one
    }
}

#[cfg(test)]
#[path = "regression_tests.rs"]
mod tests;
