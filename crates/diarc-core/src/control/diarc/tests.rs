//! The exact derivative of `PLd` (dual numbers) against central finite differences, and the
//! step's contract (finite output, closed valve on non-finite input), on the paper's arm,
//! random chains of 2 to 5 joints and the 4-joint excavator.

use nalgebra::SVector;
use num_dual::Dual64;
use proptest::prelude::*;

use super::desired_force::{StepOneInputs, step_one};
use super::*;
use crate::JointVector;
use crate::arm::random_chain::SplitMix;
use crate::control::settings::{ControllerKind, ControllerSettings};
use crate::plant::random_plant::{random_plant, random_posture, uniform};
use crate::sizes::{Joints, ParamSize};

fn inputs_at<const N: usize, const P: usize>(
    s: f64,
    base: &StepOneInputs<f64, N, P>,
    dir: &StepOneInputs<f64, N, P>,
) -> StepOneInputs<f64, N, P> {
    StepOneInputs {
        q: base.q + dir.q * s,
        q_dot: base.q_dot + dir.q_dot * s,
        theta: base.theta + dir.theta * s,
        dc: base.dc + dir.dc * s,
        rod_friction: None,
        qd: base.qd + dir.qd * s,
        qd_dot: base.qd_dot + dir.qd_dot * s,
        qd_ddot: base.qd_ddot + dir.qd_ddot * s,
    }
}

/// `x + dx eps`.
fn dual_of<const D: usize>(x: &SVector<f64, D>, dx: &SVector<f64, D>) -> SVector<Dual64, D> {
    SVector::from_fn(|i, _| Dual64::new(x[i], dx[i]))
}

