//! Build plumbing, not code: the dependencies of this crate turn on the features that
//! `cargo test --workspace` turns on, so that `cargo xtask` and the Python extension's build
//! reuse the workspace build's artifacts (see the manifest).
