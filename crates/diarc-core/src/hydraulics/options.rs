//! Optional plant effects the paper's model leaves out (valve lag, internal leakage, rod
//! friction, valve deadband); all off by default, so the default plant is the paper's (5)-(8).

use serde::{Deserialize, Serialize};

use crate::error::{ModelError, Num, check_positive, check_range};

/// Plant effects the paper's model leaves out. Default: every effect off (its coefficient
/// zero); the smoothing velocity 1e-3 m/s only matters once Coulomb friction is on.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlantOptions {
    /// First-order valve lag `tau xv' = u - xv`, s; 0 = ideal valve (`xv = u`).
    pub valve_time_constant: f64,
    /// `Cl`: internal (cross-piston) leakage coefficient, `Qleak = Cl (P1 - P2)`, m^3/(s Pa).
    pub internal_leakage: f64,
    /// Viscous friction at the rod, N s/m.
    pub viscous_friction: f64,
    /// Coulomb friction force at the rod, N.
    pub coulomb_friction: f64,
    /// Velocity scale of the smoothed Coulomb law `Fc tanh(xL'/v)`, m/s (> 0).
    pub coulomb_smoothing_velocity: f64,
    /// Stribeck excess `Fs - Fc` of the breakaway over the Coulomb force, N (>= 0; 0 = none,
    /// the default, and then not written out): the Coulomb level becomes
    /// `Fc + (Fs - Fc) exp(-(xL'/v_st)^2)`, a friction that falls with speed before the
    /// viscous part takes over.
    #[serde(skip_serializing_if = "is_zero")]
    pub stribeck_friction: f64,
    /// Stribeck velocity `v_st`, m/s (> 0). Default 0.01 m/s; written out only with a
    /// Stribeck excess.
    #[serde(skip_serializing_if = "is_default_stribeck_velocity")]
    pub stribeck_velocity: f64,
    /// Valve deadband: `|xv|` below it gives no opening, V.
    pub valve_deadband: f64,
}

impl Default for PlantOptions {
    fn default() -> Self {
        Self {
            valve_time_constant: 0.0,
            internal_leakage: 0.0,
            viscous_friction: 0.0,
            coulomb_friction: 0.0,
            coulomb_smoothing_velocity: 1e-3,
            stribeck_friction: 0.0,
            stribeck_velocity: DEFAULT_STRIBECK_VELOCITY,
            valve_deadband: 0.0,
        }
    }
}

/// The default Stribeck velocity, m/s.
pub const DEFAULT_STRIBECK_VELOCITY: f64 = 0.01;

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

fn is_default_stribeck_velocity(x: &f64) -> bool {
    *x == DEFAULT_STRIBECK_VELOCITY
}

/// Shortest valve time constant accepted when the lag is on, s: 1e-5 (a 16 kHz corner, ten
/// times faster than the fastest servo valves, about 1 kHz); 0 keeps the ideal valve.
pub const MIN_VALVE_TIME_CONSTANT: f64 = 1e-5;
/// Largest internal leakage coefficient accepted, m^3/(s Pa): 1e-8, a leak of 1 m^3/s at
/// 1000 bar, ten times what the largest hydraulic pumps deliver (about 0.1 m^3/s).
pub const MAX_INTERNAL_LEAKAGE: f64 = 1e-8;
/// Largest rod friction accepted: 1e8 N (Coulomb) and 1e8 N s/m (viscous, 1e8 N at 1 m/s), the
/// force of the largest accepted piston (1 m^2) at the highest accepted supply (1e8 Pa).
pub const MAX_ROD_FRICTION: f64 = 1e8;

