//! The Coriolis torque `C(q, a) b` (N m) as a vector, O(n), without forming `C`: what step 1 of
//! the controller needs (`C(q, q') qr'`), and, over dual kinematics ([`kinematics_with_rates_from`]),
//! its exact time derivative for a fraction of a dual-number matrix.
//!
//! With the Christoffel-consistent `C` of [`super::dynamics`],
//! `C(a) b = sum_i m_i Jv_i^T (Jv_i'(a) b) + Jw_i^T (Iw_i Jw_i'(a) b + B_i(a) Jw_i b)`, where
//! `Jw_i b = W_i = sum_{k <= i} z_k b_k` (rad/s), `Jw_i'(a) b = A_i = sum_{k <= i} (w_k x z_k) b_k`
//! (rad/s^2), `Jv_i'(a) b = sum_{k <= i} ((w_k x z_k) x (c_i - o_k) + z_k x (c_i' - o_k')) b_k`
//! (m/s^2) with the rates `w`, `o'`, `c'` along `a`, and
//! `B_i(a) W = 1/2 (w_i x Iw_i W - Iw_i (w_i x W) - (Iw_i w_i) x W)`.
//!
//! Both sums are prefix sums, so one forward pass carries them (the Newton-Euler pattern): for a
//! point `p` of body `i`, with `r = p - o_i`, `Jv'(a) b = Q_i + A_i x r + W_i x (w_i x r)`, where
//! `Q_i` (m/s^2, the same sum for the origin `o_i`) obeys `Q_0 = 0`,
//! `Q_i = Q_(i-1) + A_(i-1) x d_i + W_(i-1) x (w_(i-1) x d_i)`, `d_i = o_i - o_(i-1)`. The
//! projections `Jv_i^T f = [z_j . ((c_i - o_j) x f)]_j`, `Jw_i^T n = [z_j . n]_j` (`j <= i`)
//! summed over the links are one backward pass over the subtree force `F_j` and moment `n_j`
//! about `o_j`: `n_j = n_(j+1) + d_(j+1) x F_(j+1) + (c_j - o_j) x f_j + n'_j`.
//!
//! [`kinematics_with_rates_from`]: super::kinematics_rate::kinematics_with_rates_from

use nalgebra::{SVector, Vector3};

use super::kinematics::ArmKinematics;
use super::model::ArmModel;
use crate::scalar::Scalar;

/// `(Cc(q, a) b, CL(q, a) b)`: the links' Coriolis torque (N m) and the payload's per kilogram
/// (N m/kg) at the kinematics `kin`, joint rates `a` (rad/s) and the vector `b` (rad/s).
pub(crate) fn coriolis_product<T: Scalar, const N: usize>(
    model: &ArmModel<N>,
    kin: &ArmKinematics<T, N>,
    a: &SVector<T, N>,
    b: &SVector<T, N>,
) -> (SVector<T, N>, SVector<T, N>) {
    let carrier = model.payload.joint;
    // Forward: each link's force `m_i Jv_i'(a) b` (N) and moment
    // `Iw_i A_i + B_i W_i = Iw_i (A_i - 1/2 w_i x W_i) + 1/2 (w_i x Iw_i W_i - Iw_i w_i x W_i)`
    // (N m), and the payload point's `Jp'(a) b` (m/s^2).
    let mut force = [Vector3::<T>::zeros(); N];
    let mut moment = [Vector3::<T>::zeros(); N];
    let mut acc_payload = Vector3::<T>::zeros();
    let (mut w, mut w_b) = (Vector3::<T>::zeros(), Vector3::<T>::zeros());
    let (mut alpha, mut q_acc) = (Vector3::<T>::zeros(), Vector3::<T>::zeros());
    for i in 0..N {
        if i > 0 {
            let d = kin.origin[i] - kin.origin[i - 1];
            q_acc += alpha.cross(&d) + w_b.cross(&w.cross(&d));
        }
        let z = &kin.axis[i];
        w += z * a[i];
        w_b += z * b[i];
        alpha += w.cross(z) * b[i];
        let sums = (&q_acc, &alpha, &w_b, &w);
        let com_acc = point_term(sums, &(kin.com[i] - kin.origin[i]));
        force[i] = com_acc.map(|v| v.times(model.joints[i].link.mass));
        if i == carrier {
            acc_payload = point_term(sums, &(kin.payload - kin.origin[i]));
        }
        let iw = &kin.inertia_world[i];
        let half = T::c(0.5);
        moment[i] = iw * (alpha - w.cross(&w_b) * half)
            + (w.cross(&(iw * w_b)) - (iw * w).cross(&w_b)) * half;
    }
    // Backward: the subtree's force and moment about each joint origin, projected on its axis.
    let (mut link, mut payload) = (SVector::zeros(), SVector::zeros());
    let (mut f, mut n) = (Vector3::<T>::zeros(), Vector3::<T>::zeros());
    for i in (0..N).rev() {
        if i + 1 < N {
            n += (kin.origin[i + 1] - kin.origin[i]).cross(&f);
        }
        n += (kin.com[i] - kin.origin[i]).cross(&force[i]) + moment[i];
        f += force[i];
        link[i] = kin.axis[i].dot(&n);
    }
    for j in 0..=carrier {
        payload[j] = kin.axis[j].dot(&(kin.payload - kin.origin[j]).cross(&acc_payload));
    }
    (link, payload)
}

