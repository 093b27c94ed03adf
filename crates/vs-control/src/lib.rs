//! Sliding-mode controllers: variable-structure model following (paper A) and observer-based output zeroing with hysteresis (paper B).
//!
//! Work in progress: see the project's issues for what this crate will hold.
