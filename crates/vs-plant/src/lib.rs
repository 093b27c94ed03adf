//! Plant models (the DC motor with gear backlash of paper A, the Boeing 747 lateral dynamics
//! of paper B), the backlash describing function, and hard nonlinear elements (backlash, dead
//! zone, saturation, friction, relay, the extended hysteresis of paper B).
//!
//! The run-time interface the simulator steps is in [`block`].

pub mod block;
mod error;
pub mod models;

pub use error::PlantError;
