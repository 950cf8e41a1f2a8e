use super::super::Trajectory;
use super::super::test_support::*;
use super::*;
use crate::JointVector;

fn samples(boundary: SplineBoundary) -> SampledTrajectory {
    let times: Vec<f64> = (0..12)
        .map(|k| 0.3 * k as f64 + 0.05 * (k as f64).sin())
        .collect();
    let positions = times
        .iter()
        .map(|&t| JointVector::new(t.sin(), 0.35 + 0.2 * (2.0 * t).cos(), -1.4 + 0.1 * t))
        .collect();
    SampledTrajectory::new(times, positions, boundary).unwrap()
}

#[test]
fn interpolates_the_samples_and_is_c2_at_the_knots() {
    for boundary in [SplineBoundary::Rest, SplineBoundary::Natural] {
        let s = samples(boundary);
        let traj = Trajectory::Sampled(s.clone());
        for (t, q) in s.times().iter().zip(s.positions()) {
            assert!((s.reference(*t).qd - q).amax() < 1e-14);
        }
        for t in &s.times()[1..s.times().len() - 1] {
            assert_c2_at(&traj, *t, 1e-7);
        }
    }
}

#[test]
fn derivatives_match_finite_differences_inside_intervals() {
    for boundary in [SplineBoundary::Rest, SplineBoundary::Natural] {
        let s = samples(boundary);
        let traj = Trajectory::Sampled(s.clone());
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
    }
}

#[test]
fn end_conditions_hold() {
    let rest = samples(SplineBoundary::Rest);
    let (t0, tn) = (rest.times()[0], *rest.times().last().unwrap());
    assert!(rest.reference(t0).qd_dot.amax() < 1e-13 && rest.reference(tn).qd_dot.amax() < 1e-13);
    assert_eq!(
        rest.reference(tn + 5.0),
        Reference::at_rest(*rest.positions().last().unwrap())
    );
    assert_eq!(
        rest.reference(t0 - 1.0),
        Reference::at_rest(rest.positions()[0])
    );
    let natural = Trajectory::Sampled(samples(SplineBoundary::Natural));
    assert!(
        natural.reference(t0).qd_ddot.amax() < 1e-13
            && natural.reference(tn).qd_ddot.amax() < 1e-13
    );
    assert_c2_at(&natural, t0, 1e-7);
    assert_c2_at(&natural, tn, 1e-7);
}

#[test]
fn reproduces_a_cubic_exactly_with_matching_end_conditions() {
    // A natural spline through samples of a straight line is the line.
    let times: Vec<f64> = vec![0.0, 0.4, 1.1, 1.5, 2.0];
    let line = |t: f64| JointVector::new(1.0 + 2.0 * t, -t, 0.5 * t);
    let s = SampledTrajectory::new(
        times.clone(),
        times.iter().map(|&t| line(t)).collect(),
        SplineBoundary::Natural,
    )
    .unwrap();
    for t in [0.1, 0.77, 1.9] {
        assert!((s.reference(t).qd - line(t)).amax() < 1e-14);
        assert!((s.reference(t).qd_dot - JointVector::new(2.0, -1.0, 0.5)).amax() < 1e-13);
    }
}

#[test]
fn bad_samples_are_rejected_with_the_field() {
    let q = vec![JointVector::zeros(); 3];
    let e =
        SampledTrajectory::new(vec![0.0, 1.0, 1.0], q.clone(), SplineBoundary::Rest).unwrap_err();
    assert!(e.to_string().contains("trajectory.sampled.times[2]"), "{e}");
    let e = SampledTrajectory::new(
        vec![0.0, f64::INFINITY, 2.0],
        q.clone(),
        SplineBoundary::Rest,
    )
    .unwrap_err();
    assert!(matches!(e, ModelError::NotFinite { .. }), "{e}");
    assert!(SampledTrajectory::new(vec![0.0, 1.0], q.clone(), SplineBoundary::Rest).is_err());
    assert!(
        SampledTrajectory::new(vec![0.0], vec![JointVector::zeros()], SplineBoundary::Rest)
            .is_err()
    );
}

#[test]
fn round_trips_through_toml_and_validates_on_load() {
    let traj = Trajectory::Sampled(samples(SplineBoundary::Natural));
    let text = toml::to_string(&traj).unwrap();
    let back: Trajectory = toml::from_str(&text).unwrap();
    assert_eq!(back, traj);
    let unsorted = "kind = \"sampled\"\ntimes = [0.0, 2.0, 1.0]\npositions = [[0.0,0.0,0.0],[1.0,0.0,0.0],[2.0,0.0,0.0]]\n";
    let e = toml::from_str::<Trajectory>(unsorted).unwrap_err();
    assert!(e.to_string().contains("times[2]"), "{e}");
}
