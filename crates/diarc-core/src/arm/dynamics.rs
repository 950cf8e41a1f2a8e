//! Rigid-body dynamics of equation (1), `M(q) q'' + C(q, q') q' + G(q) = tau`, with the payload
//! point mass `mL` (kg) entering linearly as in (2). Generic over the scalar, allocation-free.
//!
//! `M = sum_i m_i Jv_i^T Jv_i + Jw_i^T Iw_i Jw_i` (Jv_i: Jacobian of link i's centre of mass,
//! Jw_i: its angular Jacobian, Iw_i: its central inertia in world axes), plus `mL Jp^T Jp`.
//! `C` is the Christoffel-consistent factorisation, so `M' - 2C` is skew-symmetric:
//! `C = sum_i m_i Jv_i^T Jv_i' + Jw_i^T Iw_i Jw_i' + Jw_i^T B_i Jw_i`, with
//! `B_i = 1/2 ([w_i]x Iw_i - Iw_i [w_i]x - [Iw_i w_i]x)`, plus `mL Jp^T Jp'`.
//! `G = -sum_i m_i Jv_i^T g - mL Jp^T g` (g: gravity vector, m/s^2).

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use super::determinant::solve_spd;
use super::kinematics::{
    ArmKinematics, VelocityKinematics, forward_kinematics, point_jacobians, velocity_kinematics,
};
use super::model::ArmModel;
use crate::scalar::Scalar;

/// `Mc`: the mass matrix of the links alone (kg m^2), from the COM Jacobians `jv`:
/// `sum_i m_i Jv_i^T Jv_i` (columns beyond `i` vanish) plus the rotational part
/// `z_j^T S_k z_k` (`j <= k`), `S_k = sum_{i >= k} Iw_i` the composite central inertia.
pub(crate) fn link_mass_matrix<T: Scalar, const N: usize>(
    model: &ArmModel<N>,
    kin: &ArmKinematics<T, N>,
    jv: &[SMatrix<T, 3, N>; N],
) -> SMatrix<T, N, N> {
    let mut m = SMatrix::zeros();
    let mut composite = Matrix3::zeros();
    for k in (0..N).rev() {
        composite += kin.inertia_world[k];
        let sz = composite * kin.axis[k];
        for j in 0..=k {
            m[(j, k)] = kin.axis[j].dot(&sz);
        }
    }
    for (i, jac) in jv.iter().enumerate() {
        let mass = model.joints[i].link.mass;
        for k in 0..=i {
            let ck = jac.column(k).map(|v| v.times(mass));
            for j in 0..=k {
                m[(j, k)] += jac.column(j).dot(&ck);
            }
        }
    }
    symmetric_from_upper(m)
}

/// Copy the upper triangle onto the lower one.
#[inline]
fn symmetric_from_upper<T: Scalar, const N: usize>(mut m: SMatrix<T, N, N>) -> SMatrix<T, N, N> {
    for k in 1..N {
        for j in 0..k {
            m[(k, j)] = m[(j, k)];
        }
    }
    m
}

/// `ML = Jp^T Jp`: the mass matrix per kilogram of payload (m^2).
pub(crate) fn payload_mass_matrix<T: Scalar, const N: usize>(
    jp: &SMatrix<T, 3, N>,
) -> SMatrix<T, N, N> {
    let mut m = SMatrix::zeros();
    for k in 0..N {
        for j in 0..=k {
            m[(j, k)] = jp.column(j).dot(&jp.column(k));
        }
    }
    symmetric_from_upper(m)
}

/// `Gc`: gravity torque of the links alone (N m), by composite masses:
/// `Gc_j = z_j . ((sum_{i >= j} m_i c_i - m_{>=j} o_j) x (-g))`, i.e. `-sum_i m_i Jv_i^T g`.
pub(crate) fn link_gravity<T: Scalar, const N: usize>(
    model: &ArmModel<N>,
    kin: &ArmKinematics<T, N>,
) -> SVector<T, N> {
    let minus_g: Vector3<T> = -model.gravity.map(T::c);
    let mut out = SVector::zeros();
    let (mut first_moment, mut mass) = (Vector3::<T>::zeros(), 0.0);
    for j in (0..N).rev() {
        let m = model.joints[j].link.mass;
        first_moment += kin.com[j].map(|v| v.times(m));
        mass += m;
        out[j] =
            kin.axis[j].dot(&(first_moment - kin.origin[j].map(|v| v.times(mass))).cross(&minus_g));
    }
    out
}

/// `GL = -Jp^T g`: gravity torque per kilogram of payload (N m/kg).
pub(crate) fn payload_gravity<T: Scalar, const N: usize>(
    model: &ArmModel<N>,
    jp: &SMatrix<T, 3, N>,
) -> SVector<T, N> {
    -jp.tr_mul(&model.gravity.map(T::c))
}

