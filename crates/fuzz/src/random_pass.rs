//! Seeded random inputs for the targets' checks, compiled only into the main workspace's
//! tests (`#[path]` includes; it needs `rand`, which the fuzz crate does not depend on): not
//! coverage-guided (that is `crates/fuzz/smoke`), but a draw of the input space in every run
//! of the suite, through the same checks and the same `arbitrary` decoding as libFuzzer's.

use rand::{Rng, SeedableRng};

/// Bytes that decode into ordinary values more often than uniform ones do.
const PALETTE: [u8; 10] = [0x00, 0x01, 0x02, 0x03, 0x10, 0x40, 0x7f, 0x80, 0xc0, 0xff];

/// `runs` seeded byte strings of fewer than `max_len` bytes through `check`: half of them
/// uniform bytes, half with most bytes from a small palette (which `arbitrary` decodes into
/// small dimensions, small exact numbers and short lists, so that more inputs get past the
/// constructors to the checks of an `Ok`).
pub fn random_pass(seed: u64, runs: usize, max_len: usize, check: fn(&[u8])) {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    for _ in 0..runs {
        let len = rng.random_range(0..max_len.max(1));
        let palette = rng.random_bool(0.5);
        let data: Vec<u8> = (0..len)
            .map(|_| {
                if palette && rng.random_bool(0.8) {
                    PALETTE[rng.random_range(0..PALETTE.len())]
                } else {
                    rng.random()
                }
            })
            .collect();
        check(&data);
    }
}

/// Runs every committed seed of `target` (`crates/fuzz/seeds/TARGET/`, libFuzzer's minimised
/// corpus) through `check` and returns how many there were.
pub fn replay_seeds(target: &str, check: fn(&[u8])) -> usize {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../fuzz/seeds")
        .join(target);
    let mut count = 0;
    let entries = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("the seeds of {target} in {}: {e}", dir.display()));
    for entry in entries {
        let path = entry
            .unwrap_or_else(|e| panic!("a seed of {target}: {e}"))
            .path();
        let data = std::fs::read(&path).unwrap_or_else(|e| panic!("seed {}: {e}", path.display()));
        check(&data);
        count += 1;
    }
    count
}
