//! Built-in scenarios, embedded in the binary: `paper-constant` (the default),
//! `paper-gaussian`, and the `robust-*` family that breaks one assumption of the design model
//! at a time (valve lag, deadband, friction of two shapes, leakage, bulk-modulus error, payload picked up and dropped
//! at rest and while moving, sensor noise), all on the paper's arm; and `excavator-constant` and `excavator-gaussian`
//! on the 4-DOF excavator.

use super::Scenario;
use crate::error::SimError;
use diarc_core::sizes::{Joints, ParamSize};

/// Name and TOML text of each built-in scenario.
const BUILTINS: [(&str, &str); 13] = [
    (
        "paper-constant",
        include_str!("../../scenarios/paper-constant.toml"),
    ),
    (
        "paper-gaussian",
        include_str!("../../scenarios/paper-gaussian.toml"),
    ),
    (
        "robust-valve-lag",
        include_str!("../../scenarios/robust-valve-lag.toml"),
    ),
    (
        "robust-deadband",
        include_str!("../../scenarios/robust-deadband.toml"),
    ),
    (
        "robust-friction",
        include_str!("../../scenarios/robust-friction.toml"),
    ),
    (
        "robust-friction-stribeck",
        include_str!("../../scenarios/robust-friction-stribeck.toml"),
    ),
    (
        "robust-leakage",
        include_str!("../../scenarios/robust-leakage.toml"),
    ),
    (
        "robust-bulk-modulus",
        include_str!("../../scenarios/robust-bulk-modulus.toml"),
    ),
    (
        "robust-payload-change",
        include_str!("../../scenarios/robust-payload-change.toml"),
    ),
    (
        "robust-payload-moving",
        include_str!("../../scenarios/robust-payload-moving.toml"),
    ),
    (
        "robust-sensor-noise",
        include_str!("../../scenarios/robust-sensor-noise.toml"),
    ),
    (
        "excavator-constant",
        super::arm_source::EXCAVATOR_CONSTANT_TOML,
    ),
    (
        "excavator-gaussian",
        include_str!("../../scenarios/excavator-gaussian.toml"),
    ),
];

/// The names of the built-in scenarios (the first is the default).
pub fn builtin_names() -> [&'static str; BUILTINS.len()] {
    BUILTINS.map(|(name, _)| name)
}

/// The built-in scenarios of an arm of `joints` joints (3: the paper's arm, 4: the excavator).
pub fn builtin_names_for(joints: usize) -> Vec<&'static str> {
    BUILTINS
        .iter()
        .filter(|(_, text)| {
            let table: toml::Table = toml::from_str(text).unwrap_or_default();
            let excavator = super::arm_source::urdf_of(&table) == "excavator";
            joints == if excavator { 4 } else { 3 }
        })
        .map(|(name, _)| *name)
        .collect()
}

/// What a scenario argument names: a built-in (its TOML text) or a scenario file.
pub(super) enum ScenarioSpec<'a> {
    /// A built-in scenario's text.
    Builtin(&'static str),
    /// A `.toml` / `.json` file.
    File(&'a std::path::Path),
}

impl<'a> ScenarioSpec<'a> {
    /// A built-in's name, else an existing path or one with an extension; else an error
    /// listing the built-ins.
    pub(super) fn of(spec: &'a str) -> Result<Self, SimError> {
        if let Ok(text) = builtin_toml(spec) {
            return Ok(Self::Builtin(text));
        }
        let path = std::path::Path::new(spec);
        if path.exists() || path.extension().is_some() {
            return Ok(Self::File(path));
        }
        Err(SimError::UnknownScenario {
            name: spec.to_string(),
            available: format!(
                "{} (or give a .toml/.json file)",
                builtin_names().join(", ")
            ),
        })
    }
}

/// The TOML text of a built-in scenario.
pub fn builtin_toml(name: &str) -> Result<&'static str, SimError> {
    BUILTINS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, text)| *text)
        .ok_or_else(|| SimError::UnknownScenario {
            name: name.to_string(),
            available: builtin_names().join(", "),
        })
}

impl Scenario {
    /// The names of the built-in scenarios (the first is the default), of every arm.
    pub fn builtin_names() -> [&'static str; BUILTINS.len()] {
        builtin_names()
    }

    /// The commented TOML text of a built-in scenario.
    pub fn builtin_toml(name: &str) -> Result<&'static str, SimError> {
        builtin_toml(name)
    }
}

impl<const N: usize, const P: usize> Scenario<N, P>
where
    Joints<N>: ParamSize<P>,
{
    /// A built-in scenario by name.
    ///
    /// ```
    /// use diarc_sim::{AnyScenario, Scenario};
    ///
    /// // The first built-in is the default scenario, and every built-in has its name.
    /// let names = Scenario::builtin_names();
    /// assert_eq!(Scenario::<3>::builtin(names[0])?, Scenario::default());
    /// for name in names {
    ///     assert_eq!(AnyScenario::builtin(name)?.name(), name);
    /// }
    /// // The excavator's scenarios are of its four joints; read as another size, the error
    /// // names the arm.
    /// let excavator = Scenario::<4, 5>::builtin("excavator-constant")?;
    /// assert_eq!(excavator.joint_names(), ["swing", "boom", "stick", "bucket"]);
    /// let err = Scenario::<3>::builtin("excavator-constant").unwrap_err();
    /// assert!(err.to_string().contains("arm.urdf"), "{err}");
    /// // The Gaussian run differs from the constant one in its disturbance, not its plant.
    /// let gaussian = Scenario::<3>::builtin("paper-gaussian")?;
    /// assert_ne!(gaussian.disturbance, Scenario::default().disturbance);
    /// assert_eq!(gaussian.hydraulics, Scenario::default().hydraulics);
    ///
    /// let err = Scenario::<3>::builtin("paper-constnat").unwrap_err();
    /// assert!(err.to_string().contains("paper-constant"), "lists the built-ins: {err}");
    /// # Ok::<(), diarc_sim::SimError>(())
    /// ```
    pub fn builtin(name: &str) -> Result<Self, SimError> {
        Self::from_toml_str(builtin_toml(name)?)
    }

    /// A built-in scenario by name, else a scenario file (`.toml` / `.json`).
    pub fn builtin_or_file(spec: &str) -> Result<Self, SimError> {
        match ScenarioSpec::of(spec)? {
            ScenarioSpec::Builtin(text) => Self::from_toml_str(text),
            ScenarioSpec::File(path) => Self::from_file(path),
        }
    }
}
