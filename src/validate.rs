//! The one policy for numbers that the physics needs positive, or zero or positive: finite, and
//! on the right side of zero. Every layer checks with these two functions and wraps
//! [`InvalidValue`] into its own error, so that the message a user reads is the same wherever the
//! number was refused.

/// What a number must be.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Requirement {
    Positive,
    NonNegative,
}

impl Requirement {
    /// The requirement as the end of a sentence that names the value.
    pub fn text(self) -> &'static str {
        match self {
            Requirement::Positive => "must be positive and finite",
            Requirement::NonNegative => "must be zero or positive and finite",
        }
    }
}

/// A number refused by [`positive`] or [`non_negative`], with its name.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("{name} = {value:?} {}", requirement.text())]
pub struct InvalidValue {
    pub name: &'static str,
    pub value: f64,
    pub requirement: Requirement,
}

/// `value` if it is positive and finite.
pub fn positive(name: &'static str, value: f64) -> Result<f64, InvalidValue> {
    if value > 0.0 && value.is_finite() {
        Ok(value)
    } else {
        Err(InvalidValue { name, value, requirement: Requirement::Positive })
    }
}

/// `value` if it is zero or positive, and finite.
pub fn non_negative(name: &'static str, value: f64) -> Result<f64, InvalidValue> {
    if value >= 0.0 && value.is_finite() {
        Ok(value)
    } else {
        Err(InvalidValue { name, value, requirement: Requirement::NonNegative })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_nan_and_infinities_are_refused_where_they_must_be() {
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert!(positive("x", bad).is_err(), "{bad}");
        }
        for bad in [-1e-300, f64::NAN, f64::INFINITY] {
            assert!(non_negative("x", bad).is_err(), "{bad}");
        }
        assert_eq!(positive("x", 2.0), Ok(2.0));
        assert_eq!(non_negative("x", 0.0), Ok(0.0));
        assert_eq!(positive("m1", -1.0).unwrap_err().to_string(), "m1 = -1.0 must be positive and finite");
    }
}
