//! Playing a program as `sinew run` plays it, scored as a task would score
//! it, and its JSON form; and the random programs of
//! `sinew program random`.

use serde::Serialize;
use sinew_core::{Creature, Playback, Program, RunReport, Task, TaskKind, steps_for_seconds};
use sinew_evolve::{EvolveSettings, OptionScope, SettingsOptions};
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
            let listed = SettingsOptions::LIST
                .iter()
                .filter(|o| o.scope == OptionScope::Scoring)
                .map(|o| names.option(o.name))
                .collect::<Vec<_>>()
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

#[cfg(test)]
mod tests {
    use super::*;

    fn inchworm() -> Creature {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../examples/creatures/inchworm.toml"
        );
        crate::read::load_creature(std::path::Path::new(path))
            .unwrap()
            .0
    }

    fn scoring(max_tilt: Option<&str>, effort: Option<f64>) -> SettingsOptions {
        SettingsOptions {
            max_tilt: max_tilt.map(str::to_owned),
            effort,
            // Not a scoring option: play ignores it.
            population: Some(1),
            ..SettingsOptions::default()
        }
    }

    #[test]
    fn a_played_run_is_scored_as_its_task_with_the_scoring_options() {
        let c = inchworm();
        let p = random_program(&c, 40, 3, 1.0 / 3.0, true, Names::Flags).unwrap();
        let plain = play(
            &c,
            &p,
            2.0,
            Some("walk"),
            &scoring(None, None),
            Names::Flags,
        )
        .unwrap();
        let (task, settings) = plain.task.as_ref().expect("a task");
        assert_eq!(task.name(), "walk");
        assert_eq!(plain.fitness, Some(task.fitness(&plain.report)));
        assert_eq!(settings.task, TaskKind::Walk);
        // A scoring option changes the settings the task is built from.
        let costly = play(
            &c,
            &p,
            2.0,
            Some("walk"),
            &scoring(Some("off"), Some(5.0)),
            Names::Flags,
        )
        .unwrap();
        let costly_settings = &costly.task.as_ref().expect("a task").1;
        assert_eq!(costly_settings.scoring().effort, 5.0);
        assert_ne!(costly_settings.scoring(), settings.scoring());
        assert_eq!(
            costly.report.state_hash, plain.report.state_hash,
            "same playback"
        );
        // Without a task: a report and nothing scored.
        let bare = play(&c, &p, 2.0, None, &SettingsOptions::default(), Names::Flags).unwrap();
        assert!(bare.task.is_none() && bare.fitness.is_none());
        let json = serde_json::to_value(bare.json()).unwrap();
        assert!(json.get("task").is_none() && json.get("fitness").is_none());
        let json = serde_json::to_value(plain.json()).unwrap();
        assert_eq!(json["task"], "walk");
        assert_eq!(json["steps"], plain.report.steps);
    }

    #[test]
    fn every_scoring_option_reaches_the_task() {
        let all = SettingsOptions {
            max_tilt: Some("off".to_owned()),
            max_froude: Some("off".to_owned()),
            count_flight: Some(true),
            effort: Some(0.5),
            target_speed: Some(0.25),
            steady: Some("off".to_owned()),
            ..SettingsOptions::default()
        };
        let (_, settings) = scored_task(Some("walk"), &all, 2.0, Names::Flags)
            .unwrap()
            .expect("a task");
        let s = settings.scoring();
        assert_eq!(s.max_tilt, sinew_core::Limit::Off);
        assert_eq!(s.max_froude, sinew_core::Limit::Off);
        assert!(s.count_flight);
        assert_eq!((s.effort, s.target_speed), (0.5, Some(0.25)));
        assert_eq!(settings.steady, Some(false));
        let (_, plain) = scored_task(Some("walk"), &SettingsOptions::default(), 2.0, Names::Flags)
            .unwrap()
            .expect("a task");
        assert_ne!(plain.scoring().max_tilt, sinew_core::Limit::Off);
        assert_ne!(plain.steady, Some(false));
    }

    #[test]
    fn scoring_options_need_a_task_and_are_named_as_given() {
        for (names, flag, example) in [
            (Names::Flags, "--max-tilt", "--task walk --max-tilt 60"),
            (Names::Keywords, "max_tilt", "task=\"walk\" max_tilt=60"),
        ] {
            let err = scored_task(None, &scoring(Some("30"), None), 2.0, names).unwrap_err();
            let text = err.to_string();
            assert!(text.contains(flag) && text.contains(example), "{text}");
            // A non-scoring option alone is no reason to refuse.
            let fine = scored_task(None, &scoring(None, None), 2.0, names).unwrap();
            assert!(fine.is_none());
        }
        let err =
            scored_task(Some("fly"), &SettingsOptions::default(), 2.0, Names::Flags).unwrap_err();
        assert!(err.to_string().contains("fly"), "{err}");
        let err = scored_task(
            Some("walk"),
            &scoring(Some("sideways"), None),
            2.0,
            Names::Keywords,
        )
        .unwrap_err();
        assert!(err.to_string().starts_with("max_tilt"), "{err}");
    }

    #[test]
    fn random_programs_are_seeded_and_bounded() {
        let c = inchworm();
        let a = random_program(&c, 50, 9, 0.3, true, Names::Flags).unwrap();
        assert_eq!(
            a,
            random_program(&c, 50, 9, 0.3, true, Names::Flags).unwrap()
        );
        assert_ne!(
            a,
            random_program(&c, 50, 10, 0.3, true, Names::Flags).unwrap()
        );
        assert_eq!((a.opcodes.len(), a.looped), (50, true));
        assert!(
            !random_program(&c, 5, 9, 0.3, false, Names::Flags)
                .unwrap()
                .looped
        );
        let longest = random_program(&c, MAX_RANDOM_LENGTH, 1, 0.3, true, Names::Flags).unwrap();
        assert_eq!(longest.opcodes.len(), MAX_RANDOM_LENGTH);
        let err =
            random_program(&c, MAX_RANDOM_LENGTH + 1, 1, 0.3, true, Names::Keywords).unwrap_err();
        assert!(
            err.to_string()
                .starts_with("length must be at most 1000000"),
            "{err}"
        );
        let err = random_program(&c, 5, 1, 1.5, true, Names::Flags).unwrap_err();
        assert!(err.to_string().starts_with("--nothing-ratio"), "{err}");
        assert!(err.to_string().contains("--nothing-ratio 0.3333"), "{err}");
    }

    #[test]
    fn a_played_run_says_what_it_holds() {
        let c = inchworm();
        let p = Program::new(vec![0, 1], true);
        let played = play(
            &c,
            &p,
            0.5,
            Some("jump"),
            &SettingsOptions::default(),
            Names::Flags,
        )
        .unwrap();
        let shown = format!("{played:?}");
        assert!(
            shown.contains("jump") && shown.contains("fitness"),
            "{shown}"
        );
    }
}
