//! The controller side of diarc: reference trajectories, the adaptation tools (11)-(12), and the
//! parameter estimator (34)-(37).
//!
//! * [`trajectory`]: `qd(t)` with qd', qd'', qd''' (the pulse train through `w^3/(s+w)^3`, quintic,
//!   sinusoid, cubic spline through samples).
//! * [`projection`]: the discontinuous projection (11) onto the parameter box with a full `Gamma`.
//! * [`rate_limit`]: the norm saturation (12) of the adaptation rate, in a scaled norm.
//! * [`regression`]: the filtered regression (35)-(36) `y = Psi^T theta` without acceleration.
//! * [`instrument`]: the instrumental variable that removes the closed-loop noise bias of (37).
//! * [`least_squares`]: the recursive least squares (37) with forgetting, covariance resetting,
//!   freezing, scaling, rate limit and projection.
//! * [`static_start`]: the start of `theta^` from the holding pressures at rest.
//!
//! Everything on the control step is allocation-free and cannot fail; it reports its health as
//! data (projection active, rate limited, frozen, resets).

pub mod diarc;
pub mod friction;
pub mod instrument;
pub mod interface;
pub mod least_squares;
pub mod pid;
pub mod projection;
pub mod rate_limit;
pub mod regression;
pub mod serde_array;
pub(crate) mod serde_matrix;
pub mod settings;
pub mod static_start;
#[cfg(test)]
pub(crate) mod test_chain;
pub mod trajectory;

pub use diarc::{DiarcController, DiarcGains, GradientSettings};
pub use instrument::Instrument;
pub use interface::{ControlDiagnostics, ControlOutput, Controller, Measurement};
pub use least_squares::{EstimatorDiagnostics, LeastSquares, LeastSquaresSettings};
pub use pid::{PidController, PidGains};
pub use projection::{ParamBox, ProjectedRate, project};
pub use rate_limit::{SaturatedRate, saturate_rate};
pub use regression::{
    FilterHold, FilteredRegressor, RegressionInputs, RegressionSettings, Regressor,
};
pub use settings::{AnyController, ControllerKind, ControllerSettings};
pub use static_start::EstimateStart;
pub use trajectory::{
    PulseTrain, Quintic, Reference, SampledTrajectory, Sinusoid, SplineBoundary, Trajectory,
};