/// dPLd along (q', q'', theta', dc', t) by one dual pass equals the central difference, its
/// real part is the plain f64 evaluation, and the controller's split-seeded pass gives both.
fn check_pld_derivative<const N: usize, const P: usize>(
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
    let mut theta = uniform::<P>(&mut rng, -60.0, 60.0);
    theta[0] = rng.uniform(0.0, 50.0);
    let base = StepOneInputs::<f64, N, P> {
        q,
        q_dot: uniform(&mut rng, -1.0, 1.0),
        theta,
        dc: uniform(&mut rng, -2.0, 2.0),
        rod_friction: None,
        qd: q + uniform(&mut rng, -0.01, 0.01),
        qd_dot: uniform(&mut rng, -0.3, 0.3),
        qd_ddot: uniform(&mut rng, -2.0, 2.0),
    };
    let dir = StepOneInputs::<f64, N, P> {
        q: base.q_dot,
        q_dot: uniform(&mut rng, -5.0, 5.0),
        theta: uniform(&mut rng, -50.0, 50.0),
        dc: uniform(&mut rng, -0.5, 0.5),
        rod_friction: None,
        qd: base.qd_dot,
        qd_dot: base.qd_ddot,
        qd_ddot: uniform(&mut rng, -4.0, 4.0),
    };
    let dual = StepOneInputs::<Dual64, N, P> {
        q: dual_of(&base.q, &dir.q),
        q_dot: dual_of(&base.q_dot, &dir.q_dot),
        theta: dual_of(&base.theta, &dir.theta),
        dc: dual_of(&base.dc, &dir.dc),
        rod_friction: None,
        qd: dual_of(&base.qd, &dir.qd),
        qd_dot: dual_of(&base.qd_dot, &dir.qd_dot),
        qd_ddot: dual_of(&base.qd_ddot, &dir.qd_ddot),
    };
    let full = step_one(arm, &geometry, &gains, &dual);
    let exact = full.pld.map(|d| d.eps);
    let eps = 1e-6;
    let plus = step_one(arm, &geometry, &gains, &inputs_at(eps, &base, &dir)).pld;
    let minus = step_one(arm, &geometry, &gains, &inputs_at(-eps, &base, &dir)).pld;
    let fd = (plus - minus) / (2.0 * eps);
    let scale = 1.0 + exact.norm();
    prop_assert!(
        (exact - fd).norm() <= 1e-5 * scale,
        "N = {}: dual {} vs central difference {}",
        N,
        exact,
        fd
    );
    let plain = step_one(arm, &geometry, &gains, &base).pld;
    prop_assert!((full.pld.map(|d| d.re) - plain).norm() <= 1e-12 * (1.0 + plain.norm()));
    // The controller's pass (the model split with its rates along q' at q'' = 0, and
    // C(q, q') qr' with its whole rate from the dual kinematics) gives the same value and
    // derivative.
    let trig = crate::arm::JointTrig::new(&base.q);
    let (split, _, kin_rate) = crate::arm::payload_split_rate(arm, &trig, &base.q_dot);
    let j = super::desired_force::guarded_moment_arms(&geometry, &dual.q);
    let seeded =
        super::desired_force::step_one_split_seed(arm, &gains, &dual, &split, &kin_rate, &j);
    let (se, fe) = (seeded.pld.map(|d| d.eps), exact);
    prop_assert!(
        (se - fe).norm() <= 1e-10 * (1.0 + fe.norm()),
        "N = {}: split seed {} vs full {}",
        N,
        se,
        fe
    );
    prop_assert!((seeded.pld.map(|d| d.re) - plain).norm() <= 1e-12 * (1.0 + plain.norm()));
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn pld_directional_derivative_matches_central_differences(seed in any::<u64>()) {
        check_pld_derivative::<3, _>(&ArmModel::default_arm(), &HydraulicParams::default_arm(), seed)?;
        check_pld_derivative::<4, _>(&ArmModel::<4>::excavator(), &HydraulicParams::<4>::excavator(), seed)?;
        let (p2, p3, p4, p5) = (random_plant::<2, _>(seed), random_plant::<3, _>(seed), random_plant::<4, _>(seed), random_plant::<5, _>(seed));
        check_pld_derivative::<2, _>(&p2.plant.arm, &p2.plant.hydraulics, seed)?;
        check_pld_derivative::<3, _>(&p3.plant.arm, &p3.plant.hydraulics, seed)?;
        check_pld_derivative::<4, _>(&p4.plant.arm, &p4.plant.hydraulics, seed)?;
        check_pld_derivative::<5, _>(&p5.plant.arm, &p5.plant.hydraulics, seed)?;
    }
}

/// A measurement near `q` (rad) with small rates and chamber pressures of 1-3 MPa.
fn measurement_near<const N: usize>(q: SVector<f64, N>, seed: u64) -> Measurement<N> {
    let mut rng = SplitMix::new(seed);
    Measurement {
        q,
        q_dot: uniform(&mut rng, -0.03, 0.03),
        p_cap: uniform(&mut rng, 1.0e6, 3.0e6),
        p_rod: uniform(&mut rng, 1.0e6, 3.0e6),
    }
}

/// Every controller kind builds on the arm, and over 20 samples tracking a nearby reference
/// returns a finite command within the valve's range with finite diagnostics; a non-finite
/// measurement closes the valves.
fn check_every_kind<const N: usize, const P: usize>(
    arm: &ArmModel<N>,
    h: &HydraulicParams<N>,
    q: SVector<f64, N>,
) where
    Joints<N>: ParamSize<P>,
{
    for kind in ControllerKind::ALL {
        let settings = ControllerSettings::<N, P> {
            kind,
            ..ControllerSettings::for_joints()
        };
        let mut ctrl = settings
            .build(arm, h)
            .unwrap_or_else(|e| panic!("N = {N}, {kind}: {e}"));
        let r = Reference::at_rest(q.add_scalar(0.01));
        for k in 0..20 {
            let out = ctrl.step(&measurement_near(q, k), &r, k as f64 * 1e-3);
            let d = &out.diagnostics;
            assert!(!d.non_finite_input, "N = {N}, {kind}: step {k} flagged");
            assert!(
                out.command
                    .iter()
                    .all(|u| u.is_finite() && u.abs() <= h.input_saturation),
                "N = {N}, {kind}: u = {}",
                out.command
            );
            let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
            assert!(
                finite(d.z2.as_slice())
                    && finite(d.z3.as_slice())
                    && finite(d.theta_hat.as_slice())
            );
            assert_eq!(d.theta_hat.len(), N + 1);
        }
        let mut bad = measurement_near(q, 99);
        bad.p_cap[N - 1] = f64::NAN;
        let out = ctrl.step(&bad, &r, 0.1);
        assert!(out.diagnostics.non_finite_input && out.command == SVector::<f64, N>::zeros());
    }
}

