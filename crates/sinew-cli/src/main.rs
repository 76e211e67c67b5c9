//! The `sinew` binary: parse arguments, run the command, map the result to an exit code.
//!
//! Exit codes: 0 success, 1 failure (an unstable run is not a failure; I/O
//! or internal errors are), 2 bad input (arguments, creature or program files).

use std::process::ExitCode;

fn main() -> ExitCode {
    ExitCode::from(sinew_cli::main(std::env::args_os().collect()))
}
