//! The start from the holding pressures: the static fit's defining properties (it explains
//! the holding torques, and it is the smallest correction of `theta0` that does), and its
//! effect on the law at rest.

use proptest::prelude::*;

use super::*;
use crate::arm::payload_split;
use crate::control::{Controller, ControllerKind, ControllerSettings, Measurement, Reference};
use crate::plant::Plant;
use crate::sizes::ParamSize;
use crate::{JointVector, ParamVector};

/// `(Gc, GL)` (N m, N m/kg) of the default arm at `q` (rad).
fn gravity_split(q: &JointVector) -> (JointVector, JointVector) {
    let s = payload_split(&Plant::default_arm().arm, q, &JointVector::zeros());
    (s.gc, s.gl)
}

/// The hydraulic torque (N m) that holds the arm at rest under `theta = [mL, Tn]`:
/// `tau = Gc + mL GL - Tn` (the arm equation (1) at `q' = q'' = 0`).
fn holding_torque(gc: &JointVector, gl: &JointVector, theta: &ParamVector) -> JointVector {
    gc + gl * theta[0] - theta.fixed_rows::<3>(1)
}

fn settings_with_noise(sigma: f64) -> LeastSquaresSettings {
    LeastSquaresSettings {
        start_torque_noise: sigma,
        ..Default::default()
    }
}

/// Whether the entries `range` of `theta` lie strictly inside the box of `settings`.
fn strictly_inside(
    settings: &LeastSquaresSettings,
    theta: &ParamVector,
    range: std::ops::Range<usize>,
) -> bool {
    range
        .into_iter()
        .all(|i| theta[i] > settings.bounds.min[i] && theta[i] < settings.bounds.max[i])
}

/// A joint configuration inside the default arm's range and a true `theta` strictly inside
/// the default box.
fn case() -> impl Strategy<Value = (JointVector, ParamVector)> {
    (
        (-0.5..0.5f64, 0.0..0.8f64, -2.0..-1.0f64),
        (1.0..49.0f64, -50.0..50.0f64, -50.0..50.0f64, -50.0..50.0f64),
    )
        .prop_map(|((a, b, c), (m, t1, t2, t3))| {
            (JointVector::new(a, b, c), ParamVector::new(m, t1, t2, t3))
        })
}

proptest! {
    /// With a small noise the estimate explains the holding torques: the torque it predicts
    /// at rest is the measured one to within `sigma^2 / (D^2 + sigma^2)` of the residual at
    /// `theta0`, also when the payload is held at a bound (unless a torque is).
    #[test]
    fn the_start_explains_the_holding_torques((q, truth) in case()) {
        let settings = settings_with_noise(1e-3);
        let (gc, gl) = gravity_split(&q);
        let tau = holding_torque(&gc, &gl, &truth);
        let start = static_estimate(&settings, &gc, &gl, &tau);
        // The payload may sit at a bound (the torques are then fitted again); a torque at its
        // bound cannot explain its joint.
        prop_assume!(strictly_inside(&settings, &start, 1..4));
        let miss = (holding_torque(&gc, &gl, &start) - tau).amax();
        let prior_miss = (holding_torque(&gc, &gl, &settings.theta0) - tau).amax();
        prop_assert!(miss <= 1e-6 * prior_miss.max(1.0), "miss {miss} N m of {prior_miss}");
    }

    /// The correction `D^-1 (theta^(0) - theta0)` is orthogonal to the direction the holding
    /// torques cannot see (the null space of `A_n`: more payload, balanced by the torques
    /// `Tn_i = GL_i dmL`): it is the minimum-norm correction.
    #[test]
    fn the_start_is_the_smallest_correction((q, truth) in case(), sigma in 1e-3..10.0f64) {
        let settings = settings_with_noise(sigma);
        let (gc, gl) = gravity_split(&q);
        let tau = holding_torque(&gc, &gl, &truth);
        let start = static_estimate(&settings, &gc, &gl, &tau);
        prop_assume!(strictly_inside(&settings, &start, 0..4));
        let d = settings.scale;
        // Unseen direction in physical units: dmL = 1 kg, dTn_i = GL_i (N m); normalised: D^-1 n.
        let unseen = ParamVector::new(1.0, gl[0], gl[1], gl[2]).component_div(&d);
        let correction = (start - settings.theta0).component_div(&d);
        let cosine = unseen.dot(&correction) / (unseen.norm() * correction.norm()).max(1e-300);
        prop_assert!(cosine.abs() <= 1e-9, "cos = {cosine}");
    }
}

