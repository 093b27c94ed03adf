//! See `vs_fuzz::laws` (`src/laws.rs`): the inputs, calls and checks of this target, shared with
//! the test that replays its committed seeds in `cargo test`.

#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| vs_fuzz::laws::check(data));
