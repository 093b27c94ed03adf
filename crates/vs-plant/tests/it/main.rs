//! Integration tests of vs-plant, compiled as one binary: the plant models against finite
//! differences and reference values, the extended hysteresis against its special cases and
//! its defining properties, and the describing functions against Fourier integrals of the
//! simulated elements.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic
)]

mod b747;
mod describing_function;
mod errors_inventory;
mod fuzz_pass;
mod hysteresis;
mod hysteresis_envelope;
mod numerical_limits;
