//! Cubic spline through user-supplied samples `(t_k, q_k)`, built once at setup.
//!
//! On `[t_k, t_{k+1}]`, with `h = t_{k+1} - t_k`, `a = (t_{k+1} - t)/h`, `b = 1 - a` and the knot
//! second derivatives `M_k` (one tridiagonal solve per joint at setup):
//! `S = a q_k + b q_{k+1} + ((a^3 - a) M_k + (b^3 - b) M_{k+1}) h^2/6`, `S'' = a M_k + b M_{k+1}`,
//! `S''' = (M_{k+1} - M_k)/h`. So qd, qd', qd'' are continuous (C2) and **qd''' is piecewise
//! constant**, jumping at the knots: acceptable for the DIARC law, which uses qd''' only inside
//! `dPLd/dt` (27); choose knots densely enough that the jumps are small.
//!
//! End conditions ([`SplineBoundary`]): `Rest` (default) clamps the end velocities to zero, so the
//! reference starts and ends at rest and holds the end samples outside the range (qd'' jumps to
//! zero there); `Natural` sets `M = 0` at both ends and extrapolates linearly with the end
//! velocity outside the range (C2 everywhere, but the reference keeps moving).
//!
//! Evaluation is a binary search and a few multiply-adds: no allocation.

use super::Reference;
use crate::control::serde_matrix::vector;
use crate::error::{ModelError, Num, check_finite};
use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// End condition of the spline.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SplineBoundary {
    /// Zero velocity at both ends (clamped spline); hold the end samples outside the range.
    #[default]
    Rest,
    /// Zero second derivative at both ends; extrapolate linearly outside the range.
    Natural,
}

/// One sample's joint angles (rad): a TOML array of exactly `N` numbers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
struct SampleRow<const N: usize>(#[serde(with = "vector")] SVector<f64, N>);

/// Serialised form: the samples and the end condition (coefficients are rebuilt on load).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SampledSpec<const N: usize> {
    times: Vec<f64>,
    positions: Vec<SampleRow<N>>,
    #[serde(default)]
    boundary: SplineBoundary,
}

/// A cubic-spline reference through sorted samples of `N` joint angles (owns its samples;
/// evaluation never allocates).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SampledSpec<N>", into = "SampledSpec<N>")]
pub struct SampledTrajectory<const N: usize = 3> {
    times: Vec<f64>,
    positions: Vec<SVector<f64, N>>,
    /// Knot second derivatives `M_k` (rad/s^2).
    second: Vec<SVector<f64, N>>,
    boundary: SplineBoundary,
}

impl<const N: usize> TryFrom<SampledSpec<N>> for SampledTrajectory<N> {
    type Error = ModelError;
    fn try_from(s: SampledSpec<N>) -> Result<Self, ModelError> {
        Self::new(
            s.times,
            s.positions.into_iter().map(|p| p.0).collect(),
            s.boundary,
        )
    }
}

impl<const N: usize> From<SampledTrajectory<N>> for SampledSpec<N> {
    fn from(s: SampledTrajectory<N>) -> Self {
        Self {
            times: s.times,
            positions: s.positions.into_iter().map(SampleRow).collect(),
            boundary: s.boundary,
        }
    }
}

impl<const N: usize> SampledTrajectory<N> {
    /// Build from at least two samples with strictly increasing finite times (s) and finite
    /// positions (rad).
    pub fn new(
        times: Vec<f64>,
        positions: Vec<SVector<f64, N>>,
        boundary: SplineBoundary,
    ) -> Result<Self, ModelError> {
        let field = "trajectory.sampled";
        if times.len() != positions.len() {
            return Err(ModelError::invalid(
                format!("{field}.positions"),
                format!("{} samples", positions.len()),
                format!("one per time ({})", times.len()),
            ));
        }
        if times.len() < 2 {
            return Err(ModelError::invalid(
                format!("{field}.times"),
                format!("{} samples", times.len()),
                "at least 2",
            ));
        }
        for (k, t) in times.iter().enumerate() {
            check_finite(&format!("{field}.times[{k}]"), *t)?;
            if k > 0 && *t <= times[k - 1] {
                return Err(ModelError::invalid(
                    format!("{field}.times[{k}]"),
                    Num(*t),
                    format!(
                        "strictly greater than times[{}] = {}",
                        k - 1,
                        Num(times[k - 1])
                    ),
                ));
            }
        }
        for (k, p) in positions.iter().enumerate() {
            for (i, x) in p.iter().enumerate() {
                check_finite(&format!("{field}.positions[{k}][{i}]"), *x)?;
            }
        }
        let second = solve_second_derivatives(&times, &positions, boundary);
        Ok(Self {
            times,
            positions,
            second,
            boundary,
        })
    }

