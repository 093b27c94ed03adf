//! Integration tests of vs-control, compiled as one binary.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic
)]

mod allocation;
mod errors_inventory;
mod examples;
mod model_following;
mod output_zeroing;
mod sliding_mode;
