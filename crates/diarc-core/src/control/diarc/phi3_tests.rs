//! `phi3` (31) against an independent computation of the step-2 dynamics: for any true
//! `theta` (parametric uncertainty only, `d~ = 0`), the residual of (25) computed from the true
//! model, `J z2 + I w - I PLd' + 1/2 I' z3 + Ic K3 z3` (with the true `I = |M|`, its rate, and
//! `PLd'` along the true `q'' = M^-1 (J^T PL - C q' - G + theta2)`), equals `-phi3 beta~`
//! exactly, `beta~ = beta^ - beta(theta)`, for an arbitrary (inconsistent) `beta^` in its box.

use nalgebra::{Vector3, Vector4};
use num_dual::Dual64;
use proptest::prelude::*;

use super::beta::{BetaBox, BetaVector, beta_of_theta, theta_part};
use super::desired_force::{StepOneInputs, guarded_moment_arms, pld_velocity_jacobian, step_one};
use super::phi3::BetaModel;
use super::*;
use crate::arm::{forward_kinematics, payload_split};
use crate::control::projection::ParamBox;
use crate::hydraulics::moment_arms;

fn v3(a: (f64, f64, f64)) -> Vector3<f64> {
    Vector3::new(a.0, a.1, a.2)
}

fn theta_box() -> ParamBox {
    ParamBox::new(
        Vector4::new(0.0, -60.0, -60.0, -60.0),
        Vector4::new(50.0, 60.0, 60.0, 60.0),
    )
    .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn phi3_is_the_regressor_of_the_step_two_dynamics(
        q in (-0.7..0.7f64, -0.3..1.0f64, -2.5..-0.8f64),
        w in (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64),
        err in (-0.01..0.01f64, -0.01..0.01f64, -0.01..0.01f64),
        pl in (-2e5..2e5f64, -2e5..2e5f64, -2e5..2e5f64),
        u in prop::array::uniform12(0.0..1.0f64),
        t in prop::array::uniform4(0.0..1.0f64),
        rate in (-10.0..10.0f64, -50.0..50.0f64),
    ) {
        let arm = ArmModel::default_arm();
        let h = HydraulicParams::default_arm();
        let geometry = h.geometry();
        let gains = DiarcGains::default();
        let (q, q_dot, pl) = (v3(q), v3(w), v3(pl));
        let bx = BetaBox::from_theta_box(&theta_box());
        let beta_hat = BetaVector::from_fn(|i, _| bx.min[i] + u[i] * (bx.max[i] - bx.min[i]));
        let theta_hat = theta_part(&beta_hat);
        let theta_rate = Vector4::new(rate.0, rate.1, -0.5 * rate.1, 0.2 * rate.1);
        let b = theta_box();
        let theta = Vector4::from_fn(|i, _| b.min[i] + t[i] * (b.max[i] - b.min[i]));
        let j = moment_arms(&geometry, &q);
        let joint_torque = j.component_mul(&pl);
        let inputs = |q_ddot: &Vector3<f64>| StepOneInputs {
            q: Vector3::from_fn(|i, _| Dual64::new(q[i], q_dot[i])),
            q_dot: Vector3::from_fn(|i, _| Dual64::new(q_dot[i], q_ddot[i])),
            theta: Vector4::from_fn(|i, _| Dual64::new(theta_hat[i], theta_rate[i])),
            dc: Vector3::zeros(),
            qd: Vector3::from_fn(|i, _| Dual64::new(q[i] + [err.0, err.1, err.2][i], 0.3)),
            qd_dot: Vector3::from_fn(|i, _| Dual64::new(0.3 - 0.1 * i as f64, 1.0)),
            qd_ddot: Vector3::from_fn(|i, _| Dual64::new(1.0, -2.0 + i as f64)),
        };

        // The controller's side: the beta^ model, q''^, the (I PLd')c pass, (29)'s bracket, phi3.
        let q_dual = Vector3::from_fn(|i, _| Dual64::new(q[i], q_dot[i]));
        let split_dual = payload_split(&arm, &q_dual, &q_dot.map(Dual64::from));
        let bm = BetaModel::new(&split_dual, &q_dot);
        let det_hat = bm.det(&beta_hat);
        let q_ddot_hat = bm.det_times_acceleration(&beta_hat, &joint_torque) / det_hat;
        let s1 = step_one(&arm, &geometry, &gains, &inputs(&q_ddot_hat));
        let pld_rate = s1.pld.map(|d| d.eps);
        let (z2, z3) = (s1.z2.map(|d| d.re), pl - s1.pld.map(|d| d.re));
        let ic = bm.det_links();
        let k3z3 = Vector3::from(gains.k3).component_mul(&z3);
        let bracket = -j.component_mul(&z2) + pld_rate * det_hat
            - z3 * (0.5 * bm.det_rate(&beta_hat)) - k3z3 * ic;
        let w_cmd = bracket / det_hat;
        let split = payload_split(&arm, &q, &q_dot);
        let k1 = Vector3::from(gains.k1);
        let qd = q + v3(err);
        let qr_dot = inputs(&q_ddot_hat).qd_dot.map(|d| d.re) - k1.component_mul(&(q - qd));
        let kin = forward_kinematics(&arm, &q);
        let (cc, cl) = crate::arm::coriolis_split(&arm, &kin, &qr_dot);
        let pv = pld_velocity_jacobian(
            &gains,
            &split.mass_matrix(theta_hat[0]),
            &(cc + cl * theta_hat[0]),
            &guarded_moment_arms(&geometry, &q),
        );
        let phi3 = bm.phi3(&w_cmd, &(pld_rate - pv * q_ddot_hat), &pv, &joint_torque, &z3);

        // The truth: I, I', q'' and PLd' from the true model (LU solve, determinant, dual pass).
        let m_true = split.mass_matrix(theta[0]);
        let det_true = determinant(&m_true);
        let det_rate_true = determinant(&split_dual.mass_matrix(Dual64::from(theta[0]))).eps;
        let tn = Vector3::new(theta[1], theta[2], theta[3]);
        let q_ddot = m_true
            .lu()
            .solve(&(joint_torque - split.coriolis_matrix(theta[0]) * q_dot - split.gravity(theta[0]) + tn))
            .unwrap();
        let pld_rate_true = step_one(&arm, &geometry, &gains, &inputs(&q_ddot)).pld.map(|d| d.eps);
        let residual = j.component_mul(&z2) + w_cmd * det_true - pld_rate_true * det_true
            + z3 * (0.5 * det_rate_true) + k3z3 * ic;
        let predicted = -(phi3 * (beta_hat - beta_of_theta(&theta)));
        let scale = (w_cmd * det_true).norm() + (pld_rate_true * det_true).norm();
        prop_assert!(
            (residual - predicted).norm() <= 1e-9 * scale,
            "residual {residual} vs -phi3 beta~ {predicted} (scale {scale:e})"
        );
    }

    /// At a consistent `beta^ = beta(theta^)` the coefficient forms give the direct ones:
    /// `I^ = |M^|` and `q''^ = M^^-1 (J^T PL - C^ q' - G^ + theta2^)`.
    #[test]
    fn beta_model_at_a_consistent_beta_is_the_model_at_theta(
        q in (-0.7..0.7f64, -0.3..1.0f64, -2.5..-0.8f64),
        w in (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64),
        tau in (-1e4..1e4f64, -1e4..1e4f64, -1e4..1e4f64),
        t in prop::array::uniform4(0.0..1.0f64),
    ) {
        let arm = ArmModel::default_arm();
        let (q, q_dot, tau) = (v3(q), v3(w), v3(tau));
        let b = theta_box();
        let theta = Vector4::from_fn(|i, _| b.min[i] + t[i] * (b.max[i] - b.min[i]));
        let q_dual = Vector3::from_fn(|i, _| Dual64::new(q[i], q_dot[i]));
        let split_dual = payload_split(&arm, &q_dual, &q_dot.map(Dual64::from));
        let bm = BetaModel::new(&split_dual, &q_dot);
        let beta = beta_of_theta(&theta);
        let split = payload_split(&arm, &q, &q_dot);
        let m = split.mass_matrix(theta[0]);
        let det = determinant(&split_dual.mass_matrix(Dual64::from(theta[0])));
        prop_assert!((bm.det(&beta) - det.re).abs() <= 1e-12 * det.re);
        prop_assert!((bm.det_rate(&beta) - det.eps).abs() <= 1e-10 * (det.eps.abs() + det.re));
        let rhs = tau - split.coriolis_matrix(theta[0]) * q_dot - split.gravity(theta[0])
            + Vector3::new(theta[1], theta[2], theta[3]);
        let direct = m.lu().solve(&rhs).unwrap();
        let via_beta = bm.det_times_acceleration(&beta, &tau) / bm.det(&beta);
        prop_assert!((direct - via_beta).norm() <= 1e-10 * (1.0 + direct.norm()), "{direct} vs {via_beta}");
    }
}
