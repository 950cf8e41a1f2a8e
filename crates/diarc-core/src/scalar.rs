//! The scalar type the model and the control law are written over, so that the same code runs
//! on `f64` and on forward-mode dual numbers (`num_dual::Dual64`) for exact derivatives.

use nalgebra::RealField;

/// A real scalar: `f64`, or a dual number over `f64` for forward-mode differentiation.
///
/// Blanket-implemented for every `nalgebra::RealField + Copy` that embeds `f64`.
pub trait Scalar: RealField + Copy {
    /// Lift an `f64` model constant into this scalar (a constant: zero derivative part).
    fn c(value: f64) -> Self;
}

impl<T: RealField + Copy> Scalar for T {
    #[inline(always)]
    fn c(value: f64) -> Self {
        nalgebra::convert(value)
    }
}
