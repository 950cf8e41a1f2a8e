//! What the bad-input table accepts on purpose, and the errors that name another field than the
//! one set; each entry says why. Patterns are `--set` paths with `*` for one key or index.

/// Fields that accept some of the bad values, by path pattern (`*` matches one key or index):
/// the values accepted (space separated) and why. Every other (field, value) must be rejected.
/// NaN and +-inf are rejected everywhere.
pub const ACCEPTED: &[(&str, &str, &str)] = &[
    ("truth.payload_mass", "0", "no payload"),
    ("truth.payload_changes.*.mass", "0", "payload dropped"),
    ("truth.payload_changes.0.time", "0", "a change at the start"),
    ("disturbance.torque.*", "-1 0", "any torque"),
    ("disturbance.mean.*", "-1 0", "any torque"),
    ("disturbance.sigma.*", "0", "no noise on that joint"),
    ("disturbance.seed", "0", "any seed"),
    ("disturbance.before.*", "-1 0", "any torque"),
    ("disturbance.after.*", "-1 0", "any torque"),
    ("disturbance.time", "-1 0", "a step before the start"),
    ("disturbance.offset.*", "-1 0", "any torque"),
    ("disturbance.amplitude.*", "-1 0", "any sign"),
    ("disturbance.phase.*", "-1 0", "any phase"),
    ("sensor_noise.sigma.*", "0", "off"),
    ("sensor_noise.quantisation.*", "0", "off"),
    ("sensor_noise.seed", "0", "any seed"),
    (
        "plant_options.*",
        "0",
        "effect off (coulomb_smoothing_velocity excepted)",
    ),
    (
        "hydraulics.return_pressure",
        "-1 0",
        "gauge pressure above the cavitation floor",
    ),
    (
        "controller_model.hydraulics.return_pressure",
        "-1 0",
        "gauge pressure above the floor",
    ),
    (
        "*.numerics.pressure_floor",
        "-1",
        "below the return pressure",
    ),
    ("*.numerics.end_stop_stiffness", "0", "no end-stop spring"),
    ("*.numerics.end_stop_damping", "0", "no end-stop damper"),
    (
        "*.cylinder.*.geometry.sign",
        "-1",
        "the rod extends as the joint angle falls",
    ),
    (
        "*.cylinder.*.geometry.offset",
        "-1 0",
        "any angle that keeps the triangle closable",
    ),
    (
        "*.*.cylinder.*.geometry.sign",
        "-1",
        "the rod extends as the joint angle falls",
    ),
    (
        "*.*.cylinder.*.geometry.offset",
        "-1 0",
        "any angle that keeps the triangle closable",
    ),
    ("*.*.numerics.end_stop_stiffness", "0", "no end-stop spring"),
    ("*.*.numerics.end_stop_damping", "0", "no end-stop damper"),
    (
        "*.*.numerics.pressure_floor",
        "-1",
        "below the return pressure",
    ),
    (
        "numerics.max_saturated_time",
        "0",
        "never stop on saturation",
    ),
    ("initial.low_pressure", "0", "the return pressure"),
    ("initial.q0.*", "-1 0", "inside the joint range"),
    (
        "trajectory.*.*",
        "-1 0",
        "inside the joint range over the run (checked against the arm)",
    ),
    (
        "trajectory.*.*.*",
        "-1 0",
        "inside the joint range over the run",
    ),
    (
        "trajectory.start_time",
        "-1 0",
        "a motion that began before the run",
    ),
    (
        "trajectory.times.0",
        "-1 0",
        "samples may start before the run",
    ),
    ("controller.gains.ks2.*", "0", "no step-1 robust term"),
    ("controller.gains.ks3", "0", "no step-2 robust term"),
    (
        "controller.gains.fast_compensation_*",
        "0",
        "fast compensation off",
    ),
    ("controller.estimator.alpha", "0", "no forgetting"),
    ("controller.estimator.nu", "0", "no normalisation"),
    ("controller.estimator.theta0.0", "0", "no payload expected"),
    (
        "controller.estimator.change_detection.drift",
        "0",
        "no drift: alarm on any rise of the normalised residual",
    ),
    (
        "controller.estimator.change_detection.warm_up",
        "0",
        "armed from the first sample",
    ),
    (
        "controller.estimator.change_detection.boost_forgetting",
        "0",
        "no forgetting during a boost",
    ),
    (
        "controller.estimator.theta0.*",
        "-1 0",
        "any torque inside the bounds",
    ),
    (
        "controller.estimator.bounds.min.*",
        "-1 0",
        "below theta0 and the max",
    ),
    (
        "controller.estimator.bounds.max.*",
        "0",
        "above theta0 and the min",
    ),
    (
        "controller.regression.viscous_friction.*.*",
        "-1 0",
        "any finite known friction matrix B (N m s/rad)",
    ),
    ("controller.pid.*.*", "0", "that term off"),
];

/// Errors that name a field other than the one set, because the value is checked against it
/// (`theta0` inside the bounds, the trajectory inside the joint range), or that can only name
/// the section (a wrong type inside the tagged `disturbance` / `trajectory` tables: serde reads
/// them buffered, without key positions). Pattern, value, what the message names instead.
pub const NAMES_OTHER: &[(&str, &str, &str)] = &[
    (
        "controller.estimator.bounds.max.*",
        "-1",
        "controller.estimator.theta0",
    ),
    (
        "controller.estimator.bounds.min.0",
        "0",
        "controller.estimator.theta0",
    ),
    ("trajectory.*.*", "-1 0", "trajectory = qd["),
    ("trajectory.*.*.*", "-1 0", "trajectory = qd["),
    ("disturbance.seed", "nan inf -inf -1", "disturbance"),
    // The moment-arm and stroke checks along the run name the geometry table as a whole.
    ("*.cylinder.*.geometry.*", "-1 0", ".geometry = "),
    ("*.*.cylinder.*.geometry.*", "-1 0", ".geometry = "),
];
