//! One control step of each controller (estimator included), of DIARC with rod friction in its
//! design model (`diarc_friction`, on robust-friction's plant), and one plant derivative
//! (dynamics + hydraulics), at a state reached by running the paper's scenario for 2 s.
//! Targets: DIARC step <= 2 us, plant derivative <= 500 ns. Run: `cargo bench --bench control_step`.

use std::hint::black_box;

use ::diarc::core::JointVector;
use ::diarc::core::control::{AnyController, Controller, ControllerKind, Measurement, Reference};
use ::diarc::core::plant::{Plant, PlantState, PlantVector};
use ::diarc::sim::integrator::rk4_step;
use ::diarc::sim::testing::BareLoop;
use criterion::{Criterion, criterion_group, criterion_main};

/// Run the loop `lp` for 2 s; return the controller, state and reference there.
fn warmed_up(mut lp: BareLoop) -> (AnyController, Plant, PlantVector, Reference, f64) {
    for _ in 0..2000 {
        lp.step();
    }
    let t = lp.time();
    (
        lp.controller,
        lp.plant,
        lp.state,
        lp.trajectory.reference(t),
        t,
    )
}

fn control_step(c: &mut Criterion) {
    let mut g = c.benchmark_group("control_step");
    let laws = ControllerKind::ALL.map(|kind| (kind.name(), BareLoop::new(kind)));
    let friction = [("diarc_friction", BareLoop::with_rod_friction())];
    for (name, lp) in laws.into_iter().chain(friction) {
        let (mut ctrl, _, x, r, t) = warmed_up(lp);
        let s = PlantState::from_vector(&x);
        let m = Measurement {
            q: s.q,
            q_dot: s.q_dot,
            p_cap: s.p_cap,
            p_rod: s.p_rod,
        };
        // The same controller steps again and again on one measurement: its estimator and
        // filters keep updating, as on a machine holding still.
        g.bench_function(name, |b| {
            b.iter(|| ctrl.step(black_box(&m), black_box(&r), t))
        });
    }
    g.finish();

    let (_, plant, x, _, _) = warmed_up(BareLoop::new(ControllerKind::Diarc));
    let u = JointVector::new(0.3, -0.2, 0.1);
    let dist = JointVector::repeat(30.0);
    c.bench_function("plant/derivative", |b| {
        b.iter(|| plant.derivative(0.0, black_box(&x), black_box(&u), black_box(&dist)))
    });
    c.bench_function("plant/rk4_control_period (10 sub-steps)", |b| {
        b.iter(|| {
            let mut y = *black_box(&x);
            for j in 0..10 {
                y = rk4_step(
                    |tt, xx| plant.derivative(tt, xx, &u, &dist),
                    j as f64 * 1e-4,
                    &y,
                    1e-4,
                );
            }
            y
        })
    });
}

criterion_group!(benches, control_step);
criterion_main!(benches);
