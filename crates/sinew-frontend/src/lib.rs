//! What every front end of sinew shares: the command line, the web app and
//! the Python package read creatures, programs and terrains, make run
//! settings from options, and play runs here, with the same problem
//! reports ([`Problems`]), so they cannot drift apart.
//!
//! Nothing here prints or parses arguments: each front end renders
//! [`Problems`] its own way (the CLI with miette, Python as exceptions)
//! and names options its own way ([`Names`]).

mod play;
mod problem;
mod read;
mod settings;

pub use play::{MAX_RANDOM_LENGTH, Played, RunJson, ScoredTask, play, random_program, scored_task};
pub use problem::{Fault, Names, Problem, Problems, Quote};
pub use read::{
    MAX_SECONDS, check_output, check_seconds, creature_from_bytes, load_creature, load_program,
    load_terrain, on_terrain, program_from_bytes, program_warning, read_bytes,
};
pub use settings::{SettingsInput, apply_problem, settings_problem};
