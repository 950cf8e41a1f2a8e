use nalgebra::SVector;

use super::*;
use crate::control::least_squares::LeastSquaresSettings;
use crate::hydraulics::{PlantOptions, friction_force};

/// The model's force is the plant's `friction_force` for the same coefficients (the plant
/// has one pair for every rod), on both sides of zero and through the smooth sign.
#[test]
fn rod_friction_is_the_plants_model() {
    let options = PlantOptions {
        viscous_friction: 2000.0,
        coulomb_friction: 200.0,
        coulomb_smoothing_velocity: 2e-3,
        ..PlantOptions::default()
    };
    let mut estimate = SVector::<f64, 10>::zeros();
    for i in 0..3 {
        estimate[4 + i] = 2000.0;
        estimate[7 + i] = 200.0;
    }
    let v = SVector::<f64, 3>::new(-0.03, 1e-3, 0.2);
    let force = rod_friction(&estimate, &v, 2e-3);
    for i in 0..3 {
        let plant = friction_force(&options, v[i]);
        assert!(
            (force[i] - plant).abs() <= 1e-12 * plant.abs(),
            "{i}: {force} vs {plant}"
        );
    }
    // Viscous only: the Coulomb term is not there.
    let viscous = rod_friction(&estimate.fixed_rows::<7>(0).into_owned(), &v, 2e-3);
    assert_eq!(viscous, v * 2000.0);
    // Without friction terms the force is zero whatever the estimate.
    let none = rod_friction(&SVector::<f64, 4>::repeat(5.0), &v, 2e-3);
    assert_eq!(none, SVector::<f64, 3>::zeros());
}

/// `extend` puts `theta`'s settings first and the coefficients' after them, viscous then
/// Coulomb, and keeps every scalar setting.
#[test]
fn extend_lays_out_theta_then_viscous_then_coulomb() {
    let mut theta = LeastSquaresSettings::<4> {
        alpha: 0.3,
        ..Default::default()
    };
    theta.change_detection.enabled = true;
    let mut friction = FrictionSettings::<3>::default();
    friction.viscous.initial = [100.0, 200.0, 300.0];
    friction.coulomb.max = [400.0, 500.0, 600.0];
    let out = friction.extend::<4, 10>(&theta);
    assert_eq!(out.alpha, 0.3);
    assert!(out.change_detection.enabled);
    for k in 0..4 {
        assert_eq!(out.theta0[k], theta.theta0[k]);
        assert_eq!(out.scale[k], theta.scale[k]);
        assert_eq!(out.bounds.min[k], theta.bounds.min[k]);
    }
    for i in 0..3 {
        assert_eq!(out.theta0[4 + i], friction.viscous.initial[i]);
        assert_eq!(out.scale[4 + i], friction.viscous.scale[i]);
        assert_eq!(out.bounds.max[7 + i], friction.coulomb.max[i]);
        assert_eq!(out.scale[7 + i], friction.coulomb.scale[i]);
    }
    out.validate().unwrap();
    let viscous = friction.extend::<4, 7>(&theta);
    assert_eq!(viscous.theta0[6], 300.0);
    viscous.validate().unwrap();
}

/// Each bad field is refused with its name and value.
#[test]
fn bad_friction_settings_name_the_field() {
    let check = |edit: fn(&mut FrictionSettings<3>), field: &str, value: &str| {
        let mut s = FrictionSettings::<3>::default();
        edit(&mut s);
        let e = s.validate("controller.friction").unwrap_err().to_string();
        assert!(e.contains(field) && e.contains(value), "{e}");
    };
    check(
        |s| s.smoothing_velocity = -1e-3,
        "controller.friction.smoothing_velocity",
        "-0.001",
    );
    check(
        |s| s.smoothing_velocity = 2.0,
        "controller.friction.smoothing_velocity",
        "2",
    );
    check(
        |s| s.viscous.min[1] = 20_000.0,
        "controller.friction.viscous.max[1]",
        "above controller.friction.viscous.min[1] = 20000",
    );
    check(
        |s| s.coulomb.initial[2] = 5_000.0,
        "controller.friction.coulomb.initial[2]",
        "5000",
    );
    check(
        |s| s.coulomb.scale[0] = 0.0,
        "controller.friction.coulomb.scale[0]",
        "0",
    );
    check(
        |s| s.viscous.max[0] = f64::NAN,
        "controller.friction.viscous.max[0]",
        "NaN",
    );
}

/// The model names read and write as the scenario spells them, and an unknown one lists them.
#[test]
fn model_names_round_trip_and_unknown_ones_list_the_choices() {
    for model in [
        FrictionModel::None,
        FrictionModel::Viscous,
        FrictionModel::ViscousCoulomb,
    ] {
        let value = toml::Value::try_from(model).unwrap();
        assert_eq!(value.as_str(), Some(model.name()));
    }
    let err = toml::Value::String("stribeck".into())
        .try_into::<FrictionModel>()
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("`none`, `viscous`, `viscous_coulomb`"),
        "{err}"
    );
}
