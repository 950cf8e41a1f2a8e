//! Eigenvalues of small matrices of a const-generic size: the range of a symmetric one (the
//! estimator's Gamma, the mass matrix) and every eigenvalue of a general one (the plant
//! Jacobian).

use nalgebra::{Complex, SMatrix};

mod symmetric;

pub use symmetric::symmetric_eigenvalues;

/// Smallest and largest eigenvalue of a symmetric P x P matrix (lower triangle read), by
/// [`symmetric_eigenvalues`]: allocation-free, any size. `(NaN, NaN)` if the matrix has a
/// non-finite entry (every comparison with the result is then false).
pub fn eigen_range<const P: usize>(m: &SMatrix<f64, P, P>) -> (f64, f64) {
    match symmetric_eigenvalues(m) {
        Some(ev) => (ev.min(), ev.max()),
        None => (f64::NAN, f64::NAN),
    }
}

/// Every eigenvalue of a general D x D matrix, `D` the size of a matrix this crate builds:
/// `1..=7` (theta) or the plant state `5 N`, `N = 1..=6`. Not for the control loop (it
/// allocates the result). The matrix goes to nalgebra's solver at its literal size
/// (nalgebra needs `Const<D>: DimSub<U1>`, which holds for literals, not for a generic `D`).
pub fn complex_eigenvalues<const D: usize>(m: &SMatrix<f64, D, D>) -> Vec<Complex<f64>> {
    macro_rules! at_literal_size {
        ($($d:literal)*) => {
            match D {
                $($d => SMatrix::<f64, $d, $d>::from_fn(|i, j| m[(i, j)])
                    .complex_eigenvalues()
                    .iter()
                    .copied()
                    .collect(),)*
                _ => unreachable!("D = {D}: the size bounds allow 1..=7 and 5 N, N = 1..=6"),
            }
        };
    }
    at_literal_size!(1 2 3 4 5 6 7 10 15 20 25 30)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_eigenvalues_of_a_block_diagonal_matrix_are_its_blocks() {
        // Rotation-like 2 x 2 blocks [[a, -b], [b, a]] have eigenvalues a +- i b (closed form).
        let blocks = [
            (-1.0, 2.0),
            (-3.0, 0.5),
            (0.25, 4.0),
            (-7.0, 1.0),
            (-0.5, 0.0),
        ];
        let m = SMatrix::<f64, 10, 10>::from_fn(|i, j| {
            let (a, b) = blocks[i / 2];
            match (i / 2 == j / 2, i % 2, j % 2) {
                (true, 0, 0) | (true, 1, 1) => a,
                (true, 0, 1) => -b,
                (true, 1, 0) => b,
                _ => 0.0,
            }
        });
        let mut got = complex_eigenvalues(&m);
        got.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
        let mut want: Vec<Complex<f64>> = blocks
            .iter()
            .flat_map(|&(a, b)| [Complex::new(a, -b), Complex::new(a, b)])
            .collect();
        want.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
        for (g, w) in got.iter().zip(&want) {
            assert!((g - w).norm() < 1e-12, "{g} vs {w}");
        }
        let s = SMatrix::<f64, 3, 3>::new(2.0, 1.0, 0.0, 1.0, 2.0, 0.0, 0.0, 0.0, 5.0);
        let (lo, hi) = eigen_range(&s);
        assert!((lo - 1.0).abs() < 1e-12 && (hi - 5.0).abs() < 1e-12);
    }
}
