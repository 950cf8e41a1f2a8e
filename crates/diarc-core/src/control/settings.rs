//! Controller choice and settings, as one serde section of a scenario (`[controller]`), and the
//! factory that builds any controller behind the same [`Controller`] interface, for an arm of
//! `N` joints (`P = N + 1` parameters; 3 and 4 by default, the paper's arm).

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use super::diarc::{Adaptation, DiarcController, DiarcGains, GradientSettings};
use super::friction::{FrictionLaw, FrictionModel, FrictionSettings, build_friction_law};
use super::interface::{ControlOutput, Controller, Measurement};
use super::least_squares::{LeastSquares, LeastSquaresSettings};
use super::pid::{PidController, PidGains};
use super::regression::{FilteredRegressor, RegressionSettings};
use super::trajectory::Reference;
use crate::arm::ArmModel;
use crate::error::{ModelError, check_range};
use crate::hydraulics::HydraulicParams;
use crate::sizes::{Joints, ParamSize};

/// Which controller runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ControllerKind {
    /// The paper's DIARC: backstepping ARC law with least-squares `theta^` (35)-(37).
    #[default]
    Diarc,
    /// Direct ARC: the same law with gradient adaptation of the overparametrised `beta` (23),
    /// `beta^' = Proj(sat(Gamma (E phi2^T z2 + phi3^T z3)))` (17), (31).
    DirectArc,
    /// Deterministic robust control: the same law with `theta^` fixed at `estimator.theta0`.
    Robust,
    /// A per-joint PID on the valve command, the industrial default.
    Pid,
}

impl ControllerKind {
    /// Every kind, in this order (the one place that lists them).
    pub const ALL: [Self; 4] = [Self::Diarc, Self::DirectArc, Self::Robust, Self::Pid];

    /// The name in a scenario (`controller.kind`), as serde reads and writes it: `"diarc"`,
    /// `"direct_arc"`, `"robust"`, `"pid"`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Diarc => "diarc",
            Self::DirectArc => "direct_arc",
            Self::Robust => "robust",
            Self::Pid => "pid",
        }
    }

    /// Whether the kind runs the backstepping law (errors `z2`, `z3`: every kind but the PID).
    pub fn is_backstepping(self) -> bool {
        self != Self::Pid
    }

    /// Whether the kind takes rod friction into its design model when `controller.friction`
    /// asks for it (diarc, robust; direct ARC's `beta` (23) and the PID have no friction terms).
    pub fn has_friction_model(self) -> bool {
        matches!(self, Self::Diarc | Self::Robust)
    }
}

