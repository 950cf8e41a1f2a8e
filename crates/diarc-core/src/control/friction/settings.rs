//! The scenario section `[controller.friction]`: which rod friction terms the design model has,
//! and for each coefficient its initial estimate, known box and scale.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use crate::control::least_squares::LeastSquaresSettings;
use crate::control::least_squares::SCALE_SPREAD;
use crate::error::{ModelError, Num, check_positive, check_range};
use crate::sizes::friction_terms;

/// Largest smoothing velocity of the Coulomb term accepted, m/s: 1 (a rod speed no
/// hydraulic cylinder reaches, so the term is then nearly viscous everywhere).
pub const MAX_SMOOTHING_VELOCITY: f64 = 1.0;

/// Which rod friction terms the design model has.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FrictionModel {
    /// None: the paper's model (`theta = [mL, Tn]`).
    #[default]
    None,
    /// Viscous `b_i xL'_i` per rod (`N` more parameters).
    Viscous,
    /// Viscous and Coulomb `b_i xL'_i + Fc_i tanh(xL'_i / v_s)` per rod (`2 N` more).
    ViscousCoulomb,
}

impl FrictionModel {
    /// Coefficients per joint: 0, 1 or 2.
    pub fn terms(self) -> usize {
        match self {
            Self::None => 0,
            Self::Viscous => 1,
            Self::ViscousCoulomb => 2,
        }
    }

    /// The name in a scenario: `"none"`, `"viscous"`, `"viscous_coulomb"`.
    pub fn name(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Viscous => "viscous",
            Self::ViscousCoulomb => "viscous_coulomb",
        }
    }
}

/// One friction coefficient per rod: initial estimate, known box and scale (N s/m for the
/// viscous coefficients, N for the Coulomb levels).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, bound(deserialize = ""))]
pub struct FrictionParameter<const N: usize = 3> {
    /// Initial estimate, inside `[min, max]`.
    #[serde(with = "crate::control::serde_array")]
    pub initial: [f64; N],
    /// Lower bound of the known box (friction opposes motion: at least 0 for a real rod).
    #[serde(with = "crate::control::serde_array")]
    pub min: [f64; N],
    /// Upper bound, strictly above `min`.
    #[serde(with = "crate::control::serde_array")]
    pub max: [f64; N],
    /// Scale `D` of the normalised estimate (the rate limit (12) and `rho0` act on `D^-1`
    /// times the coefficient), positive.
    #[serde(with = "crate::control::serde_array")]
    pub scale: [f64; N],
}

impl<const N: usize> FrictionParameter<N> {
    /// The same `initial`, `[min, max]` and `scale` on every rod.
    pub fn uniform(initial: f64, min: f64, max: f64, scale: f64) -> Self {
        Self {
            initial: [initial; N],
            min: [min; N],
            max: [max; N],
            scale: [scale; N],
        }
    }

    /// Finite box with `min < max`, `initial` inside, `scale` positive and within
    /// [`SCALE_SPREAD`] of the box's size; errors name `path.<field>[i]`.
    pub fn validate(&self, path: &str) -> Result<(), ModelError> {
        for i in 0..N {
            let name = |field: &str| format!("{path}.{field}[{i}]");
            let (lo, hi) = (self.min[i], self.max[i]);
            check_range(&name("min"), lo, -f64::MAX, f64::MAX)?;
            check_range(&name("max"), hi, -f64::MAX, f64::MAX)?;
            if lo >= hi {
                return Err(ModelError::invalid(
                    name("max"),
                    Num(hi),
                    format!("above {} = {}", name("min"), Num(lo)),
                ));
            }
            check_range(&name("initial"), self.initial[i], lo, hi)?;
            check_positive(&name("scale"), self.scale[i])?;
            let size = lo.abs().max(hi.abs());
            check_range(
                &name("scale"),
                self.scale[i],
                size / SCALE_SPREAD,
                size * SCALE_SPREAD,
            )?;
        }
        Ok(())
    }
}

