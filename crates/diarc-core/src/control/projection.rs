//! The discontinuous projection (11) of an adaptation rate onto the parameter box
//! `[theta_min, theta_max]`, for a full (symmetric positive definite) adaptation gain `Gamma`.
//!
//! `Proj(xi)` is the point of the tangent cone of the box at `theta^` nearest to `xi` in the
//! `Gamma^-1` metric. On an active set `A` of faces (unit outward normals `N`),
//! `Proj(xi) = xi - Gamma N (N^T Gamma N)^-1 N^T xi` (11). The right `A` is found by searching
//! the faces at a bound (at most `P = N + 1`, so at most `2^P` sets, smallest first) for the one meeting
//! the optimality conditions: multipliers `(N^T Gamma N)^-1 N^T xi >= 0` on `A`, and the
//! projected rate pointing inward or tangential, `n^T Proj(xi) <= 0`, on every other face at a
//! bound. That point is unique, so the search is exact, terminates, and handles corners and
//! release from a face. Consequences (Yao's P1, P2), property-tested below: the estimate stays in
//! the box, and `theta~^T Gamma^-1 (Proj(xi) - xi) <= 0` for every `theta` in the box.

use crate::error::{ModelError, check_finite};
use crate::spd::{cholesky_leading, cholesky_solve_leading};
use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

use super::serde_matrix::vector;

/// The known box `[min, max]` of the `P` parameters (units of `theta`: kg, then N m per joint).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParamBox<const P: usize = 4> {
    /// Lower bounds `theta_min`.
    #[serde(with = "vector")]
    pub min: SVector<f64, P>,
    /// Upper bounds `theta_max`, each strictly above its lower bound.
    #[serde(with = "vector")]
    pub max: SVector<f64, P>,
}

impl<const P: usize> ParamBox<P> {
    /// Build and validate.
    pub fn new(min: SVector<f64, P>, max: SVector<f64, P>) -> Result<Self, ModelError> {
        let b = Self { min, max };
        b.validate("bounds")?;
        Ok(b)
    }

    /// Finite bounds with `min[i] < max[i]`; errors name `{field}.min[i]` / `{field}.max[i]`.
    pub fn validate(&self, field: &str) -> Result<(), ModelError> {
        for i in 0..P {
            check_finite(&format!("{field}.min[{i}]"), self.min[i])?;
            check_finite(&format!("{field}.max[{i}]"), self.max[i])?;
            if self.max[i] <= self.min[i] {
                return Err(ModelError::OutOfRange {
                    field: format!("{field}.max[{i}]"),
                    value: self.max[i],
                    min: self.min[i],
                    max: f64::INFINITY,
                });
            }
        }
        Ok(())
    }

    /// Whether `theta` lies in the closed box.
    pub fn contains(&self, theta: &SVector<f64, P>) -> bool {
        (0..P).all(|i| theta[i] >= self.min[i] && theta[i] <= self.max[i])
    }

    /// The nearest point of the box (componentwise clamp).
    pub fn clamp(&self, theta: &SVector<f64, P>) -> SVector<f64, P> {
        SVector::from_fn(|i, _| theta[i].clamp(self.min[i], self.max[i]))
    }

    /// The box scaled componentwise by `1/scale` (the bounds of `D^-1 theta`, `scale > 0`).
    pub fn scaled_down(&self, scale: &SVector<f64, P>) -> Self {
        Self {
            min: self.min.component_div(scale),
            max: self.max.component_div(scale),
        }
    }
}

/// Result of [`project`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProjectedRate<const P: usize = 4> {
    /// `Proj(xi)`, in the units of `xi`.
    pub rate: SVector<f64, P>,
    /// Whether the projection changed the rate (some face active).
    pub active: bool,
}

/// Outward direction of the face at which `theta[i]` sits: `+1` at/over the upper bound, `-1`
/// at/under the lower one, `0` strictly inside.
fn outward<const P: usize>(bounds: &ParamBox<P>, theta: &SVector<f64, P>, i: usize) -> f64 {
    if theta[i] >= bounds.max[i] {
        1.0
    } else if theta[i] <= bounds.min[i] {
        -1.0
    } else {
        0.0
    }
}

