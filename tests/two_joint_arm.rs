//! A 2-joint arm (N = 2) read from a URDF and a scenario fixture (tests/fixtures/
//! paper_boom_stick.*): the paper arm's boom and stick with its swing held at q = 0, and
//! paper-constant's cylinders, reference, disturbance, payload and gains for those joints.
//! DIARC tracks it to the paper's targets of those joints, and Theorem 1A's closed-loop check
//! holds as on the paper arm (tests/controller_evidence.rs).

use std::path::Path;

use diarc::core::arm::payload_split;
use diarc::sim::{Outcome, RunResult, Scenario, Simulation};
use nalgebra::{Vector2, Vector3};

fn fixture() -> Scenario<2, 3> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/paper_boom_stick.toml");
    Scenario::<2, 3>::from_file(&path).expect("the fixture is a valid 2-joint scenario")
}

fn run() -> RunResult<2, 3> {
    let r = Simulation::new(fixture())
        .expect("valid")
        .run_scenario(&mut ())
        .expect("runs");
    assert_eq!(r.outcome, Outcome::Completed);
    r
}

/// The fixture's arm is the paper arm with the swing locked at 0: its mass matrix and gravity
/// are the paper arm's boom-stick block at swing = 0 (the payload's parts too).
#[test]
fn the_fixture_is_the_paper_arms_boom_and_stick() {
    let two = fixture().load_arm().unwrap();
    let three = Scenario::<3>::default().load_arm().unwrap();
    for (qb, qs, vb, vs) in [(0.35, -1.4, 0.0, 0.0), (0.1, -2.2, 0.3, -0.4)] {
        let a = payload_split(&two, &Vector2::new(qb, qs), &Vector2::new(vb, vs));
        let b = payload_split(
            &three,
            &Vector3::new(0.0, qb, qs),
            &Vector3::new(0.0, vb, vs),
        );
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-12 * (1.0 + y.abs());
        for i in 0..2 {
            assert!(close(a.gc[i], b.gc[i + 1]) && close(a.gl[i], b.gl[i + 1]));
            for j in 0..2 {
                assert!(
                    close(a.mc[(i, j)], b.mc[(i + 1, j + 1)]),
                    "Mc at {qb}, {qs}"
                );
                assert!(
                    close(a.ml[(i, j)], b.ml[(i + 1, j + 1)]),
                    "ML at {qb}, {qs}"
                );
                assert!(
                    close(a.cc[(i, j)], b.cc[(i + 1, j + 1)]),
                    "Cc at {qb}, {qs}"
                );
            }
        }
    }
}

/// Theorems 1B and 2 with T~ = 0: the paper's targets of its boom and stick (max |z1| 2.0 /
/// 1.5 mrad, 0.1 mrad over the last 2 s, no saturation; payload within 1 %, torques within 2 %).
#[test]
fn diarc_tracks_and_identifies_on_two_joints() {
    let r = run();
    let m = &r.metrics;
    assert_eq!(m.joint_names, ["boom", "stick"]);
    for (z, target) in m.max_abs_z1.iter().zip([2.0e-3, 1.5e-3]) {
        assert!(*z <= target, "max |z1| {:?}", m.max_abs_z1);
    }
    let end = m.simulated_time;
    for s in r
        .record
        .samples()
        .iter()
        .filter(|s| s.t >= end - 2.0 - 1e-9)
    {
        assert!(s.z1.amax() <= 1e-4, "|z1| = {} at t = {}", s.z1.amax(), s.t);
    }
    assert_eq!(m.saturated_fraction_any, 0.0);
    let e = &m.theta_error_relative_final;
    assert!(e[0].abs() <= 0.01, "payload error {}", e[0]);
    assert!(
        e[1..].iter().all(|t| t.abs() <= 0.02),
        "torque errors {e:?}"
    );
}

/// Theorem 1A on two joints: (18)(i) within eps2 at every control sample and V3 ending under
/// the bound (40).
#[test]
fn lyapunov_function_ends_under_the_theorem_1a_bound_on_two_joints() {
    let r = run();
    let t = r.metrics.theorem_1a.expect("computed for diarc");
    eprintln!("{t:#?}");
    assert_eq!(t.stride, 1);
    assert!(
        t.condition_18_max <= t.eps2,
        "robust condition (18)(i): {} > eps2 = {}",
        t.condition_18_max,
        t.eps2
    );
    assert!(t.lambda_v > 0.0 && t.max_ratio.is_finite());
    assert!(
        t.final_ratio <= 1.0,
        "V3 / bound at the end: {}",
        t.final_ratio
    );
}
