//! Playing a program as `sinew run` plays it, scored as a task would score
//! it, and its JSON form; and the random programs of
//! `sinew program random`.

use serde::Serialize;
use sinew_core::{Creature, Playback, Program, RunReport, Task, TaskKind, steps_for_seconds};
use sinew_evolve::{EvolveSettings, SettingsOptions};
use sinew_ga::{GeneSampler, OpcodeSampler};
use sinew_rng::SinewRng;

use crate::problem::{Names, Problems};
use crate::read::check_seconds;
use crate::settings::apply_problem;

/// `sinew run --json`: the report, and with a task the task and its fitness.
#[derive(Serialize)]
pub struct RunJson<'a> {
    /// The report's fields ([`RunReport`]'s JSON form).
    #[serde(flatten)]
    pub report: &'a RunReport,
    /// The task that scored the run, if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub task: Option<&'a str>,
    /// The task's fitness, if a task scored the run and it is finite.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fitness: Option<f64>,
}

/// A task and the settings it was built from.
pub type ScoredTask = (Box<dyn Task>, EvolveSettings);

/// A played run: the report, and with a task the task, its settings and the fitness.
pub struct Played {
    /// The run's report.
    pub report: RunReport,
    /// The task that scored it and the settings it was built from, if any.
    pub task: Option<ScoredTask>,
    /// The task's fitness, if a task scored the run.
    pub fitness: Option<f64>,
}

impl std::fmt::Debug for Played {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Played")
            .field("report", &self.report)
            .field("task", &self.task.as_ref().map(|(t, _)| t.name()))
            .field("fitness", &self.fitness)
            .finish()
    }
}

impl Played {
    /// The `sinew run --json` object.
    #[must_use]
    pub fn json(&self) -> RunJson<'_> {
        RunJson {
            report: &self.report,
            task: self.task.as_ref().map(|(t, _)| t.name()),
            fitness: self.fitness.filter(|f| f.is_finite()),
        }
    }
}

/// Plays `program` on `creature` for `seconds` (0 < s <= 1e6), scored as
/// `task` would score it with the scoring options of `scoring` (the upright
/// gate, Froude limit, flight, effort, speed target and steadiness; others
/// are ignored), exactly as `sinew run --task` does.
///
/// # Errors
/// A bad time, task or scoring option, named as `names` spells it.
pub fn play(
    creature: &Creature,
    program: &Program,
    seconds: f64,
    task: Option<&str>,
    scoring: &SettingsOptions,
    names: Names,
) -> Result<Played, Problems> {
    let seconds = check_seconds(seconds, names)?;
    let task = scored_task(task, scoring, seconds, names)?;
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

/// The scoring options of `options` alone.
fn scoring_only(options: &SettingsOptions) -> SettingsOptions {
    SettingsOptions {
        max_tilt: options.max_tilt.clone(),
        max_froude: options.max_froude.clone(),
        count_flight: options.count_flight,
        effort: options.effort,
        target_speed: options.target_speed,
        steady: options.steady.clone(),
        ..SettingsOptions::default()
    }
}

/// The task a run is scored as, checked before anything is played: its
/// name and scoring options, or no task (then no scoring option may be given).
///
/// # Errors
/// An unknown task, a bad scoring option, or scoring options without a task.
pub fn scored_task(
    task: Option<&str>,
    scoring: &SettingsOptions,
    seconds: f64,
    names: Names,
) -> Result<Option<ScoredTask>, Problems> {
    let scoring = scoring_only(scoring);
    match task {
        Some(name) => {
            let mut settings = EvolveSettings {
                task: name
                    .parse::<TaskKind>()
                    .map_err(|e| Problems::input(e.to_string(), None))?,
                ..EvolveSettings::default()
            };
            scoring
                .apply(&mut settings)
                .map_err(|e| apply_problem(&e, names))?;
            settings
                .validate()
                .map_err(|e| Problems::input(format!("invalid setting: {e}"), None))?;
            Ok(Some((
                settings.task.build_with(Some(seconds), settings.scoring()),
                settings,
            )))
        }
        None if scoring.sets_scoring() => {
            let listed = [
                "max_tilt",
                "max_froude",
                "count_flight",
                "effort",
                "target_speed",
            ]
            .map(|o| names.option(o))
            .join(", ");
            Err(Problems::input(
                format!(
                    "the scoring {} ({listed}) score a run as a task does, so they need {}",
                    match names {
                        Names::Flags => "flags",
                        Names::Keywords => "keywords",
                    },
                    names.option("task")
                ),
                Some(format!(
                    "for example: {} {}",
                    names.example("task", "walk"),
                    names.example("max_tilt", "60")
                )),
            ))
        }
        None => Ok(None),
    }
}

/// The longest random program [`random_program`] makes, op-codes.
pub const MAX_RANDOM_LENGTH: usize = 1_000_000;

/// A random program of `length` op-codes (at most [`MAX_RANDOM_LENGTH`])
/// with a share `nothing_ratio` (0 <= r < 1) of "nothing" op-codes, as
/// `sinew program random` makes it: the same seed gives the same program.
///
/// # Errors
/// A length or ratio out of range, named as `names` spells the options.
pub fn random_program(
    creature: &Creature,
    length: usize,
    seed: u64,
    nothing_ratio: f64,
    looped: bool,
    names: Names,
) -> Result<Program, Problems> {
    if length > MAX_RANDOM_LENGTH {
        return Err(Problems::input(
            format!(
                "{} must be at most {MAX_RANDOM_LENGTH}, not {length}",
                names.option("length")
            ),
            None,
        ));
    }
    let sampler = OpcodeSampler::new(creature.opcode_count(), nothing_ratio).map_err(|e| {
        Problems::input(
            format!("{}: {e}", names.option("nothing_ratio")),
            Some(format!(
                "the paper's ratio is one third: {}",
                names.example("nothing_ratio", "0.3333")
            )),
        )
    })?;
    let mut rng = SinewRng::from_seed(seed);
    let opcodes = (0..length).map(|_| sampler.sample(&mut rng)).collect();
    Ok(Program::new(opcodes, looped))
}
