//! # lstar-cli
//!
//! The `lstar` command: `demo`, `plan`, `scen`, `bench` and `info`. Flags are parsed in
//! [`cli`], validated into the plain configs of [`config`], and each subcommand lives in
//! [`commands`]. Exit codes are in [`exit::Exit`].
#![forbid(unsafe_code)]
#![deny(missing_docs)]
#![warn(clippy::pedantic)]
// Doc comments double as `--help` text, where backticks would show.
#![allow(
    clippy::module_name_repetitions,
    clippy::must_use_candidate,
    clippy::doc_markdown
)]

pub mod barrier_args;
pub mod cli;
pub mod commands;
pub mod config;
pub mod cost_args;
pub mod exit;
pub mod flags;
pub mod friction_args;
pub mod generate;
pub mod interrupt;
pub mod memory;
pub mod output;
pub mod progress;

use cli::{Cli, Command};
use exit::Exit;

/// Runs a parsed command line, printing errors to stderr, and returns the exit status.
pub fn run(cli: &Cli) -> Exit {
    let result = match &cli.command {
        Command::Demo(args) => commands::demo::run(args, cli),
        Command::Plan(args) => commands::plan::run(args, cli),
        Command::Scen(args) => commands::scen::run(args, cli),
        Command::Bench(args) => commands::bench::run(args, cli),
        Command::Info(args) => commands::info::run(args, cli),
        Command::Cost(args) => commands::cost::run(args, cli),
        Command::Path(args) => commands::path::run(args, cli),
        Command::Corridor(args) => commands::corridor::run(args, cli),
        Command::Costs(args) => commands::costs::run(args),
        Command::Replan(args) => commands::replan::run(args, cli),
    };
    match result {
        Ok(exit) => exit,
        Err(err) => {
            if interrupt::interrupted() {
                eprintln!("lstar: interrupted");
                return Exit::Interrupted;
            }
            eprintln!(
                "lstar: error: {}{}",
                describe(&err),
                output::flag_hint(&err)
            );
            Exit::Error
        }
    }
}

/// The error and its causes joined by ": ", skipping a cause whose text the message before it
/// already shows (the readers' errors print their source, which `{:#}` would repeat).
fn describe(err: &anyhow::Error) -> String {
    let mut out = String::new();
    for cause in err.chain() {
        let text = cause.to_string();
        if !out.contains(&text) {
            if !out.is_empty() {
                out.push_str(": ");
            }
            out.push_str(&text);
        }
    }
    out
}

// The README's code examples are doctests of the `lstar` crate.