/// `Cc`: the Christoffel-consistent Coriolis/centrifugal matrix of the links (kg m^2/s).
pub(crate) fn link_coriolis<T: Scalar, const N: usize>(
    model: &ArmModel<N>,
    kin: &ArmKinematics<T, N>,
    vk: &VelocityKinematics<T, N>,
) -> SMatrix<T, N, N> {
    let mut c = SMatrix::zeros();
    for i in 0..N {
        let iw = kin.inertia_world[i];
        // `Iw` is symmetric and `[w]x` skew, so `[w]x Iw - Iw [w]x = P + P^T` with `P = [w]x Iw`.
        let p = cross_times(&vk.omega[i], &iw);
        let b = (p + p.transpose() - (iw * vk.omega[i]).cross_matrix()).map(|v| v.times(0.5));
        let mass = model.joints[i].link.mass;
        // Only columns `j, k <= i` of `Jv_i`, `Jw_i` and their rates are nonzero.
        for k in 0..=i {
            let rot = iw * vk.axis_rate[k] + b * kin.axis[k];
            let trans = vk.jv_dot[i].column(k).map(|v| v.times(mass));
            for j in 0..=i {
                c[(j, k)] += kin.axis[j].dot(&rot) + vk.jv[i].column(j).dot(&trans);
            }
        }
    }
    c
}

/// `[w]x m` for a vector `w` and a matrix `m`: each column of `m` crossed by `w`, the product
/// with `w.cross_matrix()` without the multiplications by its zero entries.
#[inline(always)]
pub(crate) fn cross_times<T: Scalar>(w: &Vector3<T>, m: &Matrix3<T>) -> Matrix3<T> {
    Matrix3::from_columns(&[
        w.cross(&m.column(0)),
        w.cross(&m.column(1)),
        w.cross(&m.column(2)),
    ])
}

/// `CL = Jp^T Jp'`: the Coriolis matrix per kilogram of payload (m^2/s).
pub(crate) fn payload_coriolis<T: Scalar, const N: usize>(
    vk: &VelocityKinematics<T, N>,
) -> SMatrix<T, N, N> {
    vk.jp.tr_mul(&vk.jp_dot)
}

/// `M = Mc + mL ML` from kinematics (kg m^2).
#[inline]
fn mass_matrix_at<T: Scalar, const N: usize>(
    model: &ArmModel<N>,
    kin: &ArmKinematics<T, N>,
    payload_mass: T,
) -> SMatrix<T, N, N> {
    let (jv, jp) = point_jacobians(model, kin);
    link_mass_matrix(model, kin, &jv) + payload_mass_matrix(&jp) * payload_mass
}

/// The joint-space mass matrix `M(q) = Mc + mL ML` (kg m^2) at `q` (rad), payload `mL` (kg).
pub fn mass_matrix<T: Scalar, const N: usize>(
    model: &ArmModel<N>,
    q: &SVector<T, N>,
    payload_mass: T,
) -> SMatrix<T, N, N> {
    mass_matrix_at(model, &forward_kinematics(model, q), payload_mass)
}

/// The Christoffel-consistent Coriolis matrix `C(q, q') = Cc + mL CL` (kg m^2/s).
pub fn coriolis_matrix<T: Scalar, const N: usize>(
    model: &ArmModel<N>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
    payload_mass: T,
) -> SMatrix<T, N, N> {
    let kin = forward_kinematics(model, q);
    let vk = velocity_kinematics(model, &kin, qd);
    link_coriolis(model, &kin, &vk) + payload_coriolis(&vk) * payload_mass
}

/// The gravity torque `G(q) = Gc + mL GL` (N m): the torque that holds the arm still.
pub fn gravity_torque<T: Scalar, const N: usize>(
    model: &ArmModel<N>,
    q: &SVector<T, N>,
    payload_mass: T,
) -> SVector<T, N> {
    let kin = super::kinematics::position_kinematics(model, q);
    let jp = super::kinematics::payload_jacobian(model, &kin);
    link_gravity(model, &kin) + payload_gravity(model, &jp) * payload_mass
}

/// Bias torque `C(q, q') q' + G(q)` (N m), computed without forming `C`.
pub fn nonlinear_effects<T: Scalar, const N: usize>(
    model: &ArmModel<N>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
    payload_mass: T,
) -> SVector<T, N> {
    let kin = forward_kinematics(model, q);
    nonlinear_effects_at(model, &kin, qd, payload_mass)
}

/// [`nonlinear_effects`] from precomputed kinematics by the recursive Newton-Euler algorithm
/// at `q'' = 0`, O(n). Forward: `w_i = w_{i-1} + z_i q'_i`, `a_i = a_{i-1} + w_{i-1} x z_i q'_i`
/// (rad/s^2), origin accelerations `ao_i = ao_{i-1} + a_{i-1} x d + w_{i-1} x (w_{i-1} x d)`,
/// `d = o_i - o_{i-1}`, from `ao_0 = -g` (gravity folded in), and the centre-of-mass (or payload)
/// acceleration `ac = ao_i + a_i x r + w_i x (w_i x r)` (m/s^2). Backward: force `f` (N) and
/// moment `n` about `o_i` (N m) of the subtree, `tau_i = z_i . n`. This equals
/// `sum_i Jv_i^T m_i (Jv_i' q' - g) + Jw_i^T (Iw_i Jw_i' q' + w_i x Iw_i w_i)` plus the payload.
#[inline]
pub(crate) fn nonlinear_effects_at<T: Scalar, const N: usize>(
    model: &ArmModel<N>,
    kin: &ArmKinematics<T, N>,
    qd: &SVector<T, N>,
    payload_mass: T,
) -> SVector<T, N> {
    newton_euler::<T, N, false>(model, kin, qd, &SVector::zeros(), payload_mass)
}

