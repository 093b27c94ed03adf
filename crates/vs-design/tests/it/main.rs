//! Integration tests of vs-design, compiled as one binary.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod paper_a;
mod regular_form_props;

/// Reference values computed by `tests/reference/*.py` (numpy/scipy), committed with their scripts.
mod reference {
    pub(crate) mod paper_a_design {
        include!("../reference/paper_a_design.rs");
    }
}