/// An empty bucket: the true payload 0 kg is at the box's lower bound. The unconstrained fit
/// (checked with the bound widened) puts the mass below zero; held at 0 kg, the torques are
/// fitted again and explain the holding torques.
#[test]
fn a_payload_held_at_its_bound_leaves_the_torques_to_explain_the_holding() {
    let q = JointVector::new(0.0, 0.35, -1.4);
    let (gc, gl) = gravity_split(&q);
    let truth = ParamVector::new(0.0, 30.0, 30.0, 30.0);
    let tau = holding_torque(&gc, &gl, &truth);
    let settings = settings_with_noise(1e-3);
    let mut wide = settings;
    wide.bounds.min[0] = -50.0;
    let unconstrained = static_estimate(&wide, &gc, &gl, &tau);
    assert!(
        unconstrained[0] < 0.0,
        "the bound is not reached: {unconstrained}"
    );
    let start = static_estimate(&settings, &gc, &gl, &tau);
    assert_eq!(start[0], 0.0);
    let miss = (holding_torque(&gc, &gl, &start) - tau).amax();
    assert!(miss < 1e-4, "miss {miss} N m, start {start}");
}

/// The swing joint carries no gravity (`GL_swing = 0`), so its torque estimate is the holding
/// torque itself, in closed form: `Tn1 = -tau1 D1^2 / (D1^2 + sigma^2)` (with `Gc1 = 0`).
#[test]
fn the_swing_torque_starts_at_the_holding_torque_in_closed_form() {
    let q = JointVector::new(0.2, 0.35, -1.4);
    let (gc, gl) = gravity_split(&q);
    assert!(gc[0].abs() < 1e-9 && gl[0].abs() < 1e-9, "{gc} {gl}");
    let sigma = 5.0;
    let settings = settings_with_noise(sigma);
    let tau = JointVector::new(-20.0, gc[1] + 30.0 * gl[1], gc[2] + 30.0 * gl[2]);
    let start = static_estimate(&settings, &gc, &gl, &tau);
    let d1 = settings.scale[1];
    let expected = 20.0 * d1 * d1 / (d1 * d1 + sigma * sigma);
    assert!((start[1] - expected).abs() < 1e-12 * expected, "{start}");
}

/// Held at rest by the true load, the robust law with a wrong fixed estimate (10 kg for 35 kg
/// and 40 N m torques) drives the valves; started from the holding pressures it computes the
/// holding force as its desired force and keeps them closed.
#[test]
fn started_from_the_holding_pressures_the_law_holds_still() {
    let truth = ParamVector::new(35.0, 40.0, -20.0, 40.0);
    let mut plant = Plant::default_arm();
    plant.payload_mass = truth[0];
    let q0 = JointVector::new(0.0, 0.35, -1.4);
    let x = plant
        .equilibrium_state(&q0, &truth.fixed_rows::<3>(1).into(), 1.0e6)
        .unwrap();
    let m = Measurement {
        q: x.q,
        q_dot: x.q_dot,
        p_cap: x.p_cap,
        p_rod: x.p_rod,
    };
    let command = |start| {
        let mut s = ControllerSettings {
            kind: ControllerKind::Robust,
            ..Default::default()
        };
        s.estimator.start = start;
        s.estimator.start_torque_noise = 1e-3;
        let mut c = s.build(&plant.arm, &plant.hydraulics).unwrap();
        c.step(&m, &Reference::at_rest(q0), 0.0).command
    };
    let held = command(EstimateStart::HoldingPressures);
    let pushed = command(EstimateStart::Theta0);
    assert!(
        held.amax() < 1e-3 * pushed.amax(),
        "{held} V against {pushed} V"
    );
}

