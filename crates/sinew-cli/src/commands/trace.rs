//! `sinew trace`: particle positions over time as CSV.

use std::io::Write;
use std::path::Path;

use sinew_core::{Playback, steps_for_seconds};

use crate::error::{CliError, CliResult};
use crate::input::{check_seconds, load_creature, load_program_for, on_terrain};

pub fn run(
    creature: &Path,
    program: &Path,
    seconds: f64,
    every: u64,
    terrain: Option<&str>,
    output: &Path,
) -> CliResult {
    let seconds = check_seconds(seconds)?;
    let (creature, _) = load_creature(creature)?;
    let creature = on_terrain(creature, terrain)?;
    let program = load_program_for(program, &creature)?;
    let steps = steps_for_seconds(seconds, creature.simulation().physics_hz);
    let write_error = |e: std::io::Error| {
        CliError::failure(format!("could not write `{}`: {e}", output.display()))
    };
    let file = std::fs::File::create(output).map_err(|e| {
        CliError::input(
            format!("could not create `{}`: {e}", output.display()),
            Some("check that the folder exists and is writable".to_owned()),
        )
    })?;
    let mut out = std::io::BufWriter::new(file);
    writeln!(out, "t,particle,x,y").map_err(write_error)?;
    let mut playback = Playback::new(&creature, &program);
    let hz = f64::from(creature.simulation().physics_hz);
    let names: Vec<&str> = creature
        .particles()
        .iter()
        .map(|p| p.name.as_str())
        .collect();
    let rows = |playback: &Playback, out: &mut std::io::BufWriter<std::fs::File>| {
        let t = playback.steps() as f64 / hz;
        for (name, p) in names.iter().zip(playback.simulation().positions()) {
            writeln!(out, "{t},{},{},{}", csv_field(name), p.x, p.y)?;
        }
        Ok::<(), std::io::Error>(())
    };
    rows(&playback, &mut out).map_err(write_error)?;
    for _ in 0..steps {
        playback.step();
        if playback.is_unstable() {
            break;
        }
        if playback.steps() % every == 0 {
            rows(&playback, &mut out).map_err(write_error)?;
        }
    }
    out.flush().map_err(write_error)?;
    if let Some(t) = playback.report().unstable_at {
        eprintln!(
            "warning: the simulation became unstable at t = {t} s; the trace stops at the last stable step"
        );
    }
    Ok(())
}

/// Quotes a CSV field if it holds a comma, quote or newline.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}
