//! Sliding-mode controllers: paper A's variable-structure model-following controller and
//! paper B's observer-based output zeroing with actuator and sensor hysteresis.
//!
//! - [`controller`]: the [`Controller`] trait that the simulator's sampled loop calls, and the
//!   [`LoopMeasurement`] it hands over.
//! - [`model_following`]: paper A's VSMFC (design and run-time law).
//! - [`output_zeroing`]: paper B's reduced-order observer and the laws of Theorems 4.1, 5.1
//!   and 5.2.

pub mod controller;
mod error;
pub mod model_following;
pub mod output_zeroing;
pub mod sliding_mode;

pub use controller::{Controller, LoopMeasurement};
pub use error::ControlError;
