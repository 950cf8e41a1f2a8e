use super::*;
use crate::{JointVector, ParamMatrix, ParamVector};

const DT: f64 = 1e-3;

/// A persistently exciting regressor resembling the arm's: `Psi^T = [-(payload column), Hf[1] I3]`,
/// the payload column a few tens of N m/kg, varying with time. `gain` scales the payload column.
fn regressor(t: f64, gain: f64) -> Regressor {
    let col = JointVector::new(
        3.0 * (1.3 * t).sin(),
        -(15.0 + 4.0 * (2.1 * t).cos()),
        -(7.0 + 3.0 * (3.7 * t).sin()),
    ) * gain;
    let mut psi = Regressor::<3, 4>::zeros();
    psi.row_mut(0).copy_from(&col.transpose());
    psi.fixed_view_mut::<3, 3>(1, 0)
        .copy_from(&nalgebra::Matrix3::identity());
    psi
}

fn assert_spd(g: &ParamMatrix) {
    assert_eq!(*g, g.transpose(), "Gamma is not symmetric");
    assert!(
        g.cholesky().is_some(),
        "Gamma is not positive definite: {g}"
    );
}

#[test]
fn defaults_are_the_design_values_and_round_trip() {
    let s = LeastSquaresSettings::default();
    assert!(s.validate().is_ok());
    assert_eq!(
        (s.alpha, s.nu, s.rho0, s.rho1, s.rho_max, s.rate_limit),
        (0.5, 0.0, 1.0, 1e-7, 10.0, 10.0)
    );
    let back: LeastSquaresSettings = toml::from_str(&toml::to_string(&s).unwrap()).unwrap();
    assert_eq!(back, s);
    let text = "alpha = 0.2\ntheta0 = [1.0, 0.0, 0.0, 0.0]\n[bounds]\nmin = [0.0, -1.0, -1.0, -1.0]\nmax = [5.0, 1.0, 1.0, 1.0]";
    let partial: LeastSquaresSettings = toml::from_str(text).unwrap();
    assert_eq!(partial.alpha, 0.2);
    assert_eq!(partial.rho_max, 10.0);
    assert!(partial.validate().is_ok());
    assert!(toml::from_str::<LeastSquaresSettings>("forgetting = 0.5").is_err());
}

#[test]
fn invalid_settings_name_the_field() {
    let d = LeastSquaresSettings::<4>::default();
    let cases = [
        (
            LeastSquaresSettings { alpha: -1.0, ..d },
            "least_squares.alpha",
        ),
        (
            LeastSquaresSettings { rho1: 2.0, ..d },
            "least_squares.rho1",
        ),
        (
            LeastSquaresSettings { rho_max: 0.5, ..d },
            "least_squares.rho_max",
        ),
        (
            LeastSquaresSettings {
                rate_limit: 0.0,
                ..d
            },
            "least_squares.rate_limit",
        ),
        (
            LeastSquaresSettings {
                scale: ParamVector::new(20.0, 0.0, 30.0, 30.0),
                ..d
            },
            "least_squares.scale[1]",
        ),
        (
            LeastSquaresSettings {
                theta0: ParamVector::new(60.0, 0.0, 0.0, 0.0),
                ..d
            },
            "least_squares.theta0[0]",
        ),
        (
            LeastSquaresSettings { nu: f64::NAN, ..d },
            "least_squares.nu",
        ),
    ];
    for (s, field) in cases {
        let e = LeastSquares::new(s).unwrap_err();
        assert!(e.to_string().contains(field), "{field}: {e}");
    }
    let mut s = d;
    s.bounds.max[3] = -70.0;
    assert!(
        LeastSquares::new(s)
            .unwrap_err()
            .to_string()
            .contains("least_squares.bounds.max[3]")
    );
}

