//! The estimator's change detector on the payload changes (issue 11, "Payload changes"):
//! `robust-payload-change` (20 -> 40 kg near rest at 2 s, back to 20 kg at 6 s) and
//! `robust-payload-moving` (20 -> 35 kg at 4.6 s and -> 10 kg at 8.6 s, both while moving).
//! The truths are the scenarios' own `truth.payload_changes`; the targets the issue's: max |z1|
//! at most 3 mrad on every joint at rest-ish changes, the payload estimate within 5 % of the
//! new mass within 1.5 s of the first motion after each change (and staying there until the
//! next one), each change reported once with its time and size; no alarm where nothing
//! changes.

use diarc::sim::metrics::CONVERGENCE_BAND;
use diarc::sim::{Outcome, RunResult, Scenario, Simulation};

/// The reference speed (rad/s) above which the arm counts as moving.
const MOVING: f64 = 0.01;

fn scenario(name: &str, overrides: &[(&str, &str)]) -> Scenario<3> {
    let mut s = Scenario::<3>::builtin(name).unwrap();
    s.apply_overrides(overrides.iter().copied()).unwrap();
    s
}

fn run(s: &Scenario<3>) -> RunResult {
    Simulation::new(s.clone())
        .unwrap()
        .run_scenario(&mut ())
        .unwrap()
}

/// Each change of `s`'s payload: detected once, soon after, with about its size; and the mass
/// estimate of `r` within the band from 1.5 s after the first motion after it to the next.
fn assert_changes_followed(s: &Scenario<3>, r: &RunResult) {
    let changes = &s.truth.payload_changes;
    let m = &r.metrics;
    assert_eq!(
        m.change_detections,
        changes.len() as u64,
        "{:?}",
        m.detected_changes
    );
    let mut before = s.truth.payload_mass;
    for (k, c) in changes.iter().enumerate() {
        let d = m.detected_changes[k];
        assert!(
            d.time >= c.time && d.time <= c.time + 0.05,
            "change {k} at {} s detected at {} s",
            c.time,
            d.time
        );
        let jump = c.mass - before;
        assert!(
            (d.size - jump).abs() <= 0.1 * jump.abs(),
            "change {k}: size {} kg, truth {jump} kg",
            d.size
        );
        before = c.mass;
        let moving_from = (0..)
            .map(|i| c.time + i as f64 * s.controller.sample_time)
            .find(|&t| s.trajectory.reference(t).qd_dot.amax() > MOVING || t > s.duration)
            .unwrap();
        let next = changes.get(k + 1).map_or(s.duration + 1.0, |n| n.time);
        let band = CONVERGENCE_BAND * c.mass;
        for sample in r.record.samples() {
            if sample.t >= moving_from + 1.5 && sample.t < next {
                let e = sample.diagnostics.theta_hat[0] - c.mass;
                assert!(
                    e.abs() <= band,
                    "change {k}: mL^ = {} kg at {} s, truth {} kg",
                    sample.diagnostics.theta_hat[0],
                    sample.t,
                    c.mass
                );
            }
        }
    }
}

#[test]
fn payload_change_near_rest_is_detected_and_tracked_within_3_mrad() {
    let s = scenario("robust-payload-change", &[]);
    assert!(s.controller.estimator.change_detection.enabled);
    let r = run(&s);
    assert_eq!(r.outcome, Outcome::Completed);
    assert!(
        r.metrics.max_abs_z1.iter().all(|e| *e <= 3.0e-3),
        "max |z1| {:?}",
        r.metrics.max_abs_z1
    );
    assert_changes_followed(&s, &r);
}

#[test]
fn payload_changes_while_moving_are_detected_and_tracked() {
    let s = scenario("robust-payload-moving", &[]);
    let r = run(&s);
    assert_eq!(r.outcome, Outcome::Completed);
    assert_changes_followed(&s, &r);
    // Against the same run without the detector: boom and stick errors cut to a quarter.
    let off = run(&scenario(
        "robust-payload-moving",
        &[("controller.estimator.change_detection.enabled", "false")],
    ));
    assert_eq!(off.metrics.change_detections, 0);
    let (on, off) = (&r.metrics.max_abs_z1, &off.metrics.max_abs_z1);
    assert!(on.iter().all(|e| *e <= 3.5e-3), "max |z1| {on:?}");
    assert!(
        on[1] <= off[1] / 4.0 && on[2] <= off[2] / 4.0,
        "{on:?} vs {off:?}"
    );
}

/// Where nothing changes the detector raises no alarm, so the run is the run without it,
/// bit for bit: paper-constant, paper-gaussian over seeds 1-20 (docs/controller.md: 1-100 with
/// the release build) and robust-sensor-noise.
#[test]
fn no_false_alarm_on_the_paper_scenarios_and_sensor_noise() {
    let on = [("controller.estimator.change_detection.enabled", "true")];
    let mut cases = vec![
        ("paper-constant", String::new()),
        ("robust-sensor-noise", String::new()),
    ];
    cases.extend((1..=20).map(|seed| ("paper-gaussian", seed.to_string())));
    for (name, seed) in &cases {
        let mut overrides = on.to_vec();
        if !seed.is_empty() {
            overrides.push(("disturbance.seed", seed));
        }
        let s = scenario(name, &overrides);
        let r = run(&s);
        assert_eq!(
            r.metrics.change_detections, 0,
            "{name} {seed}: {:?}",
            r.metrics.detected_changes
        );
        if seed.is_empty() || seed == "1" {
            let mut off = s.clone();
            off.controller.estimator.change_detection.enabled = false;
            let baseline = run(&off);
            assert_eq!(r.metrics.max_abs_z1, baseline.metrics.max_abs_z1, "{name}");
            assert_eq!(
                r.metrics.theta_hat_final, baseline.metrics.theta_hat_final,
                "{name}"
            );
        }
    }
}
