//! Run with `cargo run --release -p vs-control --example super_twisting -- --period T
//! [--implicit]`; prints one line of JSON with the run's metrics (the scenario is described
//! in `examples/common/super_twisting.rs`). The default period is 0.01 s.

// Printing the JSON line is what an example is for.
#![allow(clippy::print_stdout)]

#[allow(dead_code)]
#[path = "common/super_twisting.rs"]
mod super_twisting;

use vs_control::higher_order::Discretisation;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut period = 0.01;
    let mut discretisation = Discretisation::Explicit;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--period" => {
                period = args.next().ok_or("--period needs a value")?.parse()?;
            }
            "--implicit" => discretisation = Discretisation::Implicit,
            other => return Err(format!("unknown argument {other}").into()),
        }
    }
    let run = super_twisting::run(period, discretisation)?;
    println!("{}", run.json());
    Ok(())
}
