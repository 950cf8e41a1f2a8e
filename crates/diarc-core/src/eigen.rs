//! Eigenvalues of small matrices of a const-generic size: the range of a symmetric one (the
//! estimator's Gamma, the mass matrix) and every eigenvalue of a general one (the plant
//! Jacobian).

use nalgebra::{Complex, SMatrix};

/// Smallest and largest eigenvalue of a symmetric P x P matrix, `P` one of the sizes the size
/// bounds allow: `1..=7` (every joint count `1..=6` and parameter count `2..=7`) and the
/// estimates with rod friction, `2 N + 1` and `3 N + 1` (9, 10, 11, 13, 16, 19).
///
/// nalgebra's symmetric eigenvalues need `Const<P>: DimSub<U1>`, which holds for every literal
/// size but not for a generic `P`; the matrix is therefore handed to the solver at its literal
/// size (a copy the optimiser removes, `P` being a constant), so no bound leaks to the callers.
pub fn eigen_range<const P: usize>(m: &SMatrix<f64, P, P>) -> (f64, f64) {
    macro_rules! at_literal_size {
        ($($p:literal)*) => {
            match P {
                $($p => {
                    let ev = SMatrix::<f64, $p, $p>::from_fn(|i, j| m[(i, j)]).symmetric_eigenvalues();
                    (ev.min(), ev.max())
                })*
                _ => unreachable!("P = {P}: not a size the size bounds allow"),
            }
        };
    }
    at_literal_size!(1 2 3 4 5 6 7 9 10 11 13 16 19)
}

/// Every eigenvalue of a general D x D matrix, `D` the size of a matrix this crate builds:
/// `1..=7` (theta) or the plant state `5 N`, `N = 1..=6`. Not for the control loop (it
/// allocates the result). As [`eigen_range`], the matrix goes to the solver at its literal
/// size.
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
