//! Integration tests of the simulator: integrator accuracy, exact discretisation, the sampled
//! loops of both papers on small hand-solvable cases, run errors and CSV output.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod allocation;
mod common;
mod integration;
mod loops;
mod paper_a;
mod run_errors;
mod stepping;
