//! Built-in scenarios, embedded in the binary: `paper-constant` (the default) and
//! `paper-gaussian`.

use super::Scenario;
use crate::error::SimError;

/// Name and TOML text of each built-in scenario.
const BUILTINS: [(&str, &str); 2] = [
    (
        "paper-constant",
        include_str!("../../scenarios/paper-constant.toml"),
    ),
    (
        "paper-gaussian",
        include_str!("../../scenarios/paper-gaussian.toml"),
    ),
];

impl Scenario {
    /// The names of the built-in scenarios (the first is the default).
    pub fn builtin_names() -> [&'static str; 2] {
        BUILTINS.map(|(name, _)| name)
    }

    /// The commented TOML text of a built-in scenario.
    pub fn builtin_toml(name: &str) -> Result<&'static str, SimError> {
        BUILTINS
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, text)| *text)
            .ok_or_else(|| SimError::UnknownScenario {
                name: name.to_string(),
                available: Self::builtin_names().join(", "),
            })
    }

    /// A built-in scenario by name.
    pub fn builtin(name: &str) -> Result<Self, SimError> {
        Self::from_toml_str(Self::builtin_toml(name)?)
    }
}
