//! Zero heap allocations on the control step and the plant derivative (the closed loop of the
//! 3-joint arm; every controller kind and the plant derivative alone for 2, 3 and 4 joints: a
//! random 2-joint plant, the paper's arm and the excavator),
//! counted by a global allocator of this test binary (its own process, so nothing else counts).

use std::hint::black_box;

use ::diarc::core::arm::ArmModel;
use ::diarc::core::control::friction::FrictionModel;
use ::diarc::core::control::static_start::static_estimate;
use ::diarc::core::control::{
    Controller, ControllerKind, ControllerSettings, FilteredRegressor, LeastSquares,
    LeastSquaresSettings, Measurement, Reference, RegressionInputs, RegressionSettings, Sinusoid,
    Trajectory,
};
use ::diarc::core::hydraulics::HydraulicParams;
use ::diarc::core::plant::Plant;
use ::diarc::core::plant::random_plant::random_plant;
use ::diarc::core::sizes::{Joints, ParamSize, StateSize};
use ::diarc::sim::testing::BareLoop;
use nalgebra::{SMatrix, SVector};

#[path = "common/counting_allocator.rs"]
mod counting_allocator;
use counting_allocator::{Counting, allocations};

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Run the closed loop for `steps` control periods after `warm_up` and return the
/// allocations counted meanwhile.
fn closed_loop_allocations(mut lp: BareLoop, warm_up: usize, steps: usize) -> u64 {
    let kind = lp.controller.kind();
    for _ in 0..warm_up {
        lp.step();
    }
    let before = allocations();
    for _ in 0..steps {
        lp.step();
    }
    let counted = allocations() - before;
    assert!(
        lp.state.iter().all(|v| v.is_finite()),
        "{kind:?} loop stayed finite"
    );
    counted
}

#[test]
fn control_step_and_plant_derivative_do_not_allocate() {
    for kind in ControllerKind::ALL {
        let n = closed_loop_allocations(BareLoop::new(kind), 100, 10_000);
        assert_eq!(n, 0, "{kind:?}: {n} allocations over 10,000 steps");
    }
    // DIARC with rod friction in its model: a boxed law (boxed once, when built), whose
    // steps allocate nothing either.
    let n = closed_loop_allocations(BareLoop::with_rod_friction(), 100, 10_000);
    assert_eq!(
        n, 0,
        "DIARC with rod friction: {n} allocations over 10,000 steps"
    );
}

/// Every controller kind of an `N`-joint arm, stepped `steps` times (after 100 warm-up steps)
/// on measurements that move every sample (rates, pressures and a reference drifting from
/// `q`, rad), with the allocations counted meanwhile.
fn controller_step_allocations<const N: usize, const P: usize>(
    arm: &ArmModel<N>,
    hydraulics: &HydraulicParams<N>,
    q: SVector<f64, N>,
    steps: usize,
) -> Vec<(ControllerKind, FrictionModel, u64)>
where
    Joints<N>: ParamSize<P>,
{
    let mut counts = Vec::new();
    // Every kind, then DIARC with each rod friction model (its boxed law at `A = 2N+1`, `3N+1`).
    let laws = ControllerKind::ALL
        .map(|kind| (kind, FrictionModel::None))
        .into_iter()
        .chain(
            [FrictionModel::Viscous, FrictionModel::ViscousCoulomb]
                .map(|f| (ControllerKind::Diarc, f)),
        );
    for (kind, friction) in laws {
        let mut settings = ControllerSettings::<N, P> {
            kind,
            ..ControllerSettings::for_joints()
        };
        settings.friction.model = friction;
        let mut ctrl = settings.build(arm, hydraulics).unwrap();
        let sample = |k: usize| {
            let s = (k as f64 * 1e-3).sin();
            let m = Measurement {
                q: q.add_scalar(0.01 * s),
                q_dot: SVector::repeat(0.05 * s),
                p_cap: SVector::repeat(2.0e6 + 1.0e5 * s),
                p_rod: SVector::repeat(1.5e6 - 1.0e5 * s),
            };
            (m, Reference::at_rest(q.add_scalar(0.02 * s)))
        };
        for k in 0..100 {
            let (m, r) = sample(k);
            ctrl.step(&m, &r, k as f64 * 1e-3);
        }
        let before = allocations();
        let mut finite = true;
        for k in 100..100 + steps {
            let (m, r) = sample(k);
            let out = ctrl.step(&m, &r, k as f64 * 1e-3);
            finite &= out.command.iter().all(|u| u.is_finite());
        }
        counts.push((kind, friction, allocations() - before));
        assert!(
            finite,
            "N = {N}, {kind:?}, {friction:?}: a non-finite command"
        );
    }
    counts
}

#[test]
fn control_step_does_not_allocate_for_two_three_and_four_joints() {
    let r = random_plant::<2, _>(20261217);
    let two =
        controller_step_allocations::<2, _>(&r.plant.arm, &r.plant.hydraulics, r.posture, 2_000);
    let three = controller_step_allocations::<3, _>(
        &ArmModel::default_arm(),
        &HydraulicParams::default_arm(),
        SVector::from([0.0, 0.35, -1.4]),
        2_000,
    );
    let excavator = ArmModel::<4>::excavator();
    let mid = (excavator.lower_limits() + excavator.upper_limits()) * 0.5;
    let four = controller_step_allocations::<4, _>(
        &excavator,
        &HydraulicParams::<4>::excavator(),
        mid,
        2_000,
    );
    for (n, counts) in [(2, two), (3, three), (4, four)] {
        for (kind, friction, count) in counts {
            assert_eq!(
                count, 0,
                "N = {n}, {kind:?}, friction {friction:?}: {count} allocations over 2,000 steps"
            );
        }
    }
}

