//! `sinew run`: play a program on a creature and report the measures.

use std::path::Path;

use sinew_evolve::SettingsOptions;
use sinew_frontend::{Names, Played, scored_task};

use super::{json_line, print_out, report_text};
use crate::cli::ScoringArgs;
use crate::error::CliResult;
use crate::input::{check_seconds, load_creature, load_program_for, on_terrain};

/// Plays as `sinew run` plays, with the scoring flags given.
pub fn play(
    creature: &sinew_core::Creature,
    program: &sinew_core::Program,
    seconds: f64,
    task: Option<&str>,
    scoring_args: &ScoringArgs,
) -> CliResult<Played> {
    Ok(sinew_frontend::play(
        creature,
        program,
        seconds,
        task,
        &scoring_options(scoring_args),
        Names::Flags,
    )?)
}

fn scoring_options(args: &ScoringArgs) -> SettingsOptions {
    let mut options = SettingsOptions::default();
    args.add_to(&mut options);
    options
}

pub fn run(
    creature: &Path,
    program: &Path,
    seconds: f64,
    terrain: Option<&str>,
    task: Option<&str>,
    scoring_args: &ScoringArgs,
    json: bool,
) -> CliResult {
    // Arguments first, files second: the order of the messages a user sees.
    scored_task(
        task,
        &scoring_options(scoring_args),
        check_seconds(seconds)?,
        Names::Flags,
    )?;
    let (creature, _) = load_creature(creature)?;
    let creature = on_terrain(creature, terrain)?;
    let program = load_program_for(program, &creature)?;
    let played = play(&creature, &program, seconds, task, scoring_args)?;
    if json {
        return print_out(&json_line(&played.json())?);
    }
    let Played {
        report,
        task,
        fitness,
    } = played;
    let mut out = format!(
        "{}: {} s, {} steps, {} op-codes issued from a program of {} ({})\n  displacement {:+.4} m\n  peak height gain {:.4} m\n{}  state hash {:016x}\n",
        creature.name(),
        report.seconds,
        report.steps,
        report.opcodes_issued,
        program.opcodes.len(),
        if program.looped { "looped" } else { "once" },
        report.displacement,
        report.max_height,
        report_text::motion_text(&report.motion),
        report.state_hash,
    );
    out.push_str(&report_text::closure_text(
        report.closure.as_ref(),
        program.looped,
    ));
    if let (Some((t, settings)), Some(f)) = (&task, fitness) {
        out.push_str(&format!(
            "  {} fitness {f:.4} ({})\n",
            t.name(),
            report_text::describe(settings)
        ));
    }
    if let Some(t) = report.tilted_at {
        out.push_str(&format!(
            "  TILTED past the upright gate at t = {t} s: the run stopped there\n"
        ));
    }
    if let Some(t) = report.unstable_at {
        out.push_str(&format!(
            "  UNSTABLE: the simulation blew up at t = {t} s; the measures above are from the last stable step\n  hint: lower spring stiffness, raise masses, or add [simulation] iterations\n"
        ));
    }
    print_out(&out)
}
