//! Run with `cargo run --release -p vs-control --example cart_pole`; prints one line of JSON with
//! the run's metrics (the scenario is described in `examples/common/mod.rs`).

#[path = "common/mod.rs"]
mod common;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let run = common::cart_pole()?;
    println!("{}", run.json());
    Ok(())
}
