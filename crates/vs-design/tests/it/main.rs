//! Integration tests of vs-design, compiled as one binary: the
//! regular form and designed surfaces on random systems, and pole placement against scipy,
//! on random systems and on every refusal.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic
)]

mod errors_inventory;
mod numerical_limits;
mod placement_errors;
mod placement_random;
mod placement_reference;
mod placement_reference_data;
mod placement_suite;
mod regular_form_props;
mod support;
