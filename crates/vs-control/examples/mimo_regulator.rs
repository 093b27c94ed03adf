//! Run with `cargo run --release -p vs-control --example mimo_regulator`; prints one line of JSON with
//! the run's metrics (the scenario is described in `examples/common/mod.rs`).

// Printing the JSON line is what an example is for.
#![allow(clippy::print_stdout)]

// Each example uses one of the shared runs; the integration test uses them all.
#[allow(dead_code, clippy::indexing_slicing)]
#[path = "common/mod.rs"]
mod common;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let run = common::mimo_regulator()?;
    println!("{}", run.json());
    Ok(())
}
