//! The fuzz target `simulation_config` (`crates/fuzz/src/simulation_config.rs`, with the shared inputs and
//! references of `crates/fuzz/src/shared.rs`) on seeded random inputs
//! (`crates/fuzz/src/random_pass.rs`), and its committed seeds.

#[path = "../../../fuzz/src/random_pass.rs"]
#[allow(unreachable_pub)]
mod random_pass;
#[path = "../../../fuzz/src/shared.rs"]
#[allow(unreachable_pub, dead_code, missing_docs)]
mod shared;
#[path = "../../../fuzz/src/simulation_config.rs"]
#[allow(unreachable_pub, dead_code)]
mod simulation_config;

#[test]
fn random_inputs_pass_the_simulation_checks() {
    random_pass::random_pass(1805, 3000, 400, simulation_config::check);
}

/// The committed seeds (libFuzzer's minimised corpus after a short coverage-guided run,
/// `crates/fuzz/smoke`) through the target's checks.
#[test]
fn the_simulation_fuzz_seeds_replay_without_failures() {
    let count = random_pass::replay_seeds("simulation_config", simulation_config::check);
    assert!(count >= 100, "{count} seeds");
}
