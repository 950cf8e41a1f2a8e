use super::*;
use crate::sizes::ParamSize;
use crate::{JointMatrix, JointVector, ParamVector};

/// A smooth symmetric positive definite matrix function of time and its derivative.
fn smooth_spd(t: f64, a: f64) -> (JointMatrix, JointMatrix) {
    let (s, c) = ((a * t).sin(), (a * t).cos());
    let m = JointMatrix::new(
        2.0 + 0.5 * s,
        0.3 * c,
        0.1,
        0.3 * c,
        1.5 + 0.2 * c,
        0.2 * s,
        0.1,
        0.2 * s,
        0.8 + 0.1 * s,
    );
    let md = JointMatrix::new(
        0.5 * a * c,
        -0.3 * a * s,
        0.0,
        -0.3 * a * s,
        -0.2 * a * s,
        0.2 * a * c,
        0.0,
        0.2 * a * c,
        0.1 * a * c,
    );
    (m, md)
}

/// `q(t)` with `q'(0) = q0_dot`: returns `(q', q'')` (rad/s, rad/s^2).
fn motion(t: f64, q0_dot: f64) -> (JointVector, JointVector) {
    let w = JointVector::new(2.0, 3.0, 5.0);
    let amp = JointVector::new(0.3, 0.2, 0.1);
    // q = amp (1 - cos w t) + q0_dot t
    let qd =
        amp.component_mul(&w).component_mul(&(w * t).map(f64::sin)) + JointVector::repeat(q0_dot);
    let qdd = amp
        .component_mul(&w)
        .component_mul(&w)
        .component_mul(&(w * t).map(f64::cos));
    (qd, qdd)
}

fn zero_inputs() -> RegressionInputs {
    RegressionInputs {
        mc: JointMatrix::zeros(),
        ml: JointMatrix::zeros(),
        mc_dot: JointMatrix::zeros(),
        ml_dot: JointMatrix::zeros(),
        cc_qdot: JointVector::zeros(),
        cl_qdot: JointVector::zeros(),
        gc: JointVector::zeros(),
        gl: JointVector::zeros(),
        joint_torque: JointVector::zeros(),
        // No rod friction rows here: the moment arms are not used.
        moment_arm: SVector::zeros(),
        q_dot: JointVector::zeros(),
        reference_q_dot: JointVector::zeros(),
    }
}

/// Largest error of `Omega1 = Hf[Mc q'']` (formed from q' only) against a fine-step filter of
/// `Mc q''` itself, over 0..0.5 s, sampled at `dt`; and the size of `Omega1`.
fn omega1_error(hold: FilterHold, dt: f64) -> (f64, f64) {
    let settings = RegressionSettings {
        hold,
        ..RegressionSettings::default()
    };
    let tau = settings.time_constant;
    let mut reg = FilteredRegressor::<3, 4>::new(settings).unwrap();
    let fine = 1e-6;
    let ratio = (dt / fine).round() as usize;
    let mut reference = JointVector::zeros();
    let direct = |t: f64| {
        let (m, _) = smooth_spd(t, 4.0);
        m * motion(t, 0.0).1
    };
    let (mut worst, mut size) = (0.0f64, 0.0f64);
    for k in 0..(0.5 / dt).round() as usize {
        let t = k as f64 * dt;
        let (mc, mc_dot) = smooth_spd(t, 4.0);
        let inputs = RegressionInputs {
            mc,
            mc_dot,
            q_dot: motion(t, 0.0).0,
            ..zero_inputs()
        };
        // y = Omega1 when every other signal is zero.
        let (y, _) = reg.update(&inputs, dt);
        worst = worst.max((y - reference).amax());
        size = size.max(reference.amax());
        for j in 0..ratio {
            // Midpoint rule on the exact ODE tau x' = -x + u: second order, step 1 us.
            let ts = t + (j as f64 + 0.5) * fine;
            let e = (-fine / tau).exp();
            reference = reference * e + direct(ts) * (1.0 - e);
        }
    }
    (worst, size)
}

#[test]
fn omega1_from_velocity_matches_filtering_the_acceleration_term_directly() {
    let (linear, size) = omega1_error(FilterHold::Linear, 1e-3);
    let (zero, _) = omega1_error(FilterHold::Zero, 1e-3);
    let (linear_fine, _) = omega1_error(FilterHold::Linear, 1e-4);
    eprintln!(
        "Omega1 error (max {size:.3}): linear 1 ms {linear:.2e}, zero 1 ms {zero:.2e}, linear 0.1 ms {linear_fine:.2e}"
    );
    assert!(size > 1.0, "Omega1 is of order {size}");
    assert!(
        linear < 1e-4 * size,
        "linear hold at 1 ms: {linear:e} of {size}"
    );
    assert!(
        linear_fine < 1e-6 * size,
        "linear hold at 0.1 ms: {linear_fine:e} of {size}"
    );
    // The zero-order hold is first order, about dt/(2 tau) d(Mc q')/dt.
    assert!(
        zero > 10.0 * linear,
        "zero hold {zero:e} vs linear {linear:e}"
    );
}

