//! The `sinew` command line as a library: parsing (clap), the commands, and
//! their output; the binary is [`main`]. What the command line shares with
//! Python and the web app (readers, settings, problem reports) lives in
//! `sinew-frontend`; this crate only adds flags, printing and progress.
//!
//! Exit codes: 0 success, 1 failure (an unstable run is not a failure; I/O
//! or internal errors are), 2 bad input (arguments, creature or program
//! files), 130 interrupted by Ctrl-C.

mod cli;
mod command_evaluator;
mod commands;
mod error;
mod input;

use std::ffi::OsString;

/// Runs the command line `argv` (program name first), printing its output
/// and messages, and returns the exit code.
#[must_use]
pub fn main(argv: Vec<OsString>) -> u8 {
    match commands::run(argv) {
        Ok(()) => 0,
        Err(e) => e.report_and_exit_code_u8(),
    }
}
