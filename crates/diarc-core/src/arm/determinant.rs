//! The determinant and adjugate of the 3x3 mass matrix, and their polynomial coefficients in
//! the payload mass (equations (3)-(4)): with `M = Mc + mL ML`,
//! `|M| = Ic + Is1 mL + Is2 mL^2 + Is3 mL^3` and `adj(M) = adjMc + adjM1 mL + adjM2 mL^2`.
//!
//! For 3x3 matrices `det(A + s B) = det A + s tr(adj(A) B) + s^2 tr(A adj(B)) + s^3 det B`, and
//! `adj(A + s B) = adj A + s K + s^2 adj B` with `K = adj(A + B) - adj A - adj B`.

use nalgebra::Matrix3;

use crate::scalar::Scalar;

/// Determinant of a 3x3 matrix (cofactor expansion; no pivoting needed for SPD `M`).
#[inline]
pub fn determinant<T: Scalar>(m: &Matrix3<T>) -> T {
    m[(0, 0)] * (m[(1, 1)] * m[(2, 2)] - m[(1, 2)] * m[(2, 1)])
        - m[(0, 1)] * (m[(1, 0)] * m[(2, 2)] - m[(1, 2)] * m[(2, 0)])
        + m[(0, 2)] * (m[(1, 0)] * m[(2, 1)] - m[(1, 1)] * m[(2, 0)])
}

/// Adjugate (transposed cofactor matrix) of a 3x3 matrix: `adj(M) M = |M| I`.
#[inline]
pub fn adjugate<T: Scalar>(m: &Matrix3<T>) -> Matrix3<T> {
    let c = |r0: usize, r1: usize, c0: usize, c1: usize| {
        m[(r0, c0)] * m[(r1, c1)] - m[(r0, c1)] * m[(r1, c0)]
    };
    Matrix3::new(
        c(1, 2, 1, 2),
        -c(0, 2, 1, 2),
        c(0, 1, 1, 2),
        -c(1, 2, 0, 2),
        c(0, 2, 0, 2),
        -c(0, 1, 0, 2),
        c(1, 2, 0, 1),
        -c(0, 2, 0, 1),
        c(0, 1, 0, 1),
    )
}

/// Coefficients of `|Mc + mL ML|` as a cubic in `mL` (units kg^3 m^6 / kg^k for the k-th).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeterminantCoefficients<T: Scalar = f64> {
    /// `Ic = |Mc|`, the determinant without payload (known).
    pub ic: T,
    /// Coefficient of `mL`.
    pub is1: T,
    /// Coefficient of `mL^2`.
    pub is2: T,
    /// Coefficient of `mL^3` (`|ML|`).
    pub is3: T,
}

impl<T: Scalar> DeterminantCoefficients<T> {
    /// `|M|` at payload mass `mL` (kg).
    pub fn eval(&self, payload_mass: T) -> T {
        self.ic + payload_mass * (self.is1 + payload_mass * (self.is2 + payload_mass * self.is3))
    }
}

/// Coefficients of `adj(Mc + mL ML)` as a quadratic in `mL`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdjugateCoefficients<T: Scalar = f64> {
    /// `adj(Mc)`.
    pub adj_mc: Matrix3<T>,
    /// Coefficient of `mL`.
    pub adj_m1: Matrix3<T>,
    /// Coefficient of `mL^2` (`adj(ML)`).
    pub adj_m2: Matrix3<T>,
}

impl<T: Scalar> AdjugateCoefficients<T> {
    /// `adj(M)` at payload mass `mL` (kg).
    pub fn eval(&self, payload_mass: T) -> Matrix3<T> {
        self.adj_mc + (self.adj_m1 + self.adj_m2 * payload_mass) * payload_mass
    }
}

/// The cubic coefficients of `|Mc + mL ML|` (equation (4)).
pub fn determinant_coefficients<T: Scalar>(
    mc: &Matrix3<T>,
    ml: &Matrix3<T>,
) -> DeterminantCoefficients<T> {
    DeterminantCoefficients {
        ic: determinant(mc),
        is1: (adjugate(mc) * ml).trace(),
        is2: (mc * adjugate(ml)).trace(),
        is3: determinant(ml),
    }
}

/// The quadratic coefficients of `adj(Mc + mL ML)` (equation (4)).
pub fn adjugate_coefficients<T: Scalar>(
    mc: &Matrix3<T>,
    ml: &Matrix3<T>,
) -> AdjugateCoefficients<T> {
    let adj_mc = adjugate(mc);
    let adj_m2 = adjugate(ml);
    AdjugateCoefficients {
        adj_mc,
        adj_m1: adjugate(&(mc + ml)) - adj_mc - adj_m2,
        adj_m2,
    }
}