/// The recursive Newton-Euler pass of [`nonlinear_effects_at`], with the joint accelerations
/// `qdd` (rad/s^2) when `ACCEL`: `a_i = a_{i-1} + w_{i-1} x z_i q'_i + z_i q''_i`, and the
/// origin and centre-of-mass accelerations above carry them, so the result is
/// `M q'' + C q' + G` (N m), O(n), without forming `M`. Without `ACCEL`, `qdd` is not read.
#[inline(always)]
fn newton_euler<T: Scalar, const N: usize, const ACCEL: bool>(
    model: &ArmModel<N>,
    kin: &ArmKinematics<T, N>,
    qd: &SVector<T, N>,
    qdd: &SVector<T, N>,
    payload_mass: T,
) -> SVector<T, N> {
    let carrier = model.payload.joint;
    let mut omega = [Vector3::zeros(); N];
    let mut alpha = [Vector3::zeros(); N];
    let mut acc_com = [Vector3::zeros(); N];
    let mut acc_payload = Vector3::zeros();
    let (mut w, mut a): (Vector3<T>, Vector3<T>) = (Vector3::zeros(), Vector3::zeros());
    let mut ao: Vector3<T> = -model.gravity.map(T::c);
    let point_acc = |ao: &Vector3<T>, a: &Vector3<T>, w: &Vector3<T>, r: Vector3<T>| {
        ao + a.cross(&r) + w.cross(&w.cross(&r))
    };
    for i in 0..N {
        if i > 0 {
            ao = point_acc(&ao, &a, &w, kin.origin[i] - kin.origin[i - 1]);
        }
        let zq = kin.axis[i] * qd[i];
        a += w.cross(&zq);
        if ACCEL {
            a += kin.axis[i] * qdd[i];
        }
        w += zq;
        (omega[i], alpha[i]) = (w, a);
        acc_com[i] = point_acc(&ao, &a, &w, kin.com[i] - kin.origin[i]);
        if i == carrier {
            acc_payload = point_acc(&ao, &a, &w, kin.payload - kin.origin[i]);
        }
    }
    let mut tau = SVector::zeros();
    let (mut f, mut n): (Vector3<T>, Vector3<T>) = (Vector3::zeros(), Vector3::zeros());
    for i in (0..N).rev() {
        if i + 1 < N {
            n += (kin.origin[i + 1] - kin.origin[i]).cross(&f);
        }
        let iw = kin.inertia_world[i];
        let fi = acc_com[i].map(|v| v.times(model.joints[i].link.mass));
        n += (kin.com[i] - kin.origin[i]).cross(&fi)
            + iw * alpha[i]
            + omega[i].cross(&(iw * omega[i]));
        f += fi;
        if i == carrier {
            let fp = acc_payload * payload_mass;
            n += (kin.payload - kin.origin[i]).cross(&fp);
            f += fp;
        }
        tau[i] = kin.axis[i].dot(&n);
    }
    tau
}

/// Forward dynamics `q'' = M^-1 (tau - C q' - G)` (rad/s^2) for joint torques `tau` (N m),
/// using `M^-1 = adj(M)/|M|` (equation (3)) for N <= 3 and a Cholesky solve beyond.
pub fn forward_dynamics<T: Scalar, const N: usize>(
    model: &ArmModel<N>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
    tau: &SVector<T, N>,
    payload_mass: T,
) -> SVector<T, N> {
    forward_dynamics_at(model, &forward_kinematics(model, q), qd, tau, payload_mass)
}

/// [`forward_dynamics`] from precomputed kinematics `kin` (e.g. built from a
/// [`super::JointTrig`] shared with the cylinder kinematics), rad/s^2.
#[inline]
pub fn forward_dynamics_at<T: Scalar, const N: usize>(
    model: &ArmModel<N>,
    kin: &ArmKinematics<T, N>,
    qd: &SVector<T, N>,
    tau: &SVector<T, N>,
    payload_mass: T,
) -> SVector<T, N> {
    let m = mass_matrix_at(model, kin, payload_mass);
    let rhs = tau - nonlinear_effects_at(model, kin, qd, payload_mass);
    solve_spd(&m, &rhs)
}

/// Inverse dynamics `tau = M q'' + C q' + G` (N m) for accelerations `qdd` (rad/s^2), by one
/// recursive Newton-Euler pass (the RNEA; `M` is not formed).
pub fn inverse_dynamics<T: Scalar, const N: usize>(
    model: &ArmModel<N>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
    qdd: &SVector<T, N>,
    payload_mass: T,
) -> SVector<T, N> {
    let kin = forward_kinematics(model, q);
    newton_euler::<T, N, true>(model, &kin, qd, qdd, payload_mass)
}
