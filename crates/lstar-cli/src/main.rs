//! The `lstar` binary. See `lstar --help`.
#![forbid(unsafe_code)]

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = lstar_cli::cli::Cli::parse();
    ExitCode::from(lstar_cli::run(&cli).code())
}
