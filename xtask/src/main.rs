//! `cargo xtask`: project automation. One module per command.

use std::process::ExitCode;

fn usage() -> &'static str {
    "usage: cargo xtask <command>\n\ncommands:\n  reproduce [--check] [--quick] [--only paper-a|paper-b]\n      regenerate the reproduction report of both papers"
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("reproduce") => {
            eprintln!("cargo xtask reproduce: not yet implemented (see the reproduction issue)");
            ExitCode::SUCCESS
        }
        _ => {
            eprintln!("{}", usage());
            ExitCode::from(2)
        }
    }
}
