//! `phi3` (31) against an independent computation of the step-2 dynamics: for any true
//! `theta` (parametric uncertainty only, `d~ = 0`), the residual of (25) computed from the true
//! model, `J z2 + I w - I PLd' + 1/2 I' z3 + Ic K3 z3` (with the true `I = |M|`, its rate, and
//! `PLd'` along the true `q'' = M^-1 (J^T PL - C q' - G + theta2)`), equals `-phi3 beta~`
//! exactly, `beta~ = beta^ - beta(theta)`, for an arbitrary (inconsistent) `beta^` in its box.
//! On the paper's arm, random chains of 2 to 5 joints and the 4-joint excavator; the true `M`
//! is solved and its determinant taken by nalgebra's pivoted LU (dynamically sized).

use nalgebra::{DMatrix, DVector, SMatrix, SVector};
use num_dual::Dual64;
use proptest::prelude::*;

use super::beta::{BetaBox, BetaVector, beta_of_theta, theta_part};
use super::desired_force::{StepOneInputs, guarded_moment_arms, pld_velocity_jacobian, step_one};
use super::phi3::BetaModel;
use super::*;
use crate::arm::random_chain::SplitMix;
use crate::arm::{forward_kinematics, payload_split};
use crate::hydraulics::moment_arms;
use crate::plant::random_plant::{random_arm, random_plant, random_posture, uniform};
use crate::sizes::{Joints, ParamSize};

/// The box `mL in [0, 50] kg`, `Tn_i in [-60, 60] N m`.
fn theta_box<const P: usize>() -> (SVector<f64, P>, SVector<f64, P>) {
    (
        SVector::from_fn(|i, _| if i == 0 { 0.0 } else { -60.0 }),
        SVector::from_fn(|i, _| if i == 0 { 50.0 } else { 60.0 }),
    )
}

/// A point of the box at the fractions `t` (in `[0, 1)`).
fn in_box<const P: usize>(t: &SVector<f64, P>) -> SVector<f64, P> {
    let (lo, hi) = theta_box::<P>();
    SVector::from_fn(|i, _| lo[i] + t[i] * (hi[i] - lo[i]))
}

/// `|M|` and `M^-1 b` by nalgebra's pivoted LU on the dynamically sized copy of `m`.
fn lu_det_solve<const N: usize>(
    m: &SMatrix<f64, N, N>,
    b: &SVector<f64, N>,
) -> (f64, SVector<f64, N>) {
    let lu = DMatrix::from_fn(N, N, |r, c| m[(r, c)]).lu();
    let x = lu
        .solve(&DVector::from_fn(N, |r, _| b[r]))
        .expect("M invertible");
    (lu.determinant(), SVector::from_fn(|r, _| x[r]))
}