#[test]
fn converges_to_the_true_parameters_with_exact_regression_data() {
    let theta = ParamVector::new(20.0, 30.0, -10.0, 5.0);
    for (gain, rho1) in [(1.0, 1e-7), (30.0, 1e-12)] {
        // gain 30: lambda(dt Gamma Psi Psi^T) ~ 1e5 at the start, far beyond explicit Euler's reach,
        // and a covariance floor near 1e-9, so rho1 goes below it (else Gamma keeps resetting).
        let settings = LeastSquaresSettings {
            rho1,
            ..LeastSquaresSettings::default()
        };
        let mut est = LeastSquares::new(settings).unwrap();
        let mut last = None;
        let mut errors = Vec::new();
        for k in 0..10_000 {
            let psi = regressor(k as f64 * DT, gain);
            last = Some(est.update(&(psi.transpose() * theta), &psi, DT));
            if (k + 1) % 1000 == 0 {
                errors.push(
                    (est.theta_hat() - theta)
                        .component_div(&est.settings().scale)
                        .amax(),
                );
            }
        }
        eprintln!(
            "gain {gain}: normalised error each second {errors:?}, resets {}",
            est.resets()
        );
        // The prior theta0 is forgotten at the rate alpha: the error keeps shrinking.
        assert!(
            errors[9] < 1e-4 && errors[9] < errors[4] / 5.0,
            "gain {gain}: theta^ = {:?}",
            est.theta_hat()
        );
        let last = last.unwrap();
        assert_eq!(est.resets(), 0);
        assert!(
            !last.rate_limited && !last.frozen && last.prediction_error.amax() < 1e-2,
            "{last:?}"
        );
    }
}

#[test]
fn the_rate_stays_within_the_limit_and_gamma_is_frozen_while_limited() {
    let theta = ParamVector::new(45.0, 50.0, -50.0, 40.0);
    let mut est = LeastSquares::new(LeastSquaresSettings::default()).unwrap();
    let psi = regressor(0.0, 1.0);
    let g0 = *est.gamma();
    let d = est.update(&(psi.transpose() * theta), &psi, DT);
    assert!(d.rate_limited && d.frozen);
    assert_eq!(*est.gamma(), g0);
    let scaled = est
        .theta_hat_rate()
        .component_div(&est.settings().scale)
        .norm();
    assert!((scaled - 10.0).abs() < 1e-9, "{scaled}");
    for k in 1..5_000 {
        let psi = regressor(k as f64 * DT, 1.0);
        est.update(&(psi.transpose() * theta), &psi, DT);
        assert!(
            est.theta_hat_rate()
                .component_div(&est.settings().scale)
                .norm()
                <= 10.0 * (1.0 + 1e-12)
        );
    }
}

#[test]
fn covariance_resets_to_rho0_when_lambda_min_reaches_rho1() {
    let settings = LeastSquaresSettings {
        alpha: 0.0,
        rho0: 2.0,
        rho1: 1e-3,
        ..LeastSquaresSettings::default()
    };
    let theta = ParamVector::new(20.0, 30.0, -10.0, 5.0);
    let mut est = LeastSquares::new(settings).unwrap();
    let mut previous_min = f64::INFINITY;
    let mut resets_seen = 0;
    for k in 0..20_000 {
        let psi = regressor(k as f64 * DT, 3.0);
        let d = est.update(&(psi.transpose() * theta), &psi, DT);
        if d.reset {
            resets_seen += 1;
            assert!(
                previous_min > 1e-3,
                "reset only once lambda_min crosses rho1"
            );
            assert_eq!(*est.gamma(), ParamMatrix::identity() * 2.0);
            assert_eq!((d.gamma_min_eigenvalue, d.gamma_max_eigenvalue), (2.0, 2.0));
            assert_eq!(d.resets, resets_seen);
        } else {
            assert!(d.gamma_min_eigenvalue > 1e-3);
        }
        previous_min = d.gamma_min_eigenvalue;
    }
    assert!(
        resets_seen >= 2,
        "without forgetting Gamma keeps shrinking: {resets_seen} resets"
    );
    assert_eq!(est.resets(), resets_seen);
}

