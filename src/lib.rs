#![doc = include_str!("../README.md")]
//! The `diarc` facade: re-exports the workspace crates.

/// Arm dynamics, hydraulics, plant and controllers (the `diarc-core` crate).
pub use diarc_core as core;

/// The closed-loop simulator (the `diarc-sim` crate).
pub use diarc_sim as sim;