/// Rod friction in the controller's design model ([`super`]); off by default (the paper's
/// law), and then not written out.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default, bound(deserialize = ""))]
pub struct FrictionSettings<const N: usize = 3> {
    /// Which terms: `none`, `viscous` or `viscous_coulomb`.
    pub model: FrictionModel,
    /// Velocity scale `v_s` of the smooth sign `tanh(xL'/v_s)` (m/s), positive, at most
    /// [`MAX_SMOOTHING_VELOCITY`]. Default 1e-3 m/s, the plant's default.
    pub smoothing_velocity: f64,
    /// Rod speed (m/s) below which a joint's equation is left out of the estimator's update
    /// (and for three filter time constants after): the stick band, where the rod's friction
    /// is not the model's (module `rows`). At most [`MAX_SMOOTHING_VELOCITY`]. Default 0
    /// (off): on robust-friction it costs tracking (the estimator starts learning only once
    /// a rod moves faster than the band) for no gain in the estimates; under a friction the
    /// model cannot represent it buys accurate estimates (docs/controller.md, "Rod friction").
    pub stick_band: f64,
    /// Viscous coefficients `b_i` (N s/m). Default: from 0, in `[0, 10000]`, scale 2500.
    pub viscous: FrictionParameter<N>,
    /// Coulomb levels `Fc_i` (N). Default: from 0, in `[0, 1000]`, scale 250.
    pub coulomb: FrictionParameter<N>,
}

impl<const N: usize> Default for FrictionSettings<N> {
    /// No friction in the model. The boxes, if it is turned on, hold the friction of cylinders
    /// of the paper arm's size (bores of 40-60 mm: 0.5-5 kN s/m, 50-500 N of Coulomb force)
    /// with room to spare; the scales are a quarter of each box.
    fn default() -> Self {
        Self {
            model: FrictionModel::None,
            smoothing_velocity: 1e-3,
            stick_band: 0.0,
            viscous: FrictionParameter::uniform(0.0, 0.0, 10_000.0, 2_500.0),
            coulomb: FrictionParameter::uniform(0.0, 0.0, 1_000.0, 250.0),
        }
    }
}

impl<const N: usize> FrictionSettings<N> {
    /// Whether these are the defaults (then a scenario does not write the section).
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }

    /// Check every field; errors name `path.<field>`.
    pub fn validate(&self, path: &str) -> Result<(), ModelError> {
        check_positive(
            &format!("{path}.smoothing_velocity"),
            self.smoothing_velocity,
        )?;
        check_range(
            &format!("{path}.smoothing_velocity"),
            self.smoothing_velocity,
            0.0,
            MAX_SMOOTHING_VELOCITY,
        )?;
        check_range(
            &format!("{path}.stick_band"),
            self.stick_band,
            0.0,
            MAX_SMOOTHING_VELOCITY,
        )?;
        self.viscous.validate(&format!("{path}.viscous"))?;
        self.coulomb.validate(&format!("{path}.coulomb"))
    }

    /// The estimator's settings over `[theta, b_1..b_N, Fc_1..Fc_N]` (`A` entries, as many
    /// terms as `A` has room for): `theta`'s own from `theta_settings`, the friction entries'
    /// initial value, box and scale from these settings; every other setting (forgetting,
    /// `rho0`, resetting, rate limit, change detection) as `theta_settings` has it.
    pub fn extend<const P: usize, const A: usize>(
        &self,
        theta_settings: &LeastSquaresSettings<P>,
    ) -> LeastSquaresSettings<A> {
        let terms = friction_terms(N, A);
        let pick = |theta: &SVector<f64, P>, of: fn(&FrictionParameter<N>) -> [f64; N]| {
            SVector::<f64, A>::from_fn(|k, _| match k {
                k if k < P => theta[k],
                k if k < P + N => of(&self.viscous)[k - P],
                k if terms >= 2 => of(&self.coulomb)[k - P - N],
                _ => unreachable!("A = {A} has at most two friction terms per joint"),
            })
        };
        let s = theta_settings;
        let mut out = LeastSquaresSettings::<A>::default();
        (
            out.alpha,
            out.nu,
            out.rho0,
            out.rho1,
            out.rho_max,
            out.rate_limit,
        ) = (s.alpha, s.nu, s.rho0, s.rho1, s.rho_max, s.rate_limit);
        (out.start, out.start_torque_noise, out.change_detection) =
            (s.start, s.start_torque_noise, s.change_detection);
        out.theta0 = pick(&s.theta0, |p| p.initial);
        out.scale = pick(&s.scale, |p| p.scale);
        out.bounds.min = pick(&s.bounds.min, |p| p.min);
        out.bounds.max = pick(&s.bounds.max, |p| p.max);
        out
    }
}
