//! The estimator's settings: the design defaults, their round trip, and refusals naming the
//! field (including the scale's nine decades).

use super::*;
use crate::ParamVector;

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
        let e = LeastSquares::<3, 4>::new(s).unwrap_err();
        assert!(e.to_string().contains(field), "{field}: {e}");
    }
    let mut s = d;
    s.bounds.max[3] = -70.0;
    assert!(
        LeastSquares::<3, 4>::new(s)
            .unwrap_err()
            .to_string()
            .contains("least_squares.bounds.max[3]")
    );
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
