//! Library error types. Every variant names the offending field, its value and what is allowed,
//! so that the CLI can print it as it is.

use thiserror::Error;

/// A parameter or input outside its allowed range.
#[derive(Debug, Error, Clone, PartialEq)]
#[error("invalid {field} = {value}: {allowed}")]
pub struct InputError {
    /// The name of the field or flag, as the user wrote it (e.g. `--mu-max`).
    pub field: String,
    /// The offending value, formatted.
    pub value: String,
    /// What is allowed instead.
    pub allowed: String,
}

impl InputError {
    /// Builds an error for `field` with `value`, explaining what is `allowed`.
    pub fn new(
        field: impl Into<String>,
        value: impl std::fmt::Display,
        allowed: impl Into<String>,
    ) -> Self {
        Self {
            field: field.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}

/// Checks that `value` is finite and strictly positive.
pub fn require_positive(field: &str, value: f64) -> Result<(), InputError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(InputError::new(field, value, "must be a finite number > 0"))
    }
}

/// Checks that `value` lies in the open interval `(lo, hi)`.
pub fn require_open_interval(field: &str, value: f64, lo: f64, hi: f64) -> Result<(), InputError> {
    if value.is_finite() && value > lo && value < hi {
        Ok(())
    } else {
        Err(InputError::new(
            field,
            value,
            format!("must lie strictly between {lo} and {hi}"),
        ))
    }
}

/// Checks that `value` is finite and `≥ 0`.
pub fn require_non_negative(field: &str, value: f64) -> Result<(), InputError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(InputError::new(
            field,
            value,
            "must be a finite number >= 0",
        ))
    }
}

/// Checks that `value` lies in `(0, 1]` (a fraction of something that is not zero).
pub fn require_fraction(field: &str, value: f64) -> Result<(), InputError> {
    if value > 0.0 && value <= 1.0 {
        Ok(())
    } else {
        Err(InputError::new(field, value, "must be in (0, 1]"))
    }
}

/// Checks that the count `value` is at least `min`; `unit` names what is counted
/// (e.g. "step").
pub fn require_at_least(field: &str, value: u64, min: u64, unit: &str) -> Result<(), InputError> {
    if value >= min {
        Ok(())
    } else {
        Err(InputError::new(
            field,
            value,
            format!("must be >= {min} {unit}"),
        ))
    }
}

/// Checks that `value` is a Poisson ratio, strictly between −1 and 0.5.
pub fn require_poisson(field: &str, value: f64) -> Result<(), InputError> {
    if value.is_finite() && value > -1.0 && value < 0.5 {
        Ok(())
    } else {
        Err(InputError::new(
            field,
            value,
            "a Poisson ratio must lie strictly between -1 and 0.5",
        ))
    }
}

/// A name a record wrote (`value` of `field`), read back as the one of `allowed` it equals (the
/// records keep such names as `&'static str` constants); any other name is refused, naming them.
pub fn recorded_name<E: serde::de::Error>(
    field: &str,
    value: &str,
    allowed: &[&'static str],
) -> Result<&'static str, E> {
    allowed
        .iter()
        .copied()
        .find(|k| *k == value)
        .ok_or_else(|| E::custom(format!("{field}: {value:?} is none of {allowed:?}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_helpers_name_the_field_and_refuse_nan() {
        assert!(require_non_negative("a", 0.0).is_ok());
        assert_eq!(require_non_negative("a", -1e-300).unwrap_err().field, "a");
        assert!(require_non_negative("a", f64::NAN).is_err());
        assert!(require_fraction("f", 1.0).is_ok() && require_fraction("f", 0.0).is_err());
        assert!(require_fraction("f", f64::NAN).is_err());
        assert!(require_at_least("n", 1, 1, "step").is_ok());
        let e = require_at_least("n", 0, 1, "step").unwrap_err();
        assert_eq!(e.to_string(), "invalid n = 0: must be >= 1 step");
        assert!(require_poisson("nu", 0.5).is_err() && require_poisson("nu", 0.2).is_ok());
    }
}
