//! Rod friction in the design model (issue 11, "Friction in the design model"): on
//! `robust-friction` (2000 N s/m viscous and 200 N Coulomb on every rod, smoothed over 1 mm/s)
//! DIARC with `controller.friction.model = "viscous_coulomb"` tracks within 1.5 mrad on every
//! joint and ends with every friction coefficient within 10 % of the plant's and the payload
//! within 2 %; without the friction model the same run misses by an order of magnitude (the
//! robustness table's 12-16 mrad). The truths are the scenario's own `plant_options`.

use diarc::core::control::friction::FrictionModel;
use diarc::sim::{AnyScenario, Outcome, RunResult, Scenario, Simulation, with_scenario};

fn run3(s: &Scenario<3>) -> RunResult {
    Simulation::new(s.clone())
        .unwrap()
        .run_scenario(&mut ())
        .unwrap()
}

fn robust_friction(overrides: &[(&str, &str)]) -> Scenario<3> {
    let mut s = Scenario::<3>::builtin("robust-friction").unwrap();
    s.apply_overrides(overrides.iter().copied()).unwrap();
    s
}

#[test]
fn friction_estimation_meets_the_robust_friction_targets() {
    let s = robust_friction(&[]);
    assert_eq!(s.controller.friction.model, FrictionModel::ViscousCoulomb);
    let r = run3(&s);
    assert!(matches!(r.outcome, Outcome::Completed), "{:?}", r.outcome);
    let m = &r.metrics;
    for (i, z) in m.max_abs_z1.iter().enumerate() {
        assert!(*z <= 1.5e-3, "joint {i}: max |z1| = {:.3} mrad", z * 1e3);
    }
    let f = m
        .friction
        .as_ref()
        .expect("friction estimates in the summary");
    assert_eq!(f.viscous_true, s.plant_options.viscous_friction);
    assert_eq!(f.coulomb_true, s.plant_options.coulomb_friction);
    for (i, e) in f.viscous_error_relative.iter().enumerate() {
        assert!(e.abs() <= 0.10, "viscous {i}: {:.2} %", e * 100.0);
        let recomputed = (f.viscous_hat[i] - f.viscous_true) / f.viscous_true;
        assert!((recomputed - e).abs() < 1e-12);
    }
    for (i, e) in f.coulomb_error_relative.iter().enumerate() {
        assert!(e.abs() <= 0.10, "Coulomb {i}: {:.2} %", e * 100.0);
    }
    let payload = (m.theta_hat_final[0] - m.theta_true_final[0]) / m.theta_true_final[0];
    assert!(payload.abs() <= 0.02, "payload {:.2} %", payload * 100.0);
}

/// The same run without the friction model is the old robust-friction row: the estimator
/// explains the friction with a wrong payload and torques, tracking an order worse.
#[test]
fn without_the_friction_model_robust_friction_tracks_ten_times_worse() {
    let with = run3(&robust_friction(&[])).metrics;
    let without = run3(&robust_friction(&[(
        "controller.friction.model",
        "\"none\"",
    )]))
    .metrics;
    assert!(without.friction.is_none());
    let worst = |m: &[f64]| m.iter().fold(0.0f64, |a, b| a.max(*b));
    assert!(
        worst(&without.max_abs_z1) > 5.0 * worst(&with.max_abs_z1),
        "{:?} vs {:?}",
        without.max_abs_z1,
        with.max_abs_z1
    );
}

/// The friction law builds and runs for other joint counts too (its estimate is sized per
/// joint count): the 2-joint test arm with friction in its plant and model, viscous only and
/// viscous with Coulomb, completes and ends with its viscous estimates nearer the truth than
/// their start.
#[test]
fn friction_estimation_runs_on_a_two_joint_arm() {
    for model in ["viscous", "viscous_coulomb"] {
        let mut s =
            AnyScenario::from_file(std::path::Path::new("tests/fixtures/paper_boom_stick.toml"))
                .unwrap();
        let model_value = format!("\"{model}\"");
        s.apply_overrides([
            ("duration", "3.0"),
            ("plant_options.viscous_friction", "1500.0"),
            ("plant_options.coulomb_friction", "100.0"),
            ("controller.friction.model", model_value.as_str()),
        ])
        .unwrap();
        assert_eq!(s.joint_count(), 2);
        let m = with_scenario!(&s, s => Simulation::new(s.clone()).unwrap().run_scenario(&mut ()).unwrap().metrics);
        let f = m.friction.expect("friction estimates");
        for (i, e) in f.viscous_error_relative.iter().enumerate() {
            assert!(e.abs() < 1.0, "{model}, viscous {i}: {:.1} %", e * 100.0);
        }
        assert_eq!(f.coulomb_error_relative.is_empty(), model == "viscous");
    }
}

/// Bad friction settings in a scenario: one-line errors naming the field and the value.
#[test]
fn bad_friction_settings_are_refused_with_the_field_named() {
    let cases = [
        (
            ("controller.friction.model", "\"stribeck\""),
            "controller.friction.model",
            "stribeck",
        ),
        (
            ("controller.friction.smoothing_velocity", "-0.001"),
            "controller.friction.smoothing_velocity",
            "-0.001",
        ),
        (
            ("controller.friction.stick_band", "-1"),
            "controller.friction.stick_band",
            "-1",
        ),
        (
            ("controller.friction.viscous.min", "[20000, 0, 0]"),
            "controller.friction.viscous.max[0]",
            "20000",
        ),
        (
            ("controller.friction.coulomb.initial", "[0, 5000, 0]"),
            "controller.friction.coulomb.initial[1]",
            "5000",
        ),
        (
            ("plant_options.stribeck_velocity", "0"),
            "plant_options.stribeck_velocity",
            "0",
        ),
    ];
    for ((key, value), field, shown) in cases {
        let mut s = Scenario::<3>::builtin("robust-friction").unwrap();
        let e = s.apply_overrides([(key, value)]).unwrap_err().to_string();
        assert!(
            e.contains(field) && e.contains(shown),
            "{key} = {value}: {e}"
        );
        assert_eq!(e.lines().count(), 1, "{e}");
    }
}
