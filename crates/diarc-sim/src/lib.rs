//! # diarc-sim
//!
//! The closed-loop simulator of diarc: the plant of `diarc-core` integrated by fixed-step RK4
//! with sub-steps inside each control period, the controller sampled with a zero-order hold,
//! disturbance models, sensor noise, scenarios, metrics and the in-memory record. A library
//! only: the `diarc` command line and its SVG report live in the `diarc` crate.
//!
//! Data flows one way: [`Scenario`] (TOML/JSON) -> validated [`Simulation`] -> closed loop ->
//! [`Record`] / [`Metrics`] (and any [`RunObserver`], e.g. a log writer; and the analyses the
//! run carries, [`STANDARD_ANALYSES`]).
//!
//! With the cargo feature `testing` (this workspace's tests, benches and fuzz targets): the
//! test helpers `testing` (minimal controllers, the bare loop) and `properties` (the fuzz and
//! proptest properties). They are not part of the library's API.
//!
//! ```
//! use diarc_sim::{Outcome, Scenario, Simulation};
//!
//! // Half a second of the paper's scenario (`paper-constant`) with the paper's DIARC law.
//! let scenario = Scenario::<3>::from_toml_str("duration = 0.5")?;
//! let simulation = Simulation::new(scenario)?;
//! let result = simulation.run_scenario(&mut ())?;
//!
//! assert_eq!(result.outcome, Outcome::Completed);
//! // One sample at t = 0 and one per 1 ms control period after it (0.5 s / 1 ms + 1), the
//! // controller stepped at each.
//! assert_eq!(result.record.len(), 501);
//! assert_eq!(result.metrics.control_steps, 501);
//! // The run starts on the reference at rest, and DIARC keeps within the paper's targets
//! // (docs/reproduction.md: 1.0 / 2.0 / 1.5 mrad).
//! assert!(result.metrics.max_abs_z1.iter().zip([1e-3, 2e-3, 1.5e-3]).all(|(z, t)| *z < t));
//! # Ok::<(), diarc_sim::SimError>(())
//! ```

pub mod analysis;
pub mod closed_loop;
pub mod disturbance;
pub mod divergence;
pub mod divergence_cause;
pub mod error;
pub mod friction_metrics;
pub mod integrator;
pub mod log;
pub mod metrics;
pub mod metrics_difference;
pub mod noise;
pub mod observer;
pub mod outcome;
pub mod period_steps;
pub mod pressure_bound;
#[cfg(any(test, feature = "testing"))]
pub mod properties;
pub mod record;
pub mod relative_error;
pub mod saturation;
pub mod scenario;
pub mod signals;
pub mod step_choice;
pub mod sweep;
#[cfg(any(test, feature = "testing"))]
pub mod testing;
pub mod theorem;
pub mod theorem_report;

pub use analysis::{AttachAnalysis, RunAnalysis};
pub use closed_loop::Simulation;
use diarc_core::sizes::{Joints, ParamSize, StateSize};
pub use divergence_cause::DivergenceCause;
pub use error::SimError;
pub use metrics::{DetectedChange, Metrics, Theorem1a};
pub use observer::RunObserver;
pub use outcome::{Outcome, RunResult};
pub use pressure_bound::PressureBoundContact;
pub use record::{Record, Sample};
pub use scenario::{AnyScenario, Scenario};
pub use step_choice::PlantStepChoice;

/// The analyses every [`Simulation`] of the paper's arm carries unless told otherwise
/// ([`Simulation::with_analyses`]): the Theorem 1A check ([`theorem`], for the backstepping
/// controllers), which fills `Metrics::theorem_1a`. [`standard_analyses`] gives them for any
/// joint count.
pub const STANDARD_ANALYSES: [AttachAnalysis; 1] = [theorem::Theorem1aAccumulator::attach];

/// [`STANDARD_ANALYSES`] for an arm of `N` joints.
pub fn standard_analyses<const N: usize, const S: usize, const P: usize>()
-> Vec<AttachAnalysis<N, S, P>>
where
    Joints<N>: StateSize<S> + ParamSize<P>,
{
    vec![theorem::Theorem1aAccumulator::attach]
}
