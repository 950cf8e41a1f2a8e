//! The built-in excavator's scenarios through the N-generic simulator: DIARC meets the
//! targets of the 4-DOF excavator (max |z1| at most 2 mrad per joint, at most 0.1 mrad over
//! the last 2 s, no valve saturation after the first 10 ms, payload within 1 % and disturbance
//! torques within 2 % at the end; 5 % / 10 % with the Gaussian disturbance), and Theorem 1A's
//! closed-loop check holds ((18)(i) within eps2, V3 ending under the bound (40)).

use diarc::sim::{Outcome, RunResult, Scenario, Simulation};

fn run(name: &str) -> RunResult<4, 5> {
    let scenario = Scenario::<4, 5>::builtin(name).expect("built-in");
    let result = Simulation::new(scenario)
        .expect("valid")
        .run_scenario(&mut ())
        .expect("runs");
    assert_eq!(result.outcome, Outcome::Completed, "{name}");
    result
}

fn check_targets(name: &str, payload_tolerance: f64, torque_tolerance: f64) {
    let r = run(name);
    let m = &r.metrics;
    assert_eq!(m.joint_names, ["swing", "boom", "stick", "bucket"]);
    for (joint, z) in m.joint_names.iter().zip(&m.max_abs_z1) {
        assert!(*z <= 2e-3, "{name}: {joint} max |z1| = {z} rad");
    }
    let end = m.simulated_time;
    for s in r
        .record
        .samples()
        .iter()
        .filter(|s| s.t >= end - 2.0 - 1e-9)
    {
        assert!(
            s.z1.amax() <= 1e-4,
            "{name}: |z1| = {} rad at t = {}",
            s.z1.amax(),
            s.t
        );
    }
    for s in r.record.samples().iter().filter(|s| s.t > 0.01) {
        assert!(
            s.u.amax() < 10.0,
            "{name}: valve at {} V at t = {}",
            s.u.amax(),
            s.t
        );
    }
    let e = &m.theta_error_relative_final;
    assert!(
        e[0].abs() <= payload_tolerance,
        "{name}: payload error {}",
        e[0]
    );
    for (j, t) in e[1..].iter().enumerate() {
        assert!(t.abs() <= torque_tolerance, "{name}: Tn{} error {t}", j + 1);
    }
}

#[test]
fn diarc_meets_the_excavator_targets_under_the_constant_disturbance() {
    check_targets("excavator-constant", 0.01, 0.02);
}

#[test]
fn diarc_meets_the_excavator_targets_under_the_gaussian_disturbance() {
    check_targets("excavator-gaussian", 0.05, 0.10);
}

/// Theorem 1A on the excavator (N = 4), as on the paper arm (tests/controller_evidence.rs):
/// with the true `M`, `I` and `theta`, the step-1 robust condition (18)(i) stays within the
/// scenario's `eps2` at every control sample (the premise the theorem needs of step 1), and
/// `V3 = 1/2 z2^T M z2 + 1/2 I z3^T z3` ends under the bound (40) built from `eps2 + eps3`.
/// The budgets are sized in the scenario files (docs/excavator.md, "Theorem 1A").
fn check_theorem_1a(name: &str) {
    let r = run(name);
    let t = r.metrics.theorem_1a.expect("computed for diarc");
    eprintln!("{name}: {t:#?}");
    assert_eq!(t.stride, 1, "{name}: every control sample is checked");
    assert!(
        t.condition_18_max <= t.eps2,
        "{name}: robust condition (18)(i): {} > eps2 = {}",
        t.condition_18_max,
        t.eps2
    );
    assert!(t.lambda_v > 0.0 && t.max_ratio.is_finite(), "{name}: {t:?}");
    assert!(
        t.final_ratio <= 1.0,
        "{name}: V3 / bound at the end: {}",
        t.final_ratio
    );
}

#[test]
fn lyapunov_function_ends_under_the_theorem_1a_bound_under_the_constant_disturbance() {
    check_theorem_1a("excavator-constant");
}

#[test]
fn lyapunov_function_ends_under_the_theorem_1a_bound_under_the_gaussian_disturbance() {
    check_theorem_1a("excavator-gaussian");
}

#[test]
fn the_excavator_scenarios_are_four_joint_scenarios_of_the_excavator() {
    for name in diarc::sim::scenario::builtin_names_for(4) {
        let s = Scenario::<4, 5>::builtin(name).unwrap();
        assert_eq!(s.arm.urdf, "excavator");
        // Read as a 3-joint scenario, the error names the arm and both counts.
        let err = Scenario::<3>::builtin(name).unwrap_err().to_string();
        assert!(
            err.contains("arm.urdf") && err.contains("4 movable joints"),
            "{err}"
        );
    }
    assert_eq!(
        diarc::sim::scenario::builtin_names_for(4),
        ["excavator-constant", "excavator-gaussian"]
    );
}
