//! The change detector on synthetic regressions: no alarm on white noise, one alarm soon after
//! a payload jump with its size, the payload reset of `Gamma`, the at-rest case against the
//! detector off, and refusals naming the field.

use super::test_signals::{DT, assert_spd, regressor};
use super::*;
use crate::{JointVector, ParamMatrix, ParamVector};

/// Standard normal samples from a fixed xorshift64 stream (Box-Muller).
struct Normal(u64);

impl Normal {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn sample(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
    fn vector(&mut self, sigma: f64) -> JointVector {
        JointVector::from_fn(|_, _| sigma * self.sample())
    }
}

fn on() -> ChangeDetectionSettings {
    ChangeDetectionSettings {
        enabled: true,
        ..Default::default()
    }
}

/// The paper's truth, 20 kg and 30 N m on every joint.
fn truth(mass: f64) -> ParamVector {
    ParamVector::new(mass, 30.0, 30.0, 30.0)
}

#[test]
fn white_noise_raises_no_alarm() {
    let s = on();
    let mut d = ChangeDetector::<3, 4>::new(&s);
    let mut noise = Normal(0x9e37_79b9_7f4a_7c15);
    let theta = truth(20.0);
    for k in 0..100_000 {
        let psi = regressor(k as f64 * DT, 1.0);
        let e = noise.vector(3.0);
        let y = psi.transpose() * theta + e;
        assert!(
            !d.observe(&s, &e, &y, &psi, &theta, DT),
            "alarm at sample {k}"
        );
    }
    assert_eq!(d.detections, 0);
}

#[test]
fn a_payload_jump_raises_one_alarm_with_its_size() {
    let s = on();
    let mut d = ChangeDetector::<3, 4>::new(&s);
    let mut noise = Normal(7);
    // The estimate stays at the old truth; the plant's payload jumps by 20 kg at 2 s.
    let held = truth(20.0);
    let mut alarms = Vec::new();
    // Up to the end of the hold-off (after it the held estimate would alarm again).
    let samples = ((2.0 + s.hold_off) / DT) as usize - 1;
    for k in 0..samples {
        let t = k as f64 * DT;
        let psi = regressor(t, 1.0);
        let now = if t < 2.0 { truth(20.0) } else { truth(40.0) };
        let y = psi.transpose() * now + noise.vector(3.0);
        let e = y - psi.transpose() * held;
        if d.observe(&s, &e, &y, &psi, &held, DT) {
            alarms.push(t);
        }
    }
    assert_eq!(alarms.len(), 1, "{alarms:?}");
    assert!(
        alarms[0] >= 2.0 && alarms[0] <= 2.0 + 2.0 * DT,
        "{alarms:?}"
    );
    assert!((d.size - 20.0).abs() < 0.2, "size {} kg", d.size);
}

/// No alarm during the warm-up: a jump just before its end is raised within a few samples
/// after it (one long before would be taken into the noise estimate instead).
#[test]
fn no_alarm_during_the_warm_up() {
    let s = on();
    let mut d = ChangeDetector::<3, 4>::new(&s);
    let theta = truth(20.0);
    let psi = regressor(0.0, 1.0);
    let jump_at = ((s.warm_up - 0.01) / DT) as usize;
    let first = (0..)
        .find(|&k| {
            let e = JointVector::repeat(if k < jump_at { 0.0 } else { 500.0 });
            let y = psi.transpose() * theta + e;
            d.observe(&s, &e, &y, &psi, &theta, DT) || k > 10_000
        })
        .unwrap();
    let elapsed = (first + 1) as f64 * DT;
    assert!(
        elapsed >= s.warm_up - 1e-9 && elapsed <= s.warm_up + 5.0 * DT,
        "alarm after {elapsed} s"
    );
}

#[test]
fn payload_reset_frees_the_mass_and_keeps_the_torques() {
    let mut ls = LeastSquares::<3, 4>::new(LeastSquaresSettings::default()).unwrap();
    for k in 0..3000 {
        let psi = regressor(k as f64 * DT, 1.0);
        ls.update(&(psi.transpose() * truth(20.0)), &psi, DT);
    }
    let before = *ls.gamma();
    ls.reset_payload_direction();
    let g = ls.gamma();
    assert_spd(g);
    assert_eq!(g[(0, 0)], ls.settings().rho0);
    for j in 1..4 {
        assert_eq!((g[(0, j)], g[(j, 0)]), (0.0, 0.0));
        for i in 1..4 {
            assert_eq!(g[(i, j)], before[(i, j)]);
        }
    }
    let identity = ls.information * g;
    assert!(
        (identity - ParamMatrix::identity()).amax() < 1e-9,
        "{identity}"
    );
}

/// At rest (a constant regressor) the payload's gravity is collinear with the torques: without
/// the detector least squares splits the jump over mass and torques (a torque runs 30 N m off,
/// into its bound); with the payload reset it puts it on the mass, and the torques keep their
/// values.
#[test]
fn at_rest_the_payload_reset_puts_the_jump_on_the_mass() {
    let run = |detect: bool| {
        let mut settings = LeastSquaresSettings::default();
        settings.change_detection.enabled = detect;
        let mut ls = LeastSquares::<3, 4>::new(settings).unwrap();
        for k in 0..6000 {
            let t = k as f64 * DT;
            // Moving (persistently exciting) for 2 s, then at rest at the last pose.
            let psi = regressor(t.min(2.0), 1.0);
            let now = if t < 3.0 { truth(20.0) } else { truth(40.0) };
            ls.update(&(psi.transpose() * now), &psi, DT);
        }
        ls.theta_hat()
    };
    let (on, off) = (run(true), run(false));
    assert!((on[0] - 40.0).abs() < 0.4, "with detection: {on}");
    assert!(on.rows(1, 3).iter().all(|t| (t - 30.0).abs() < 0.3), "{on}");
    let torque_error = off
        .rows(1, 3)
        .iter()
        .map(|t| (t - 30.0).abs())
        .fold(0.0, f64::max);
    assert!(torque_error > 10.0, "without detection: {off}");
}

#[test]
fn invalid_change_detection_settings_name_the_field() {
    let d = on();
    let cases = [
        (
            ChangeDetectionSettings {
                threshold: 0.0,
                ..d
            },
            "threshold",
        ),
        (ChangeDetectionSettings { drift: -1.0, ..d }, "drift"),
        (
            ChangeDetectionSettings {
                noise_time_constant: f64::NAN,
                ..d
            },
            "noise_time_constant",
        ),
        (
            ChangeDetectionSettings {
                noise_floor: 0.0,
                ..d
            },
            "noise_floor",
        ),
        (ChangeDetectionSettings { warm_up: -0.5, ..d }, "warm_up"),
        (ChangeDetectionSettings { hold_off: 0.0, ..d }, "hold_off"),
        (
            ChangeDetectionSettings {
                boost_forgetting: f64::INFINITY,
                ..d
            },
            "boost_forgetting",
        ),
        (
            ChangeDetectionSettings {
                boost_duration: 0.0,
                ..d
            },
            "boost_duration",
        ),
        (
            ChangeDetectionSettings {
                rate_limit_after_change: -3.0,
                ..d
            },
            "rate_limit_after_change",
        ),
    ];
    for (settings, field) in cases {
        let s = LeastSquaresSettings::<4> {
            change_detection: settings,
            ..Default::default()
        };
        let err = s.validate().unwrap_err().to_string();
        let name = format!("least_squares.change_detection.{field} = ");
        assert!(err.starts_with(&name), "{err}");
        assert!(!err.contains('\n'), "{err}");
    }
    let text = "[change_detection]\nenabled = true\nresponse = \"full_reset\"\nthreshold = 20.0";
    let s: LeastSquaresSettings = toml::from_str(text).unwrap();
    assert_eq!(s.change_detection.response, ChangeResponse::FullReset);
    assert!(toml::from_str::<LeastSquaresSettings>("[change_detection]\nlevel = 1.0").is_err());
    assert!(
        toml::from_str::<LeastSquaresSettings>("[change_detection]\nresponse = \"x\"").is_err()
    );
}
