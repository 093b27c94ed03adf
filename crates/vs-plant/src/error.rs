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
    /// An error of the design layer (dimensions, non-finite matrices, …).
    #[error(transparent)]
    Design(#[from] DesignError),
}
