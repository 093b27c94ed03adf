//! See `vs_fuzz::state_space` (`src/state_space.rs`): the inputs, calls and checks of this target, shared
//! with the test that runs seeded random inputs through them in `cargo test`.

#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| vs_fuzz::state_space::check(data));
