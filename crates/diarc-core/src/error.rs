//! Typed setup errors. Each variant names the offending field (a dotted path such as
//! `joint[boom].limit.upper` or `hydraulics.supply_pressure`) and the value it was given.

use thiserror::Error;

/// An error found while building or validating a model, a parameter set or a controller.
///
/// Only setup code returns it; the control step and the plant derivative never fail.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    /// The URDF text is not well-formed XML or does not follow the URDF schema.
    #[error("URDF could not be parsed: {message}")]
    UrdfParse {
        /// What the parser said, with the context we could add.
        message: String,
    },
    /// A data file (TOML/JSON) could not be parsed.
    #[error("{source_name} could not be parsed: {message}")]
    DataParse {
        /// Which document (file name or embedded default).
        source_name: String,
        /// What the parser said.
        message: String,
    },
    /// A number is outside its allowed closed range.
    #[error("{field} = {value} is out of range: allowed {}", range_text(*min, *max))]
    OutOfRange {
        /// Dotted path of the field.
        field: String,
        /// The value given.
        value: f64,
        /// Smallest allowed value.
        min: f64,
        /// Largest allowed value.
        max: f64,
    },
    /// A number that must be finite is NaN or infinite.
    #[error("{field} = {value} is not finite: expected a finite number")]
    NotFinite {
        /// Dotted path of the field.
        field: String,
        /// The value given.
        value: f64,
    },
    /// A value breaks a structural requirement (stated in `expected`).
    #[error("{field} = {value}: expected {expected}")]
    Invalid {
        /// Dotted path of the field, or the URDF element.
        field: String,
        /// The value given, as text.
        value: String,
        /// What would have been accepted.
        expected: String,
    },
}

/// `min ..= max` for people: `> 0` for the positive range of [`check_positive`], `>= min` when
/// unbounded above, and numbers outside 1e-4 ..= 1e7 in exponent form.
fn range_text(min: f64, max: f64) -> String {
    let num = |x: f64| {
        if x == 0.0 || (1e-4..1e7).contains(&x.abs()) {
            format!("{x}")
        } else {
            format!("{x:e}")
        }
    };
    let unbounded = max == f64::INFINITY || max == f64::MAX;
    match (min, unbounded) {
        (m, true) if m == f64::MIN_POSITIVE => "> 0".to_string(),
        (m, true) => format!(">= {}", num(m)),
        (m, false) => format!("{} ..= {}", num(m), num(max)),
    }
}

impl ModelError {
    /// The same error with its field rewritten by `f` (e.g. to add the path of the section
    /// that holds it); errors without a field are returned unchanged.
    pub fn map_field(self, f: impl FnOnce(String) -> String) -> Self {
        match self {
            Self::OutOfRange {
                field,
                value,
                min,
                max,
            } => Self::OutOfRange {
                field: f(field),
                value,
                min,
                max,
            },
            Self::NotFinite { field, value } => Self::NotFinite {
                field: f(field),
                value,
            },
            Self::Invalid {
                field,
                value,
                expected,
            } => Self::Invalid {
                field: f(field),
                value,
                expected,
            },
            other => other,
        }
    }

    /// The same error with a leading `from` of its field replaced by `to`.
    pub fn reprefix(self, from: &str, to: &str) -> Self {
        self.map_field(|field| match field.strip_prefix(from) {
            Some(rest) => format!("{to}{rest}"),
            None => field,
        })
    }

    /// Shorthand for [`ModelError::Invalid`].
    pub fn invalid(
        field: impl Into<String>,
        value: impl ToString,
        expected: impl Into<String>,
    ) -> Self {
        Self::Invalid {
            field: field.into(),
            value: value.to_string(),
            expected: expected.into(),
        }
    }
}

/// Check that `value` is finite and inside `[min, max]`; the error names `field`.
pub fn check_range(field: &str, value: f64, min: f64, max: f64) -> Result<f64, ModelError> {
    if !value.is_finite() {
        return Err(ModelError::NotFinite {
            field: field.to_string(),
            value,
        });
    }
    if value < min || value > max {
        return Err(ModelError::OutOfRange {
            field: field.to_string(),
            value,
            min,
            max,
        });
    }
    Ok(value)
}

/// Check that `value` is finite and strictly positive; the error names `field`.
pub fn check_positive(field: &str, value: f64) -> Result<f64, ModelError> {
    if !value.is_finite() {
        return Err(ModelError::NotFinite {
            field: field.to_string(),
            value,
        });
    }
    if value <= 0.0 {
        return Err(ModelError::OutOfRange {
            field: field.to_string(),
            value,
            min: f64::MIN_POSITIVE,
            max: f64::INFINITY,
        });
    }
    Ok(value)
}

/// Check that `value` is finite; the error names `field`.
pub fn check_finite(field: &str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ModelError::NotFinite {
            field: field.to_string(),
            value,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_check_names_field_and_value() {
        let e = check_range("hydraulics.supply_pressure", -1.0, 0.0, 1e9).unwrap_err();
        let text = e.to_string();
        assert!(
            text.contains("hydraulics.supply_pressure") && text.contains("-1"),
            "{text}"
        );
        assert!(matches!(
            check_positive("a", f64::NAN),
            Err(ModelError::NotFinite { .. })
        ));
        assert!(check_positive("a", 0.0).is_err());
        assert_eq!(check_positive("a", 2.0), Ok(2.0));
    }

    #[test]
    fn ranges_read_as_people_write_them() {
        let text = |min, max| check_range("x", -1.0, min, max).unwrap_err().to_string();
        assert!(
            text(0.0, 1000.0).ends_with("allowed 0 ..= 1000"),
            "{}",
            text(0.0, 1000.0)
        );
        assert!(text(0.0, f64::MAX).ends_with("allowed >= 0"));
        assert!(text(1e-5, 0.1).ends_with("allowed 1e-5 ..= 0.1"));
        let positive = check_positive("x", 0.0).unwrap_err().to_string();
        assert!(positive.ends_with("allowed > 0"), "{positive}");
        let e = check_positive("least_squares.rho0", 0.0)
            .unwrap_err()
            .reprefix("least_squares.", "controller.estimator.");
        assert!(
            e.to_string().starts_with("controller.estimator.rho0 = 0"),
            "{e}"
        );
    }
}
