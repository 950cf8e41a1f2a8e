//! The overparametrised vector `beta` of (23) and its box, for the direct-ARC baseline:
//! `beta = [theta1, theta1^2, theta1^3, theta2, theta1 theta2, theta1^2 theta2]` (12 entries,
//! `theta1 = mL` in kg, `theta2 = Tn` in N m), the parameters in which the step-2 dynamics
//! (21)-(22) are linear. DIARC computes `beta` from `theta^`; direct ARC estimates all twelve
//! entries independently (the method the paper improves on).

use nalgebra::SVector;

use crate::ParamVector;
use crate::control::projection::ParamBox;

/// Number of entries of `beta` (23) for n = 3 joints: 3 powers of `theta1`, then 3 blocks of 3.
pub(crate) const N_BETA: usize = 12;

/// A vector in `beta` coordinates: `[kg, kg^2, kg^3, N m (3), kg N m (3), kg^2 N m (3)]`.
pub(crate) type BetaVector = SVector<f64, N_BETA>;

/// `beta(theta)` of (23).
pub(crate) fn beta_of_theta(theta: &ParamVector) -> BetaVector {
    let m = theta[0];
    let mut b = BetaVector::zeros();
    (b[0], b[1], b[2]) = (m, m * m, m * m * m);
    for i in 0..3 {
        b[3 + i] = theta[1 + i];
        b[6 + i] = m * theta[1 + i];
        b[9 + i] = m * m * theta[1 + i];
    }
    b
}

/// The entries of `beta` that are `theta` itself: `[beta1, beta4, beta5, beta6]` (the
/// embedding `E^T` with `theta = E^T beta(theta)`).
pub(crate) fn theta_part(beta: &BetaVector) -> ParamVector {
    ParamVector::new(beta[0], beta[3], beta[4], beta[5])
}

/// `E theta`: a vector in `theta` coordinates placed on `theta`'s entries of `beta` (the others
/// zero), so that `E phi2^T z2` is step 1's share of the adaptation function.
pub(crate) fn embed_theta(v: &ParamVector) -> BetaVector {
    let mut b = BetaVector::zeros();
    b[0] = v[0];
    b.fixed_rows_mut::<3>(3).copy_from(&v.fixed_rows::<3>(1));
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
/// `beta1..3 >= 0`, which keeps `I^ = Ic + sum Is_k beta_k >= Ic > 0` (the `Is_k` are
/// non-negative for the positive semi-definite `ML`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct BetaBox {
    pub min: BetaVector,
    pub max: BetaVector,
}

impl BetaBox {
    pub fn from_theta_box(b: &ParamBox) -> Self {
        let (mut min, mut max) = (BetaVector::zeros(), BetaVector::zeros());
        let mut set = |i: usize, (lo, hi): (f64, f64)| {
            min[i] = lo;
            max[i] = hi;
        };
        let powers = [1, 2, 3].map(|k| power_interval(b.min[0], b.max[0], k));
        for (k, p) in powers.iter().enumerate() {
            set(k, *p);
        }
        for i in 0..3 {
            let tn = (b.min[1 + i], b.max[1 + i]);
            set(3 + i, tn);
            set(6 + i, product_interval(powers[0], tn));
            set(9 + i, product_interval(powers[1], tn));
        }
        Self { min, max }
    }

    pub fn clamp(&self, beta: &BetaVector) -> BetaVector {
        BetaVector::from_fn(|i, _| beta[i].clamp(self.min[i], self.max[i]))
    }

    /// The projection (11) for a diagonal `Gamma`: a rate component pushing an entry at a
    /// bound outward is removed (with a diagonal `Gamma` the active-set form
    /// `xi - Gamma N (N^T Gamma N)^-1 N^T xi` reduces to exactly that). Returns whether it acted.
    pub fn project(&self, beta: &BetaVector, rate: &mut BetaVector) -> bool {
        let mut active = false;
        for i in 0..N_BETA {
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
/// scaled by the same monomial of the scales, `[s1, s1^2, s1^3, s2, s1 s2, s1^2 s2]`, so that a
/// normalised `beta` entry is the same monomial of normalised `theta` entries.
pub(crate) fn beta_scale(scale: &ParamVector) -> BetaVector {
    beta_of_theta(scale)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Every `beta(theta)` with `theta` in its box lies in the `beta` box, and the box is
        /// tight (its corners are reached at corners of the `theta` box).
        #[test]
        fn beta_of_the_theta_box_is_in_the_beta_box(
            t in prop::array::uniform4(0.0..1.0f64),
            lo in -5.0..5.0f64,
        ) {
            let b = ParamBox::new(
                ParamVector::new(lo.abs(), -60.0, lo - 1.0, -3.0),
                ParamVector::new(lo.abs() + 50.0, 60.0, lo + 1.0, 40.0),
            ).unwrap();
            let theta = ParamVector::from_fn(|i, _| b.min[i] + t[i] * (b.max[i] - b.min[i]));
            let bb = BetaBox::from_theta_box(&b);
            let beta = beta_of_theta(&theta);
            for i in 0..N_BETA {
                prop_assert!(beta[i] >= bb.min[i] - 1e-9 && beta[i] <= bb.max[i] + 1e-9);
            }
            prop_assert_eq!(theta_part(&beta), theta);
        }
    }

    #[test]
    fn box_corners_come_from_theta_corners() {
        let b = ParamBox::new(
            ParamVector::new(0.0, -60.0, -60.0, -60.0),
            ParamVector::new(50.0, 60.0, 60.0, 60.0),
        )
        .unwrap();
        let bb = BetaBox::from_theta_box(&b);
        let hi = beta_of_theta(&ParamVector::new(50.0, 60.0, 60.0, 60.0));
        let lo = beta_of_theta(&ParamVector::new(50.0, -60.0, -60.0, -60.0));
        assert_eq!(bb.max, hi);
        for i in 0..3 {
            assert_eq!(bb.min[i], 0.0);
            assert_eq!(bb.min[6 + i], lo[6 + i]);
            assert_eq!(bb.min[9 + i], lo[9 + i]);
        }
        let mut rate = BetaVector::repeat(1.0);
        assert!(bb.project(&hi, &mut rate));
        assert_eq!(rate, BetaVector::zeros());
    }
}