/// `Q_i`, `A_i`, `W_i` (m/s^2, rad/s^2, rad/s) and `w_i` (rad/s) of the forward pass.
type PrefixSums<'a, T> = (
    &'a Vector3<T>,
    &'a Vector3<T>,
    &'a Vector3<T>,
    &'a Vector3<T>,
);

/// `Jv'(a) b = Q_i + A_i x r + W_i x (w_i x r)` (m/s^2) of a point at `r = p - o_i` (m) on
/// body `i`.
#[inline(always)]
fn point_term<T: Scalar>((q_acc, alpha, w_b, w): PrefixSums<'_, T>, r: &Vector3<T>) -> Vector3<T> {
    q_acc + alpha.cross(r) + w_b.cross(&w.cross(r))
}

#[cfg(test)]
mod tests {
    use super::super::dynamics::{link_coriolis, payload_coriolis};
    use super::super::kinematics::{forward_kinematics, velocity_kinematics};
    use super::super::kinematics_rate::kinematics_with_rates;
    use super::*;
    use num_dual::Dual64;
    use proptest::prelude::*;

    fn v3(t: (f64, f64, f64)) -> Vector3<f64> {
        Vector3::new(t.0, t.1, t.2)
    }

    /// Largest entry of `a - b` over the largest of `b` (some entries vanish).
    fn gap(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
        (a - b).amax() / b.amax().max(f64::MIN_POSITIVE)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// `C(q, a) b` equals the Coriolis matrices of `dynamics` times `b`, to 1e-12.
        #[test]
        fn product_matches_the_coriolis_matrices(
            q in (-3.0..3.0f64, -3.0..3.0f64, -3.0..3.0f64),
            a in (-3.0..3.0f64, -3.0..3.0f64, -3.0..3.0f64),
            b in (-3.0..3.0f64, -3.0..3.0f64, -3.0..3.0f64),
        ) {
            let model = ArmModel::default_arm();
            let (q, a, b) = (v3(q), v3(a), v3(b));
            let kin = forward_kinematics(&model, &q);
            let vk = velocity_kinematics(&model, &kin, &a);
            let (link, payload) = coriolis_product(&model, &kin, &a, &b);
            let e = gap(&link, &(link_coriolis(&model, &kin, &vk) * b));
            prop_assert!(e <= 1e-12, "Cc b: {:e}", e);
            let e = gap(&payload, &(payload_coriolis(&vk) * b));
            prop_assert!(e <= 1e-12, "CL b: {:e}", e);
            // The Christoffel symmetry `C(q, a) b = C(q, b) a` the controller's `dPLd/dq'`
            // relies on.
            let (link_ba, payload_ba) = coriolis_product(&model, &kin, &b, &a);
            let (e, f) = (gap(&link_ba, &link), gap(&payload_ba, &payload));
            prop_assert!(e <= 1e-12 && f <= 1e-12, "C(q, b) a vs C(q, a) b: {:e}, {:e}", e, f);
        }

        /// Over the closed-form kinematic rates along `q'`, with `a = q' + q'' eps` and
        /// `b = v + v' eps`, the derivative part is `d/dt (C(q, q') v)`: equal, to 1e-12, to
        /// the straightforward dual-number pass of the Coriolis matrices seeded `q + q' eps`
        /// (every term differentiated by dual arithmetic) times `v + v' eps`.
        #[test]
        fn rate_over_dual_kinematics_matches_the_dual_number_matrices(
            q in (-3.0..3.0f64, -3.0..3.0f64, -3.0..3.0f64),
            w in (-3.0..3.0f64, -3.0..3.0f64, -3.0..3.0f64),
            acc in (-3.0..3.0f64, -3.0..3.0f64, -3.0..3.0f64),
            v in (-3.0..3.0f64, -3.0..3.0f64, -3.0..3.0f64),
            v_dot in (-3.0..3.0f64, -3.0..3.0f64, -3.0..3.0f64),
        ) {
            let model = ArmModel::default_arm();
            let (q, w, acc, v, v_dot) = (v3(q), v3(w), v3(acc), v3(v), v3(v_dot));
            let dual = |x: &Vector3<f64>, dx: &Vector3<f64>| {
                Vector3::from_fn(|i, _| Dual64::new(x[i], dx[i]))
            };
            let (a, b) = (dual(&w, &acc), dual(&v, &v_dot));
            let kin_rate = kinematics_with_rates(&model, &forward_kinematics(&model, &q), &w);
            let (link, payload) = coriolis_product(&model, &kin_rate, &a, &b);
            let kin_dual = forward_kinematics(&model, &dual(&q, &w));
            let vk = velocity_kinematics(&model, &kin_dual, &a);
            let oracle_link = link_coriolis(&model, &kin_dual, &vk) * b;
            let oracle_payload = payload_coriolis(&vk) * b;
            for (name, x, y) in [("Cc v", link, oracle_link), ("CL v", payload, oracle_payload)] {
                let re = gap(&x.map(|d| d.re), &y.map(|d| d.re));
                let eps = gap(&x.map(|d| d.eps), &y.map(|d| d.eps));
                prop_assert!(re <= 1e-12 && eps <= 1e-12, "{}: value {:e}, rate {:e}", name, re, eps);
            }
        }
    }
}
