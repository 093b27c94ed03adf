//! See `vs_fuzz::simulation_config` (`src/simulation_config.rs`): the inputs, calls and checks of this target, shared
//! with the test that runs seeded random inputs through them in `cargo test`.

#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| vs_fuzz::simulation_config::check(data));
