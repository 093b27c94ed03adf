//! Ready-made closed loops of the two papers, shared by the tests, the benchmarks and the
//! reproduction so that all three run exactly the same set-up.

pub mod paper_a;
pub mod paper_a_truth;
pub mod paper_b;
