//! Sliding-mode controllers: paper A's variable-structure model-following controller
//! ([`model_following`]) and, later, paper B's observer-based output zeroing with hysteresis.

mod error;
pub mod model_following;

pub use error::ControlError;
