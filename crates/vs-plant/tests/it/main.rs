//! Integration tests of vs-plant: the extended hysteresis against its special cases and its
//! defining properties, and the describing functions against Fourier integrals of the
//! simulated elements.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod describing_function;
mod hysteresis;
