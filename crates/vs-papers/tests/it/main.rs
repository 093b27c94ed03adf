//! Tests of the papers' numbers and loops, compiled as one binary: the printed data and its
//! reconstruction, the designs of both papers, their closed loops (allocation, determinism,
//! chattering, stepping), the truth model, and the refusals of the scenario constructors;
//! plus the check that no toolkit crate's public names mention a paper.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic
)]

mod allocation;
mod chattering;
mod describing_a;
mod design_a;
mod determinism;
mod errors;
mod gear_a;
mod integrate;
mod loop_a;
mod loop_b;
mod model_following_a;
mod motor_a;
mod names;
mod plant_a;
mod stepping;
mod truth_a;

/// Reference values computed by `tests/reference/*.py` (numpy/scipy), committed with their scripts.
mod reference {
    // Generated numbers, printed with all the digits the script had.
    #[allow(clippy::excessive_precision)]
    pub(crate) mod paper_a_design {
        include!("../reference/paper_a_design.rs");
    }
}
