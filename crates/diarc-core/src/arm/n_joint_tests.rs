//! Property tests of the arm for N = 1, 2, 4, 5, 6 joints on random serial chains
//! ([`super::random_chain`]), against independent oracles: dual-number derivatives of `M` for
//! `M' = C + C^T` and the O(n) Coriolis product, the Newton-Euler pass inverted by the mass-matrix solve, and nalgebra's
//! pivoted LU for the determinant and adjugate behind the payload polynomials (3)-(4).

use nalgebra::{DMatrix, SMatrix, SVector};
use num_dual::Dual64;
use proptest::prelude::*;

use super::random_chain::{SplitMix, random_chain_urdf};
use super::*;

/// The random chain of `N` joints for `seed`, loaded (payload at `tip`).
fn chain<const N: usize>(seed: u64) -> ArmModel<N> {
    let xml = random_chain_urdf(N, &mut SplitMix::new(seed));
    ArmModel::<N>::from_urdf_str(&xml, "tip").unwrap_or_else(|e| panic!("{e}\n{xml}"))
}

fn random_vector<const N: usize>(rng: &mut SplitMix, bound: f64) -> SVector<f64, N> {
    SVector::from_fn(|_, _| rng.uniform(-bound, bound))
}

/// `|a - b|` over `1 + max(|a|, |b|)` (Frobenius norms).
fn gap<const R: usize, const C: usize>(a: &SMatrix<f64, R, C>, b: &SMatrix<f64, R, C>) -> f64 {
    (a - b).norm() / (1.0 + a.norm().max(b.norm()))
}

/// `|a - b|` over `max(|a|, |b|)`: relative, for quantities far from 1 (determinants).
fn relative<const R: usize, const C: usize>(a: &SMatrix<f64, R, C>, b: &SMatrix<f64, R, C>) -> f64 {
    (a - b).norm() / a.norm().max(b.norm()).max(f64::MIN_POSITIVE)
}

/// Every identity at one random state of the chain `seed` with `N` joints.
fn check_chain<const N: usize>(seed: u64) -> Result<(), TestCaseError> {
    let arm = chain::<N>(seed);
    let mut rng = SplitMix::new(seed ^ 0x5eed);
    let (q, qd, qdd) = (
        random_vector::<N>(&mut rng, 3.0),
        random_vector::<N>(&mut rng, 2.0),
        random_vector::<N>(&mut rng, 3.0),
    );
    let ml = rng.uniform(0.0, 50.0);

    // M symmetric positive definite.
    let m = mass_matrix(&arm, &q, ml);
    prop_assert!(
        (m - m.transpose()).norm() <= 1e-14 * m.norm(),
        "N = {N}: M not symmetric"
    );
    prop_assert!(
        m.cholesky().is_some(),
        "N = {N}: M not positive definite: {m}"
    );

    // M' = C + C^T, M' by a dual number seeded with q'.
    let seeded = SVector::<Dual64, N>::from_fn(|i, _| Dual64::new(q[i], qd[i]));
    let m_dot = mass_matrix(&arm, &seeded, Dual64::from(ml)).map(|d| d.eps);
    let c = coriolis_matrix(&arm, &q, &qd, ml);
    let e = gap(&m_dot, &(c + c.transpose()));
    prop_assert!(e <= 1e-11, "N = {N}: M' vs C + C^T: {e:e}");

    // Inverse dynamics is M q'' + C q' + G, and forward dynamics inverts it.
    let tau = inverse_dynamics(&arm, &q, &qd, &qdd, ml);
    let formed = m * qdd + c * qd + gravity_torque(&arm, &q, ml);
    let e = gap(&tau, &formed);
    prop_assert!(e <= 1e-12, "N = {N}: rnea vs M q'' + C q' + G: {e:e}");
    let e = gap(
        &nonlinear_effects(&arm, &q, &qd, ml),
        &(c * qd + gravity_torque(&arm, &q, ml)),
    );
    prop_assert!(e <= 1e-12, "N = {N}: nonlinear effects vs C q' + G: {e:e}");
    let back = forward_dynamics(&arm, &q, &qd, &tau, ml);
    let e = gap(&back, &qdd);
    prop_assert!(e <= 1e-9, "N = {N}: forward(inverse(q'')) vs q'': {e:e}");

    check_coriolis_product(&arm, &q, &qd, &qdd, ml, &mut rng)?;
    check_payload_polynomials(&payload_split(&arm, &q, &qd), &mut rng)
}

