//! Forward kinematics of the chain, in the base frame: joint frames, axes, centres of mass,
//! the payload point and their Jacobians. Generic over the scalar, allocation-free.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use super::model::{ArmModel, JointFrame};
use crate::scalar::{Scalar, mat_const_mat, mat_const_vec};

/// Positions and orientations of every body of an `N`-joint chain at one configuration `q`
/// (rad), base frame.
#[derive(Debug, Clone, Copy)]
pub struct ArmKinematics<T: Scalar, const N: usize = 3> {
    /// World rotation of each joint (link) frame.
    pub rotation: [Matrix3<T>; N],
    /// World position of each joint origin (m).
    pub origin: [Vector3<T>; N],
    /// World unit axis of each joint.
    pub axis: [Vector3<T>; N],
    /// World position of each link's centre of mass (m).
    pub com: [Vector3<T>; N],
    /// Each link's inertia about its centre of mass in world axes (kg m^2): `R I R^T`.
    pub inertia_world: [Matrix3<T>; N],
    /// World position of the payload point (m).
    pub payload: Vector3<T>,
}

/// `R I R^T` (kg m^2) for a symmetric `I`: the upper triangle of `(R I) R^T`, mirrored.
#[inline(always)]
fn rotate_inertia<T: Scalar>(r: &Matrix3<T>, inertia: &Matrix3<f64>) -> Matrix3<T> {
    let ri = mat_const_mat(r, inertia);
    let mut out = Matrix3::zeros();
    for k in 0..3 {
        for j in 0..=k {
            let v = ri.row(j).dot(&r.row(k));
            out[(j, k)] = v;
            out[(k, j)] = v;
        }
    }
    out
}

/// Sines and cosines of the `N` joint angles (dimensionless): computed once per state and
/// shared by the chain kinematics and the cylinder kinematics.
#[derive(Debug, Clone, Copy)]
pub struct JointTrig<T: Scalar, const N: usize = 3> {
    /// `sin q_i`.
    pub sin: SVector<T, N>,
    /// `cos q_i`.
    pub cos: SVector<T, N>,
}

impl<T: Scalar, const N: usize> JointTrig<T, N> {
    /// `sin_cos` of each joint angle `q` (rad).
    #[inline(always)]
    pub fn new(q: &SVector<T, N>) -> Self {
        let (mut sin, mut cos) = (SVector::zeros(), SVector::zeros());
        for i in 0..N {
            (sin[i], cos[i]) = q[i].sin_cos();
        }
        Self { sin, cos }
    }
}

/// Forward kinematics at joint angles `q` (rad).
#[inline]
pub fn forward_kinematics<T: Scalar, const N: usize>(
    model: &ArmModel<N>,
    q: &SVector<T, N>,
) -> ArmKinematics<T, N> {
    chain_kinematics::<T, N, true>(model, &JointTrig::new(q))
}

/// Forward kinematics from the joint angles' sines and cosines.
#[inline(always)]
pub fn forward_kinematics_from_trig<T: Scalar, const N: usize>(
    model: &ArmModel<N>,
    trig: &JointTrig<T, N>,
) -> ArmKinematics<T, N> {
    chain_kinematics::<T, N, true>(model, trig)
}

/// Forward kinematics without the world inertias (left zero): enough for gravity and Jacobians.
#[inline]
pub(crate) fn position_kinematics<T: Scalar, const N: usize>(
    model: &ArmModel<N>,
    q: &SVector<T, N>,
) -> ArmKinematics<T, N> {
    chain_kinematics::<T, N, false>(model, &JointTrig::new(q))
}

/// Kinematics from the model's cached frame constants, or (if a joint's public data was
/// changed since the model was built) from freshly computed ones.
#[inline(always)]
fn chain_kinematics<T: Scalar, const N: usize, const INERTIA: bool>(
    model: &ArmModel<N>,
    trig: &JointTrig<T, N>,
) -> ArmKinematics<T, N> {
    // One call of the walk in either case, so its result is built in place (two calls, one
    // per branch, made the compiler copy the 672-byte f64 result out).
    let fresh;
    let frames = if model.frames_current() {
        &model.frames
    } else {
        fresh = stale_frames(model);
        &fresh
    };
    chain_walk::<T, N, INERTIA>(model, frames, trig)
}

#[cold]
#[inline(never)]
fn stale_frames<const N: usize>(model: &ArmModel<N>) -> [JointFrame; N] {
    JointFrame::for_joints(&model.joints)
}

