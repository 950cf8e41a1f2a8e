//! Against nalgebra's Cholesky (an independent implementation) and the defining identities
//! `A A^-1 = I`, `A y = b`.

use super::*;
use proptest::prelude::*;

/// `G G^T + I / 10`: SPD with condition number at most about `10 (|G|^2 + 1)`.
fn spd<const P: usize>(entries: &[f64]) -> SMatrix<f64, P, P> {
    let g = SMatrix::<f64, P, P>::from_fn(|i, j| entries[i * P + j]);
    g * g.transpose() + SMatrix::identity() * 0.1
}

proptest! {
    #[test]
    fn the_inverse_agrees_with_nalgebra_and_is_an_inverse(
        entries in prop::collection::vec(-3.0..3.0f64, 100),
    ) {
        let a = spd::<10>(&entries);
        let inv = spd_inverse(&a).expect("SPD");
        let oracle = a.cholesky().expect("SPD").inverse();
        let scale = oracle.amax();
        prop_assert!((inv - oracle).amax() <= 1e-10 * scale, "{inv} vs {oracle}");
        prop_assert!((a * inv - SMatrix::<f64, 10, 10>::identity()).amax() <= 1e-9);
        prop_assert_eq!(inv, inv.transpose());
    }

    #[test]
    fn a_leading_block_solve_satisfies_its_system(
        entries in prop::collection::vec(-3.0..3.0f64, 49),
        rhs in prop::collection::vec(-10.0..10.0f64, 7),
        k in 1usize..=7,
    ) {
        let a = spd::<7>(&entries);
        let b = SVector::<f64, 7>::from_column_slice(&rhs);
        let l = cholesky_leading(&a, k).expect("a leading block of an SPD matrix is SPD");
        let y = cholesky_solve_leading(&l, &b, k);
        for i in 0..7 {
            let row: f64 = (0..k).map(|j| a[(i, j)] * y[j]).sum();
            if i < k {
                prop_assert!((row - b[i]).abs() <= 1e-9 * (1.0 + b.amax()), "row {i}");
            } else {
                prop_assert_eq!(y[i], 0.0);
            }
        }
    }
}

#[test]
fn a_matrix_that_is_not_positive_definite_does_not_factorise() {
    let a = SMatrix::<f64, 2, 2>::new(1.0, 2.0, 2.0, 1.0); // eigenvalues 3 and -1
    assert!(spd_inverse(&a).is_none());
    assert!(cholesky_leading(&a, 1).is_some()); // its 1 x 1 leading block is SPD
    let mut n = SMatrix::<f64, 2, 2>::identity();
    n[(1, 1)] = f64::NAN;
    assert!(spd_inverse(&n).is_none());
}
