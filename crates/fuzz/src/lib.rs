//! Structured inputs and independent checks shared by the fuzz targets (`shared.rs`), and the
//! targets whose checks are also run by `cargo test` on the committed seeds: the description
//! files of the `vs` command, the sliding-mode laws of vs-control and the surface designs of
//! vs-design.

pub mod descriptions;
pub mod laws;
mod shared;
pub mod surfaces;

pub use shared::*;
