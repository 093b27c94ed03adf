//! Run with `cargo run --release -p vs-control --example tracking`; prints one line of JSON with
//! the run's metrics (the scenario is described in `examples/common/mod.rs`).

#[path = "common/mod.rs"]
mod common;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let run = common::tracking()?;
    println!("{}", run.json());
    Ok(())
}
