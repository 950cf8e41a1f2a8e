//! Where a scenario's arm comes from (`arm.urdf`: `"default"`, `"excavator"` or a URDF file),
//! how many joints it has and what they are called, and the defaults a file is read over for
//! that arm: the paper's scenario for the paper's joints, `excavator-constant` for the
//! excavator's, and for any other arm only the sections that do not depend on the joints
//! ([`JOINT_SECTIONS`] must then be given).

use std::borrow::Cow;
use std::path::Path;

use diarc_core::arm::{DEFAULT_ARM_URDF, EXCAVATOR_URDF, movable_joint_count, movable_joint_names};
use diarc_core::hydraulics::{DEFAULT_JOINT_NAMES, EXCAVATOR_JOINT_NAMES};
use toml::{Table, Value};

use super::Scenario;
use crate::error::SimError;

/// The sections a file must give for an arm that is not built in: they hold one value (or one
/// table) per joint.
pub const JOINT_SECTIONS: [&str; 4] = [
    "trajectory",
    "disturbance",
    "controller",
    "hydraulics.cylinder",
];

/// The complete `excavator-constant` scenario, the defaults of the excavator's joints.
pub(super) const EXCAVATOR_CONSTANT_TOML: &str =
    include_str!("../../scenarios/excavator-constant.toml");

/// An arm source, as `arm.urdf` names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ArmSource<'a> {
    /// `"default"`: the embedded paper arm (swing, boom, stick).
    Default,
    /// `"excavator"`: the embedded 4-DOF excavator (swing, boom, stick, bucket).
    Excavator,
    /// A URDF file path.
    File(&'a str),
}

impl<'a> ArmSource<'a> {
    /// The source `arm.urdf = urdf` names.
    pub fn of(urdf: &'a str) -> Self {
        match urdf {
            "default" => Self::Default,
            "excavator" => Self::Excavator,
            path => Self::File(path),
        }
    }

    /// The URDF text (embedded, or read from the file).
    pub fn urdf_text(&self) -> Result<Cow<'static, str>, SimError> {
        match self {
            Self::Default => Ok(Cow::Borrowed(DEFAULT_ARM_URDF)),
            Self::Excavator => Ok(Cow::Borrowed(EXCAVATOR_URDF)),
            Self::File(path) => {
                std::fs::read_to_string(path)
                    .map(Cow::Owned)
                    .map_err(|e| SimError::Io {
                        path: path.to_string(),
                        message: e.to_string(),
                    })
            }
        }
    }

    /// The number of movable joints (`1..=6`, else an error naming `arm.urdf`).
    pub fn joint_count(&self) -> Result<usize, SimError> {
        let xml = self.urdf_text()?;
        movable_joint_count(&xml).map_err(|e| {
            SimError::Model(e.map_field(|f| format!("arm.urdf ({}): {f}", self.describe())))
        })
    }

    /// The movable joints' names, in joint order.
    pub fn joint_names(&self) -> Result<Vec<String>, SimError> {
        let xml = self.urdf_text()?;
        movable_joint_names(&xml).map_err(|e| {
            SimError::Model(e.map_field(|f| format!("arm.urdf ({}): {f}", self.describe())))
        })
    }

    /// How a message names the source.
    pub fn describe(&self) -> String {
        match self {
            Self::Default => "the embedded paper arm".to_string(),
            Self::Excavator => "the embedded excavator".to_string(),
            Self::File(path) => format!("`{path}`"),
        }
    }
}

/// `arm.urdf` of a user document (`"default"` when absent or not a string).
pub(super) fn urdf_of(user: &Table) -> &str {
    user.get("arm")
        .and_then(Value::as_table)
        .and_then(|a| a.get("urdf"))
        .and_then(Value::as_str)
        .unwrap_or("default")
}

/// The defaults for an arm with joints `names`: a complete scenario for a built-in arm's
/// joints (and `true`), else the paper's scenario without its per-joint sections (and
/// `false`).
pub(super) fn defaults_for(names: &[String]) -> (Table, bool) {
    if names.iter().eq(DEFAULT_JOINT_NAMES.iter()) {
        (Scenario::default().to_table(), true)
    } else if names.iter().eq(EXCAVATOR_JOINT_NAMES.iter()) {
        let table = toml::from_str(EXCAVATOR_CONSTANT_TOML)
            .expect("the embedded excavator-constant scenario is valid TOML");
        (table, true)
    } else {
        let mut table = Scenario::default().to_table();
        for section in JOINT_SECTIONS.into_iter().filter(|s| !s.contains('.')) {
            table.remove(section);
        }
        if let Some(Value::Table(h)) = table.get_mut("hydraulics") {
            h.remove("cylinder");
        }
        (table, false)
    }
}

/// A scenario file's document: TOML, or JSON for a `.json` path; a relative `arm.urdf` is made
/// relative to the file's folder.
pub(super) fn parse_document(path: &Path, text: &str) -> Result<Table, SimError> {
    let mut user = if path.extension().is_some_and(|e| e == "json") {
        super::tree::json_table(text)?
    } else {
        super::tree::toml_table(text)?
    };
    let urdf = urdf_of(&user).to_string();
    if let ArmSource::File(file) = ArmSource::of(&urdf)
        && Path::new(file).is_relative()
        && let Some(dir) = path.parent()
        && let Some(Value::Table(arm)) = user.get_mut("arm")
    {
        let joined = dir.join(file).display().to_string();
        arm.insert("urdf".to_string(), Value::String(joined));
    }
    Ok(user)
}
