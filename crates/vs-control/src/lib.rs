//! Sliding-mode controllers: paper A's variable-structure model-following controller and,
//! later, paper B's observer-based output zeroing with hysteresis.
//!
//! - [`controller`]: the [`Controller`] trait that the simulator's sampled loop calls, and the
//!   [`LoopMeasurement`] it hands over.
//! - [`model_following`]: paper A's VSMFC (design and run-time law).

pub mod controller;
mod error;
pub mod model_following;

pub use controller::{Controller, LoopMeasurement};
pub use error::ControlError;