/// `Proj(xi)` of (11) at the estimate `theta_hat` for the SPD gain `gamma`. Allocation-free.
///
/// Exact-arithmetic rounding is cleaned up on the faces at a bound: an active face gets an exactly
/// tangential rate, and an outward component left by rounding (at most 1e-12 relative) is removed,
/// so `n^T Proj(xi) <= 0` holds exactly on every face at a bound.
///
/// `P` is at most 19 (`3 N + 1` with rod friction, `N <= MAX_JOINTS`), so the face sets fit a
/// `u32` bit mask. The search visits the subsets of the `k` faces at a bound only (`2^k`
/// candidate sets at most, each a Cholesky solve of its size; smallest first, so it usually
/// stops at the first sizes).
pub fn project<const P: usize>(
    bounds: &ParamBox<P>,
    theta_hat: &SVector<f64, P>,
    xi: &SVector<f64, P>,
    gamma: &SMatrix<f64, P, P>,
) -> ProjectedRate<P> {
    const { assert!(P < 32, "the face sets are u32 bit masks") };
    let sign = SVector::from_fn(|i, _| outward(bounds, theta_hat, i));
    // Faces at a bound; none of them pointed outward -> the rate is admissible as it is.
    let at_bound: u32 = (0..P)
        .filter(|&i| sign[i] != 0.0)
        .fold(0, |m, i| m | (1 << i));
    if (0..P).all(|i| sign[i] * xi[i] <= 0.0) {
        return ProjectedRate {
            rate: *xi,
            active: false,
        };
    }
    let tol = 1e-12 * xi.amax();
    let mut best: Option<(u32, SVector<f64, P>)> = None;
    // Subsets of the faces at a bound, in order of size (the empty set is excluded above),
    // each size's in increasing order of their mask (`(set - at_bound) & at_bound` walks the
    // subsets of `at_bound` upwards, back to 0 after the last).
    'search: for size in 1..=at_bound.count_ones() {
        let mut set = 0u32;
        loop {
            set = set.wrapping_sub(at_bound) & at_bound;
            if set == 0 {
                break;
            }
            if set.count_ones() != size {
                continue;
            }
            let (rate, multipliers) = solve_active_set(set, &sign, xi, gamma);
            let in_set = |i: usize| set & (1 << i) != 0;
            let dual_ok =
                (0..P).all(|i| !in_set(i) || multipliers[i] >= -1e-12 * multipliers.amax());
            let primal_ok = (0..P).all(|i| in_set(i) || sign[i] * rate[i] <= tol);
            if dual_ok && primal_ok {
                best = Some((set, rate));
                break 'search;
            }
        }
    }
    // Rounding fallback (not reached in the tests): tangential to every face at a bound.
    let (set, mut rate) = best.unwrap_or_else(|| {
        let (rate, _) = solve_active_set(at_bound, &sign, xi, gamma);
        (at_bound, rate)
    });
    for i in 0..P {
        if set & (1 << i) != 0 || sign[i] * rate[i] > 0.0 {
            rate[i] = 0.0;
        }
    }
    ProjectedRate { rate, active: true }
}

/// For the active set `set` (bit i = face of parameter i, outward normal `sign[i] e_i`): the rate
/// `xi - Gamma N lambda` with `(N^T Gamma N) lambda = N^T xi`, and `lambda` (zero off the set).
/// The reduced `k x k` system (`k` faces) is gathered into the leading block of a stack matrix
/// and solved by its Cholesky factorisation, `k^3 / 6` multiply-adds.
fn solve_active_set<const P: usize>(
    set: u32,
    sign: &SVector<f64, P>,
    xi: &SVector<f64, P>,
    gamma: &SMatrix<f64, P, P>,
) -> (SVector<f64, P>, SVector<f64, P>) {
    // The faces of the set, in order: face[r] is the parameter of reduced row r.
    let mut face = [0usize; P];
    let mut k = 0;
    for (i, slot) in (0..P).filter(|&i| set & (1 << i) != 0).zip(face.iter_mut()) {
        *slot = i;
        k += 1;
    }
    let reduced = SMatrix::<f64, P, P>::from_fn(|r, c| {
        if r < k && c < k {
            let (i, j) = (face[r], face[c]);
            sign[i] * sign[j] * gamma[(i, j)]
        } else {
            0.0
        }
    });
    let b = SVector::<f64, P>::from_fn(|r, _| {
        if r < k {
            sign[face[r]] * xi[face[r]]
        } else {
            0.0
        }
    });
    let Some(l) = cholesky_leading(&reduced, k) else {
        let on = |i: usize| set & (1 << i) != 0;
        return (
            SVector::from_fn(|i, _| if on(i) { 0.0 } else { xi[i] }),
            SVector::zeros(),
        );
    };
    let y = cholesky_solve_leading(&l, &b, k);
    // Scatter: lambda on the faces, and the rate xi - Gamma N lambda.
    let mut lambda = SVector::<f64, P>::zeros();
    let mut rate = *xi;
    for r in 0..k {
        let i = face[r];
        lambda[i] = y[r];
        let w = y[r] * sign[i];
        for m in 0..P {
            rate[m] -= gamma[(m, i)] * w;
        }
    }
    (rate, lambda)
}

#[cfg(test)]
#[path = "projection_tests.rs"]
mod tests;
