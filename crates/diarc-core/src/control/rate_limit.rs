//! The rate limit (12): norm saturation of an adaptation rate, direction kept, in a scaled norm
//! (the parameters have different units):
//! `sat(xi) = xi` if `|D^-1 xi| <= thetaM`, else `xi thetaM / |D^-1 xi|`,
//! with `D` the diagonal parameter scale (e.g. `[20 kg, 30, 30, 30 N m]` for three joints) and
//! `thetaM` in 1/s. Any parameter count `P` (`P = N + 1` for `N` joints).

use nalgebra::SVector;

/// Result of [`saturate_rate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SaturatedRate<const P: usize = 4> {
    /// `sat(xi)`, in the units of `xi`.
    pub rate: SVector<f64, P>,
    /// Whether the limit acted (`|D^-1 xi| > thetaM`).
    pub limited: bool,
}

/// `sat(xi)` of (12) with scale `D = diag(scale)` (each entry > 0, units of `theta`) and limit
/// `theta_m` (1/s: the bound on `|D^-1 theta^'|`). Pass `scale = [1, ..., 1]` for an estimate
/// already in normalised units. A non-finite scaled norm gives the zero rate, flagged as limited.
pub fn saturate_rate<const P: usize>(
    xi: &SVector<f64, P>,
    scale: &SVector<f64, P>,
    theta_m: f64,
) -> SaturatedRate<P> {
    let norm = xi.component_div(scale).norm();
    if norm <= theta_m {
        SaturatedRate {
            rate: *xi,
            limited: false,
        }
    } else if norm.is_finite() {
        SaturatedRate {
            rate: xi * (theta_m / norm),
            limited: true,
        }
    } else {
        SaturatedRate {
            rate: SVector::zeros(),
            limited: true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ParamVector;
    use proptest::prelude::*;

    fn scale() -> ParamVector {
        ParamVector::new(20.0, 30.0, 30.0, 30.0)
    }

    proptest! {
        #[test]
        fn bound_is_respected_and_direction_kept(xi in prop::array::uniform4(-1e4..1e4f64), m in 0.1..100.0f64) {
            let xi = ParamVector::from(xi);
            let s = saturate_rate(&xi, &scale(), m);
            prop_assert!(s.rate.component_div(&scale()).norm() <= m * (1.0 + 1e-12));
            // Same direction: a non-negative multiple of xi.
            let k = s.rate.dot(&xi) / xi.norm_squared();
            prop_assert!(k > 0.0 && k <= 1.0 + 1e-15);
            prop_assert!((s.rate - xi * k).amax() <= 1e-12 * xi.amax());
            prop_assert_eq!(s.limited, xi.component_div(&scale()).norm() > m);
        }

        #[test]
        fn identity_inside_the_limit(xi in prop::array::uniform4(-1.0..1.0f64)) {
            // |D^-1 xi| <= 2/20 < 10
            let xi = ParamVector::from(xi);
            let s = saturate_rate(&xi, &scale(), 10.0);
            prop_assert_eq!(s.rate, xi);
            prop_assert!(!s.limited);
        }
    }

    /// The bound and the direction for `P = N + 1` parameters, scale `[20, 30, ..., 30]`.
    fn check_any_size<const P: usize>(xi: &[f64], m: f64) -> Result<(), TestCaseError> {
        let xi = SVector::<f64, P>::from_column_slice(xi);
        let scale = SVector::<f64, P>::from_fn(|i, _| if i == 0 { 20.0 } else { 30.0 });
        let s = saturate_rate(&xi, &scale, m);
        let norm = xi.component_div(&scale).norm();
        prop_assert!(s.rate.component_div(&scale).norm() <= m * (1.0 + 1e-12));
        prop_assert_eq!(s.limited, norm > m);
        let expected = if norm > m { xi * (m / norm) } else { xi };
        prop_assert!((s.rate - expected).amax() <= 1e-12 * xi.amax());
        Ok(())
    }

    proptest! {
        #[test]
        fn bound_holds_for_every_joint_count(
            xi in prop::collection::vec(-1e4..1e4f64, 7), m in 0.1..100.0f64,
        ) {
            check_any_size::<2>(&xi[..2], m)?;
            check_any_size::<3>(&xi[..3], m)?;
            check_any_size::<5>(&xi[..5], m)?;
            check_any_size::<6>(&xi[..6], m)?;
            check_any_size::<7>(&xi, m)?;
        }
    }

    #[test]
    fn the_norm_is_scaled_per_parameter() {
        // 150 kg/s on the mass alone is 7.5 scaled units (under 10); 400 N m/s on a torque is 13.3.
        assert!(!saturate_rate(&ParamVector::new(150.0, 0.0, 0.0, 0.0), &scale(), 10.0).limited);
        let s = saturate_rate(&ParamVector::new(0.0, 400.0, 0.0, 0.0), &scale(), 10.0);
        assert!(s.limited && (s.rate[1] - 300.0).abs() < 1e-12);
        let s = saturate_rate(&ParamVector::new(f64::NAN, 0.0, 0.0, 0.0), &scale(), 10.0);
        assert!(s.limited && s.rate == ParamVector::zeros());
    }
}