/// Not at rest on the first sample: the start keeps `theta0` (the static equation does not
/// hold while the arm moves).
#[test]
fn a_moving_first_sample_keeps_theta0() {
    let plant = Plant::default_arm();
    let q0 = JointVector::new(0.0, 0.35, -1.4);
    let x = plant
        .equilibrium_state(&q0, &JointVector::repeat(30.0), 1.0e6)
        .unwrap();
    let mut s = ControllerSettings::default();
    s.estimator.start = EstimateStart::HoldingPressures;
    let mut c = s.build(&plant.arm, &plant.hydraulics).unwrap();
    let moving = Measurement {
        q: x.q,
        q_dot: JointVector::new(0.0, 2.0 * REST_SPEED, 0.0),
        p_cap: x.p_cap,
        p_rod: x.p_rod,
    };
    let out = c.step(&moving, &Reference::at_rest(q0), 0.0);
    let first = out.diagnostics.theta_hat;
    // The first estimate is theta0 moved by one least-squares update only: far from the
    // static fit, which would put the mass near 20 kg.
    let fit = {
        let (gc, gl) = gravity_split(&q0);
        static_estimate(
            &s.estimator,
            &gc,
            &gl,
            &holding_torque(&gc, &gl, &ParamVector::new(20.0, 30.0, 30.0, 30.0)),
        )
    };
    assert!(
        (first[0] - s.estimator.theta0[0]).abs() < 0.1 * (fit[0] - s.estimator.theta0[0]).abs(),
        "{first} vs fit {fit}"
    );
}

/// The start for an arm of `N` joints at a random rest pose `q` of the chain `arm` under a
/// random true `theta`: the torques `Tn` it starts at are strictly inside the box (else
/// `None`), it explains the holding torques to within `1e-6` of the miss of `theta0`, and its
/// correction of `theta0` is orthogonal (normalised units) to the direction the holding
/// torques cannot see, `dmL = 1 kg`, `dTn = GL dmL`.
fn check_any_size<const N: usize, const P: usize>(
    arm: &crate::arm::ArmModel<N>,
    seed: u64,
) -> Option<(f64, f64)>
where
    Joints<N>: ParamSize<P>,
{
    use crate::arm::random_chain::SplitMix;
    use crate::control::test_chain::random_theta;
    use crate::plant::random_plant::uniform;
    let mut rng = SplitMix::new(seed);
    let q = uniform::<N>(&mut rng, -1.5, 1.5);
    let truth = random_theta::<P>(&mut rng);
    let s = payload_split(arm, &q, &SVector::zeros());
    let holding = |theta: &SVector<f64, P>| {
        s.gc + s.gl * theta[0] - SVector::<f64, N>::from_fn(|i, _| theta[i + 1])
    };
    let settings = LeastSquaresSettings::<P> {
        start_torque_noise: 1e-3,
        ..Default::default()
    };
    let tau = holding(&truth);
    let start = static_estimate(&settings, &s.gc, &s.gl, &tau);
    let b = &settings.bounds;
    if !(0..P).all(|i| start[i] > b.min[i] && start[i] < b.max[i]) {
        return None;
    }
    let miss = (holding(&start) - tau).amax() / (holding(&settings.theta0) - tau).amax().max(1.0);
    let d = settings.scale;
    let unseen =
        SVector::<f64, P>::from_fn(|i, _| if i == 0 { 1.0 } else { s.gl[i - 1] }).component_div(&d);
    let correction = (start - settings.theta0).component_div(&d);
    let cosine = unseen.dot(&correction) / (unseen.norm() * correction.norm()).max(1e-300);
    Some((miss, cosine.abs()))
}

/// [`check_any_size`] over many rest poses of random chains of two and four joints and of the
/// excavator; most cases start strictly inside the box.
#[test]
fn the_start_explains_the_holding_torques_of_two_and_four_joints() {
    use crate::plant::random_plant::random_arm;
    let excavator = crate::arm::ArmModel::<4>::excavator();
    let mut inside = 0;
    for seed in 0..60u64 {
        let cases = [
            check_any_size::<2, 3>(&random_arm::<2>(seed / 10), seed),
            check_any_size::<4, 5>(&random_arm::<4>(seed / 10), seed),
            check_any_size::<4, 5>(&excavator, seed),
        ];
        for (miss, cosine) in cases.into_iter().flatten() {
            assert!(
                miss <= 1e-6 && cosine <= 1e-9,
                "seed {seed}: miss {miss:e}, cos {cosine:e}"
            );
            inside += 1;
        }
    }
    assert!(inside >= 90, "only {inside} of 180 cases inside the box");
}
