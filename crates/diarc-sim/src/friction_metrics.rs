//! The rod friction estimates at the end of a run against the true plant's, for a controller
//! whose design model has rod friction (`controller.friction`, [`diarc_core::control::friction`]).

use diarc_core::control::friction::{FrictionModel, FrictionSettings};
use diarc_core::hydraulics::PlantOptions;
use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use crate::relative_error::error_divisor;

/// Final friction estimates per cylinder and their errors. The plant has one viscous
/// coefficient and one Coulomb level for every rod (`plant_options`); with a Stribeck excess
/// the Coulomb truth is the level at speed, `Fc` (the excess is not in the design model).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct FrictionEstimates {
    /// Which terms the design model has.
    pub model: FrictionModel,
    /// Estimated viscous coefficients `b^_i` at the end (N s/m).
    pub viscous_hat: Vec<f64>,
    /// Estimated Coulomb levels `Fc^_i` at the end (N; zeros for a viscous model).
    pub coulomb_hat: Vec<f64>,
    /// The plant's viscous coefficient (N s/m) and Coulomb level (N).
    pub viscous_true: f64,
    /// The plant's Coulomb level (N).
    pub coulomb_true: f64,
    /// `(b^_i - b) / |b|` (relative to the estimate's scale where the truth is 0).
    pub viscous_error_relative: Vec<f64>,
    /// `(Fc^_i - Fc) / |Fc|` likewise (empty for a viscous model).
    pub coulomb_error_relative: Vec<f64>,
}

impl FrictionEstimates {
    /// From the last estimates `viscous` (N s/m) and `coulomb` (N) of a controller with the
    /// friction `settings`, against the true plant's `options`; `None` without friction in
    /// the model.
    pub fn at_end<const N: usize>(
        settings: &FrictionSettings<N>,
        options: &PlantOptions,
        viscous: &SVector<f64, N>,
        coulomb: &SVector<f64, N>,
    ) -> Option<Self> {
        if settings.model == FrictionModel::None {
            return None;
        }
        let relative = |hat: &SVector<f64, N>, truth: f64, scale: &[f64; N]| {
            (0..N)
                .map(|i| (hat[i] - truth) / error_divisor(truth, scale[i]))
                .collect::<Vec<_>>()
        };
        let coulomb_on = settings.model == FrictionModel::ViscousCoulomb;
        Some(Self {
            model: settings.model,
            viscous_hat: viscous.as_slice().to_vec(),
            coulomb_hat: coulomb.as_slice().to_vec(),
            viscous_true: options.viscous_friction,
            coulomb_true: options.coulomb_friction,
            viscous_error_relative: relative(
                viscous,
                options.viscous_friction,
                &settings.viscous.scale,
            ),
            coulomb_error_relative: if coulomb_on {
                relative(coulomb, options.coulomb_friction, &settings.coulomb.scale)
            } else {
                Vec::new()
            },
        })
    }

    /// The largest relative error of either kind.
    pub fn worst_error(&self) -> f64 {
        self.viscous_error_relative
            .iter()
            .chain(&self.coulomb_error_relative)
            .fold(0.0, |m, e| m.max(e.abs()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_are_relative_to_the_truth_or_the_scale() {
        let mut settings = FrictionSettings::<2> {
            model: FrictionModel::ViscousCoulomb,
            ..Default::default()
        };
        let options = PlantOptions {
            viscous_friction: 2000.0,
            ..PlantOptions::default()
        };
        let e = FrictionEstimates::at_end(
            &settings,
            &options,
            &SVector::from([1800.0, 2100.0]),
            &SVector::from([25.0, -50.0]),
        )
        .unwrap();
        assert_eq!(e.viscous_error_relative, vec![-0.1, 0.05]);
        // Coulomb truth 0: relative to the scale, 250 N.
        assert_eq!(e.coulomb_error_relative, vec![0.1, -0.2]);
        assert_eq!(e.worst_error(), 0.2);
        settings.model = FrictionModel::None;
        assert!(
            FrictionEstimates::at_end(&settings, &options, &SVector::zeros(), &SVector::zeros())
                .is_none()
        );
    }
}