impl std::fmt::Display for ControllerKind {
    /// The scenario name ([`ControllerKind::name`]).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Everything that defines a controller of an arm of `N` joints (`P = N + 1` parameters; its
/// model of the plant is passed separately).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default = "ControllerSettings::for_joints")]
pub struct ControllerSettings<const N: usize = 3, const P: usize = 4> {
    /// Which controller.
    pub kind: ControllerKind,
    /// Sample period (s): 1 ms by default (1 kHz, inferred from the paper's Fig. 2(f)).
    pub sample_time: f64,
    /// Gains of the backstepping law (diarc, direct_arc, robust).
    pub gains: DiarcGains<N>,
    /// Least-squares estimator (diarc); its `theta0`, `bounds`, `scale` and `rate_limit` also
    /// serve the gradient law and the fixed estimate of the robust controller.
    pub estimator: LeastSquaresSettings<P>,
    /// Filtered regression (diarc).
    pub regression: RegressionSettings<N>,
    /// Gradient adaptation gains (direct_arc).
    pub gradient: GradientSettings<P>,
    /// PID gains (pid).
    pub pid: PidGains<N>,
    /// Rod friction in the design model (diarc, robust; direct ARC and the PID have no
    /// friction terms and run without). Off by default (and then not written out).
    #[serde(skip_serializing_if = "FrictionSettings::is_default")]
    pub friction: FrictionSettings<N>,
}

/// The paper's arm's defaults ([`ControllerSettings::for_joints`] with `N = 3`). Only this
/// size implements `Default`, so `ControllerSettings::default()` names the 3-joint settings
/// without annotations.
impl Default for ControllerSettings {
    fn default() -> Self {
        Self::for_joints()
    }
}

impl<const N: usize, const P: usize> ControllerSettings<N, P> {
    /// The default settings for an arm of `N` joints: DIARC at 1 kHz with every section's
    /// defaults for that size (the paper's gains for `N = 3`; see [`DiarcGains`]).
    pub fn for_joints() -> Self {
        Self {
            kind: ControllerKind::Diarc,
            sample_time: 1e-3,
            gains: DiarcGains::default(),
            estimator: LeastSquaresSettings::default(),
            regression: RegressionSettings::default(),
            gradient: GradientSettings::default(),
            pid: PidGains::default(),
            friction: FrictionSettings::default(),
        }
    }
}

impl<const N: usize, const P: usize> ControllerSettings<N, P>
where
    Joints<N>: ParamSize<P>,
{
    /// Check every setting; errors name `controller.<field>`.
    pub fn validate(&self) -> Result<(), ModelError> {
        check_range("controller.sample_time", self.sample_time, 1e-5, 0.1)?;
        self.gains.validate("controller.gains")?;
        self.estimator
            .validate()
            .map_err(|e| e.reprefix("least_squares.", "controller.estimator."))?;
        self.regression
            .validate()
            .map_err(|e| e.reprefix("regression.", "controller.regression."))?;
        self.gradient.validate("controller.gradient")?;
        self.pid.validate("controller.pid")?;
        self.friction.validate("controller.friction")
    }

    /// Build the controller on its model of the arm and hydraulics (checked against the arm's
    /// joint names).
    ///
    /// ```
    /// use diarc_core::control::{Controller, ControllerKind, ControllerSettings, Measurement, Reference};
    /// use diarc_core::{JointVector, ParamVector};
    /// use diarc_core::plant::Plant;
    ///
    /// // The paper's plant held at rest against T = 30 N m per joint (see `Plant::derivative`).
    /// let plant = Plant::default_arm();
    /// let (q0, torque) = (JointVector::new(0.0, 0.35, -1.4), JointVector::repeat(30.0));
    /// let x = plant.equilibrium_state(&q0, &torque, 1.0e6)?;
    /// let measured = Measurement { q: x.q, q_dot: x.q_dot, p_cap: x.p_cap, p_rod: x.p_rod };
    /// let at_rest = Reference::at_rest(q0);
    ///
    /// // The robust law with its fixed estimate at the truth [mL = 20 kg, Tn = 30 N m]:
    /// // every error is zero, so the desired load force equals the holding force and the
    /// // valves stay closed.
    /// let mut settings = ControllerSettings { kind: ControllerKind::Robust, ..Default::default() };
    /// settings.estimator.theta0 = ParamVector::new(20.0, 30.0, 30.0, 30.0);
    /// let mut robust = settings.build(&plant.arm, &plant.hydraulics)?;
    /// let out = robust.step(&measured, &at_rest, 0.0);
    /// assert_eq!(out.diagnostics.z1, JointVector::zeros());
    /// assert!(out.command.amax() < 1e-6, "u = {} V", out.command);
    ///
    /// // A non-finite measurement never fails: the valves close and the step is flagged.
    /// let mut diarc = ControllerSettings::default().build(&plant.arm, &plant.hydraulics)?;
    /// let broken = Measurement { q: JointVector::new(f64::NAN, 0.35, -1.4), ..measured };
    /// let out = diarc.step(&broken, &at_rest, 0.0);
    /// assert!(out.diagnostics.non_finite_input);
    /// assert_eq!(out.command, JointVector::zeros());
    /// # Ok::<(), diarc_core::ModelError>(())
    /// ```
    pub fn build(
        &self,
        arm: &ArmModel<N>,
        hydraulics: &HydraulicParams<N>,
    ) -> Result<AnyController<N, P>, ModelError> {
        self.validate()?;
        hydraulics.validate_named(&arm.joint_names())?;
        let with_friction = self.friction.model != FrictionModel::None;
        if with_friction && self.kind.has_friction_model() {
            return Ok(AnyController::Friction(build_friction_law(
                self, arm, hydraulics,
            )?));
        }
        let diarc = |adaptation| {
            DiarcController::new(
                arm.clone(),
                hydraulics.clone(),
                self.gains.clone(),
                adaptation,
                &self.estimator,
                self.sample_time,
            )
        };
        Ok(match self.kind {
            ControllerKind::Diarc => AnyController::Diarc(diarc(Adaptation::LeastSquares {
                regressor: FilteredRegressor::new(self.regression)?,
                estimator: LeastSquares::new(self.estimator)?,
            })),
            ControllerKind::DirectArc => AnyController::DirectArc(diarc(Adaptation::gradient(
                &self.gradient,
                &self.estimator,
            ))),
            ControllerKind::Robust => AnyController::Robust(diarc(Adaptation::Fixed {
                theta: self.estimator.theta0,
            })),
            ControllerKind::Pid => {
                // The sign of each moment arm (constant over the joint range of a sane design).
                let direction = SVector::<f64, N>::from_fn(|i, _| {
                    let mid = 0.5 * (arm.joints[i].lower + arm.joints[i].upper);
                    hydraulics.cylinders[i].geometry.moment_arm(mid).signum()
                });
                AnyController::Pid(PidController::new(
                    self.pid.clone(),
                    self.sample_time,
                    hydraulics.input_saturation,
                    direction,
                ))
            }
        })
    }
}

/// Any of the controllers of an arm of `N` joints, by value (no boxing: the step stays
/// allocation-free).
#[derive(Debug, Clone)]
pub enum AnyController<const N: usize = 3, const P: usize = 4> {
    /// The paper's DIARC.
    Diarc(DiarcController<N, P, P>),
    /// Direct ARC (gradient adaptation).
    DirectArc(DiarcController<N, P, P>),
    /// Deterministic robust control (no adaptation).
    Robust(DiarcController<N, P, P>),
    /// Per-joint PID.
    Pid(PidController<N>),
    /// DIARC or the robust law with rod friction in the design model (boxed once at build:
    /// its estimate's length is not `P`, [`crate::control::friction`]).
    Friction(Box<dyn FrictionLaw<N, P>>),
}

impl<const N: usize, const P: usize> AnyController<N, P> {
    /// Which kind this is.
    pub fn kind(&self) -> ControllerKind {
        match self {
            Self::Diarc(_) => ControllerKind::Diarc,
            Self::DirectArc(_) => ControllerKind::DirectArc,
            Self::Robust(_) => ControllerKind::Robust,
            Self::Pid(_) => ControllerKind::Pid,
            Self::Friction(law) => law.kind(),
        }
    }
}

impl<const N: usize, const P: usize> Controller<N, P> for AnyController<N, P>
where
    Joints<N>: ParamSize<P>,
{
    fn step(
        &mut self,
        measurement: &Measurement<N>,
        reference: &Reference<N>,
        t: f64,
    ) -> ControlOutput<N, P> {
        match self {
            Self::Diarc(c) | Self::DirectArc(c) | Self::Robust(c) => {
                c.step(measurement, reference, t)
            }
            Self::Pid(c) => c.step(measurement, reference, t),
            Self::Friction(c) => c.step(measurement, reference, t),
        }
    }

    fn reset(&mut self) {
        match self {
            Self::Diarc(c) | Self::DirectArc(c) | Self::Robust(c) => c.reset(),
            Self::Pid(c) => c.reset(),
            Self::Friction(c) => c.reset(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::ControllerKind;

    /// Each kind of `ALL` serialises to its name and parses back from it; none is there twice.
    #[test]
    fn all_kinds_round_trip_through_their_serde_names() {
        for kind in ControllerKind::ALL {
            let value = toml::Value::try_from(kind).unwrap();
            assert_eq!(value.as_str(), Some(kind.name()));
            let back: ControllerKind = value.try_into().unwrap();
            assert_eq!(back, kind);
        }
        for (i, a) in ControllerKind::ALL.iter().enumerate() {
            assert!(!ControllerKind::ALL[i + 1..].contains(a), "{a:?} twice");
        }
    }

    /// `ALL` is every kind, in declaration order: serde's own list of the variants (in its
    /// error for an unknown name) is exactly `ALL`'s names.
    #[test]
    fn all_is_serdes_list_of_variants() {
        let err = toml::Value::String("no_such_kind".to_string())
            .try_into::<ControllerKind>()
            .unwrap_err()
            .to_string();
        let names: Vec<String> = ControllerKind::ALL
            .iter()
            .map(|k| format!("`{}`", k.name()))
            .collect();
        let listed = err
            .split("expected one of ")
            .nth(1)
            .unwrap_or_else(|| panic!("{err}"));
        assert_eq!(listed.trim_end(), names.join(", "), "{err}");
    }
}
