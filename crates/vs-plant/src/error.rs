//! The error type of the plant layer.

use vs_design::DesignError;

/// What can go wrong when building a plant model or a nonlinear element.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlantError {
    /// A physical or element parameter is non-finite or outside its admissible range.
    #[error("parameter {name} = {value} is invalid: it must be {requirement}")]
    InvalidParameter {
        /// The parameter's name, as in the struct or the paper.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// An output selection names no output at all.
    #[error("the output selection is empty: name at least one output")]
    EmptyOutputSelection,
    /// An output selection names the same output twice, which makes C rank-deficient.
    #[error("output {output} is selected twice (positions {first} and {second})")]
    RepeatedOutput {
        /// The output named twice.
        output: &'static str,
        /// Its first position in the selection.
        first: usize,
        /// Its second position in the selection.
        second: usize,
    },
    /// Options of a model builder that cannot be combined.
    #[error("inconsistent options: {reason}")]
    InconsistentOptions {
        /// Which combination is refused and why.
        reason: &'static str,
    },
    /// Two corners of the hysteresis loop are in the wrong order, so the loop is not
    /// well formed.
    #[error("corner {corner} = ({v}, {u}) must lie {requirement} corner {other}")]
    CornerOrder {
        /// The corner at fault (`P_tr`, `P_tl`, `P_bl` or `P_br`).
        corner: &'static str,
        /// The corner it is compared with.
        other: &'static str,
        /// The required relation, e.g. `"left of"`, `"below"`.
        requirement: &'static str,
        /// Abscissa of the corner at fault.
        v: f64,
        /// Ordinate of the corner at fault.
        u: f64,
    },
    /// The initial (or restored) output of an element with memory lies outside the band
    /// `[lower, upper]` admissible at its input.
    #[error("output {output} at input {input} is outside the loop [{lower}, {upper}]")]
    InitialOutputOutsideLoop {
        /// The input of the state.
        input: f64,
        /// The output given.
        output: f64,
        /// The ascending boundary at that input.
        lower: f64,
        /// The descending boundary at that input.
        upper: f64,
    },
    /// A describing-function quantity was asked for at an amplitude where it is not defined
    /// (e.g. the first-order fit of the backlash describing function for `M ≤ D`).
    #[error("amplitude {amplitude} is out of range: it must exceed {minimum}")]
    AmplitudeOutOfRange {
        /// The amplitude M given.
        amplitude: f64,
        /// The smallest admissible amplitude (exclusive).
        minimum: f64,
    },
    /// A branch of the hysteresis cannot be inverted (it is flat or at infinity).
    #[error("branch {branch} cannot be inverted: {reason}")]
    BranchNotInvertible {
        /// The branch's name.
        branch: &'static str,
        /// Why not.
        reason: &'static str,
    },
    /// The mid-curve of a hysteresis loop is flat on an interval, so the nominal sensor
    /// inverse does not exist.
    #[error("the mid-curve of the loop is flat on [{from}, {to}], so it has no inverse")]
    NotStrictlyIncreasing {
        /// Left end of the flat interval.
        from: f64,
        /// Right end of the flat interval.
        to: f64,
    },
    /// An error of the design layer (dimensions, non-finite matrices, …).
    #[error(transparent)]
    Design(#[from] DesignError),
}

/// Checks that `value` is finite.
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

/// Checks that `value` is finite and strictly positive.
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

/// Checks that `value` is finite and non-negative.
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