/// Data from the design model (34) with known theta and B: smooth matrices and vectors of time,
/// `J^T PL` solved from (34).
fn model_inputs(t: f64, theta: &ParamVector, b: &JointMatrix) -> RegressionInputs {
    let (mc, mc_dot) = smooth_spd(t, 1.7);
    let (ml, ml_dot) = smooth_spd(t + 0.4, 2.3);
    let (ml, ml_dot) = (ml * 0.6, ml_dot * 0.6);
    let (q_dot, q_ddot) = motion(t, 0.4);
    let cc_qdot = JointVector::new((3.0 * t).sin(), 0.5 * t.cos(), -0.2) * 2.0;
    let cl_qdot = JointVector::new(0.1 * t.cos(), (2.0 * t).sin(), 0.3);
    let gc = JointVector::new(0.0, 150.0 + 20.0 * t.sin(), 60.0 * (0.5 * t).cos());
    let gl = JointVector::new(0.0, 15.0 * (1.0 + 0.3 * t.cos()), 7.0);
    let theta1 = theta[0];
    let theta2 = JointVector::new(theta[1], theta[2], theta[3]);
    let joint_torque =
        (mc + ml * theta1) * q_ddot + cc_qdot + cl_qdot * theta1 + b * q_dot + gc + gl * theta1
            - theta2;
    RegressionInputs {
        mc,
        ml,
        mc_dot,
        ml_dot,
        cc_qdot,
        cl_qdot,
        gc,
        gl,
        joint_torque,
        // No rod friction rows here: the moment arms are not used.
        moment_arm: SVector::zeros(),
        q_dot,
        reference_q_dot: q_dot,
    }
}

#[test]
fn regression_residual_vanishes_after_the_filter_transient_for_design_model_data() {
    let theta = ParamVector::new(20.0, 30.0, -10.0, 5.0);
    let b = JointMatrix::from_diagonal(&JointVector::new(5.0, 8.0, 3.0));
    let settings = RegressionSettings {
        viscous_friction: b,
        ..RegressionSettings::default()
    };
    let mut reg = FilteredRegressor::<3, 4>::new(settings).unwrap();
    let dt = 1e-3;
    let (mut early, mut late, mut scale) = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..3000 {
        let t = k as f64 * dt;
        let inputs = model_inputs(t, &theta, &b);
        let (y, psi) = reg.update(&inputs, dt);
        let residual = (y - psi.transpose() * theta).amax();
        scale = scale.max(inputs.joint_torque.amax());
        if k < 5 {
            early = early.max(residual);
        } else if t > 0.2 {
            late = late.max(residual);
        }
    }
    eprintln!(
        "regression residual: first samples {early:.3e}, after 0.2 s {late:.3e} (torque scale {scale:.1})"
    );
    // q'(0) = 0.4 rad/s: the transient is (M q'(0)/tau) e^{-t/tau}.
    assert!(early > 10.0, "the transient of q'(0) shows: {early}");
    assert!(
        late < 1e-5 * scale,
        "residual {late:e} vs torque scale {scale}"
    );
    assert!((reg.hf_one() - 1.0).abs() < 1e-12);
}

#[test]
fn hf_one_is_the_exact_step_response() {
    let mut reg = FilteredRegressor::<3, 4>::new(RegressionSettings::default()).unwrap();
    for k in 0..50 {
        let (_, psi) = reg.update(&zero_inputs(), 1e-3);
        let t = k as f64 * 1e-3;
        assert!((psi[(1, 0)] - (1.0 - (-t / 0.01f64).exp())).abs() < 1e-14);
        assert_eq!(psi[(2, 1)], psi[(1, 0)]);
        assert_eq!(psi[(1, 1)], 0.0);
    }
    reg.reset();
    assert_eq!(
        reg.update(&zero_inputs(), 1e-3).1,
        Regressor::<3, 4>::zeros()
    );
}

#[test]
fn settings_validate_and_round_trip() {
    let s = RegressionSettings::default();
    let back: RegressionSettings = toml::from_str(&toml::to_string(&s).unwrap()).unwrap();
    assert_eq!(back, s);
    let partial: RegressionSettings = toml::from_str("hold = \"zero\"").unwrap();
    assert_eq!(partial.hold, FilterHold::Zero);
    let e = FilteredRegressor::<3, 4>::new(RegressionSettings {
        time_constant: 0.0,
        ..s
    })
    .unwrap_err();
    assert!(e.to_string().contains("regression.time_constant"), "{e}");
    assert!(toml::from_str::<RegressionSettings>("tau = 0.1").is_err());
}

