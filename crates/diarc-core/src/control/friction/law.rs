//! The DIARC (or robust) law with rod friction in its design model, behind the controller
//! interface of its arm, `Controller<N, P>`.
//!
//! Its estimate is longer than `theta` (`A = 2 N + 1` or `3 N + 1` entries), a size stable
//! Rust cannot write from `N`. The law is therefore built at its literal sizes, one arm of a
//! `match` per joint count and model (the same device as [`crate::eigen::complex_eigenvalues`]), and
//! held boxed, so the simulator, its logs and the bindings keep the arm's `(N, P)` and are not
//! compiled again per friction model. The box is made once, when the controller is built; a
//! step allocates nothing (one virtual call).

use std::any::Any;

use super::settings::FrictionModel;
use crate::arm::ArmModel;
use crate::control::diarc::{Adaptation, DiarcController};
use crate::control::interface::{ControlOutput, Controller, Measurement};
use crate::control::least_squares::LeastSquares;
use crate::control::regression::FilteredRegressor;
use crate::control::settings::{ControllerKind, ControllerSettings};
use crate::control::trajectory::Reference;
use crate::error::ModelError;
use crate::hydraulics::HydraulicParams;
use crate::sizes::{EstimateSize, Joints, ParamSize};

/// A controller of an arm of `N` joints (`P = N + 1`) whose estimate also holds rod friction
/// coefficients, as [`ControllerSettings::build`] makes it for `controller.friction`.
pub trait FrictionLaw<const N: usize, const P: usize>:
    Controller<N, P> + std::fmt::Debug + Send + Sync
{
    /// The law's kind (`diarc` or `robust`).
    fn kind(&self) -> ControllerKind;
    /// A copy in a new box.
    fn clone_box(&self) -> Box<dyn FrictionLaw<N, P>>;
}

impl<const N: usize, const P: usize> Clone for Box<dyn FrictionLaw<N, P>> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}

/// The law of one kind at its literal sizes.
#[derive(Debug, Clone)]
struct Sized<const N: usize, const P: usize, const A: usize> {
    kind: ControllerKind,
    law: DiarcController<N, P, A>,
}

impl<const N: usize, const P: usize, const A: usize> Controller<N, P> for Sized<N, P, A>
where
    Joints<N>: ParamSize<P> + EstimateSize<A>,
{
    fn step(&mut self, m: &Measurement<N>, r: &Reference<N>, t: f64) -> ControlOutput<N, P> {
        self.law.step(m, r, t)
    }

    fn reset(&mut self) {
        self.law.reset()
    }
}

impl<const N: usize, const P: usize, const A: usize> FrictionLaw<N, P> for Sized<N, P, A>
where
    Joints<N>: ParamSize<P> + EstimateSize<A>,
{
    fn kind(&self) -> ControllerKind {
        self.kind
    }

    fn clone_box(&self) -> Box<dyn FrictionLaw<N, P>> {
        Box::new(self.clone())
    }
}

/// Build the law at `A` entries (`settings` validated by the caller).
fn sized_law<const N: usize, const P: usize, const A: usize>(
    settings: &ControllerSettings<N, P>,
    arm: &ArmModel<N>,
    hydraulics: &HydraulicParams<N>,
) -> Result<Box<dyn FrictionLaw<N, P>>, ModelError>
where
    Joints<N>: ParamSize<P> + EstimateSize<A>,
{
    let friction = &settings.friction;
    let estimator = friction.extend::<P, A>(&settings.estimator);
    let adaptation = match settings.kind {
        ControllerKind::Diarc => Adaptation::LeastSquares {
            regressor: FilteredRegressor::new(settings.regression)?
                .with_friction(friction.smoothing_velocity, friction.stick_band),
            estimator: LeastSquares::new(estimator)?,
        },
        _ => Adaptation::Fixed {
            theta: estimator.theta0,
        },
    };
    let law = DiarcController::new(
        arm.clone(),
        hydraulics.clone(),
        settings.gains.clone(),
        adaptation,
        &estimator,
        settings.sample_time,
    )
    .with_friction(friction.smoothing_velocity);
    Ok(Box::new(Sized {
        kind: settings.kind,
        law,
    }))
}

/// `value` as the type it is (`T` and `U` the same type at run time, told apart only by
/// const parameters the compiler cannot see are equal).
fn same<T: 'static, U: 'static>(value: &T) -> &U {
    (value as &dyn Any)
        .downcast_ref::<U>()
        .expect("the joint count was matched")
}

/// [`same`] for an owned value (one allocation, when the controller is built).
fn same_owned<T: 'static, U: 'static>(value: T) -> U {
    *(Box::new(value) as Box<dyn Any>)
        .downcast::<U>()
        .expect("the joint count was matched")
}

/// The law for `settings.friction.model` (not `none`) and `settings.kind` (`diarc` or
/// `robust`; direct ARC's overparametrised `beta` (23) and the PID have no friction terms and
/// run without), at the estimate length of its joint count and model.
pub(crate) fn build_friction_law<const N: usize, const P: usize>(
    settings: &ControllerSettings<N, P>,
    arm: &ArmModel<N>,
    hydraulics: &HydraulicParams<N>,
) -> Result<Box<dyn FrictionLaw<N, P>>, ModelError>
where
    Joints<N>: ParamSize<P>,
{
    macro_rules! at_literal_sizes {
        ($($n:literal => $p:literal, $v:literal, $c:literal;)*) => {
            match (N, settings.friction.model) {
                $(
                    ($n, FrictionModel::Viscous) => {
                        let law = sized_law::<$n, $p, $v>(same(settings), same(arm), same(hydraulics))?;
                        Ok(same_owned::<_, Box<dyn FrictionLaw<N, P>>>(law))
                    }
                    ($n, FrictionModel::ViscousCoulomb) => {
                        let law = sized_law::<$n, $p, $c>(same(settings), same(arm), same(hydraulics))?;
                        Ok(same_owned::<_, Box<dyn FrictionLaw<N, P>>>(law))
                    }
                )*
                (_, model) => unreachable!("N = {N}, friction model {model:?}: not a friction law"),
            }
        };
    }
    at_literal_sizes! {
        1 => 2, 3, 4;
        2 => 3, 5, 7;
        3 => 4, 7, 10;
        4 => 5, 9, 13;
        5 => 6, 11, 16;
        6 => 7, 13, 19;
    }
}