fn check_phi3<const N: usize, const P: usize>(
    arm: &ArmModel<N>,
    h: &HydraulicParams<N>,
    seed: u64,
) -> Result<(), TestCaseError>
where
    Joints<N>: ParamSize<P>,
{
    let mut rng = SplitMix::new(seed);
    let geometry = h.geometry();
    let gains = DiarcGains::<N>::default();
    let q = random_posture::<N>(&mut rng, 0.3);
    let q_dot = uniform::<N>(&mut rng, -1.0, 1.0);
    let err = uniform::<N>(&mut rng, -0.01, 0.01);
    let pl = uniform::<N>(&mut rng, -2e5, 2e5);
    let (lo, hi) = theta_box::<P>();
    let bx = BetaBox::from_theta_box(&lo, &hi);
    let u = uniform::<{ super::beta::MAX_BETA }>(&mut rng, 0.0, 1.0);
    let beta_hat = BetaVector::from_fn(|i, _| bx.min[i] + u[i] * (bx.max[i] - bx.min[i]));
    let theta_hat = theta_part::<P>(&beta_hat);
    let theta_rate = uniform::<P>(&mut rng, -20.0, 20.0);
    let theta = in_box(&uniform::<P>(&mut rng, 0.0, 1.0));
    let j = moment_arms(&geometry, &q);
    let joint_torque = j.component_mul(&pl);
    let inputs = |q_ddot: &SVector<f64, N>| StepOneInputs::<Dual64, N, P> {
        q: SVector::from_fn(|i, _| Dual64::new(q[i], q_dot[i])),
        q_dot: SVector::from_fn(|i, _| Dual64::new(q_dot[i], q_ddot[i])),
        theta: SVector::from_fn(|i, _| Dual64::new(theta_hat[i], theta_rate[i])),
        dc: SVector::zeros(),
        rod_friction: None,
        qd: SVector::from_fn(|i, _| Dual64::new(q[i] + err[i], 0.3)),
        qd_dot: SVector::from_fn(|i, _| Dual64::new(0.3 - 0.1 * i as f64, 1.0)),
        qd_ddot: SVector::from_fn(|i, _| Dual64::new(1.0, -2.0 + i as f64)),
    };

    // The controller's side: the beta^ model, q''^, the (I PLd')c pass, (29)'s bracket, phi3.
    let q_dual = SVector::<Dual64, N>::from_fn(|i, _| Dual64::new(q[i], q_dot[i]));
    let split_dual = payload_split(arm, &q_dual, &q_dot.map(Dual64::from));
    let bm = BetaModel::new(&split_dual, &q_dot);
    let det_hat = bm.det(&beta_hat);
    let q_ddot_hat = bm.det_times_acceleration(&beta_hat, &joint_torque) / det_hat;
    let s1 = step_one(arm, &geometry, &gains, &inputs(&q_ddot_hat));
    let pld_rate = s1.pld.map(|d| d.eps);
    let (z2, z3) = (s1.z2.map(|d| d.re), pl - s1.pld.map(|d| d.re));
    let ic = bm.det_links();
    let k3z3 = SVector::from(gains.k3).component_mul(&z3);
    let bracket = -j.component_mul(&z2) + pld_rate * det_hat
        - z3 * (0.5 * bm.det_rate(&beta_hat))
        - k3z3 * ic;
    let w_cmd = bracket / det_hat;
    let split = payload_split(arm, &q, &q_dot);
    let k1 = SVector::from(gains.k1);
    let qr_dot = inputs(&q_ddot_hat).qd_dot.map(|d| d.re) - k1.component_mul(&(-err));
    let kin = forward_kinematics(arm, &q);
    let (cc, cl) = crate::arm::coriolis_split(arm, &kin, &qr_dot);
    let pv = pld_velocity_jacobian(
        &gains,
        &split.mass_matrix(theta_hat[0]),
        &(cc + cl * theta_hat[0]),
        &guarded_moment_arms(&geometry, &q),
    );
    let phi3 = bm.phi3(
        &w_cmd,
        &(pld_rate - pv * q_ddot_hat),
        &pv,
        &joint_torque,
        &z3,
    );

    // The truth: I, I', q'' and PLd' from the true model (LU solve and determinant, dual pass).
    let m_true = split.mass_matrix(theta[0]);
    let tn = SVector::<f64, N>::from_fn(|i, _| theta[1 + i]);
    let rhs = joint_torque - split.coriolis_matrix(theta[0]) * q_dot - split.gravity(theta[0]) + tn;
    let (det_true, q_ddot) = lu_det_solve(&m_true, &rhs);
    // I' along q': the determinant of the dual mass matrix (its rate along q' as derivative).
    let det_rate_true = determinant(&split_dual.mass_matrix(Dual64::from(theta[0]))).eps;
    let pld_rate_true = step_one(arm, &geometry, &gains, &inputs(&q_ddot))
        .pld
        .map(|d| d.eps);
    let residual = j.component_mul(&z2) + w_cmd * det_true - pld_rate_true * det_true
        + z3 * (0.5 * det_rate_true)
        + k3z3 * ic;
    let predicted = -(phi3 * (beta_hat - beta_of_theta(&theta)));
    let scale = (w_cmd * det_true).norm() + (pld_rate_true * det_true).norm();
    prop_assert!(
        (residual - predicted).norm() <= 1e-9 * scale,
        "N = {}: residual {} vs -phi3 beta~ {} (scale {:e})",
        N,
        residual,
        predicted,
        scale
    );
    Ok(())
}

