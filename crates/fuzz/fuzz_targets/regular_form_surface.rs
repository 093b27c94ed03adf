//! See `vs_fuzz::regular_form_surface` (`src/regular_form_surface.rs`): the inputs, calls and checks of this target, shared
//! with the test that runs seeded random inputs through them in `cargo test`.

#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| vs_fuzz::regular_form_surface::check(data));
