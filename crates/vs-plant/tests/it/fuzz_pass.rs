//! The fuzz target `nonlinear_elements` (`crates/fuzz/src/nonlinear_elements.rs`, with the shared inputs and
//! references of `crates/fuzz/src/shared.rs`) on seeded random inputs
//! (`crates/fuzz/src/random_pass.rs`), and its committed seeds.

#[path = "../../../fuzz/src/nonlinear_elements.rs"]
#[allow(unreachable_pub, dead_code)]
mod nonlinear_elements;
#[path = "../../../fuzz/src/random_pass.rs"]
#[allow(unreachable_pub)]
mod random_pass;
#[path = "../../../fuzz/src/shared.rs"]
#[allow(unreachable_pub, dead_code, missing_docs)]
mod shared;

#[test]
fn random_inputs_pass_the_element_checks() {
    random_pass::random_pass(1804, 30000, 800, nonlinear_elements::check);
}

/// The committed seeds (libFuzzer's minimised corpus after a short coverage-guided run,
/// `crates/fuzz/smoke`) through the target's checks.
#[test]
fn the_element_fuzz_seeds_replay_without_failures() {
    let count = random_pass::replay_seeds("nonlinear_elements", nonlinear_elements::check);
    assert!(count >= 100, "{count} seeds");
}
