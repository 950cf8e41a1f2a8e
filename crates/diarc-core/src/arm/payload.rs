//! The payload split of equation (2): every dynamics term as a link part plus the payload mass
//! `mL` (kg) times a per-kilogram part, computed in one kinematics pass.

use nalgebra::{Matrix3, Vector3};

use super::dynamics::{
    link_coriolis, link_gravity, link_mass_matrix, payload_coriolis, payload_gravity,
    payload_mass_matrix,
};
use super::kinematics::{ArmKinematics, forward_kinematics, velocity_kinematics};
use super::model::ArmModel;
use crate::scalar::Scalar;

/// `M = mc + mL ml`, `C = cc + mL cl`, `G = gc + mL gl` at one `(q, q')`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PayloadSplit<T: Scalar = f64> {
    /// `Mc`: link mass matrix (kg m^2).
    pub mc: Matrix3<T>,
    /// `ML = Jp^T Jp` (m^2).
    pub ml: Matrix3<T>,
    /// `Cc`: link Coriolis matrix (kg m^2/s).
    pub cc: Matrix3<T>,
    /// `CL = Jp^T Jp'` (m^2/s).
    pub cl: Matrix3<T>,
    /// `Gc`: link gravity torque (N m).
    pub gc: Vector3<T>,
    /// `GL = -Jp^T g` (N m/kg).
    pub gl: Vector3<T>,
}

impl<T: Scalar> PayloadSplit<T> {
    /// `M` at payload mass `mL` (kg).
    pub fn mass_matrix(&self, payload_mass: T) -> Matrix3<T> {
        self.mc + self.ml * payload_mass
    }
    /// `C` at payload mass `mL` (kg).
    pub fn coriolis_matrix(&self, payload_mass: T) -> Matrix3<T> {
        self.cc + self.cl * payload_mass
    }
    /// `G` at payload mass `mL` (kg).
    pub fn gravity(&self, payload_mass: T) -> Vector3<T> {
        self.gc + self.gl * payload_mass
    }
}

/// Compute the payload split at `q` (rad), `qd` (rad/s).
pub fn payload_split<T: Scalar>(
    model: &ArmModel,
    q: &Vector3<T>,
    qd: &Vector3<T>,
) -> PayloadSplit<T> {
    payload_split_with_kinematics(model, q, qd).0
}

/// `(Cc, CL)` at the kinematics `kin` and joint rates `qd` (rad/s): both linear in `qd`.
pub(crate) fn coriolis_split<T: Scalar>(
    model: &ArmModel,
    kin: &ArmKinematics<T>,
    qd: &Vector3<T>,
) -> (Matrix3<T>, Matrix3<T>) {
    let vk = velocity_kinematics(model, kin, qd);
    (link_coriolis(model, kin, &vk), payload_coriolis(&vk))
}

/// [`payload_split`] and the forward kinematics it was computed from.
pub(crate) fn payload_split_with_kinematics<T: Scalar>(
    model: &ArmModel,
    q: &Vector3<T>,
    qd: &Vector3<T>,
) -> (PayloadSplit<T>, ArmKinematics<T>) {
    let kin = forward_kinematics(model, q);
    let vk = velocity_kinematics(model, &kin, qd);
    let split = PayloadSplit {
        mc: link_mass_matrix(model, &kin, &vk.jv),
        ml: payload_mass_matrix(&vk.jp),
        cc: link_coriolis(model, &kin, &vk),
        cl: payload_coriolis(&vk),
        gc: link_gravity(model, &kin),
        gl: payload_gravity(model, &vk.jp),
    };
    (split, kin)
}
