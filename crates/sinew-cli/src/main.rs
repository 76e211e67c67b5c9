//! The `sinew` binary: parse arguments, run the command, map the result to an exit code.
//!
//! Exit codes: 0 success, 1 failure (an unstable run is not a failure; I/O
//! or internal errors are), 2 bad input (arguments, creature or program files).

mod cli;
mod commands;
mod error;
mod input;

use std::process::ExitCode;

fn main() -> ExitCode {
    match commands::run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => e.report_and_exit_code(),
    }
}
