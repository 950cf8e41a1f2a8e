//! Rigid-body dynamics of equation (1), `M(q) q'' + C(q, q') q' + G(q) = tau`, with the payload
//! point mass `mL` (kg) entering linearly as in (2). Generic over the scalar, allocation-free.
//!
//! `M = sum_i m_i Jv_i^T Jv_i + Jw_i^T Iw_i Jw_i` (Jv_i: Jacobian of link i's centre of mass,
//! Jw_i: its angular Jacobian, Iw_i: its central inertia in world axes), plus `mL Jp^T Jp`.
//! `C` is the Christoffel-consistent factorisation, so `M' - 2C` is skew-symmetric:
//! `C = sum_i m_i Jv_i^T Jv_i' + Jw_i^T Iw_i Jw_i' + Jw_i^T B_i Jw_i`, with
//! `B_i = 1/2 ([w_i]x Iw_i - Iw_i [w_i]x - [Iw_i w_i]x)`, plus `mL Jp^T Jp'`.
//! `G = -sum_i m_i Jv_i^T g - mL Jp^T g` (g: gravity vector, m/s^2).

use nalgebra::{Matrix3, Vector3};

use super::determinant::{adjugate, determinant};
use super::kinematics::{
    ArmKinematics, angular_jacobian, angular_jacobian_dot, angular_velocities, forward_kinematics,
    payload_jacobian, point_jacobian, point_jacobian_dot,
};
use super::model::ArmModel;
use crate::scalar::Scalar;

/// `Mc`: the mass matrix of the links alone (kg m^2).
pub(crate) fn link_mass_matrix<T: Scalar>(model: &ArmModel, kin: &ArmKinematics<T>) -> Matrix3<T> {
    let mut m = Matrix3::zeros();
    for i in 0..3 {
        let jv = point_jacobian(kin, &kin.com[i], i);
        let jw = angular_jacobian(kin, i);
        m += jv.tr_mul(&jv) * T::c(model.joints[i].link.mass)
            + jw.tr_mul(&(kin.inertia_world[i] * jw));
    }
    m
}

/// `ML = Jp^T Jp`: the mass matrix per kilogram of payload (m^2).
pub(crate) fn payload_mass_matrix<T: Scalar>(
    model: &ArmModel,
    kin: &ArmKinematics<T>,
) -> Matrix3<T> {
    let jp = payload_jacobian(model, kin);
    jp.tr_mul(&jp)
}

/// `Gc`: gravity torque of the links alone (N m).
pub(crate) fn link_gravity<T: Scalar>(model: &ArmModel, kin: &ArmKinematics<T>) -> Vector3<T> {
    let g: Vector3<T> = model.gravity.map(T::c);
    let mut out = Vector3::zeros();
    for i in 0..3 {
        let jv = point_jacobian(kin, &kin.com[i], i);
        out -= jv.tr_mul(&g) * T::c(model.joints[i].link.mass);
    }
    out
}

/// `GL = -Jp^T g`: gravity torque per kilogram of payload (N m/kg).
pub(crate) fn payload_gravity<T: Scalar>(model: &ArmModel, kin: &ArmKinematics<T>) -> Vector3<T> {
    let g: Vector3<T> = model.gravity.map(T::c);
    -payload_jacobian(model, kin).tr_mul(&g)
}

/// `Cc`: the Christoffel-consistent Coriolis/centrifugal matrix of the links (kg m^2/s).
pub(crate) fn link_coriolis<T: Scalar>(
    model: &ArmModel,
    kin: &ArmKinematics<T>,
    qd: &Vector3<T>,
) -> Matrix3<T> {
    let omega = angular_velocities(kin, qd);
    let half = T::c(0.5);
    let mut c = Matrix3::zeros();
    for i in 0..3 {
        let jv = point_jacobian(kin, &kin.com[i], i);
        let jv_dot = point_jacobian_dot(kin, &omega, &kin.com[i], i, qd);
        let jw = angular_jacobian(kin, i);
        let jw_dot = angular_jacobian_dot(kin, &omega, i);
        let iw = kin.inertia_world[i];
        let w = omega[i].cross_matrix();
        let b = (w * iw - iw * w - (iw * omega[i]).cross_matrix()) * half;
        c += jv.tr_mul(&jv_dot) * T::c(model.joints[i].link.mass)
            + jw.tr_mul(&(iw * jw_dot + b * jw));
    }
    c
}

/// `CL = Jp^T Jp'`: the Coriolis matrix per kilogram of payload (m^2/s).
pub(crate) fn payload_coriolis<T: Scalar>(
    model: &ArmModel,
    kin: &ArmKinematics<T>,
    qd: &Vector3<T>,
) -> Matrix3<T> {
    let omega = angular_velocities(kin, qd);
    let carrier = model.payload.joint;
    let jp = point_jacobian(kin, &kin.payload, carrier);
    jp.tr_mul(&point_jacobian_dot(kin, &omega, &kin.payload, carrier, qd))
}

