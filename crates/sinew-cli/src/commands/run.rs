//! `sinew run`: play a program on a creature and report the measures.

use std::path::Path;

use serde::Serialize;
use sinew_core::{Closure, Motion, Playback, RunReport, TaskKind, steps_for_seconds};
use sinew_evolve::EvolveSettings;

use super::{json_line, print_out, scoring};
use crate::cli::ScoringArgs;
use crate::error::{CliError, CliResult};
use crate::input::{check_seconds, load_creature, load_program_for, on_terrain};

/// The JSON form of a run report (the state hash as a 16-digit hex string).
#[derive(Serialize)]
pub struct ReportJson {
    pub seconds: f64,
    pub steps: u64,
    pub opcodes_issued: u64,
    pub displacement: f64,
    pub max_height: f64,
    pub height_gain: f64,
    pub unstable: bool,
    pub unstable_at: Option<f64>,
    pub tilted_at: Option<f64>,
    pub motion: Motion,
    pub closure: Option<Closure>,
    pub state_hash: String,
    pub final_center_of_mass: [f64; 2],
}

impl From<&RunReport> for ReportJson {
    fn from(r: &RunReport) -> Self {
        Self {
            seconds: r.seconds,
            steps: r.steps,
            opcodes_issued: r.opcodes_issued,
            displacement: r.displacement,
            max_height: r.max_height,
            height_gain: r.height_gain,
            unstable: r.unstable,
            unstable_at: r.unstable_at,
            tilted_at: r.tilted_at,
            motion: r.motion,
            closure: r.closure,
            state_hash: format!("{:016x}", r.state_hash),
            final_center_of_mass: [r.final_center_of_mass.x, r.final_center_of_mass.y],
        }
    }
}

/// `sinew run --json`: the report, and with `--task` the task and its fitness.
#[derive(Serialize)]
pub struct RunJson<'a> {
    #[serde(flatten)]
    pub report: ReportJson,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub task: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fitness: Option<f64>,
}

/// A played run: the report, and with a task its fitness.
pub struct Played {
    pub report: RunReport,
    pub task: Option<(Box<dyn sinew_core::Task>, EvolveSettings)>,
    pub fitness: Option<f64>,
}

impl Played {
    /// The `sinew run --json` object.
    pub fn json(&self) -> RunJson<'_> {
        RunJson {
            report: ReportJson::from(&self.report),
            task: self.task.as_ref().map(|(t, _)| t.name()),
            fitness: self.fitness.filter(|f| f.is_finite()),
        }
    }
}

/// Plays `program` on `creature` for `seconds`, scored as `task` (with its
/// scoring flags) would score it, exactly as `sinew run` does.
pub fn play(
    creature: &sinew_core::Creature,
    program: &sinew_core::Program,
    seconds: f64,
    task: Option<&str>,
    scoring_args: &ScoringArgs,
) -> CliResult<Played> {
    let seconds = check_seconds(seconds)?;
    let task = scored_task(task, scoring_args, seconds)?;
    let mut playback = Playback::new(creature, program);
    let steps = steps_for_seconds(seconds, creature.simulation().physics_hz);
    playback.set_tilt_gate(task.as_ref().and_then(|(t, _)| t.tilt_gate()));
    playback.set_closure_end(Some(steps));
    playback.run_steps(steps);
    let report = playback.report();
    let fitness = task.as_ref().map(|(t, _)| t.fitness(&report));
    Ok(Played {
        report,
        task,
        fitness,
    })
}

type ScoredTask = Option<(Box<dyn sinew_core::Task>, EvolveSettings)>;

fn scored_task(
    task: Option<&str>,
    scoring_args: &ScoringArgs,
    seconds: f64,
) -> CliResult<ScoredTask> {
    Ok(match task {
        Some(name) => {
            let mut settings = EvolveSettings {
                task: name
                    .parse::<TaskKind>()
                    .map_err(|e| CliError::input(e.to_string(), None))?,
                ..EvolveSettings::default()
            };
            scoring::apply(scoring_args, &mut settings)?;
            settings
                .validate()
                .map_err(|e| CliError::input(format!("invalid setting: {e}"), None))?;
            Some((
                settings.task.build_with(Some(seconds), settings.scoring()),
                settings,
            ))
        }
        None if scoring::any(scoring_args) => {
            return Err(CliError::input(
                "the scoring flags (--max-tilt, --max-froude, --count-flight, --effort, --target-speed) score a run as a task does, so they need --task",
                Some("for example: --task walk --max-tilt 60".to_owned()),
            ));
        }
        None => None,
    })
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
    scored_task(task, scoring_args, check_seconds(seconds)?)?;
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
        scoring::motion_text(&report.motion),
        report.state_hash,
    );
    out.push_str(&scoring::closure_text(
        report.closure.as_ref(),
        program.looped,
    ));
    if let (Some((t, settings)), Some(f)) = (&task, fitness) {
        out.push_str(&format!(
            "  {} fitness {f:.4} ({})\n",
            t.name(),
            scoring::describe(settings)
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
