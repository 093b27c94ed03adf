//! Integration tests of the simulator: integrator accuracy, exact discretisation, the sampled
//! loops of both papers on small hand-solvable cases, run errors, CSV output and Monte Carlo
//! campaigns.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic
)]

mod allocation;
mod builder;
mod common;
mod errors_inventory;
mod fuzz_pass;
mod integration;
mod lanes;
mod loops;
mod monte_carlo;
mod numerical_limits;
mod run_errors;
mod stepping;
