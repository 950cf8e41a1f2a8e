//! # diarc-sim
//!
//! The closed-loop simulator of diarc: the plant of `diarc-core` integrated by fixed-step RK4
//! with sub-steps inside each control period, the controller sampled with a zero-order hold,
//! disturbance models, scenarios, metrics and MCAP logs.

pub mod disturbance;
pub mod integrator;
