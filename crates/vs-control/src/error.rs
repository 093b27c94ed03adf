//! The error type of the control layer.

use vs_design::DesignError;
use vs_plant::PlantError;

/// What can go wrong when designing or building a controller.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ControlError {
    /// A controller parameter is non-finite or out of range.
    #[error("parameter {name} = {value} is invalid: it must be {requirement}")]
    InvalidParameter {
        /// The parameter's name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// An uncertainty bound is negative or non-finite.
    #[error("bound {what}[{row}, {col}] = {value} must be finite and non-negative")]
    InvalidBound {
        /// Which bound matrix.
        what: &'static str,
        /// Row of the entry.
        row: usize,
        /// Column of the entry.
        col: usize,
        /// The value given.
        value: f64,
    },
    /// A lower bound exceeds the corresponding upper bound.
    #[error("{what}[{row}, {col}]: lower bound {lower} exceeds upper bound {upper}")]
    InvertedBounds {
        /// Which matrix.
        what: &'static str,
        /// Row of the entry.
        row: usize,
        /// Column of the entry.
        col: usize,
        /// Lower bound.
        lower: f64,
        /// Upper bound.
        upper: f64,
    },
    /// The input-matrix uncertainty can reverse the control direction: the sliding condition
    /// cannot be guaranteed by any gain (eq. A.9 of the derivation requires β < 1).
    #[error("input uncertainty too large: β = {beta:.4} ≥ 1 (|C| b̄ |(C B̂)⁻¹| row sum)")]
    InputUncertaintyTooLarge {
        /// The computed β.
        beta: f64,
    },
    /// An error of the design layer (dimensions, singular CB, placement, …).
    #[error(transparent)]
    Design(#[from] DesignError),
    /// An error of the plant layer.
    #[error(transparent)]
    Plant(#[from] PlantError),
}