#[test]
fn estimates_never_leave_the_bounds_when_the_truth_lies_outside() {
    // Payload beyond the 50 kg bound and a torque beyond 60 N m.
    let theta = ParamVector::new(80.0, 70.0, -10.0, 5.0);
    let mut est = LeastSquares::new(LeastSquaresSettings::default()).unwrap();
    let mut projected = 0;
    for k in 0..10_000 {
        let psi = regressor(k as f64 * DT, 1.0);
        let d = est.update(&(psi.transpose() * theta), &psi, DT);
        assert!(
            est.settings().bounds.contains(&est.theta_hat()),
            "{:?}",
            est.theta_hat()
        );
        projected += d.projection_active as usize;
    }
    assert!(projected > 1000);
    assert!((est.theta_hat()[0] - 50.0).abs() < 1e-9 && (est.theta_hat()[1] - 60.0).abs() < 1e-9);
}

#[test]
fn gamma_stays_symmetric_positive_definite_and_below_rho_max_over_a_long_run() {
    // 200 s alternating rich excitation, none at all (forgetting inflates Gamma up to rhoM) and
    // excitation of the torques only (the mass direction unexcited).
    let theta = ParamVector::new(20.0, 30.0, -10.0, 5.0);
    let mut est = LeastSquares::new(LeastSquaresSettings::default()).unwrap();
    let (mut frozen, mut max_seen) = (0usize, 0.0f64);
    for k in 0..200_000 {
        let t = k as f64 * DT;
        let psi = match (t / 10.0) as usize % 3 {
            0 => regressor(t, 1.0 + 20.0 * (0.1 * t).sin().abs()),
            1 => Regressor::zeros(),
            _ => regressor(t, 0.0),
        };
        let d = est.update(&(psi.transpose() * theta), &psi, DT);
        if k % 97 == 0 {
            assert_spd(est.gamma());
        }
        assert!(
            d.gamma_min_eigenvalue > 0.0 && d.gamma_max_eigenvalue <= 10.0 + 1e-12,
            "{d:?}"
        );
        max_seen = max_seen.max(d.gamma_max_eigenvalue);
        frozen += d.frozen as usize;
        assert!(est.settings().bounds.contains(&est.theta_hat()));
    }
    assert!(
        max_seen > 9.9,
        "the unexcited phases reach rhoM: {max_seen}"
    );
    assert!(frozen > 1000);
    assert!(
        (est.theta_hat() - theta).amax() < 1e-6,
        "{:?}",
        est.theta_hat()
    );
}

#[test]
fn information_form_is_exact_for_a_constant_regressor() {
    // alpha = 0, theta^ = theta: P(t) = P0 + t Psi_n Psi_n^T exactly, whatever the step.
    let theta = ParamVector::new(10.0, 0.0, 0.0, 0.0);
    let settings = LeastSquaresSettings {
        alpha: 0.0,
        rho1: 1e-9,
        ..LeastSquaresSettings::default()
    };
    let mut est = LeastSquares::new(settings).unwrap();
    let psi = regressor(0.3, 1.0);
    let n = 500;
    for _ in 0..n {
        est.update(&(psi.transpose() * theta), &psi, DT);
    }
    let psi_n = Regressor::<3, 4>::from_fn(|i, j| settings.scale[i] * psi[(i, j)]);
    let expected = (ParamMatrix::identity() + psi_n * psi_n.transpose() * (n as f64 * DT))
        .cholesky()
        .unwrap()
        .inverse();
    assert!(
        (est.gamma() - expected).amax() < 1e-9 * expected.amax(),
        "{} vs {expected}",
        est.gamma()
    );
    assert_eq!(est.theta_hat(), theta);
}

