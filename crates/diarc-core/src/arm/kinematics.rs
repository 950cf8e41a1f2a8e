//! Forward kinematics of the chain, in the base frame: joint frames, axes, centres of mass,
//! the payload point and their Jacobians. Generic over the scalar, allocation-free.

use nalgebra::{Matrix3, Vector3};

use super::model::ArmModel;
use crate::scalar::Scalar;

/// Positions and orientations of every body at one configuration `q` (rad), base frame.
#[derive(Debug, Clone, Copy)]
pub struct ArmKinematics<T: Scalar> {
    /// World rotation of each joint (link) frame.
    pub rotation: [Matrix3<T>; 3],
    /// World position of each joint origin (m).
    pub origin: [Vector3<T>; 3],
    /// World unit axis of each joint.
    pub axis: [Vector3<T>; 3],
    /// World position of each link's centre of mass (m).
    pub com: [Vector3<T>; 3],
    /// Each link's inertia about its centre of mass in world axes (kg m^2): `R I R^T`.
    pub inertia_world: [Matrix3<T>; 3],
    /// World position of the payload point (m).
    pub payload: Vector3<T>,
}

/// Rotation by `angle` (rad) about the unit `axis` (Rodrigues' formula,
/// `R = c I + s [a]x + (1 - c) a a^T`).
#[inline(always)]
fn axis_angle<T: Scalar>(axis: &Vector3<T>, angle: T) -> Matrix3<T> {
    let (s, c) = angle.sin_cos();
    let k = axis.cross_matrix() * s;
    let mut r = axis * axis.transpose() * (T::one() - c) + k;
    r[(0, 0)] += c;
    r[(1, 1)] += c;
    r[(2, 2)] += c;
    r
}

/// Forward kinematics at joint angles `q` (rad).
pub fn forward_kinematics<T: Scalar>(model: &ArmModel, q: &Vector3<T>) -> ArmKinematics<T> {
    let mut rotation = [Matrix3::identity(); 3];
    let mut origin = [Vector3::zeros(); 3];
    let mut axis = [Vector3::zeros(); 3];
    let mut com = [Vector3::zeros(); 3];
    let mut inertia_world = [Matrix3::zeros(); 3];
    let mut r_prev: Matrix3<T> = Matrix3::identity();
    let mut p_prev: Vector3<T> = Vector3::zeros();
    for (i, joint) in model.joints.iter().enumerate() {
        let r0: Matrix3<T> = joint.origin_rotation.map(T::c);
        let local_axis: Vector3<T> = joint.axis.map(T::c);
        let o = p_prev + r_prev * joint.origin_translation.map(T::c);
        let r_fixed = r_prev * r0;
        let r = r_fixed * axis_angle(&local_axis, q[i]);
        axis[i] = r_fixed * local_axis;
        origin[i] = o;
        rotation[i] = r;
        com[i] = o + r * joint.link.com.map(T::c);
        inertia_world[i] = r * joint.link.inertia.map(T::c) * r.transpose();
        r_prev = r;
        p_prev = o;
    }
    let carrier = model.payload.joint;
    let payload = origin[carrier] + rotation[carrier] * model.payload.offset.map(T::c);
    ArmKinematics {
        rotation,
        origin,
        axis,
        com,
        inertia_world,
        payload,
    }
}

/// Linear-velocity Jacobian (3 x 3, m/rad) of a point `p` rigidly carried by joint `carrier`:
/// column `j` is `z_j x (p - o_j)` for `j <= carrier`, zero beyond.
#[inline]
pub fn point_jacobian<T: Scalar>(
    kin: &ArmKinematics<T>,
    p: &Vector3<T>,
    carrier: usize,
) -> Matrix3<T> {
    let mut jac = Matrix3::zeros();
    for j in 0..=carrier {
        jac.set_column(j, &kin.axis[j].cross(&(p - kin.origin[j])));
    }
    jac
}

/// Angular-velocity Jacobian (3 x 3, 1) of the body moved by joint `carrier`.
#[inline]
pub fn angular_jacobian<T: Scalar>(kin: &ArmKinematics<T>, carrier: usize) -> Matrix3<T> {
    let mut jac = Matrix3::zeros();
    for j in 0..=carrier {
        jac.set_column(j, &kin.axis[j]);
    }
    jac
}

/// The payload point's Jacobian `Jp = dp/dq` (m/rad), as in equation (2).
pub fn payload_jacobian<T: Scalar>(model: &ArmModel, kin: &ArmKinematics<T>) -> Matrix3<T> {
    point_jacobian(kin, &kin.payload, model.payload.joint)
}

/// Velocity (m/s) of a point `p` carried by joint `carrier`, given joint rates `qd` (rad/s).
#[inline]
pub fn point_velocity<T: Scalar>(
    kin: &ArmKinematics<T>,
    p: &Vector3<T>,
    carrier: usize,
    qd: &Vector3<T>,
) -> Vector3<T> {
    let mut v = Vector3::zeros();
    for j in 0..=carrier {
        v += kin.axis[j].cross(&(p - kin.origin[j])) * qd[j];
    }
    v
}

/// Angular velocity (rad/s) of each joint frame, world axes.
#[inline]
pub(crate) fn angular_velocities<T: Scalar>(
    kin: &ArmKinematics<T>,
    qd: &Vector3<T>,
) -> [Vector3<T>; 3] {
    let mut w = [Vector3::zeros(); 3];
    let mut acc = Vector3::zeros();
    for j in 0..3 {
        acc += kin.axis[j] * qd[j];
        w[j] = acc;
    }
    w
}

/// Time derivative of [`point_jacobian`] along joint rates `qd` (rad/s): column `j` is
/// `(w_j x z_j) x (p - o_j) + z_j x (p' - o_j')`, with `w_j` the angular velocity of the frame
/// that carries axis `j` (the joint's own rate adds nothing since `z_j x z_j = 0`).
pub(crate) fn point_jacobian_dot<T: Scalar>(
    kin: &ArmKinematics<T>,
    omega: &[Vector3<T>; 3],
    p: &Vector3<T>,
    carrier: usize,
    qd: &Vector3<T>,
) -> Matrix3<T> {
    let p_dot = point_velocity(kin, p, carrier, qd);
    let mut jac = Matrix3::zeros();
    for j in 0..=carrier {
        let z_dot = omega[j].cross(&kin.axis[j]);
        let o_dot = if j == 0 {
            Vector3::zeros()
        } else {
            point_velocity(kin, &kin.origin[j], j - 1, qd)
        };
        jac.set_column(
            j,
            &(z_dot.cross(&(p - kin.origin[j])) + kin.axis[j].cross(&(p_dot - o_dot))),
        );
    }
    jac
}

/// Time derivative of [`angular_jacobian`]: column `j` is `w_j x z_j`.
pub(crate) fn angular_jacobian_dot<T: Scalar>(
    kin: &ArmKinematics<T>,
    omega: &[Vector3<T>; 3],
    carrier: usize,
) -> Matrix3<T> {
    let mut jac = Matrix3::zeros();
    for j in 0..=carrier {
        jac.set_column(j, &omega[j].cross(&kin.axis[j]));
    }
    jac
}
