//! The two papers that vs reproduces, and nothing else: their printed data, the parameter
//! sets reconstructed from it, the closed loops of their examples, and the reproduction
//! report. Only this crate knows the papers; everything here is a configuration of the
//! toolkit's general parts (vs-design, vs-plant, vs-control, vs-sim).
//!
//! - [`paper_a`]: variable-structure model-following control of a DC motor driving its load
//!   through a gear with backlash — the printed matrices ([`paper_a::printed`]), the motor
//!   and gear parameter sets, the five-state integral-augmented form, the closed loops of
//!   section 6 ([`paper_a::scenario`]) and on a truth model with a real gap
//!   ([`paper_a::truth`]).
//! - [`paper_b`]: Parlangeli & Corradini, "Output zeroing of MIMO plants in the presence of
//!   actuator and sensor uncertain hysteresis nonlinearities", IEEE TAC 50(1), 2005 — the
//!   hysteresis parameter sets, the Boeing 747 loops of section VI and a classical yaw damper
//!   for contrast ([`paper_b::scenario`]).
//! - [`reproduce`]: the report `docs/reproduction.md`, its figures and its summary, which
//!   `cargo xtask reproduce` writes and `--check` compares.
//!
//! The crate is not published: its names may mention the papers, the toolkit's must not
//! (`docs/ARCHITECTURE.md`, checked by `tests/it/names.rs`).

pub mod paper_a;
pub mod paper_b;
// The reproduction is a report generator, not library code a user calls with their own
// numbers: it may index its own tables directly and its module-private items are `pub` for
// their siblings only.
#[allow(
    unreachable_pub,
    missing_docs,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::print_stdout
)]
pub mod reproduce;
