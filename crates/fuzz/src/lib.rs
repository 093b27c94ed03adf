//! Structured inputs and independent checks shared by the fuzz targets (`shared.rs`), and every
//! target's inputs, calls and checks, one module per target: `cargo test` in the main workspace
//! compiles the same modules (`#[path]` includes) and runs their committed seeds and seeded
//! random inputs through them.

pub mod descriptions;
pub mod laws;
pub mod nonlinear_elements;
pub mod placement;
pub mod regular_form_surface;
mod shared;
pub mod simulation_config;
pub mod state_space;
pub mod surfaces;

pub use shared::*;
