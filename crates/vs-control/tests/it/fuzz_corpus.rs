//! The committed seeds of the fuzz target `sliding_laws` replayed through the target's own
//! checks (`crates/fuzz/src/laws.rs`, with the shared inputs and references of
//! `crates/fuzz/src/shared.rs`), so that `cargo test` runs them without libFuzzer; then seeded
//! random inputs through the same checks.

use std::path::Path;

use rand::{Rng, SeedableRng};

#[path = "../../../fuzz/src/laws.rs"]
#[allow(unreachable_pub, dead_code)]
mod laws;
#[path = "../../../fuzz/src/shared.rs"]
#[allow(unreachable_pub, dead_code, missing_docs)]
mod shared;

#[test]
fn the_law_fuzz_seeds_replay_without_failures() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fuzz/seeds/sliding_laws");
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        laws::check(&std::fs::read(entry.unwrap().path()).unwrap());
        count += 1;
    }
    assert!(count >= 20, "{count} seeds in {}", dir.display());
}

/// Seeded random byte strings through the target's checks: not coverage-guided, but a fresh
/// draw of the input space on every run of the suite.
#[test]
fn random_inputs_pass_the_law_checks() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(18);
    for _ in 0..2000 {
        let len = rng.random_range(0..300);
        let data: Vec<u8> = (0..len).map(|_| rng.random()).collect();
        laws::check(&data);
    }
}
