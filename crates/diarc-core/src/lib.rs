//! # diarc-core
//!
//! Pure numerics for the integrated direct/indirect adaptive robust controller (DIARC) of
//! Mohanty & Yao, "Integrated direct/indirect adaptive robust control of multi-DOF hydraulic
//! robotic arms" (IMECE2007-41891), for a 3-DOF swing/boom/stick arm driven by three single-rod
//! hydraulic cylinders.
//!
//! * [`arm`]: the rigid arm, loaded from URDF, with `M(q)`, `C(q, q')`, `G(q)` split linearly in the
//!   payload mass (equation (2)) and the determinant/adjugate parametrisation of `M` (3)-(4).
//! * [`hydraulics`]: cylinder kinematics, valve orifice flows and chamber pressure dynamics (5)-(8).
//! * [`plant`]: the full plant state `(q, q', P1, P2)` and its derivative, allocation-free.
//! * [`control`]: projection (11), rate limit (12), filtered regression and recursive least squares
//!   (35)-(37), reference trajectories and the backstepping DIARC law (13)-(33) with baselines.
//!
//! Units are SI throughout: rad, rad/s, m, kg, N, N m, Pa, m^3, m^3/s, s; the valve command is
//! in volts.
//!
//! Setup returns typed errors ([`ModelError`]); nothing on the control step allocates or fails.
//!
//! ```
//! use diarc_core::JointVector;
//! use diarc_core::arm::{ArmModel, mass_matrix};
//!
//! // The paper's arm (docs/model.md) carrying its 20 kg payload, in a pose of the trajectory.
//! let arm = ArmModel::default_arm();
//! let q = JointVector::new(0.1, 0.35, -1.4); // rad
//! let m = mass_matrix(&arm, &q, 20.0); // kg m^2
//!
//! // The stick's diagonal entry in closed form from the paper's stick mass m3 (kg) and
//! // length l3 (m): a slender rod about its end plus the point payload at its tip.
//! let (m3, l3, ml) = (19.68_f64, 0.8001_f64, 20.0_f64);
//! let m33 = m3 * l3 * l3 / 12.0 + m3 * (l3 / 2.0).powi(2) + ml * l3 * l3;
//! assert!((m[(2, 2)] - m33).abs() < 1e-12 * m33);
//! // The swing axis is vertical, so the swing does not couple to the boom or the stick.
//! assert!(m[(0, 1)].abs() < 1e-12 && m[(0, 2)].abs() < 1e-12);
//! // Symmetric positive definite.
//! assert!((m - m.transpose()).norm() < 1e-12 * m.norm());
//! assert!(m.cholesky().is_some());
//! ```

// Index loops over joints read like the equations they implement.
#![allow(clippy::needless_range_loop)]

pub mod arm;
pub mod control;
pub mod eigen;
pub mod error;
pub mod hydraulics;
pub mod plant;
/// The fuzz property of the hydraulics file's four-bar fields (cargo feature `testing`).
#[cfg(any(test, feature = "testing"))]
pub mod properties;
pub mod scalar;
pub mod sizes;
pub mod spd;

pub use error::ModelError;

/// Number of joints (and cylinders) of the paper's arm: swing, boom, stick.
pub const N_JOINTS: usize = 3;
/// The largest joint count an arm may have ([`arm::ArmModel<N>`] for `N` in `1..=MAX_JOINTS`).
pub const MAX_JOINTS: usize = 6;
/// Number of unknown parameters `theta = [mL, Tn1, Tn2, Tn3]` of the design model (9)-(10).
pub const N_PARAMS: usize = 4;

/// A joint-space vector `[swing, boom, stick]` (rad, rad/s, N m, ... as documented at each use).
pub type JointVector<T = f64> = nalgebra::Vector3<T>;
/// A joint-space 3x3 matrix (mass matrix in kg m^2, Coriolis matrix in kg m^2/s, ...).
pub type JointMatrix<T = f64> = nalgebra::Matrix3<T>;
/// The parameter vector `theta = [mL (kg), Tn1, Tn2, Tn3 (N m)]`.
pub type ParamVector<T = f64> = nalgebra::Vector4<T>;
/// A 4x4 matrix over the parameters (adaptation gain / covariance `Gamma`).
pub type ParamMatrix<T = f64> = nalgebra::Matrix4<T>;
