//! Empty: the build-dependencies of this crate only unify features (see the manifest).
fn main() {}
