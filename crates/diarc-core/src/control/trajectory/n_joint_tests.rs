//! Every trajectory kind for an arm of four joints: the derivatives against central finite
//! differences, continuity where the kind promises it, and TOML arrays of exactly four numbers.

use super::test_support::*;
use super::*;
use nalgebra::Vector4;

type V4 = Vector4<f64>;

fn sinusoid() -> Trajectory<4> {
    Trajectory::Sinusoid(
        Sinusoid::new(
            V4::new(0.0, 0.35, -1.4, 0.6),
            V4::new(0.1, 0.05, 0.2, 0.3),
            V4::new(0.5, 1.0, 0.25, 0.8),
            V4::new(0.0, 1.0, -2.0, 0.5),
        )
        .unwrap(),
    )
}

fn quintic() -> Trajectory<4> {
    Trajectory::Quintic(
        Quintic::new(
            V4::new(0.0, 0.35, -1.4, 0.2),
            V4::new(0.3, 0.6, -1.0, -0.4),
            0.5,
            2.0,
        )
        .unwrap(),
    )
}

fn pulse_train() -> Trajectory<4> {
    Trajectory::PulseTrain(
        PulseTrain::new(
            V4::new(0.0, 0.35, -1.4, 0.3),
            V4::new(0.2, 0.15, 0.2, -0.25),
            8.0,
            3.0,
        )
        .unwrap(),
    )
}

fn sampled(boundary: SplineBoundary) -> Trajectory<4> {
    let times: Vec<f64> = (0..10)
        .map(|k| 0.4 * k as f64 + 0.03 * (k as f64).cos())
        .collect();
    let positions = times
        .iter()
        .map(|&t| {
            V4::new(
                t.sin(),
                0.35 + 0.2 * (2.0 * t).cos(),
                -1.4 + 0.1 * t,
                0.5 * (1.3 * t).sin(),
            )
        })
        .collect();
    Trajectory::Sampled(SampledTrajectory::new(times, positions, boundary).unwrap())
}

#[test]
fn four_joint_derivatives_match_finite_differences() {
    for i in 0..80 {
        let t = 0.05 + i as f64 * 0.0731;
        assert_derivatives_match_finite_differences(&sinusoid(), t, 1e-5, 1e-7);
        if t > 0.5 && t < 2.5 {
            assert_derivatives_match_finite_differences(&quintic(), t, 1e-5, 1e-7);
        }
        if (t / 4.0 - (t / 4.0).round()).abs() * 4.0 > 1e-3 {
            assert_derivatives_match_finite_differences(&pulse_train(), t, 1e-5, 1e-7);
        }
    }
    for boundary in [SplineBoundary::Rest, SplineBoundary::Natural] {
        let traj = sampled(boundary);
        let Trajectory::Sampled(s) = &traj else {
            unreachable!()
        };
        for w in s.times().windows(2) {
            for f in [0.25, 0.5, 0.75] {
                assert_derivatives_match_finite_differences(
                    &traj,
                    w[0] + f * (w[1] - w[0]),
                    1e-6,
                    1e-6,
                );
            }
        }
        // C2 at the inner knots (at the ends qd'' of the `Rest` spline jumps to zero).
        for t in &s.times()[1..s.times().len() - 1] {
            assert_c2_at(&traj, *t, 1e-7);
        }
    }
    assert_c2_at(&quintic(), 0.5, 1e-7);
    assert_c2_at(&quintic(), 2.5, 1e-7);
    assert_c2_at(&pulse_train(), 4.0, 1e-7);
}

#[test]
fn four_joint_trajectories_round_trip_and_refuse_three_numbers() {
    for traj in [
        sinusoid(),
        quintic(),
        pulse_train(),
        sampled(SplineBoundary::Rest),
    ] {
        let text = toml::to_string(&traj).unwrap();
        let back: Trajectory<4> = toml::from_str(&text).unwrap();
        assert_eq!(back, traj, "{text}");
    }
    let text = "kind = \"quintic\"\nstart = [0.0, 0.1, 0.2]\nend = [0.0, 0.1, 0.2, 0.3]\n\
                start_time = 0.0\nduration = 1.0\n";
    let e = toml::from_str::<Trajectory<4>>(text)
        .unwrap_err()
        .to_string();
    assert!(e.contains("expected 4 elements"), "{e}");
    let text = "kind = \"sampled\"\ntimes = [0.0, 1.0]\n\
                positions = [[0.0, 0.1, 0.2, 0.3], [0.0, 0.1, 0.2, 0.3, 0.4]]\n";
    let e = toml::from_str::<Trajectory<4>>(text)
        .unwrap_err()
        .to_string();
    assert!(e.contains("expected 4 elements"), "{e}");
    let ok = text.replace(", 0.4]", "]");
    assert!(toml::from_str::<Trajectory<4>>(&ok).is_ok());
}
