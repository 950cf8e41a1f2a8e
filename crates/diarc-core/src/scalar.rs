//! The scalar type the model and the control law are written over, so that the same code runs
//! on `f64` and on forward-mode dual numbers (`num_dual::Dual64`) for exact derivatives.

use std::ops::Mul;

use nalgebra::{Matrix3, RealField, Vector3};

/// A real scalar: `f64`, or a dual number over `f64` for forward-mode differentiation.
///
/// Blanket-implemented for every `nalgebra::RealField + Copy` that embeds `f64`.
pub trait Scalar: RealField + Copy + Mul<f64, Output = Self> {
    /// Lift an `f64` model constant into this scalar (a constant: zero derivative part).
    fn c(value: f64) -> Self;

    /// `self * k` for an `f64` model constant `k`: for a dual number this scales the value and
    /// the derivative parts (2 multiplications) instead of multiplying by a lifted constant
    /// (3 multiplications and an addition); for `f64` it is the plain product.
    #[inline(always)]
    fn times(self, k: f64) -> Self {
        self * k
    }
}

impl<T: RealField + Copy + Mul<f64, Output = T>> Scalar for T {
    #[inline(always)]
    fn c(value: f64) -> Self {
        nalgebra::convert(value)
    }
}

/// `m v` for a matrix `m` over the scalar and a vector `v` of model constants (f64).
#[inline(always)]
pub(crate) fn mat_const_vec<T: Scalar>(m: &Matrix3<T>, v: &Vector3<f64>) -> Vector3<T> {
    Vector3::new(
        m[(0, 0)].times(v[0]) + m[(0, 1)].times(v[1]) + m[(0, 2)].times(v[2]),
        m[(1, 0)].times(v[0]) + m[(1, 1)].times(v[1]) + m[(1, 2)].times(v[2]),
        m[(2, 0)].times(v[0]) + m[(2, 1)].times(v[1]) + m[(2, 2)].times(v[2]),
    )
}

/// `m k` for a matrix `m` over the scalar and a matrix `k` of model constants (f64).
#[inline(always)]
pub(crate) fn mat_const_mat<T: Scalar>(m: &Matrix3<T>, k: &Matrix3<f64>) -> Matrix3<T> {
    Matrix3::from_fn(|r, c| {
        m[(r, 0)].times(k[(0, c)]) + m[(r, 1)].times(k[(1, c)]) + m[(r, 2)].times(k[(2, c)])
    })
}
