//! Zero heap allocations on the control step and the plant derivative, counted by a global
//! allocator of this test binary (its own process, so nothing else counts).

use ::diarc::core::JointVector;
use ::diarc::core::control::{
    Controller, ControllerKind, ControllerSettings, Measurement, Trajectory,
};
use ::diarc::core::plant::{Plant, PlantState};
use ::diarc::sim::integrator::rk4_step;

#[path = "common/counting_allocator.rs"]
mod counting_allocator;
use counting_allocator::{Counting, allocations};

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Run the closed loop for `steps` control periods and return the allocations counted.
fn closed_loop_allocations(kind: ControllerKind, warm_up: usize, steps: usize) -> u64 {
    let plant = Plant::default_arm();
    let settings = ControllerSettings {
        kind,
        ..Default::default()
    };
    let mut ctrl = settings.build(&plant.arm, &plant.hydraulics).unwrap();
    let traj = Trajectory::default();
    let dist = JointVector::repeat(30.0);
    let mut x = plant
        .equilibrium_state(&traj.reference(0.0).qd, &dist, 1e6)
        .unwrap()
        .to_vector();
    let mut before = 0;
    for k in 0..warm_up + steps {
        if k == warm_up {
            before = allocations();
        }
        let t = k as f64 * 1e-3;
        let s = PlantState::from_vector(&x);
        let m = Measurement {
            q: s.q,
            q_dot: s.q_dot,
            p_cap: s.p_cap,
            p_rod: s.p_rod,
        };
        let out = ctrl.step(&m, &traj.reference(t), t);
        for j in 0..10 {
            x = rk4_step(
                |tt, xx| plant.derivative(tt, xx, &out.command, &dist),
                t + j as f64 * 1e-4,
                &x,
                1e-4,
            );
        }
    }
    assert!(
        x.iter().all(|v| v.is_finite()),
        "{kind:?} loop stayed finite"
    );
    allocations() - before
}

#[test]
fn control_step_and_plant_derivative_do_not_allocate() {
    for kind in [
        ControllerKind::Diarc,
        ControllerKind::DirectArc,
        ControllerKind::Robust,
        ControllerKind::Pid,
    ] {
        let n = closed_loop_allocations(kind, 100, 10_000);
        assert_eq!(n, 0, "{kind:?}: {n} allocations over 10,000 steps");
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