/// Evaluate `plant`'s derivative `calls` times at its equilibrium at `posture`, every valve
/// open by 1 V against a 30 N m disturbance per joint, and return the allocations counted.
fn derivative_allocations<const N: usize, const S: usize>(
    plant: &Plant<N, S>,
    posture: &SVector<f64, N>,
    calls: usize,
) -> u64
where
    Joints<N>: StateSize<S>,
{
    let disturbance = SVector::<f64, N>::repeat(30.0);
    let x = plant
        .equilibrium_state(posture, &disturbance, 1e6)
        .expect("the posture can be held")
        .to_vector();
    let command = SVector::<f64, N>::repeat(1.0);
    let before = allocations();
    let mut sum = 0.0;
    for k in 0..calls {
        let t = k as f64 * 1e-4;
        sum += plant
            .derivative(t, black_box(&x), black_box(&command), &disturbance)
            .sum();
    }
    let counted = allocations() - before;
    assert!(sum.is_finite(), "N = {N}: the derivative stayed finite");
    counted
}

#[test]
fn plant_derivative_does_not_allocate_for_two_three_and_four_joints() {
    let two = random_plant::<2, _>(20261217);
    let n = derivative_allocations(&two.plant, &two.posture, 10_000);
    assert_eq!(
        n, 0,
        "N = 2 (random chain): {n} allocations over 10,000 calls"
    );
    let paper = SVector::from([0.0, 0.35, -1.4]);
    let n = derivative_allocations(&Plant::default_arm(), &paper, 10_000);
    assert_eq!(
        n, 0,
        "N = 3 (default arm): {n} allocations over 10,000 calls"
    );
    let dig = SVector::from([0.0, 0.3, -1.6, -0.8]);
    let n = derivative_allocations(&Plant::excavator(), &dig, 10_000);
    assert_eq!(n, 0, "N = 4 (excavator): {n} allocations over 10,000 calls");
}

/// Allocations of 1,000 estimator samples of an arm of `N` joints (regression filter, least
/// squares with projection and rate limit, the static start, a sinusoid reference) on smooth
/// synthetic signals; with `detect`, the change detector armed from the start at a threshold
/// that raises alarms, so its responses run too.
fn estimator_allocations<const N: usize, const P: usize>(detect: bool) -> u64
where
    Joints<N>: ParamSize<P>,
{
    let mut regressor = FilteredRegressor::<N, P>::new(RegressionSettings::default()).unwrap();
    let mut settings = LeastSquaresSettings::<P>::default();
    let d = &mut settings.change_detection;
    (d.enabled, d.threshold, d.drift, d.warm_up, d.hold_off) = (detect, 1e-3, 0.0, 0.0, 0.01);
    let mut estimator = LeastSquares::<N, P>::new(settings).unwrap();
    let reference = Trajectory::Sinusoid(
        Sinusoid::new(
            SVector::<f64, N>::repeat(0.1),
            SVector::repeat(0.2),
            SVector::repeat(0.5),
            SVector::zeros(),
        )
        .unwrap(),
    );
    let mut alarms = 0;
    let before = allocations();
    for k in 0..1000 {
        let t = k as f64 * 1e-3;
        let r = reference.reference(t);
        let m = SMatrix::<f64, N, N>::identity() * (2.0 + t.sin());
        let gl = SVector::<f64, N>::from_fn(|i, _| 5.0 + i as f64 + (3.0 * t).cos());
        let inputs = RegressionInputs {
            mc: m,
            ml: m * 0.1,
            mc_dot: m * 0.01,
            ml_dot: m * 0.001,
            cc_qdot: r.qd_dot * 0.3,
            cl_qdot: r.qd_dot * 0.03,
            gc: gl * 10.0,
            gl,
            joint_torque: gl * 25.0 + r.qd_ddot,
            // No rod friction rows here: the moment arms are not used.
            moment_arm: SVector::zeros(),
            q_dot: r.qd_dot,
            reference_q_dot: r.qd_dot,
        };
        let (y, psi) = regressor.update(&inputs, 1e-3);
        let diag = std::hint::black_box(estimator.update(&y, &psi, 1e-3));
        alarms += diag.change_detections;
        std::hint::black_box(static_estimate(
            &settings,
            &inputs.gc,
            &gl,
            &inputs.joint_torque,
        ));
    }
    let allocated = allocations() - before;
    assert_eq!(alarms > 0, detect, "alarms {alarms}");
    allocated
}

#[test]
fn the_estimator_of_two_three_and_four_joints_does_not_allocate() {
    for detect in [false, true] {
        assert_eq!(estimator_allocations::<2, 3>(detect), 0, "N = 2, {detect}");
        assert_eq!(estimator_allocations::<3, 4>(detect), 0, "N = 3, {detect}");
        assert_eq!(estimator_allocations::<4, 5>(detect), 0, "N = 4, {detect}");
    }
}

#[test]
fn the_counter_sees_allocations() {
    let before = allocations();
    let v: Vec<u64> = std::hint::black_box(vec![1, 2, 3]);
    assert_eq!(v.len(), 3);
    assert!(
        allocations() > before,
        "a Vec must be counted, or the zero above proves nothing"
    );
}
