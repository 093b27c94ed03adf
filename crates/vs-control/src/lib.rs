//! Sliding-mode controllers: variable-structure model following (paper A) and observer-based output zeroing with hysteresis (paper B).
//!
//! - [`controller`]: the [`Controller`] trait that the simulator's sampled loop calls, and the
//!   [`LoopMeasurement`] it hands over.

pub mod controller;

pub use controller::{Controller, LoopMeasurement};
