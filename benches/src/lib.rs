//! Shared set-ups for the criterion benchmarks of the workspace.