impl PlantOptions {
    /// Check every option (finite, non-negative and within its physical bound, smoothing
    /// velocity positive, deadband below the input saturation `u_max`, V).
    pub fn validate(&self, u_max: f64) -> Result<(), ModelError> {
        let tau = self.valve_time_constant;
        check_range("plant_options.valve_time_constant", tau, 0.0, f64::MAX)?;
        if tau > 0.0 && tau < MIN_VALVE_TIME_CONSTANT {
            return Err(ModelError::invalid(
                "plant_options.valve_time_constant",
                Num(tau),
                format!(
                    "0 (ideal valve) or at least {} s",
                    Num(MIN_VALVE_TIME_CONSTANT)
                ),
            ));
        }
        let bounded = [
            (
                "internal_leakage",
                self.internal_leakage,
                MAX_INTERNAL_LEAKAGE,
            ),
            ("viscous_friction", self.viscous_friction, MAX_ROD_FRICTION),
            ("coulomb_friction", self.coulomb_friction, MAX_ROD_FRICTION),
            (
                "stribeck_friction",
                self.stribeck_friction,
                MAX_ROD_FRICTION,
            ),
        ];
        for (name, value, max) in bounded {
            check_range(&format!("plant_options.{name}"), value, 0.0, max)?;
        }
        check_positive(
            "plant_options.coulomb_smoothing_velocity",
            self.coulomb_smoothing_velocity,
        )?;
        check_positive("plant_options.stribeck_velocity", self.stribeck_velocity)?;
        check_range(
            "plant_options.valve_deadband",
            self.valve_deadband,
            0.0,
            u_max,
        )?;
        if self.valve_deadband >= u_max {
            return Err(ModelError::invalid(
                "plant_options.valve_deadband",
                Num(self.valve_deadband),
                format!("below input_saturation = {}", Num(u_max)),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plant_options_default_off_and_validated() {
        let o = PlantOptions::default();
        assert_eq!(o.validate(10.0), Ok(()));
        assert_eq!(
            (
                o.valve_time_constant,
                o.internal_leakage,
                o.viscous_friction
            ),
            (0.0, 0.0, 0.0)
        );
        assert_eq!((o.coulomb_friction, o.valve_deadband), (0.0, 0.0));
        let partial: PlantOptions = toml::from_str("viscous_friction = 500.0").unwrap();
        assert_eq!(
            partial,
            PlantOptions {
                viscous_friction: 500.0,
                ..o
            }
        );
        assert!(toml::from_str::<PlantOptions>("friction = 1.0").is_err());
        let cases: [(PlantOptions, &str); 6] = [
            (
                PlantOptions {
                    valve_time_constant: -1e-3,
                    ..o
                },
                "plant_options.valve_time_constant",
            ),
            (
                PlantOptions {
                    internal_leakage: f64::NAN,
                    ..o
                },
                "plant_options.internal_leakage",
            ),
            (
                PlantOptions {
                    viscous_friction: -1.0,
                    ..o
                },
                "plant_options.viscous_friction",
            ),
            (
                PlantOptions {
                    coulomb_friction: -1.0,
                    ..o
                },
                "plant_options.coulomb_friction",
            ),
            (
                PlantOptions {
                    coulomb_smoothing_velocity: 0.0,
                    ..o
                },
                "plant_options.coulomb_smoothing_velocity",
            ),
            (
                PlantOptions {
                    valve_deadband: 10.0,
                    ..o
                },
                "plant_options.valve_deadband",
            ),
        ];
        for (bad, field) in cases {
            let text = bad.validate(10.0).expect_err(field).to_string();
            assert!(text.contains(field), "{text}");
        }
    }

    #[test]
    fn options_beyond_their_physical_bounds_are_refused() {
        let o = PlantOptions::default();
        let at_bounds = PlantOptions {
            valve_time_constant: MIN_VALVE_TIME_CONSTANT,
            internal_leakage: MAX_INTERNAL_LEAKAGE,
            viscous_friction: MAX_ROD_FRICTION,
            coulomb_friction: MAX_ROD_FRICTION,
            ..o
        };
        assert_eq!(at_bounds.validate(10.0), Ok(()));
        let fast = PlantOptions {
            valve_time_constant: 1e-300,
            ..o
        };
        assert_eq!(
            fast.validate(10.0).unwrap_err().to_string(),
            "plant_options.valve_time_constant = 1e-300: expected 0 (ideal valve) or at least 1e-5 s"
        );
        let strong = PlantOptions {
            coulomb_friction: f64::MAX,
            ..o
        };
        let text = strong.validate(10.0).unwrap_err().to_string();
        assert!(text.starts_with("plant_options.coulomb_friction = 1.7976931348623157e308"));
        assert!(text.ends_with("allowed 0 ..= 1e8"), "{text}");
    }
}
