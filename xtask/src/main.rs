//! `cargo xtask`: project automation. One module per command; `reproduce` is the only one.

// A binary has no public API: `pub` marks what a module offers to its siblings.
#![allow(unreachable_pub)]
// A build tool, not library code: it may index directly and panic on a broken invariant.
#![allow(clippy::indexing_slicing, clippy::panic)]

mod plot;
mod report;
mod reproduce;
mod summary;

use std::process::ExitCode;

const USAGE: &str = "usage: cargo xtask reproduce [--check] [--quick] [--only paper-a|paper-b]

  reproduce          regenerate docs/reproduction.md, docs/reproduction/*.svg|*.csv and
                     docs/reproduction/summary.json from first principles
  --check            recompute and compare with the committed summary.json; write nothing
                     into docs/, exit 1 on a difference
  --quick            shorter horizons and coarser sweeps, for iteration (not with --check)
  --only SECTION     paper-a or paper-b only";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some((command, rest)) = args.split_first() else {
        eprintln!("{USAGE}");
        return ExitCode::from(2);
    };
    match command.as_str() {
        "reproduce" => match reproduce::Options::parse(rest) {
            Ok(options) => match reproduce::run(&options) {
                Ok(code) => code,
                Err(e) => {
                    eprintln!("cargo xtask reproduce: {e}");
                    ExitCode::FAILURE
                }
            },
            Err(e) => {
                eprintln!("{e}\n\n{USAGE}");
                ExitCode::from(2)
            }
        },
        "--help" | "-h" | "help" => {
            eprintln!("{USAGE}");
            ExitCode::SUCCESS
        }
        other => {
            eprintln!("unknown command `{other}`\n\n{USAGE}");
            ExitCode::from(2)
        }
    }
}
