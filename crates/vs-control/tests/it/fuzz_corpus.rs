//! The committed seeds of the fuzz target `sliding_laws` replayed through the target's own
//! checks (`crates/fuzz/src/laws.rs`, with the shared inputs and references of
//! `crates/fuzz/src/shared.rs`), so that `cargo test` runs them without libFuzzer; then seeded
//! random inputs through the same checks.

#[path = "../../../fuzz/src/laws.rs"]
#[allow(unreachable_pub, dead_code)]
mod laws;
#[path = "../../../fuzz/src/random_pass.rs"]
#[allow(unreachable_pub)]
mod random_pass;
#[path = "../../../fuzz/src/shared.rs"]
#[allow(unreachable_pub, dead_code, missing_docs)]
mod shared;

#[test]
fn the_law_fuzz_seeds_replay_without_failures() {
    let count = random_pass::replay_seeds("sliding_laws", laws::check);
    assert!(count >= 20, "{count} seeds");
}

/// Seeded random inputs through the target's checks (`crates/fuzz/src/random_pass.rs`).
#[test]
fn random_inputs_pass_the_law_checks() {
    random_pass::random_pass(18, 2000, 300, laws::check);
}
