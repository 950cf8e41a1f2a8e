//! The estimator (37) for arms of `N` joints (`P = N + 1` parameters): on the exact regression
//! `y = Psi^T theta` of a random serial chain ([`crate::control::test_chain`]) moving
//! smoothly, with a true `theta` drawn inside the box, the estimate converges to it, stays in
//! the box, and `Gamma` stays symmetric positive definite.

use super::*;
use crate::arm::random_chain::SplitMix;
use crate::control::test_chain::{Motion, exact_regressor, random_theta};
use crate::plant::random_plant::random_arm;
use crate::sizes::ParamSize;

/// The sample time of these runs (s).
const DT: f64 = 0.01;

/// Run 30 s on the chain `seed`; return the normalised error `|D^-1 (theta^ - theta)|_inf`
/// after 10 s and at the end.
fn run<const N: usize, const P: usize>(seed: u64) -> (f64, f64)
where
    Joints<N>: ParamSize<P>,
{
    let arm = random_arm::<N>(seed);
    let mut rng = SplitMix::new(seed ^ 0xe57);
    let theta = random_theta::<P>(&mut rng);
    let motion = Motion::<N>::random(&mut rng);
    let mut est = LeastSquares::<N, _>::new(LeastSquaresSettings::default()).unwrap();
    let error = |est: &LeastSquares<N, P>| {
        (est.theta_hat() - theta)
            .component_div(&est.settings().scale)
            .amax()
    };
    let mut at_10 = f64::NAN;
    for k in 0..3000 {
        let psi = exact_regressor::<N, P>(&arm, &motion.at(k as f64 * DT));
        est.update(&(psi.transpose() * theta), &psi, DT);
        let g = est.gamma();
        assert_eq!(*g, g.transpose(), "N = {N}: Gamma is not symmetric");
        assert!(g.cholesky().is_some(), "N = {N}: Gamma is not SPD: {g}");
        assert!(est.settings().bounds.contains(&est.theta_hat()));
        if k + 1 == 1000 {
            at_10 = error(&est);
        }
    }
    (at_10, error(&est))
}

fn converges<const N: usize, const P: usize>()
where
    Joints<N>: ParamSize<P>,
{
    for seed in 1..=3 {
        let (early, late) = run::<N, P>(seed);
        eprintln!(
            "N = {N}, chain {seed}: normalised error {early:.2e} at 10 s, {late:.2e} at 30 s"
        );
        // The prior theta0 is forgotten at the rate alpha = 0.5 1/s: e^-10 between the two.
        assert!(
            late < 1e-5 && late < early * 1e-2,
            "N = {N}, chain {seed}: {early:e} then {late:e}"
        );
    }
}

#[test]
fn converges_to_a_random_chains_true_parameters_for_every_joint_count() {
    converges::<1, 2>();
    converges::<2, 3>();
    converges::<3, 4>();
    converges::<4, 5>();
    converges::<5, 6>();
    converges::<6, 7>();
}

#[test]
fn default_settings_of_any_size_are_valid_and_round_trip() {
    fn check<const P: usize>() {
        let s = LeastSquaresSettings::<P>::default();
        s.validate().unwrap();
        assert_eq!(s.scale[0], 20.0);
        assert!((1..P).all(|i| s.scale[i] == 30.0 && s.bounds.max[i] == 60.0));
        let text = toml::to_string(&s).unwrap();
        let back: LeastSquaresSettings<P> = toml::from_str(&text).unwrap();
        assert_eq!(back, s);
    }
    check::<2>();
    check::<5>();
    check::<7>();
}

#[test]
fn settings_of_five_parameters_read_arrays_of_five_and_name_the_length() {
    let text = "scale = [20.0, 30.0, 30.0, 30.0, 30.0]\ntheta0 = [5.0, 1.0, 2.0, 3.0, 4.0]\n\
                [bounds]\nmin = [0.0, -9.0, -9.0, -9.0, -9.0]\nmax = [9.0, 9.0, 9.0, 9.0, 9.0]\n";
    let s: LeastSquaresSettings<5> = toml::from_str(text).unwrap();
    s.validate().unwrap();
    assert_eq!(s.theta0[4], 4.0);
    let short = text.replace(
        "theta0 = [5.0, 1.0, 2.0, 3.0, 4.0]",
        "theta0 = [5.0, 1.0, 2.0, 3.0]",
    );
    let e = toml::from_str::<LeastSquaresSettings<5>>(&short)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("theta0") && e.contains("expected 5 elements"),
        "{e}"
    );
}
