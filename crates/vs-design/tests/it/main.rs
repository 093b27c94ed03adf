//! Integration tests of vs-design.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod placement_errors;
mod placement_random;
mod placement_reference;
mod placement_reference_data;
mod support;