/// At a consistent `beta^ = beta(theta^)` the coefficient forms give the direct ones:
/// `I^ = |M^|` and `q''^ = M^^-1 (J^T PL - C^ q' - G^ + theta2^)`.
fn check_consistent_beta<const N: usize, const P: usize>(
    arm: &ArmModel<N>,
    seed: u64,
) -> Result<(), TestCaseError>
where
    Joints<N>: ParamSize<P>,
{
    let mut rng = SplitMix::new(seed);
    let q = random_posture::<N>(&mut rng, 0.3);
    let q_dot = uniform::<N>(&mut rng, -1.0, 1.0);
    let tau = uniform::<N>(&mut rng, -1e4, 1e4);
    let theta = in_box(&uniform::<P>(&mut rng, 0.0, 1.0));
    let q_dual = SVector::<Dual64, N>::from_fn(|i, _| Dual64::new(q[i], q_dot[i]));
    let split_dual = payload_split(arm, &q_dual, &q_dot.map(Dual64::from));
    let bm = BetaModel::new(&split_dual, &q_dot);
    let beta = beta_of_theta(&theta);
    let split = payload_split(arm, &q, &q_dot);
    let m = split.mass_matrix(theta[0]);
    let rhs = tau - split.coriolis_matrix(theta[0]) * q_dot - split.gravity(theta[0])
        + SVector::<f64, N>::from_fn(|i, _| theta[1 + i]);
    let (det, direct) = lu_det_solve(&m, &rhs);
    let det_rate = determinant(&split_dual.mass_matrix(Dual64::from(theta[0]))).eps;
    prop_assert!(
        (bm.det(&beta) - det).abs() <= 1e-9 * det,
        "N = {}: I^ {} vs {}",
        N,
        bm.det(&beta),
        det
    );
    prop_assert!(
        (bm.det_rate(&beta) - det_rate).abs() <= 1e-6 * (det_rate.abs() + det),
        "N = {}: I^' {} vs {}",
        N,
        bm.det_rate(&beta),
        det_rate
    );
    let via_beta = bm.det_times_acceleration(&beta, &tau) / bm.det(&beta);
    prop_assert!(
        (direct - via_beta).norm() <= 1e-8 * (1.0 + direct.norm()),
        "N = {}: {} vs {}",
        N,
        direct,
        via_beta
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn phi3_is_the_regressor_of_the_step_two_dynamics(seed in any::<u64>()) {
        check_phi3::<3, _>(&ArmModel::default_arm(), &HydraulicParams::default_arm(), seed)?;
        check_phi3::<4, _>(&ArmModel::<4>::excavator(), &HydraulicParams::<4>::excavator(), seed)?;
        let (p2, p3, p4, p5) = (random_plant::<2, _>(seed), random_plant::<3, _>(seed), random_plant::<4, _>(seed), random_plant::<5, _>(seed));
        check_phi3::<2, _>(&p2.plant.arm, &p2.plant.hydraulics, seed)?;
        check_phi3::<3, _>(&p3.plant.arm, &p3.plant.hydraulics, seed)?;
        check_phi3::<4, _>(&p4.plant.arm, &p4.plant.hydraulics, seed)?;
        check_phi3::<5, _>(&p5.plant.arm, &p5.plant.hydraulics, seed)?;
    }

    #[test]
    fn beta_model_at_a_consistent_beta_is_the_model_at_theta(seed in any::<u64>()) {
        check_consistent_beta::<3, _>(&ArmModel::default_arm(), seed)?;
        check_consistent_beta::<4, _>(&ArmModel::<4>::excavator(), seed)?;
        check_consistent_beta::<1, _>(&random_arm::<1>(seed), seed)?;
        check_consistent_beta::<2, _>(&random_arm::<2>(seed), seed)?;
        check_consistent_beta::<4, _>(&random_arm::<4>(seed), seed)?;
        check_consistent_beta::<5, _>(&random_arm::<5>(seed), seed)?;
        check_consistent_beta::<6, _>(&random_arm::<6>(seed), seed)?;
    }
}