/// The joint-space mass matrix `M(q) = Mc + mL ML` (kg m^2) at `q` (rad), payload `mL` (kg).
pub fn mass_matrix<T: Scalar>(model: &ArmModel, q: &Vector3<T>, payload_mass: T) -> Matrix3<T> {
    let kin = forward_kinematics(model, q);
    link_mass_matrix(model, &kin) + payload_mass_matrix(model, &kin) * payload_mass
}

/// The Christoffel-consistent Coriolis matrix `C(q, q') = Cc + mL CL` (kg m^2/s).
pub fn coriolis_matrix<T: Scalar>(
    model: &ArmModel,
    q: &Vector3<T>,
    qd: &Vector3<T>,
    payload_mass: T,
) -> Matrix3<T> {
    let kin = forward_kinematics(model, q);
    link_coriolis(model, &kin, qd) + payload_coriolis(model, &kin, qd) * payload_mass
}

/// The gravity torque `G(q) = Gc + mL GL` (N m): the torque that holds the arm still.
pub fn gravity_torque<T: Scalar>(model: &ArmModel, q: &Vector3<T>, payload_mass: T) -> Vector3<T> {
    let kin = forward_kinematics(model, q);
    link_gravity(model, &kin) + payload_gravity(model, &kin) * payload_mass
}

/// Bias torque `C(q, q') q' + G(q)` (N m), computed without forming `C`.
pub fn nonlinear_effects<T: Scalar>(
    model: &ArmModel,
    q: &Vector3<T>,
    qd: &Vector3<T>,
    payload_mass: T,
) -> Vector3<T> {
    let kin = forward_kinematics(model, q);
    nonlinear_effects_at(model, &kin, qd, payload_mass)
}

/// [`nonlinear_effects`] from precomputed kinematics: sum over bodies of
/// `Jv^T m (a_c - g) + Jw^T (Iw Jw' q' + w x Iw w)`, with `a_c = Jv' q'`.
pub(crate) fn nonlinear_effects_at<T: Scalar>(
    model: &ArmModel,
    kin: &ArmKinematics<T>,
    qd: &Vector3<T>,
    payload_mass: T,
) -> Vector3<T> {
    let omega = angular_velocities(kin, qd);
    let g: Vector3<T> = model.gravity.map(T::c);
    let mut h = Vector3::zeros();
    for i in 0..3 {
        let jv = point_jacobian(kin, &kin.com[i], i);
        let acc = point_jacobian_dot(kin, &omega, &kin.com[i], i, qd) * qd;
        let jw = angular_jacobian(kin, i);
        let iw = kin.inertia_world[i];
        let alpha = angular_jacobian_dot(kin, &omega, i) * qd;
        h += jv.tr_mul(&(acc - g)) * T::c(model.joints[i].link.mass)
            + jw.tr_mul(&(iw * alpha + omega[i].cross(&(iw * omega[i]))));
    }
    let carrier = model.payload.joint;
    let jp = point_jacobian(kin, &kin.payload, carrier);
    let acc = point_jacobian_dot(kin, &omega, &kin.payload, carrier, qd) * qd;
    h + jp.tr_mul(&(acc - g)) * payload_mass
}

/// Forward dynamics `q'' = M^-1 (tau - C q' - G)` (rad/s^2) for joint torques `tau` (N m),
/// using `M^-1 = adj(M)/|M|` (equation (3)).
pub fn forward_dynamics<T: Scalar>(
    model: &ArmModel,
    q: &Vector3<T>,
    qd: &Vector3<T>,
    tau: &Vector3<T>,
    payload_mass: T,
) -> Vector3<T> {
    let kin = forward_kinematics(model, q);
    let m = link_mass_matrix(model, &kin) + payload_mass_matrix(model, &kin) * payload_mass;
    let rhs = tau - nonlinear_effects_at(model, &kin, qd, payload_mass);
    adjugate(&m) * rhs / determinant(&m)
}

/// Inverse dynamics `tau = M q'' + C q' + G` (N m) for accelerations `qdd` (rad/s^2).
pub fn inverse_dynamics<T: Scalar>(
    model: &ArmModel,
    q: &Vector3<T>,
    qd: &Vector3<T>,
    qdd: &Vector3<T>,
    payload_mass: T,
) -> Vector3<T> {
    let kin = forward_kinematics(model, q);
    let m = link_mass_matrix(model, &kin) + payload_mass_matrix(model, &kin) * payload_mass;
    m * qdd + nonlinear_effects_at(model, &kin, qd, payload_mass)
}
