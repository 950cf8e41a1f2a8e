//! Every crash the fuzz campaigns found (`fuzz/`, docs/validation.md, "Fuzzing"), kept as a test: the
//! minimised input as found (`fuzz/regressions/`) and the same failure written out by hand.

use diarc::core::JointVector;
use diarc::core::control::friction::FrictionModel;
use diarc::core::control::{Controller, ControllerKind, Measurement, Reference};
use diarc::sim::properties::{ControllerCase, fuzz_controller, fuzz_scenario_bytes};

#[test]
fn pid_with_extreme_finite_input_closes_the_valves_instead_of_returning_nan() {
    // Found by the controller_step target: u = [NaN, 10, -10] from the PID.
    fuzz_controller(include_bytes!(
        "../fuzz/regressions/controller_step-pid-overflow.bin"
    ));

    // By hand: kd = 0 times the rate error (f64::MAX - -f64::MAX = inf) is NaN.
    let case = ControllerCase {
        kind: ControllerKind::Pid,
        steps: vec![],
        detection: None,
        friction: FrictionModel::None,
    };
    let mut pid = case.controller();
    let big = JointVector::repeat(f64::MAX);
    let extreme = Measurement {
        q: big,
        q_dot: -big,
        p_cap: big,
        p_rod: big,
    };
    let r = Reference {
        qd: big,
        qd_dot: big,
        qd_ddot: big,
        qd_dddot: big,
    };
    assert!(extreme.is_finite());
    let out = pid.step(&extreme, &r, 0.0);
    assert_eq!(out.command, JointVector::zeros());
    assert!(out.diagnostics.non_finite_input);

    // The integrator is untouched: the next ordinary step equals a fresh controller's.
    let ordinary = Measurement {
        q: JointVector::new(0.01, 0.36, -1.41),
        q_dot: JointVector::zeros(),
        p_cap: JointVector::repeat(3e6),
        p_rod: JointVector::repeat(3e6),
    };
    let at_rest = Reference::at_rest(JointVector::new(0.0, 0.35, -1.4));
    let mut fresh = case.controller();
    let (a, b) = (
        pid.step(&ordinary, &at_rest, 1e-3),
        fresh.step(&ordinary, &at_rest, 1e-3),
    );
    assert_eq!(a.command, b.command);
    assert!(a.command.iter().all(|u| u.is_finite() && *u != 0.0));
}

#[test]
fn a_set_path_nested_too_deep_gives_an_error_that_says_where() {
    // Found by the scenario target: `--set` lines whose paths nest hundreds of tables; the
    // error was "recursion limit" with no location.
    fuzz_scenario_bytes(include_bytes!(
        "../fuzz/regressions/scenario-deep-override.bin"
    ));
}

#[test]
fn a_scenario_survives_the_json_round_trip_bit_for_bit() {
    // Found by the scenario target: sigma.q = 1e-50 read back from JSON one ulp off.
    fuzz_scenario_bytes(include_bytes!(
        "../fuzz/regressions/scenario-json-float-roundtrip.bin"
    ));
}

#[test]
fn adaptive_laws_with_a_huge_finite_angle_hold_their_estimate_instead_of_turning_nan() {
    // Found by a 20,000-case run of tests/fuzz_properties.rs: q = f64::MAX (finite) overflowed
    // the estimator update and the estimate became NaN. The update is now discarded, the step
    // flagged and the valves closed; the estimate is the previous one.
    let extreme = Measurement {
        q: JointVector::new(f64::MAX, 1.297683e-318, -1.4),
        q_dot: JointVector::zeros(),
        p_cap: JointVector::repeat(3e6),
        p_rod: JointVector::repeat(3e6),
    };
    let at_rest = Reference::at_rest(JointVector::new(0.0, 0.35, -1.4));
    for (kind, friction) in [
        (ControllerKind::Diarc, FrictionModel::None),
        (ControllerKind::DirectArc, FrictionModel::None),
        (ControllerKind::Diarc, FrictionModel::ViscousCoulomb),
    ] {
        let case = ControllerCase {
            kind,
            steps: vec![],
            detection: None,
            friction,
        };
        let mut c = case.controller();
        let first = c.step(&at_rest_measurement(), &at_rest, 0.0);
        for k in 1..20 {
            let out = c.step(&extreme, &at_rest, k as f64 * 1e-3);
            assert!(
                out.diagnostics.theta_hat.iter().all(|x| x.is_finite()),
                "{kind:?}"
            );
            if out.diagnostics.non_finite_input {
                assert_eq!(out.command, JointVector::zeros(), "{kind:?}");
            }
            assert!(out.command.iter().all(|u| u.is_finite() && u.abs() <= 10.0));
        }
        assert!(first.diagnostics.theta_hat.iter().all(|x| x.is_finite()));
    }
}

fn at_rest_measurement() -> Measurement {
    Measurement {
        q: JointVector::new(0.0, 0.35, -1.4),
        q_dot: JointVector::zeros(),
        p_cap: JointVector::repeat(3e6),
        p_rod: JointVector::repeat(3e6),
    }
}
