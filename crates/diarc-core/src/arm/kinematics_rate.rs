//! The forward kinematics at `q` (rad) as dual numbers whose derivative parts are the time
//! derivatives along the joint rates `q'` (rad/s) at `q'' = 0`: what a dual-number chain walk
//! seeded `q + q' eps` gives, here in closed form from the real kinematics (no dual sines, no
//! dual rotation products), for every part but the rotations (`R_i' = [w_i]x R_i` is read by
//! no caller, so the rotations carry a zero derivative part). With the body angular velocities
//! `w_i = sum_{j <= i} z_j q'_j`: `z_i' = w_i x z_i`, `o_i' = o_{i-1}' + w_{i-1} x (o_i - o_{i-1})`,
//! a point `p` carried by body `i` moves at `o_i' + w_i x (p - o_i)` (m/s), and the world inertia
//! `Iw_i = R_i I_i R_i^T` at `[w_i]x Iw_i - Iw_i [w_i]x = P + P^T`, `P = [w_i]x Iw_i` (kg m^2/s).

use nalgebra::{Matrix3, Vector3};
use num_dual::Dual64;

use super::dynamics::cross_times;
use super::kinematics::ArmKinematics;
use super::model::ArmModel;

#[inline(always)]
fn dual_vec(value: &Vector3<f64>, rate: &Vector3<f64>) -> Vector3<Dual64> {
    Vector3::from_fn(|r, _| Dual64::new(value[r], rate[r]))
}

#[inline(always)]
fn dual_mat(value: &Matrix3<f64>, rate: &Matrix3<f64>) -> Matrix3<Dual64> {
    Matrix3::from_fn(|r, c| Dual64::new(value[(r, c)], rate[(r, c)]))
}

/// [`kinematics_with_rates_from`] with its own velocity pass along `q_dot` (rad/s): the tests'
/// entry (the controller's pass shares its velocity pass with the Jacobians).
#[cfg(test)]
pub(crate) fn kinematics_with_rates<const N: usize>(
    model: &ArmModel<N>,
    kin: &ArmKinematics<f64, N>,
    q_dot: &nalgebra::SVector<f64, N>,
) -> ArmKinematics<Dual64, N> {
    use super::kinematics::{angular_velocities, origin_rates};
    let omega = angular_velocities(kin, q_dot);
    let origin_rate = origin_rates(kin, &omega);
    let axis_rate = std::array::from_fn(|i| omega[i].cross(&kin.axis[i]));
    kinematics_with_rates_from(model, kin, &omega, &origin_rate, &axis_rate)
}

/// `kin` (the real kinematics at `q`, world inertias included) with its rates along `q'` as
/// derivative parts, the rotations excepted: they carry a zero derivative part (nothing
/// downstream of the kinematics reads `R'`; the axes, origins, centres of mass, payload point
/// and world inertias carry theirs). From the velocity pass along `q'`: the body angular
/// velocities `omega` (rad/s), the joint origins' velocities `origin_rate` (m/s) and the axis
/// rates `axis_rate = w_i x z_i` (1/s).
#[inline(always)]
pub(crate) fn kinematics_with_rates_from<const N: usize>(
    model: &ArmModel<N>,
    kin: &ArmKinematics<f64, N>,
    omega: &[Vector3<f64>; N],
    origin_rate: &[Vector3<f64>; N],
    axis_rate: &[Vector3<f64>; N],
) -> ArmKinematics<Dual64, N> {
    let point_rate =
        |p: &Vector3<f64>, i: usize| origin_rate[i] + omega[i].cross(&(p - kin.origin[i]));
    let carrier = model.payload.joint;
    ArmKinematics {
        rotation: std::array::from_fn(|i| kin.rotation[i].map(Dual64::from_re)),
        origin: std::array::from_fn(|i| dual_vec(&kin.origin[i], &origin_rate[i])),
        axis: std::array::from_fn(|i| dual_vec(&kin.axis[i], &axis_rate[i])),
        com: std::array::from_fn(|i| dual_vec(&kin.com[i], &point_rate(&kin.com[i], i))),
        inertia_world: std::array::from_fn(|i| {
            let p = cross_times(&omega[i], &kin.inertia_world[i]);
            dual_mat(&kin.inertia_world[i], &(p + p.transpose()))
        }),
        payload: dual_vec(&kin.payload, &point_rate(&kin.payload, carrier)),
    }
}
