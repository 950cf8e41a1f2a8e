//! Zero heap allocations on the control step and the plant derivative (the closed loop of the
//! 3-joint arm; the plant derivative alone for 2, 3 and 4 joints), counted by a global
//! allocator of this test binary (its own process, so nothing else counts).

use std::hint::black_box;

use ::diarc::core::control::ControllerKind;
use ::diarc::core::plant::Plant;
use ::diarc::core::plant::random_plant::random_plant;
use ::diarc::core::sizes::{Joints, StateSize};
use ::diarc::sim::testing::BareLoop;
use nalgebra::SVector;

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
