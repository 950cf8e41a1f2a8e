//! Cholesky factorisation, inverse and solve of small symmetric positive definite matrices of
//! a const size, allocation-free, exploiting symmetry: the inverse `A^-1 = L^-T L^-1` costs
//! about `P^3 / 2` multiply-adds (factor, triangular inverse, product; a third each), where
//! factorising and solving `A X = I` column by column (two triangular solves per column) costs
//! about `7 P^3 / 6`. The estimator inverts its information
//! matrix every sample with it (37).

use nalgebra::{SMatrix, SVector};

/// The lower Cholesky factor `L` (`A = L L^T`) of the leading `k x k` block of `a` (lower
/// triangle read), in the leading block of the result; `None` unless every pivot is positive
/// and finite (nalgebra's `cholesky` also rejects a non-positive pivot, but accepts an
/// infinite one). Entries outside the leading block are zero.
pub fn cholesky_leading<const P: usize>(
    a: &SMatrix<f64, P, P>,
    k: usize,
) -> Option<SMatrix<f64, P, P>> {
    let mut l = SMatrix::<f64, P, P>::zeros();
    for j in 0..k {
        let pivot = a[(j, j)] - (0..j).map(|m| l[(j, m)] * l[(j, m)]).sum::<f64>();
        if !(pivot > 0.0 && pivot.is_finite()) {
            return None;
        }
        let ljj = pivot.sqrt();
        l[(j, j)] = ljj;
        let inv_ljj = 1.0 / ljj;
        for i in j + 1..k {
            let s = a[(i, j)] - (0..j).map(|m| l[(i, m)] * l[(j, m)]).sum::<f64>();
            l[(i, j)] = s * inv_ljj;
        }
    }
    Some(l)
}

/// `A^-1` of the SPD `a` (lower triangle read), exactly symmetric; `None` if `a` does not
/// factorise ([`cholesky_leading`]).
pub fn spd_inverse<const P: usize>(a: &SMatrix<f64, P, P>) -> Option<SMatrix<f64, P, P>> {
    let l = cholesky_leading(a, P)?;
    // X = L^-1, lower triangular, column by column.
    // One division per row: the reciprocal pivots.
    let inv_diag = SVector::<f64, P>::from_fn(|i, _| 1.0 / l[(i, i)]);
    let mut x = SMatrix::<f64, P, P>::zeros();
    for j in 0..P {
        x[(j, j)] = inv_diag[j];
        for i in j + 1..P {
            let s: f64 = (j..i).map(|m| l[(i, m)] * x[(m, j)]).sum();
            x[(i, j)] = -s * inv_diag[i];
        }
    }
    // A^-1 = X^T X: entry (i, j), i >= j, sums over rows m >= i.
    let mut inv = SMatrix::<f64, P, P>::zeros();
    for j in 0..P {
        for i in j..P {
            let s: f64 = (i..P).map(|m| x[(m, i)] * x[(m, j)]).sum();
            inv[(i, j)] = s;
            inv[(j, i)] = s;
        }
    }
    Some(inv)
}

/// Solve `A y = b` in the leading `k x k` block, `l` from [`cholesky_leading`]`(a, k)`;
/// entries of `b` from `k` on are ignored and returned as zero.
pub fn cholesky_solve_leading<const P: usize>(
    l: &SMatrix<f64, P, P>,
    b: &SVector<f64, P>,
    k: usize,
) -> SVector<f64, P> {
    let mut y = SVector::<f64, P>::zeros();
    for i in 0..k {
        let s: f64 = (0..i).map(|m| l[(i, m)] * y[m]).sum();
        y[i] = (b[i] - s) / l[(i, i)];
    }
    for i in (0..k).rev() {
        let s: f64 = (i + 1..k).map(|m| l[(m, i)] * y[m]).sum();
        y[i] = (y[i] - s) / l[(i, i)];
    }
    y
}

#[cfg(test)]
#[path = "spd_tests.rs"]
mod tests;