#[test]
fn every_controller_kind_gives_a_finite_command_for_every_joint_count() {
    let mut rng = SplitMix::new(20261217);
    check_every_kind::<3, _>(
        &ArmModel::default_arm(),
        &HydraulicParams::default_arm(),
        JointVector::new(0.0, 0.35, -1.4),
    );
    let excavator = ArmModel::<4>::excavator();
    let mid = (excavator.lower_limits() + excavator.upper_limits()) * 0.5;
    check_every_kind::<4, _>(&excavator, &HydraulicParams::<4>::excavator(), mid);
    for seed in [1, 2, 3] {
        let (p2, p3, p4, p5) = (
            random_plant::<2, _>(seed).plant,
            random_plant::<3, _>(seed).plant,
            random_plant::<4, _>(seed).plant,
            random_plant::<5, _>(seed).plant,
        );
        check_every_kind::<2, _>(&p2.arm, &p2.hydraulics, random_posture(&mut rng, 0.2));
        check_every_kind::<3, _>(&p3.arm, &p3.hydraulics, random_posture(&mut rng, 0.2));
        check_every_kind::<4, _>(&p4.arm, &p4.hydraulics, random_posture(&mut rng, 0.2));
        check_every_kind::<5, _>(&p5.arm, &p5.hydraulics, random_posture(&mut rng, 0.2));
    }
}

fn measurement() -> Measurement {
    Measurement {
        q: JointVector::new(0.0, 0.35, -1.4),
        q_dot: JointVector::new(0.01, -0.02, 0.03),
        p_cap: JointVector::new(1.0e6, 1.6e6, 1.0e6),
        p_rod: JointVector::new(1.9e6, 1.0e6, 2.9e6),
    }
}

#[test]
fn non_finite_measurement_closes_the_valves_and_keeps_the_state() {
    let arm = ArmModel::default_arm();
    let h = HydraulicParams::default_arm();
    let mut ctrl = ControllerSettings::default().build(&arm, &h).unwrap();
    let r = Reference::at_rest(JointVector::new(0.0, 0.35, -1.4));
    let mut reference = ctrl.clone();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let mut m = measurement();
        m.p_rod[1] = bad;
        let out = ctrl.step(&m, &r, 0.0);
        assert_eq!(out.command, JointVector::zeros());
        assert!(out.diagnostics.non_finite_input);
    }
    // The bad samples left no trace: the next good step equals a fresh controller's.
    let a = ctrl.step(&measurement(), &r, 0.0);
    let b = reference.step(&measurement(), &r, 0.0);
    assert_eq!(a, b);
    assert!(a.command.iter().all(|u| u.is_finite() && u.abs() <= 10.0));
}

#[test]
fn reset_returns_to_the_initial_estimate() {
    let arm = ArmModel::default_arm();
    let h = HydraulicParams::default_arm();
    let mut ctrl = ControllerSettings::default().build(&arm, &h).unwrap();
    let r = Reference::at_rest(JointVector::new(0.0, 0.3, -1.4));
    let first = ctrl.step(&measurement(), &r, 0.0);
    for k in 1..50 {
        ctrl.step(&measurement(), &r, k as f64 * 1e-3);
    }
    ctrl.reset();
    assert_eq!(ctrl.step(&measurement(), &r, 0.0), first);
}
