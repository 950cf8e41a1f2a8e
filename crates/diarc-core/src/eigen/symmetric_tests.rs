//! The eigenvalues against two independent oracles: matrices built as `Q diag(lambda) Q^T` from
//! a random orthogonal `Q` (Gram-Schmidt of a random matrix), whose eigenvalues are `lambda` by
//! construction, and nalgebra's own symmetric eigenvalue solver.

use super::*;
use proptest::prelude::*;

fn sorted<const P: usize>(v: SVector<f64, P>) -> Vec<f64> {
    let mut v: Vec<f64> = v.iter().copied().collect();
    v.sort_by(f64::total_cmp);
    v
}

/// `Q diag(lambda) Q^T` with `Q` orthogonal: `seed`'s columns orthonormalised by modified
/// Gram-Schmidt (twice, for orthogonality to rounding), shifted by `2 I` (independent almost
/// surely; a dependent draw would give a non-finite column, which fails the check, not passes it).
fn with_spectrum<const P: usize>(seed: &[f64], lambda: &[f64]) -> SMatrix<f64, P, P> {
    let mut q = SMatrix::<f64, P, P>::from_fn(|i, j| seed[i * P + j]) + SMatrix::identity() * 2.0;
    for _ in 0..2 {
        for j in 0..P {
            for k in 0..j {
                let r = q.column(k).dot(&q.column(j));
                let qk = q.column(k).into_owned();
                q.column_mut(j).axpy(-r, &qk, 1.0);
            }
            let n = q.column(j).norm();
            q.column_mut(j).scale_mut(1.0 / n);
        }
    }
    let d = SMatrix::<f64, P, P>::from_fn(|i, j| if i == j { lambda[i] } else { 0.0 });
    let a = q * d * q.transpose();
    (a + a.transpose()) * 0.5
}

fn check_spectrum<const P: usize>(seed: &[f64], lambda: &[f64]) -> Result<(), TestCaseError> {
    let a = with_spectrum::<P>(seed, lambda);
    let got = sorted(symmetric_eigenvalues(&a).expect("converges"));
    let mut want = lambda.to_vec();
    want.sort_by(f64::total_cmp);
    let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (g, w) in got.iter().zip(&want) {
        prop_assert!((g - w).abs() <= 1e-12 * scale, "{got:?} vs {want:?}");
    }
    Ok(())
}

proptest! {
    #[test]
    fn a_built_spectrum_is_recovered_at_size_10(
        seed in prop::collection::vec(-1.0..1.0f64, 100),
        lambda in prop::collection::vec(1e-3..1e3f64, 10),
    ) {
        check_spectrum::<10>(&seed, &lambda)?;
    }

    #[test]
    fn a_built_spectrum_is_recovered_at_sizes_1_to_7_and_19(
        seed in prop::collection::vec(-1.0..1.0f64, 361),
        lambda in prop::collection::vec(-50.0..50.0f64, 19),
    ) {
        check_spectrum::<1>(&seed, &lambda[..1])?;
        check_spectrum::<2>(&seed, &lambda[..2])?;
        check_spectrum::<3>(&seed, &lambda[..3])?;
        check_spectrum::<4>(&seed, &lambda[..4])?;
        check_spectrum::<7>(&seed, &lambda[..7])?;
        check_spectrum::<19>(&seed, &lambda)?;
    }

    #[test]
    fn a_random_symmetric_matrix_agrees_with_nalgebra(
        entries in prop::collection::vec(-1e2..1e2f64, 49),
    ) {
        let a = SMatrix::<f64, 7, 7>::from_fn(|i, j| entries[i.max(j) * 7 + i.min(j)]);
        // The power-of-two scaling changes no bit at these magnitudes.
        prop_assert_eq!(
            symmetric_eigenvalues(&a),
            tridiagonal_eigenvalues(tridiagonalize(&a))
        );
        let got = sorted(symmetric_eigenvalues(&a).expect("converges"));
        let want = sorted(a.symmetric_eigenvalues());
        let scale = want.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        for (g, w) in got.iter().zip(&want) {
            prop_assert!((g - w).abs() <= 1e-12 * scale, "{got:?} vs {want:?}");
        }
    }
}

#[test]
fn repeated_eigenvalues_and_a_diagonal_matrix_are_recovered() {
    // rho I plus a rank-one update: eigenvalue rho (multiplicity 9) and rho + |u|^2.
    let u = SVector::<f64, 10>::from_fn(|i, _| (i as f64 + 1.0) * 0.1);
    let a = SMatrix::<f64, 10, 10>::identity() * 2.5 + u * u.transpose();
    let got = sorted(symmetric_eigenvalues(&a).expect("converges"));
    for g in &got[..9] {
        assert!((g - 2.5).abs() < 1e-13, "{got:?}");
    }
    assert!((got[9] - (2.5 + u.norm_squared())).abs() < 1e-13, "{got:?}");
    let d = SMatrix::<f64, 4, 4>::from_diagonal(&SVector::from([3.0, -1.0, 7.0, 0.0]));
    assert_eq!(
        sorted(symmetric_eigenvalues(&d).unwrap()),
        [-1.0, 0.0, 3.0, 7.0]
    );
}

#[test]
fn non_finite_entries_give_none() {
    let mut a = SMatrix::<f64, 3, 3>::identity();
    a[(2, 1)] = f64::NAN;
    assert!(symmetric_eigenvalues(&a).is_none());
}

#[test]
fn the_zero_matrix_and_extreme_scales_are_handled() {
    assert_eq!(
        symmetric_eigenvalues(&SMatrix::<f64, 3, 3>::zeros()),
        Some(SVector::zeros())
    );
    let seed: Vec<f64> = (0..16).map(|i| ((i * 7 % 11) as f64 - 5.0) / 5.0).collect();
    let lambda = [3.0, -1.0, 0.5, 2.0];
    let mut want = lambda.to_vec();
    want.sort_by(f64::total_cmp);
    // The same spectrum scaled by 1e-200 and 1e200: squares of such entries under- or overflow
    // unless the solver rescales first.
    for scale in [1e-200, 1e200] {
        let a = with_spectrum::<4>(&seed, &lambda) * scale;
        let got = sorted(symmetric_eigenvalues(&a).expect("converges"));
        for (g, w) in got.iter().zip(&want) {
            assert!((g / scale - w).abs() <= 1e-12 * 3.0, "{scale}: {got:?}");
        }
    }
    // A tiny off-diagonal pair: eigenvalues +-1e-300.
    let t = SMatrix::<f64, 2, 2>::new(0.0, 1e-300, 1e-300, 0.0);
    let got = sorted(symmetric_eigenvalues(&t).expect("converges"));
    assert!(
        (got[0] + 1e-300).abs() <= 1e-312 && (got[1] - 1e-300).abs() <= 1e-312,
        "{got:?}"
    );
}
