//! The fuzz target `simulation_config` (`crates/fuzz/src/simulation_config.rs`, with the shared inputs and
//! references of `crates/fuzz/src/shared.rs`) on seeded random inputs: not coverage-guided
//! (that is `crates/fuzz/smoke`), but a draw of the input space in every run of the suite,
//! through the same checks and the same `arbitrary` decoding as libFuzzer's.

use rand::{Rng, SeedableRng};

#[path = "../../../fuzz/src/shared.rs"]
#[allow(unreachable_pub, dead_code, missing_docs)]
mod shared;
#[path = "../../../fuzz/src/simulation_config.rs"]
#[allow(unreachable_pub, dead_code)]
mod simulation_config;

/// Bytes that decode into ordinary values more often than uniform ones do.
const PALETTE: [u8; 10] = [0x00, 0x01, 0x02, 0x03, 0x10, 0x40, 0x7f, 0x80, 0xc0, 0xff];

#[test]
fn random_inputs_pass_the_simulation_checks() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1805);
    for _ in 0..3000 {
        let len = rng.random_range(0..400);
        // Half the inputs from uniform bytes, half with most bytes from a small palette
        // (which `arbitrary` decodes into small dimensions, small exact numbers and short
        // lists, so that more inputs get past the constructors to the checks of an `Ok`).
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
        simulation_config::check(&data);
    }
}
