//! The front end's readers as the command line uses them: options named by
//! their flags, and warnings printed on stderr.

use std::path::Path;

use sinew_core::{Creature, Program};
use sinew_frontend::Names;

use crate::error::CliResult;

pub use sinew_frontend::{
    check_output, creature_from_bytes, load_creature, load_program, on_terrain, program_from_bytes,
};

/// Checks a `--seconds` value: finite and in `(0, 1e6]`.
pub fn check_seconds(seconds: f64) -> CliResult<f64> {
    Ok(sinew_frontend::check_seconds(seconds, Names::Flags)?)
}

/// Reads a program to play on `creature`, warning on stderr (it still
/// plays) about what plays as "nothing" without saying so
/// ([`sinew_frontend::program_warning`]).
pub fn load_program_for(path: &Path, creature: &Creature) -> CliResult<Program> {
    let program = load_program(path)?;
    if let Some(warning) =
        sinew_frontend::program_warning(&path.display().to_string(), &program, creature)
    {
        eprintln!("warning: {warning}");
    }
    Ok(program)
}
