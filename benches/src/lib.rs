//! Shared set-ups for the criterion benchmarks of the workspace: paper A's closed loop in
//! its library forms (exact ZOH as built by `vs_papers::paper_a::scenario`, RK4, with an
//! actuator backlash), a hand-written straight-line baseline of the same loop (dense, and with the system's
//! structural zeros left out), a seeded
//! campaign of paper-A runs, and seeded random pairs (A, B) for the design benchmarks.
//!
//! Every set-up returns `vs_sim::SimError` rather than panicking, so benchmarks, examples
//! and tests share one code path.

// Benchmark tooling, not library code: it may index directly and panic on a failed set-up.
#![allow(clippy::indexing_slicing, clippy::panic)]

pub mod baseline;
pub mod campaign;
pub mod loops;
pub mod structured;
pub mod systems;