/// The instrument differs from `Psi` only by the reference velocity in the differentiated
/// `ML q'/tau` terms: with constant `ML` and a constant velocity gap `d = qd' - q'`, its payload
/// row is `Psi`'s minus `ML d / tau` times `e^(-t/tau)` (the filter's own transient of the
/// feed-through, from zero at the first sample), in closed form; with `qd' = q'` it is `Psi`.
#[test]
fn the_instrument_is_psi_with_the_reference_velocity_in_closed_form() {
    let settings = RegressionSettings {
        instrument: Instrument::Reference,
        ..RegressionSettings::default()
    };
    let tau = settings.time_constant;
    let dt = 1e-3;
    let ml = smooth_spd(0.3, 1.0).0;
    let q_dot = JointVector::new(0.1, -0.2, 0.05);
    let gap = JointVector::new(0.02, 0.01, -0.03);
    let mut reg = FilteredRegressor::<3, 4>::new(settings).unwrap();
    let mut same = FilteredRegressor::<3, 4>::new(settings).unwrap();
    for k in 0..50 {
        let inputs = RegressionInputs {
            ml,
            q_dot,
            reference_q_dot: q_dot + gap,
            gl: JointVector::new(0.0, 12.0, 4.0),
            ..zero_inputs()
        };
        let (_, psi) = reg.update(&inputs, dt);
        let row_gap = (reg.instrument() - psi).row(0).transpose();
        let expected = -(ml * gap / tau) * (-(k as f64) * dt / tau).exp();
        assert!(
            (row_gap - expected).amax() <= 1e-9 * expected.amax().max(1e-3),
            "k = {k}: {row_gap} vs {expected}"
        );
        assert_eq!(reg.instrument().fixed_rows::<3>(1), psi.fixed_rows::<3>(1));
        let (_, psi_same) = same.update(
            &RegressionInputs {
                reference_q_dot: q_dot,
                ..inputs
            },
            dt,
        );
        assert!((same.instrument() - psi_same).amax() <= 1e-12 * psi_same.amax());
    }
}

/// The residual `y - Psi^T theta` of a random chain of `N` joints ([`super::super::test_chain`])
/// moving smoothly under a random `theta` and viscous friction, over the torque scale, after
/// the filter transient (0.2 s) of a 2 s run at 1 ms.
fn chain_residual<const N: usize, const P: usize>(seed: u64) -> f64
where
    Joints<N>: ParamSize<P>,
{
    use super::super::test_chain::{Motion, design_inputs, random_theta};
    use crate::arm::random_chain::SplitMix;
    use crate::plant::random_plant::{random_arm, uniform};
    let arm = random_arm::<N>(seed);
    let mut rng = SplitMix::new(seed ^ 0x4e9);
    let theta = random_theta::<P>(&mut rng);
    let motion = Motion::<N>::random(&mut rng);
    let b = SMatrix::<f64, N, N>::from_diagonal(&uniform(&mut rng, 1.0, 10.0));
    let settings = RegressionSettings {
        viscous_friction: b,
        ..RegressionSettings::default()
    };
    let mut reg = FilteredRegressor::<N, P>::new(settings).unwrap();
    let (mut late, mut scale) = (0.0f64, 0.0f64);
    for k in 0..2000 {
        let t = k as f64 * 1e-3;
        let inputs = design_inputs(&arm, &motion.at(t), &theta, &b);
        let (y, psi) = reg.update(&inputs, 1e-3);
        scale = scale.max(inputs.joint_torque.amax());
        if t > 0.2 {
            late = late.max((y - psi.transpose() * theta).amax());
        }
    }
    late / scale
}

#[test]
fn the_regression_holds_on_random_chains_of_every_joint_count() {
    for seed in 1..=3 {
        let residuals = [
            chain_residual::<1, 2>(seed),
            chain_residual::<2, 3>(seed),
            chain_residual::<3, 4>(seed),
            chain_residual::<4, 5>(seed),
            chain_residual::<5, 6>(seed),
            chain_residual::<6, 7>(seed),
        ];
        eprintln!("chain {seed}: relative residual for N = 1..6: {residuals:?}");
        // The linear hold leaves about (dt/tau)^2/12 of the filtered rates (module doc).
        assert!(residuals.iter().all(|r| *r < 1e-4), "{residuals:?}");
    }
}
