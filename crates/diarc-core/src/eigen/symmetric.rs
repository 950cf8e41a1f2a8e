//! Every eigenvalue of a small symmetric matrix, allocation-free and for any const size:
//! Householder reduction to tridiagonal form, then the implicit QL iteration with Wilkinson's
//! shift on the tridiagonal (Golub and Van Loan, *Matrix Computations*, 4th ed., algorithms
//! 8.3.1 and 8.3.3; the QL ordering of Bowdler, Martin, Reinsch and Wilkinson, `tql1`,
//! Numer. Math. 11, 1968). Eigenvalues only: no rotation is accumulated, so the cost is about
//! `2/3 P^3` multiply-adds for the reduction and `O(P^2)` for the iteration.
//!
//! Only the input's lower triangle is read; the working copy is kept symmetric. The matrix is
//! first scaled by the power of two nearest its largest entry (as nalgebra's solver scales by
//! that entry), so no square in the reduction or the rotations overflows or underflows, and
//! since a power-of-two scaling is exact in floating point, the result is the same, bit for
//! bit, as without it wherever that would not over- or underflow.

use nalgebra::{SMatrix, SVector};

/// Diagonal and off-diagonal of a symmetric tridiagonal matrix: `off[i]` couples `i` and
/// `i + 1`; `off[P - 1]` is zero.
struct Tridiagonal<const P: usize> {
    diag: SVector<f64, P>,
    off: SVector<f64, P>,
}

/// Householder tridiagonalisation `Q^T A Q = T` of the symmetric `a` (lower triangle read).
fn tridiagonalize<const P: usize>(a: &SMatrix<f64, P, P>) -> Tridiagonal<P> {
    let mut a = SMatrix::<f64, P, P>::from_fn(|i, j| if i >= j { a[(i, j)] } else { a[(j, i)] });
    let mut off = SVector::<f64, P>::zeros();
    for k in 0..P.saturating_sub(2) {
        // x = a[k+1.., k]; reflect it onto alpha e1.
        let sigma: f64 = (k + 2..P).map(|i| a[(i, k)] * a[(i, k)]).sum();
        let x0 = a[(k + 1, k)];
        if sigma == 0.0 {
            off[k] = x0;
            continue;
        }
        let norm = (x0 * x0 + sigma).sqrt();
        let alpha = if x0 > 0.0 { -norm } else { norm };
        // v = x - alpha e1, beta = 2 / (v^T v); v lives in a[k+1.., k].
        let v0 = x0 - alpha;
        a[(k + 1, k)] = v0;
        let beta = 2.0 / (v0 * v0 + sigma);
        off[k] = alpha;
        // p = beta A22 v, w = p - (beta p^T v / 2) v, A22 -= v w^T + w v^T.
        let mut p = SVector::<f64, P>::zeros();
        for i in k + 1..P {
            p[i] = beta * (k + 1..P).map(|j| a[(i, j)] * a[(j, k)]).sum::<f64>();
        }
        let pv: f64 = (k + 1..P).map(|i| p[i] * a[(i, k)]).sum();
        let half = 0.5 * beta * pv;
        for i in k + 1..P {
            p[i] -= half * a[(i, k)];
        }
        for j in k + 1..P {
            for i in j..P {
                let update = a[(i, k)] * p[j] + p[i] * a[(j, k)];
                a[(i, j)] -= update;
                a[(j, i)] = a[(i, j)];
            }
        }
    }
    if P >= 2 {
        off[P - 2] = a[(P - 1, P - 2)];
    }
    Tridiagonal {
        diag: SVector::from_fn(|i, _| a[(i, i)]),
        off,
    }
}

/// The implicit QL iteration on `t` (eigenvalues only): the eigenvalues in no particular
/// order, or `None` if an eigenvalue has not converged in 60 iterations (not met in the
/// tests; the standard bound is 30).
fn tridiagonal_eigenvalues<const P: usize>(t: Tridiagonal<P>) -> Option<SVector<f64, P>> {
    let Tridiagonal {
        diag: mut d,
        off: mut e,
    } = t;
    for l in 0..P {
        let mut iterations = 0;
        loop {
            // The first negligible off-diagonal at or after l.
            let mut m = l;
            while m + 1 < P {
                let dd = d[m].abs() + d[m + 1].abs();
                if e[m].abs() <= f64::EPSILON * dd {
                    break;
                }
                m += 1;
            }
            if m == l {
                break;
            }
            iterations += 1;
            if iterations > 60 {
                return None;
            }
            ql_sweep(&mut d, &mut e, l, m);
        }
    }
    Some(d)
}

/// One implicit QL sweep with Wilkinson's shift over the unreduced block `l..=m`.
fn ql_sweep<const P: usize>(d: &mut SVector<f64, P>, e: &mut SVector<f64, P>, l: usize, m: usize) {
    let mut g = (d[l + 1] - d[l]) / (2.0 * e[l]);
    // |g| < 1 / EPSILON here (e[l] is not negligible), so g * g cannot overflow.
    let mut r = (g * g + 1.0).sqrt();
    g = d[m] - d[l] + e[l] / (g + r.copysign(g));
    let (mut s, mut c, mut p) = (1.0, 1.0, 0.0);
    for i in (l..m).rev() {
        let f = s * e[i];
        let b = c * e[i];
        // Of the size of the (scaled, at most 2) entries: the squares cannot overflow.
        r = (f * f + g * g).sqrt();
        e[i + 1] = r;
        if r == 0.0 {
            // Underflow: the block splits at i + 1; the caller scans again.
            d[i + 1] -= p;
            e[m] = 0.0;
            return;
        }
        let inv_r = 1.0 / r;
        s = f * inv_r;
        c = g * inv_r;
        g = d[i + 1] - p;
        r = (d[i] - g) * s + 2.0 * c * b;
        p = s * r;
        d[i + 1] = g + p;
        g = c * r - b;
    }
    d[l] -= p;
    e[l] = g;
    e[m] = 0.0;
}

/// Every eigenvalue of the symmetric `a` (lower triangle read), in no particular order;
/// `None` if an entry is not finite or the iteration did not converge.
pub fn symmetric_eigenvalues<const P: usize>(a: &SMatrix<f64, P, P>) -> Option<SVector<f64, P>> {
    if !a.iter().all(|v| v.is_finite()) {
        return None;
    }
    let amax = a.amax();
    if amax == 0.0 {
        return Some(SVector::zeros());
    }
    // 2^-e with 2^e near the largest entry; e clamped so both powers stay normal numbers.
    let e = (amax.log2().round() as i32).clamp(-1000, 1000);
    let ev = tridiagonal_eigenvalues(tridiagonalize(&(a * 2f64.powi(-e))))?;
    Some(ev * 2f64.powi(e))
}

#[cfg(test)]
#[path = "symmetric_tests.rs"]
mod tests;
