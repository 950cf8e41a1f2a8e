//! The overparametrised vector `beta` of (23) and its box, for the direct-ARC baseline on an
//! arm of `n` joints: the monomials of `I q''` (21)-(22) in `theta = [theta1, theta2]`
//! (`theta1 = mL` in kg, `theta2 = Tn` in N m, `n` entries), the parameters in which the
//! step-2 dynamics are linear:
//! `beta = [theta1, .., theta1^dI, theta2, theta1 theta2, .., theta1^dA theta2]`
//! with `dI = min(n, 3)` the degree of `I = |M|` in `mL` and `dA = min(n - 1, 3)` that of
//! `adj M` ((3)-(4), [`crate::arm::determinant_coefficients`]): `dI + (dA + 1) n` entries, 2, 6,
//! 12, 19, 23, 27 for n = 1..6 (12 for the paper's arm:
//! `[theta1, theta1^2, theta1^3, theta2, theta1 theta2, theta1^2 theta2]`). The powers of
//! `theta1` in `Ct q' + Gt = adjM (C q' + G)` stop at `dI` too: for n >= 4 the top coefficient
//! `A3` of `adj M` maps the payload's `CL q' + GL = Jp^T (..)` to zero (`ML A3 = 0` is the
//! vanishing `mL^4` coefficient of `M adjM = |M| I`, so `Jp A3 = 0`).
//! DIARC computes `beta` from `theta^`; direct ARC estimates all entries independently (the
//! method the paper improves on). A [`BetaVector`] has the capacity of the largest arm,
//! [`MAX_BETA`], and the length [`beta_len`] of its own; the entries past it stay zero.

use nalgebra::SVector;

use crate::MAX_JOINTS;

/// Degree `dI = min(n, 3)` of `I = |Mc + mL ML|` in `mL` for `n` joints (a point payload: `ML`
/// has rank at most 3).
pub(crate) const fn det_degree(n: usize) -> usize {
    if n < 3 { n } else { 3 }
}

/// Degree `dA = min(n - 1, 3)` of `adj(Mc + mL ML)` in `mL` for `n >= 1` joints.
pub(crate) const fn adj_degree(n: usize) -> usize {
    if n < 4 { n - 1 } else { 3 }
}

/// Number of entries of `beta` (23) for `n` joints: `dI` powers of `theta1`, then `dA + 1`
/// blocks of `n`.
pub(crate) const fn beta_len(n: usize) -> usize {
    det_degree(n) + (adj_degree(n) + 1) * n
}

/// Index in `beta` of block `m` (`theta1^m theta2`, m = 0..=dA) for `n` joints.
pub(crate) const fn block_start(n: usize, m: usize) -> usize {
    det_degree(n) + m * n
}

/// The capacity of a [`BetaVector`]: `beta`'s length for [`MAX_JOINTS`] joints (27 = 3 + 4 * 6).
pub(crate) const MAX_BETA: usize = beta_len(MAX_JOINTS);

/// A vector in `beta` coordinates: `[kg, .., kg^dI, N m (n), kg N m (n), ..]`, zero past
/// [`beta_len`].
pub(crate) type BetaVector = SVector<f64, MAX_BETA>;

/// The joint count of a parameter vector of `P = n + 1` entries.
const fn joints_of(params: usize) -> usize {
    params - 1
}

/// `beta(theta)` of (23) for `theta = [mL (kg), Tn (N m, n entries)]`.
pub(crate) fn beta_of_theta<const P: usize>(theta: &SVector<f64, P>) -> BetaVector {
    let n = joints_of(P);
    let m = theta[0];
    // powers[k] = m^(k + 1), multiplied left to right (m * m * m).
    let mut powers = [m; 3];
    for k in 1..3 {
        powers[k] = powers[k - 1] * m;
    }
    let mut b = BetaVector::zeros();
    for k in 0..det_degree(n) {
        b[k] = powers[k];
    }
    for i in 0..n {
        let tn = theta[1 + i];
        b[block_start(n, 0) + i] = tn;
        for block in 1..=adj_degree(n) {
            b[block_start(n, block) + i] = powers[block - 1] * tn;
        }
    }
    b
}

/// The entries of `beta` that are `theta` itself, `theta1` and block 0 (the embedding `E^T`
/// with `theta = E^T beta(theta)`).
pub(crate) fn theta_part<const P: usize>(beta: &BetaVector) -> SVector<f64, P> {
    let n = joints_of(P);
    SVector::from_fn(|i, _| {
        if i == 0 {
            beta[0]
        } else {
            beta[block_start(n, 0) + i - 1]
        }
    })
}

