//! The truth `theta` follows the disturbance in force: after a step disturbance the true
//! torques are the step's `after` values, in the record and in the metrics computed from them.

use diarc_sim::disturbance::DisturbanceSpec;
use diarc_sim::metrics::CONVERGENCE_BAND;
use diarc_sim::{Outcome, Scenario, Simulation};

const BEFORE: [f64; 3] = [30.0, 30.0, 30.0];
const AFTER: [f64; 3] = [10.0, -20.0, 45.0];
const STEP_TIME: f64 = 0.3;

#[test]
fn after_a_step_the_true_torques_are_the_after_values() {
    let mut s = Scenario::default();
    s.apply_overrides([("duration", "0.8")]).unwrap();
    s.disturbance = DisturbanceSpec::Step {
        before: BEFORE,
        after: AFTER,
        time: STEP_TIME,
    };
    let mass = s.truth.payload_mass;
    let r = Simulation::new(s).unwrap().run_scenario(&mut ()).unwrap();
    assert_eq!(r.outcome, Outcome::Completed);
    let samples = r.record.samples();
    for x in samples {
        let expected = if x.t < STEP_TIME { BEFORE } else { AFTER };
        let tn = [x.theta_true[1], x.theta_true[2], x.theta_true[3]];
        assert_eq!(tn, expected, "t = {}", x.t);
        // The step is all nominal: the applied torque is the truth (T~ = 0).
        assert_eq!(<[f64; 3]>::from(x.disturbance), expected, "t = {}", x.t);
    }
    let m = &r.metrics;
    assert_eq!(m.theta_true_final[1..], AFTER);
    let last = samples.last().unwrap();
    for j in 1..4 {
        let truth = AFTER[j - 1];
        let rel = (last.diagnostics.theta_hat[j] - truth) / truth.abs();
        assert_eq!(m.theta_error_relative_final[j], rel, "theta[{j}]");
    }
    // The within-5 % times recomputed from the record against the step's values.
    for j in 0..4 {
        let mut since = None;
        for x in samples {
            let truth = if j == 0 {
                mass
            } else if x.t < STEP_TIME {
                BEFORE[j - 1]
            } else {
                AFTER[j - 1]
            };
            if (x.diagnostics.theta_hat[j] - truth).abs() <= CONVERGENCE_BAND * truth.abs() {
                since.get_or_insert(x.t);
            } else {
                since = None;
            }
        }
        assert_eq!(m.theta_within_5pct_since[j], since, "theta[{j}]");
    }
}
