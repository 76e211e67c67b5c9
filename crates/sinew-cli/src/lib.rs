//! The `sinew` command line as a library: the binary is [`embed::main`]
//! with no host, and the Python package hosts the same commands (`python -m
//! sinew`), reads creatures and programs with the same messages, and turns
//! keyword arguments into run settings by the same rules ([`embed`]).
//!
//! Exit codes: 0 success, 1 failure (an unstable run is not a failure; I/O
//! or internal errors are), 2 bad input (arguments, creature or program
//! files), 130 interrupted by Ctrl-C.

mod cli;
mod commands;
pub mod embed;
mod error;
mod input;
