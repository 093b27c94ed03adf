//! Integration tests of vs-design, compiled as one binary: paper A's design example, the
//! regular form and designed surfaces on random systems, and pole placement against scipy,
//! on random systems and on every refusal.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic
)]

mod errors_inventory;
mod numerical_limits;
mod paper_a;
mod placement_errors;
mod placement_random;
mod placement_reference;
mod placement_reference_data;
mod regular_form_props;
mod support;

/// Reference values computed by `tests/reference/*.py` (numpy/scipy), committed with their scripts.
mod reference {
    // Generated numbers, printed with all the digits the script had.
    #[allow(clippy::excessive_precision)]
    pub(crate) mod paper_a_design {
        include!("../reference/paper_a_design.rs");
    }
}
