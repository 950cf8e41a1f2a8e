//! Zero heap allocations on the control step and the plant derivative, counted by a global
//! allocator of this test binary (its own process, so nothing else counts).

use ::diarc::core::control::static_start::static_estimate;
use ::diarc::core::control::{
    ControllerKind, FilteredRegressor, LeastSquares, LeastSquaresSettings, RegressionInputs,
    RegressionSettings, Sinusoid, Trajectory,
};
use ::diarc::core::sizes::{Joints, ParamSize};
use ::diarc::sim::testing::BareLoop;
use nalgebra::{SMatrix, SVector};

#[path = "common/counting_allocator.rs"]
mod counting_allocator;
use counting_allocator::{Counting, allocations};

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Run the closed loop for `steps` control periods after `warm_up` and return the
/// allocations counted meanwhile.
fn closed_loop_allocations(kind: ControllerKind, warm_up: usize, steps: usize) -> u64 {
    let mut lp = BareLoop::new(kind);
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
        let n = closed_loop_allocations(kind, 100, 10_000);
        assert_eq!(n, 0, "{kind:?}: {n} allocations over 10,000 steps");
    }
}

/// Allocations of 1,000 estimator samples of an arm of `N` joints (regression filter, least
/// squares with projection and rate limit, the static start, a sinusoid reference) on smooth
/// synthetic signals.
fn estimator_allocations<const N: usize, const P: usize>() -> u64
where
    Joints<N>: ParamSize<P>,
{
    let mut regressor = FilteredRegressor::<N, P>::new(RegressionSettings::default()).unwrap();
    let settings = LeastSquaresSettings::<P>::default();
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
            q_dot: r.qd_dot,
            reference_q_dot: r.qd_dot,
        };
        let (y, psi) = regressor.update(&inputs, 1e-3);
        std::hint::black_box(estimator.update(&y, &psi, 1e-3));
        std::hint::black_box(static_estimate(
            &settings,
            &inputs.gc,
            &gl,
            &inputs.joint_torque,
        ));
    }
    allocations() - before
}

#[test]
fn the_estimator_of_two_three_and_four_joints_does_not_allocate() {
    assert_eq!(estimator_allocations::<2, 3>(), 0, "N = 2");
    assert_eq!(estimator_allocations::<3, 4>(), 0, "N = 3");
    assert_eq!(estimator_allocations::<4, 5>(), 0, "N = 4");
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