/// The chain walk. Each joint's rotation relative to its parent is
/// `R0 Rot(a, q) = R0 + sin q (R0 [a]x) + (1 - cos q) (R0 [a]x^2)` (Rodrigues, unit `a`) from
/// the [`JointFrame`] constants; the base frame is the identity, so joint 0 needs no product.
#[inline(always)]
fn chain_walk<T: Scalar, const N: usize, const INERTIA: bool>(
    model: &ArmModel<N>,
    frames: &[JointFrame; N],
    trig: &JointTrig<T, N>,
) -> ArmKinematics<T, N> {
    let mut kin = ArmKinematics {
        rotation: [Matrix3::zeros(); N],
        origin: [Vector3::zeros(); N],
        axis: [Vector3::zeros(); N],
        com: [Vector3::zeros(); N],
        inertia_world: [Matrix3::zeros(); N],
        payload: Vector3::zeros(),
    };
    let (mut parent_rotation, mut parent_origin) =
        (Matrix3::<T>::identity(), Vector3::<T>::zeros());
    for i in 0..N {
        let (joint, frame) = (&model.joints[i], &frames[i]);
        let (s, c) = (trig.sin[i], trig.cos[i]);
        let v = T::one() - c;
        let local: Matrix3<T> = Matrix3::from_fn(|r, k| {
            T::c(frame.rotation[(r, k)])
                + s.times(frame.sin_part[(r, k)])
                + v.times(frame.versine_part[(r, k)])
        });
        let (t, a) = (&joint.origin_translation, &frame.parent_axis);
        // The parent's rotation and origin come from locals, not from `kin` (reading back what
        // was just stored).
        let (rotation, origin, axis) = if i == 0 {
            (local, t.map(T::c), a.map(T::c))
        } else {
            (
                parent_rotation * local,
                parent_origin + mat_const_vec(&parent_rotation, t),
                mat_const_vec(&parent_rotation, a),
            )
        };
        kin.rotation[i] = rotation;
        kin.origin[i] = origin;
        kin.axis[i] = axis;
        kin.com[i] = origin + mat_const_vec(&rotation, &joint.link.com);
        if INERTIA {
            kin.inertia_world[i] = rotate_inertia(&rotation, &joint.link.inertia);
        }
        (parent_rotation, parent_origin) = (rotation, origin);
    }
    let carrier = model.payload.joint;
    kin.payload =
        kin.origin[carrier] + mat_const_vec(&kin.rotation[carrier], &model.payload.offset);
    kin
}

/// Linear-velocity Jacobian (3 x N, m/rad) of a point `p` rigidly carried by joint `carrier`:
/// column `j` is `z_j x (p - o_j)` for `j <= carrier`, zero beyond.
#[inline(always)]
pub fn point_jacobian<T: Scalar, const N: usize>(
    kin: &ArmKinematics<T, N>,
    p: &Vector3<T>,
    carrier: usize,
) -> SMatrix<T, 3, N> {
    let mut jac = SMatrix::<T, 3, N>::zeros();
    for j in 0..=carrier {
        jac.set_column(j, &kin.axis[j].cross(&(p - kin.origin[j])));
    }
    jac
}

/// The payload point's Jacobian `Jp = dp/dq` (m/rad), as in equation (2).
pub fn payload_jacobian<T: Scalar, const N: usize>(
    model: &ArmModel<N>,
    kin: &ArmKinematics<T, N>,
) -> SMatrix<T, 3, N> {
    point_jacobian(kin, &kin.payload, model.payload.joint)
}

/// Velocity (m/s) of a point `p` carried by joint `carrier`, given joint rates `qd` (rad/s).
#[inline]
pub fn point_velocity<T: Scalar, const N: usize>(
    kin: &ArmKinematics<T, N>,
    p: &Vector3<T>,
    carrier: usize,
    qd: &SVector<T, N>,
) -> Vector3<T> {
    let mut v = Vector3::zeros();
    for j in 0..=carrier {
        v += kin.axis[j].cross(&(p - kin.origin[j])) * qd[j];
    }
    v
}

/// Angular velocity (rad/s) of each joint frame, world axes: `w_i = sum_{j <= i} z_j q'_j`.
#[inline]
pub(crate) fn angular_velocities<T: Scalar, const N: usize>(
    kin: &ArmKinematics<T, N>,
    qd: &SVector<T, N>,
) -> [Vector3<T>; N] {
    let mut w = [Vector3::zeros(); N];
    let mut acc = Vector3::zeros();
    for j in 0..N {
        acc += kin.axis[j] * qd[j];
        w[j] = acc;
    }
    w
}

/// Velocity (m/s) of each joint origin, from the body angular velocities `omega` (rad/s):
/// `o_j' = o_{j-1}' + w_{j-1} x (o_j - o_{j-1})`, the base joint's origin fixed.
#[inline(always)]
pub(crate) fn origin_rates<T: Scalar, const N: usize>(
    kin: &ArmKinematics<T, N>,
    omega: &[Vector3<T>; N],
) -> [Vector3<T>; N] {
    let mut origin_rate = [Vector3::zeros(); N];
    for j in 1..N {
        origin_rate[j] =
            origin_rate[j - 1] + omega[j - 1].cross(&(kin.origin[j] - kin.origin[j - 1]));
    }
    origin_rate
}

