//! Parameter checks shared by the plant models: each returns
//! [`PlantError::InvalidParameter`] naming the parameter, and never alters the value.

use crate::PlantError;

/// Accepts a finite value.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64, PlantError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(PlantError::InvalidParameter {
            name,
            value,
            requirement: "finite",
        })
    }
}

/// Accepts a finite value strictly greater than zero.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, PlantError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(PlantError::InvalidParameter {
            name,
            value,
            requirement: "finite and > 0",
        })
    }
}

/// Accepts a finite value greater than or equal to zero.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64, PlantError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(PlantError::InvalidParameter {
            name,
            value,
            requirement: "finite and >= 0",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checks_name_the_parameter_and_keep_the_value() {
        assert_eq!(positive("x", 2.0), Ok(2.0));
        assert_eq!(non_negative("x", 0.0), Ok(0.0));
        assert_eq!(finite("x", -3.0), Ok(-3.0));
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                positive("x", bad),
                Err(PlantError::InvalidParameter { name: "x", .. })
            ));
        }
        for bad in [-1e-300, f64::NAN, f64::NEG_INFINITY] {
            assert!(matches!(
                non_negative("y", bad),
                Err(PlantError::InvalidParameter { name: "y", .. })
            ));
        }
        assert!(matches!(
            finite("z", f64::NAN),
            Err(PlantError::InvalidParameter { name: "z", .. })
        ));
    }
}
