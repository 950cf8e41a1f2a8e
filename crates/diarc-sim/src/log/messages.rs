//! The JSON messages of the log, as borrowed serde structs serialised into one reused buffer
//! (no allocation per message once the buffer has grown). Non-finite numbers become `null`
//! (JSON has no NaN), so a diverged sample still parses. Units: SI (rad, rad/s, Pa, V, N m, kg, m).

use diarc_core::arm::{ArmKinematics, ArmModel};
use nalgebra::{Matrix3, Rotation3, UnitQuaternion};
use serde::Serialize;

use crate::record::Sample;

/// A Foxglove time: whole seconds and nanoseconds (`nsec < 1e9`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Time {
    /// Whole seconds.
    pub sec: u64,
    /// Nanoseconds within the second.
    pub nsec: u32,
}

impl Time {
    /// From nanoseconds since the start of the run.
    pub fn from_nanos(ns: u64) -> Self {
        Self {
            sec: ns / 1_000_000_000,
            nsec: (ns % 1_000_000_000) as u32,
        }
    }
}

/// Simulated time `t` (s) as integer nanoseconds (negative or non-finite times map to 0).
pub fn nanos(t: f64) -> u64 {
    if t.is_finite() && t > 0.0 {
        (t * 1e9).round() as u64
    } else {
        0
    }
}

/// `/arm/state`: the true plant state, reference, error and input.
#[derive(Serialize)]
pub struct ArmState {
    /// Sample time.
    pub timestamp: Time,
    /// Sample time (s), for plotting against a number.
    pub t: f64,
    /// Joint angles (rad).
    pub q: [f64; 3],
    /// Joint rates (rad/s).
    pub q_dot: [f64; 3],
    /// Desired joint angles (rad).
    pub qd: [f64; 3],
    /// Tracking error `z1 = q - qd` (rad).
    pub z1: [f64; 3],
    /// Cap-chamber pressures (Pa).
    pub p_cap: [f64; 3],
    /// Rod-chamber pressures (Pa).
    pub p_rod: [f64; 3],
    /// Valve commands (V).
    pub u: [f64; 3],
    /// Disturbance torques (N m).
    pub disturbance: [f64; 3],
}

/// `/controller/internals`: the controller's internal signals and flags.
#[derive(Serialize)]
pub struct ControllerInternals {
    /// Sample time.
    pub timestamp: Time,
    /// `z2 = q' - qr'` (rad/s).
    pub z2: [f64; 3],
    /// `z3 = PL - PLd` (N).
    pub z3: [f64; 3],
    /// Desired load force `PLd` (N).
    pub pld: [f64; 3],
    /// Robust part of `PLd` (N).
    pub pld_robust: [f64; 3],
    /// Desired load flow `QLd` (m^2/s).
    pub qld: [f64; 3],
    /// Robust part of `QLd` (m^2/s).
    pub qld_robust: [f64; 3],
    /// Valve command before saturation (V).
    pub command_unsaturated: [f64; 3],
    /// A valve command hit the saturation.
    pub saturated: bool,
    /// The parameter projection acted.
    pub projection_active: bool,
    /// The adaptation rate limit acted.
    pub rate_limited: bool,
    /// The controller saw a non-finite input.
    pub non_finite_input: bool,
}

/// `/estimator`: the parameter estimate against the truth and the adaptation gain.
#[derive(Serialize)]
pub struct Estimator {
    /// Sample time.
    pub timestamp: Time,
    /// `theta^ = [mL (kg), Tn1, Tn2, Tn3 (N m)]`.
    pub theta_hat: [f64; 4],
    /// True `theta`.
    pub theta_true: [f64; 4],
    /// `theta^'` (kg/s, N m/s).
    pub theta_hat_rate: [f64; 4],
    /// Smallest eigenvalue of the adaptation gain.
    pub gamma_min_eigenvalue: f64,
    /// Largest eigenvalue of the adaptation gain.
    pub gamma_max_eigenvalue: f64,
    /// Covariance resets so far.
    pub resets: u64,
}

/// One joint of `foxglove.JointStates`.
#[derive(Serialize)]
pub struct JointState<'a> {
    /// URDF joint name.
    pub name: &'a str,
    /// Angle (rad).
    pub position: f64,
    /// Rate (rad/s).
    pub velocity: f64,
}

/// `foxglove.JointStates`.
#[derive(Serialize)]
pub struct JointStates<'a> {
    /// Sample time.
    pub timestamp: Time,
    /// The three joints, base outwards.
    pub joints: [JointState<'a>; 3],
}