/// Jacobians of the `N` centres of mass and of the payload point, with their time
/// derivatives along `q'`, from one O(n) velocity pass shared by `M`, `C` and `G`.
///
/// Column `j <= i` of `Jv_i` is `z_j x (c_i - o_j)` (m/rad); of `Jv_i'` it is
/// `(w_j x z_j) x (c_i - o_j) + z_j x (c_i' - o_j')` (m/(rad s)), with the origin velocities
/// `o_j' = o_{j-1}' + w_{j-1} x (o_j - o_{j-1})` and `c_i' = o_i' + w_i x (c_i - o_i)` (m/s).
/// The angular Jacobian `Jw_i` has columns `z_j`, its derivative `w_j x z_j`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct VelocityKinematics<T: Scalar, const N: usize = 3> {
    /// Angular velocity of each body (rad/s).
    pub omega: [Vector3<T>; N],
    /// `w_j x z_j`: rate of each world joint axis (1/s).
    pub axis_rate: [Vector3<T>; N],
    /// Centre-of-mass Jacobians `Jv_i` (3 x N, m/rad).
    pub jv: [SMatrix<T, 3, N>; N],
    /// Their time derivatives `Jv_i'` (m/(rad s)).
    pub jv_dot: [SMatrix<T, 3, N>; N],
    /// Payload Jacobian `Jp` (m/rad).
    pub jp: SMatrix<T, 3, N>,
    /// Its time derivative `Jp'` (m/(rad s)).
    pub jp_dot: SMatrix<T, 3, N>,
}

/// The point Jacobians alone (no rates): COMs and payload, m/rad.
#[inline(always)]
pub(crate) fn point_jacobians<T: Scalar, const N: usize>(
    model: &ArmModel<N>,
    kin: &ArmKinematics<T, N>,
) -> ([SMatrix<T, 3, N>; N], SMatrix<T, 3, N>) {
    let mut jv = [SMatrix::zeros(); N];
    for (i, jac) in jv.iter_mut().enumerate() {
        *jac = point_jacobian(kin, &kin.com[i], i);
    }
    (jv, payload_jacobian(model, kin))
}

/// One velocity-kinematics pass at joint rates `qd` (rad/s), see [`VelocityKinematics`].
pub(crate) fn velocity_kinematics<T: Scalar, const N: usize>(
    model: &ArmModel<N>,
    kin: &ArmKinematics<T, N>,
    qd: &SVector<T, N>,
) -> VelocityKinematics<T, N> {
    let omega = angular_velocities(kin, qd);
    let origin_rate = origin_rates(kin, &omega);
    velocity_kinematics_from_rates(model, kin, &omega, &origin_rate)
}

/// [`velocity_kinematics`] from the body angular velocities `omega` (rad/s) and the joint
/// origins' velocities `origin_rate` (m/s) along the same joint rates, when the caller has
/// them already.
pub(crate) fn velocity_kinematics_from_rates<T: Scalar, const N: usize>(
    model: &ArmModel<N>,
    kin: &ArmKinematics<T, N>,
    omega: &[Vector3<T>; N],
    origin_rate: &[Vector3<T>; N],
) -> VelocityKinematics<T, N> {
    let omega = *omega;
    let mut axis_rate = [Vector3::zeros(); N];
    for j in 0..N {
        axis_rate[j] = omega[j].cross(&kin.axis[j]);
    }
    let mut out = VelocityKinematics {
        omega,
        axis_rate,
        jv: [SMatrix::zeros(); N],
        jv_dot: [SMatrix::zeros(); N],
        jp: SMatrix::zeros(),
        jp_dot: SMatrix::zeros(),
    };
    // Each point's Jacobian and its rate are written in place (zero columns beyond `carrier`
    // stay zero), not returned: for dual numbers a returned pair is a 288-byte copy.
    let rates = (&omega, &axis_rate, origin_rate);
    for i in 0..N {
        point_jacobian_rate(
            kin,
            rates,
            &kin.com[i],
            i,
            &mut out.jv[i],
            &mut out.jv_dot[i],
        );
    }
    let carrier = model.payload.joint;
    let (jp, jp_dot) = (&mut out.jp, &mut out.jp_dot);
    point_jacobian_rate(kin, rates, &kin.payload, carrier, jp, jp_dot);
    out
}

/// The angular velocities (rad/s), axis rates (1/s) and origin velocities (m/s) of a velocity
/// pass.
type BodyRates<'a, T, const N: usize> = (
    &'a [Vector3<T>; N],
    &'a [Vector3<T>; N],
    &'a [Vector3<T>; N],
);

/// The Jacobian (m/rad) of a point `p` carried by joint `carrier` and its rate (m/(rad s)),
/// written into `jac` and `jac_dot` (columns beyond `carrier` left as they are).
#[inline(always)]
fn point_jacobian_rate<T: Scalar, const N: usize>(
    kin: &ArmKinematics<T, N>,
    (omega, axis_rate, origin_rate): BodyRates<'_, T, N>,
    p: &Vector3<T>,
    carrier: usize,
    jac: &mut SMatrix<T, 3, N>,
    jac_dot: &mut SMatrix<T, 3, N>,
) {
    let p_dot = origin_rate[carrier] + omega[carrier].cross(&(p - kin.origin[carrier]));
    for j in 0..=carrier {
        let r = p - kin.origin[j];
        jac.set_column(j, &kin.axis[j].cross(&r));
        let col = axis_rate[j].cross(&r) + kin.axis[j].cross(&(p_dot - origin_rate[j]));
        jac_dot.set_column(j, &col);
    }
}