#[test]
fn a_bad_step_changes_nothing() {
    let mut est = LeastSquares::new(LeastSquaresSettings::default()).unwrap();
    let before = est.clone();
    let psi = regressor(0.0, 1.0);
    for dt in [0.0, -1e-3, f64::NAN] {
        let d = est.update(&JointVector::new(1.0, 2.0, 3.0), &psi, dt);
        assert!(d.frozen);
    }
    assert_eq!(est, before);
}

#[test]
fn the_scale_stays_within_nine_decades_of_its_box() {
    // The mass box [0, 50] kg admits D in 50e-9 ..= 50e9 kg; outside either end is refused
    // naming the entry and the range.
    let d = LeastSquaresSettings::<4>::default();
    let (lo, hi) = d.scale_range(0);
    assert_eq!((lo, hi), (50.0 / SCALE_SPREAD, 50.0 * SCALE_SPREAD));
    for ok in [lo, 20.0, hi] {
        let mut s = d;
        s.scale[0] = ok;
        s.validate().unwrap();
    }
    let mut s = d;
    s.scale[0] = f64::MIN_POSITIVE;
    let text = s.validate().unwrap_err().to_string();
    assert!(
        text.starts_with("least_squares.scale[0] = 2.2250738585072014e-308 is out of range"),
        "{text}"
    );
    assert!(text.ends_with("allowed 5e-8 ..= 5e10"), "{text}");
    s.scale[0] = 1.01 * hi;
    assert!(s.validate().is_err());
}

/// An errors-in-variables regression: the measured payload column carries a noise `v` that is
/// the prediction noise `e` itself (`Psi = Psi0 + v`, `y = Psi0^T theta + e`, `v = c e`), as
/// `Hf[ML q'']` carries `Hf[w]` on the arm. Least squares on `Psi` converges to a biased mass
/// (`E[Psi e] != 0`); with an instrument uncorrelated with `e` it is at least ten times closer.
/// The instrument is `2 Psi0`: the IV estimate does not change with its scale, but a prediction
/// error formed from it instead of `Psi` would halve the estimate. With and without the
/// normalisation `nu`.
#[test]
fn the_instrument_removes_an_errors_in_variables_bias() {
    let truth = ParamVector::new(20.0, 30.0, -10.0, 5.0);
    // A deterministic, zero-mean, broadband noise (N m) per joint.
    let noise = |t: f64| {
        JointVector::new(
            (913.0 * t).sin(),
            (1297.0 * t + 1.0).sin(),
            (1733.0 * t + 2.0).sin(),
        ) * 10.0
    };
    let coupling = 0.01; // (N m/kg) per N m of noise
    for nu in [0.0, 1.0] {
        let settings = LeastSquaresSettings {
            alpha: 0.05,
            nu,
            rate_limit: 1e6,
            ..LeastSquaresSettings::default()
        };
        let (mut plain, mut instrumented) = (
            LeastSquares::new(settings).unwrap(),
            LeastSquares::new(settings).unwrap(),
        );
        for k in 0..100_000 {
            let t = k as f64 * DT;
            let psi0 = regressor(t, 0.3);
            let e = noise(t);
            let y = psi0.transpose() * truth + e;
            let mut psi = psi0;
            for j in 0..3 {
                psi[(0, j)] += coupling * e[j];
            }
            plain.update(&y, &psi, DT);
            instrumented.update_instrumented(&y, &psi, &(psi0 * 2.0), DT);
        }
        let plain_error = plain.theta_hat()[0] - truth[0];
        let iv_error = instrumented.theta_hat()[0] - truth[0];
        eprintln!("nu {nu}: mass error: least squares {plain_error} kg, instrument {iv_error} kg");
        assert!(
            plain_error.abs() > 0.05,
            "no bias to remove: {}",
            plain.theta_hat()
        );
        assert!(
            iv_error.abs() < 0.1 * plain_error.abs(),
            "nu {nu}: IV {} vs LS {}",
            instrumented.theta_hat(),
            plain.theta_hat()
        );
    }
}