/// The O(n) Coriolis product `C(q, a) b` against the Coriolis matrices times `b`, and over the
/// controller's kinematic rates ([`payload_split_rate`]) with `a = q' + q'' eps`,
/// `b = v + v' eps` against the dual-number Coriolis matrix seeded `q + q' eps` times `b`
/// (value and rate), to 1e-12; the split's `M'` against the dual-number mass matrix.
fn check_coriolis_product<const N: usize>(
    arm: &ArmModel<N>,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    qdd: &SVector<f64, N>,
    ml: f64,
    rng: &mut SplitMix,
) -> Result<(), TestCaseError> {
    let (v, v_dot) = (random_vector::<N>(rng, 2.0), random_vector::<N>(rng, 2.0));
    let (link, payload) = coriolis_product(arm, &forward_kinematics(arm, q), qd, &v);
    let e = gap(
        &(link + payload * ml),
        &(coriolis_matrix(arm, q, qd, ml) * v),
    );
    prop_assert!(e <= 1e-12, "N = {N}: C(q, a) b vs C b: {e:e}");

    let dual = |x: &SVector<f64, N>, dx: &SVector<f64, N>| {
        SVector::<Dual64, N>::from_fn(|i, _| Dual64::new(x[i], dx[i]))
    };
    let (split, _, kin_rate) = payload_split_rate(arm, &JointTrig::new(q), qd);
    let (link, payload) = coriolis_product(arm, &kin_rate, &dual(qd, qdd), &dual(&v, &v_dot));
    let ours = link + payload * Dual64::from(ml);
    let c = coriolis_matrix(arm, &dual(q, qd), &dual(qd, qdd), Dual64::from(ml));
    let oracle = c * dual(&v, &v_dot);
    let e = gap(&ours.map(|d| d.re), &oracle.map(|d| d.re));
    let f = gap(&ours.map(|d| d.eps), &oracle.map(|d| d.eps));
    prop_assert!(
        e <= 1e-12 && f <= 1e-12,
        "N = {N}: C b over the rates: {e:e}, {f:e}"
    );

    let m_dot = mass_matrix(arm, &dual(q, qd), Dual64::from(ml)).map(|d| d.eps);
    let ours = split.mass_matrix(Dual64::from(ml)).map(|d| d.eps);
    let e = gap(&ours, &m_dot);
    prop_assert!(e <= 1e-11, "N = {N}: the split's M' vs dual M: {e:e}");
    Ok(())
}

/// The determinant and adjugate coefficients against the direct determinant and adjugate of
/// `Mc + mL ML` at random payload masses, both ours and nalgebra's pivoted LU (`|M| M^-1`),
/// to 1e-9 relative, and the coefficients above the degree bounds exactly zero.
fn check_payload_polynomials<const N: usize>(
    split: &PayloadSplit<f64, N>,
    rng: &mut SplitMix,
) -> Result<(), TestCaseError> {
    let det = determinant_coefficients(&split.mc, &split.ml);
    let adj = adjugate_coefficients(&split.mc, &split.ml);
    let zero = SMatrix::<f64, N, N>::zeros();
    if N < 3 {
        prop_assert!(
            det.is3 == 0.0 && adj.adj_m2 == zero,
            "N = {N}: degree above the bound"
        );
    }
    if N < 2 {
        prop_assert!(
            det.is2 == 0.0 && adj.adj_m1 == zero,
            "N = {N}: degree above the bound"
        );
    }
    if N <= 3 {
        prop_assert!(adj.adj_m3 == zero, "N = {N}: adjugate degree above 2");
    }
    for _ in 0..4 {
        let s = rng.uniform(0.0, 50.0);
        let m = split.mass_matrix(s);
        // Dynamically sized: nalgebra's static LU needs a size it can name as a type number.
        let dynamic = DMatrix::from_fn(N, N, |r, c| m[(r, c)]);
        let lu_det = dynamic.clone().lu().determinant();
        let dynamic_inverse = dynamic.try_inverse().expect("M invertible");
        let inverse = SMatrix::<f64, N, N>::from_fn(|r, c| dynamic_inverse[(r, c)]);
        let ours = SMatrix::<f64, 1, 1>::new(determinant(&m));
        let oracle = SMatrix::<f64, 1, 1>::new(lu_det);
        prop_assert!(
            relative(&ours, &oracle) <= 1e-12,
            "N = {N}: |M| vs pivoted LU"
        );
        let poly = SMatrix::<f64, 1, 1>::new(det.eval(s));
        let e = relative(&poly, &oracle);
        prop_assert!(e <= 1e-9, "N = {N}: |M| polynomial at mL = {s}: {e:e}");
        let direct = inverse * lu_det;
        let e = relative(&adjugate(&m), &direct);
        prop_assert!(e <= 1e-11, "N = {N}: adj(M) vs |M| M^-1: {e:e}");
        let e = relative(&adj.eval(s), &direct);
        prop_assert!(e <= 1e-9, "N = {N}: adj polynomial at mL = {s}: {e:e}");
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn one_joint(seed in any::<u64>()) {
        check_chain::<1>(seed)?;
    }

    #[test]
    fn two_joints(seed in any::<u64>()) {
        check_chain::<2>(seed)?;
    }

    #[test]
    fn three_joints(seed in any::<u64>()) {
        check_chain::<3>(seed)?;
    }

    #[test]
    fn four_joints(seed in any::<u64>()) {
        check_chain::<4>(seed)?;
    }

    #[test]
    fn five_joints(seed in any::<u64>()) {
        check_chain::<5>(seed)?;
    }

    #[test]
    fn six_joints(seed in any::<u64>()) {
        check_chain::<6>(seed)?;
    }
}

/// A URDF with one joint count loaded as another is an error naming both.
#[test]
fn a_chain_of_the_wrong_size_names_both_counts() {
    let xml = random_chain_urdf(5, &mut SplitMix::new(7));
    assert_eq!(movable_joint_count(&xml).unwrap(), 5);
    let e = ArmModel::<4>::from_urdf_str(&xml, "tip")
        .unwrap_err()
        .to_string();
    assert!(e.contains("= 5") && e.contains("exactly 4"), "{e}");
    let arm = ArmModel::<5>::from_urdf_str(&xml, "tip").unwrap();
    assert_eq!(arm.joint_names(), ["j1", "j2", "j3", "j4", "j5"]);
    assert_eq!(arm.payload.joint, 4);
}