/// A translation (m) or the vector part of a quaternion.
#[derive(Serialize, Clone, Copy)]
pub struct Xyz {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

/// A unit quaternion `(x, y, z, w)`.
#[derive(Serialize, Clone, Copy)]
pub struct Quat {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w (scalar part).
    pub w: f64,
}

/// One `foxglove.FrameTransform`: the child frame's pose in the parent frame.
#[derive(Serialize)]
pub struct FrameTransform<'a> {
    /// Sample time.
    pub timestamp: Time,
    /// Parent frame (the URDF base link).
    pub parent_frame_id: &'a str,
    /// Child frame (a URDF link).
    pub child_frame_id: &'a str,
    /// Child origin in the parent frame (m).
    pub translation: Xyz,
    /// Child orientation in the parent frame.
    pub rotation: Quat,
}

/// `foxglove.FrameTransforms`: base -> each moving link, and base -> the payload frame.
#[derive(Serialize)]
pub struct FrameTransforms<'a> {
    /// The transforms.
    pub transforms: [FrameTransform<'a>; 4],
}

impl ArmState {
    /// From a sample.
    pub fn new(s: &Sample, timestamp: Time) -> Self {
        Self {
            timestamp,
            t: s.t,
            q: s.q.into(),
            q_dot: s.q_dot.into(),
            qd: s.qd.into(),
            z1: s.z1.into(),
            p_cap: s.p_cap.into(),
            p_rod: s.p_rod.into(),
            u: s.u.into(),
            disturbance: s.disturbance.into(),
        }
    }
}

impl ControllerInternals {
    /// From a sample.
    pub fn new(s: &Sample, timestamp: Time) -> Self {
        let d = &s.diagnostics;
        Self {
            timestamp,
            z2: d.z2.into(),
            z3: d.z3.into(),
            pld: d.pld.into(),
            pld_robust: d.pld_robust.into(),
            qld: d.qld.into(),
            qld_robust: d.qld_robust.into(),
            command_unsaturated: d.command_unsaturated.into(),
            saturated: d.saturated,
            projection_active: d.projection_active,
            rate_limited: d.rate_limited,
            non_finite_input: d.non_finite_input,
        }
    }
}

impl Estimator {
    /// From a sample.
    pub fn new(s: &Sample, timestamp: Time) -> Self {
        let d = &s.diagnostics;
        Self {
            timestamp,
            theta_hat: d.theta_hat.into(),
            theta_true: s.theta_true.into(),
            theta_hat_rate: d.theta_hat_rate.into(),
            gamma_min_eigenvalue: d.gamma_min_eigenvalue,
            gamma_max_eigenvalue: d.gamma_max_eigenvalue,
            resets: d.resets,
        }
    }
}

impl<'a> JointStates<'a> {
    /// From a sample and the joint names.
    pub fn new(s: &Sample, timestamp: Time, names: [&'a str; 3]) -> Self {
        let joint = |i: usize| JointState {
            name: names[i],
            position: s.q[i],
            velocity: s.q_dot[i],
        };
        Self {
            timestamp,
            joints: [joint(0), joint(1), joint(2)],
        }
    }
}

/// A rotation matrix as a unit quaternion (identity if it is not finite).
fn quaternion(r: &Matrix3<f64>) -> Quat {
    if !r.iter().all(|v| v.is_finite()) {
        return Quat {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0,
        };
    }
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r));
    Quat {
        x: q.i,
        y: q.j,
        z: q.k,
        w: q.w,
    }
}

impl<'a> FrameTransforms<'a> {
    /// The link frames of `arm` at the kinematics `k`; the payload frame keeps the orientation
    /// of the link that carries it.
    pub fn new(arm: &'a ArmModel, k: &ArmKinematics<f64>, timestamp: Time) -> Self {
        let base = arm.base_link.as_str();
        let xyz = |v: &nalgebra::Vector3<f64>| Xyz {
            x: v[0],
            y: v[1],
            z: v[2],
        };
        let link = |i: usize| FrameTransform {
            timestamp,
            parent_frame_id: base,
            child_frame_id: &arm.joints[i].link_name,
            translation: xyz(&k.origin[i]),
            rotation: quaternion(&k.rotation[i]),
        };
        let payload = FrameTransform {
            timestamp,
            parent_frame_id: base,
            child_frame_id: &arm.payload.name,
            translation: xyz(&k.payload),
            rotation: quaternion(&k.rotation[arm.payload.joint]),
        };
        Self {
            transforms: [link(0), link(1), link(2), payload],
        }
    }
}