    /// Sample times (s).
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Sample positions (rad).
    pub fn positions(&self) -> &[SVector<f64, N>] {
        &self.positions
    }

    /// End condition.
    pub fn boundary(&self) -> SplineBoundary {
        self.boundary
    }

    /// Velocity of the spline at knot `k` (rad/s), from interval `k` (or `k - 1` at the end).
    fn knot_velocity(&self, k: usize) -> SVector<f64, N> {
        let (t, q, m) = (&self.times, &self.positions, &self.second);
        if k + 1 < t.len() {
            let h = t[k + 1] - t[k];
            (q[k + 1] - q[k]) / h - (m[k] * 2.0 + m[k + 1]) * (h / 6.0)
        } else {
            let h = t[k] - t[k - 1];
            (q[k] - q[k - 1]) / h + (m[k - 1] + m[k] * 2.0) * (h / 6.0)
        }
    }

    /// The reference at `t` (s).
    pub fn reference(&self, t: f64) -> Reference<N> {
        let (ts, q, m) = (&self.times, &self.positions, &self.second);
        let n = ts.len();
        let outside = if t < ts[0] {
            Some(0)
        } else if t > ts[n - 1] {
            Some(n - 1)
        } else {
            None
        };
        if let Some(k) = outside {
            let v = match self.boundary {
                SplineBoundary::Rest => SVector::zeros(), // zero by construction: hold exactly
                SplineBoundary::Natural => self.knot_velocity(k),
            };
            let mut r = Reference::at_rest(q[k] + v * (t - ts[k]));
            r.qd_dot = v;
            return r;
        }
        let k = ts.partition_point(|&x| x <= t).clamp(1, n - 1) - 1;
        let h = ts[k + 1] - ts[k];
        let a = (ts[k + 1] - t) / h;
        let b = 1.0 - a;
        let h6 = h * h / 6.0;
        Reference {
            qd: q[k] * a
                + q[k + 1] * b
                + (m[k] * (a * a * a - a) + m[k + 1] * (b * b * b - b)) * h6,
            qd_dot: (q[k + 1] - q[k]) / h - m[k] * ((3.0 * a * a - 1.0) * h / 6.0)
                + m[k + 1] * ((3.0 * b * b - 1.0) * h / 6.0),
            qd_ddot: m[k] * a + m[k + 1] * b,
            qd_dddot: (m[k + 1] - m[k]) / h,
        }
    }
}

/// Knot second derivatives `M` of the cubic spline: the tridiagonal system
/// `h_{k-1} M_{k-1} + 2 (h_{k-1} + h_k) M_k + h_k M_{k+1} = 6 (slope_k - slope_{k-1})` with the
/// end rows of `boundary`, solved by the Thomas algorithm (the matrix is diagonally dominant).
fn solve_second_derivatives<const N: usize>(
    t: &[f64],
    q: &[SVector<f64, N>],
    boundary: SplineBoundary,
) -> Vec<SVector<f64, N>> {
    let n = t.len();
    let h = |k: usize| t[k + 1] - t[k];
    let slope = |k: usize| (q[k + 1] - q[k]) / h(k);
    let (mut sub, mut diag, mut sup) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut rhs = vec![SVector::<f64, N>::zeros(); n];
    for k in 1..n - 1 {
        (sub[k], diag[k], sup[k]) = (h(k - 1), 2.0 * (h(k - 1) + h(k)), h(k));
        rhs[k] = (slope(k) - slope(k - 1)) * 6.0;
    }
    match boundary {
        SplineBoundary::Natural => {
            (diag[0], diag[n - 1]) = (1.0, 1.0);
        }
        SplineBoundary::Rest => {
            (diag[0], sup[0], rhs[0]) = (2.0 * h(0), h(0), slope(0) * 6.0);
            (sub[n - 1], diag[n - 1], rhs[n - 1]) = (h(n - 2), 2.0 * h(n - 2), -slope(n - 2) * 6.0);
        }
    }
    for k in 1..n {
        let w = sub[k] / diag[k - 1];
        diag[k] -= w * sup[k - 1];
        let prev = rhs[k - 1];
        rhs[k] -= prev * w;
    }
    rhs[n - 1] /= diag[n - 1];
    for k in (0..n - 1).rev() {
        let next = rhs[k + 1];
        rhs[k] = (rhs[k] - next * sup[k]) / diag[k];
    }
    rhs
}

#[cfg(test)]
#[path = "spline_tests.rs"]
mod tests;
