//! Integration tests of vs-control, compiled as one binary.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic
)]

mod allocation;
mod chattering;
mod errors_inventory;
mod examples;
mod fuzz_corpus;
mod gain_search;
mod higher_order;
mod integral_action;
mod model_following;
mod observers;
mod output_zeroing;
mod sliding_mode;

// The run of the example `super_twisting`, shared by `examples` and `higher_order`.
#[allow(dead_code)]
#[path = "../../examples/common/super_twisting.rs"]
mod super_twisting;

// The relay-loop simulation of the example `chattering`, shared by `chattering` and
// `examples`.
#[allow(dead_code)]
#[path = "../../examples/common/chattering.rs"]
mod chattering_run;

// The run of the example `observer`, checked by `examples`.
#[allow(dead_code)]
#[path = "../../examples/common/observer.rs"]
mod observer_run;