/// `E theta`: a vector in `theta` coordinates placed on `theta`'s entries of `beta` (the others
/// zero), so that `E phi2^T z2` is step 1's share of the adaptation function.
pub(crate) fn embed_theta<const P: usize>(v: &SVector<f64, P>) -> BetaVector {
    let n = joints_of(P);
    let mut b = BetaVector::zeros();
    b[0] = v[0];
    for i in 0..n {
        b[block_start(n, 0) + i] = v[1 + i];
    }
    b
}

/// Interval `[lo, hi]` of `x^k` for `x` in `[lo, hi]`.
fn power_interval(lo: f64, hi: f64, k: i32) -> (f64, f64) {
    let (a, b) = (lo.powi(k), hi.powi(k));
    if k % 2 == 0 && lo < 0.0 && hi > 0.0 {
        (0.0, a.max(b))
    } else {
        (a.min(b), a.max(b))
    }
}

/// Interval of the product of two intervals.
fn product_interval(x: (f64, f64), y: (f64, f64)) -> (f64, f64) {
    let p = [x.0 * y.0, x.0 * y.1, x.1 * y.0, x.1 * y.1];
    (
        p.iter().copied().fold(f64::INFINITY, f64::min),
        p.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    )
}

/// The box of `beta`: the image of the `theta` box under (23), by interval arithmetic
/// (exact here: each entry is a monomial in independent intervals). For `mL >= 0` every power
/// `beta1..dI >= 0`, which keeps `I^ = Ic + sum Is_k beta_k >= Ic > 0` (the `Is_k` are
/// non-negative for the positive semi-definite `ML`: `Ic` times the elementary symmetric
/// polynomials of the eigenvalues of `Mc^-1 ML`). Entries past `beta`'s length are `[0, 0]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct BetaBox {
    pub min: BetaVector,
    pub max: BetaVector,
    /// The length of `beta` ([`beta_len`]).
    pub len: usize,
}

impl BetaBox {
    /// From the box `[min, max]` of `theta = [mL (kg), Tn (N m)]` (P = n + 1 entries).
    pub fn from_theta_box<const P: usize>(
        theta_min: &SVector<f64, P>,
        theta_max: &SVector<f64, P>,
    ) -> Self {
        let n = joints_of(P);
        let (mut min, mut max) = (BetaVector::zeros(), BetaVector::zeros());
        let mut set = |i: usize, (lo, hi): (f64, f64)| {
            min[i] = lo;
            max[i] = hi;
        };
        let mut powers = [(0.0, 0.0); 3];
        for k in 0..det_degree(n) {
            powers[k] = power_interval(theta_min[0], theta_max[0], k as i32 + 1);
            set(k, powers[k]);
        }
        for i in 0..n {
            let tn = (theta_min[1 + i], theta_max[1 + i]);
            set(block_start(n, 0) + i, tn);
            for block in 1..=adj_degree(n) {
                set(
                    block_start(n, block) + i,
                    product_interval(powers[block - 1], tn),
                );
            }
        }
        Self {
            min,
            max,
            len: beta_len(n),
        }
    }

    pub fn clamp(&self, beta: &BetaVector) -> BetaVector {
        BetaVector::from_fn(|i, _| beta[i].clamp(self.min[i], self.max[i]))
    }

    /// The projection (11) for a diagonal `Gamma`: a rate component pushing an entry at a
    /// bound outward is removed (with a diagonal `Gamma` the active-set form
    /// `xi - Gamma N (N^T Gamma N)^-1 N^T xi` reduces to exactly that). Returns whether it acted.
    pub fn project(&self, beta: &BetaVector, rate: &mut BetaVector) -> bool {
        let mut active = false;
        for i in 0..self.len {
            if (beta[i] >= self.max[i] && rate[i] > 0.0)
                || (beta[i] <= self.min[i] && rate[i] < 0.0)
            {
                rate[i] = 0.0;
                active = true;
            }
        }
        active
    }
}

/// The scale of `beta` from the scale `D = [s1 (kg), s2 (N m) ...]` of `theta`: each monomial
/// scaled by the same monomial of the scales, `[s1, s1^2, s1^3, s2, s1 s2, s1^2 s2]` for the
/// paper's arm, so that a normalised `beta` entry is the same monomial of normalised `theta`
/// entries. Entries past `beta`'s length are 1 (so dividing by the scale keeps them zero).
pub(crate) fn beta_scale<const P: usize>(scale: &SVector<f64, P>) -> BetaVector {
    let len = beta_len(joints_of(P));
    let b = beta_of_theta(scale);
    BetaVector::from_fn(|i, _| if i < len { b[i] } else { 1.0 })
}

#[cfg(test)]
#[path = "beta_tests.rs"]
mod tests;
