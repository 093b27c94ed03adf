//! Integration tests of vs-plant, compiled as one binary.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod b747;
mod dc_motor;
mod gear;
mod integrate;
mod paper_a;
