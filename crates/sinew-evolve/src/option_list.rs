//! The one list of run options: each field of [`SettingsOptions`] with the
//! kind of value it takes and the calls that take it, so that the CLI's
//! `--resume` conflicts, Python's keywords and stub, and the web app's evolve
//! form are all derived from here.
//!
//! A test ties [`SettingsOptions::LIST`] to the struct's serde fields, name by
//! name and in order, so an option added to the struct and not here (or here
//! and not there) fails the build's tests, not a user.

use serde::Serialize;
use sinew_core::Limit;

use crate::options::SettingsOptions;
use crate::settings::EvolveSettings;

/// Which calls take an option, from the narrowest.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum OptionScope {
    /// How one playback is scored (the upright gate, the Froude limit,
    /// flight, effort, the speed target, steady): `sinew run` and Python's
    /// `run` take these beside the task and the seconds.
    Scoring,
    /// The rest of what one evaluation is (the task, its seconds, the
    /// muscles, several terrains' score): Python's `evaluate` and
    /// `TaskEvaluator` take these and the scoring ones.
    Task,
    /// The search: population, budget, seed and the GA. A run's alone.
    Search,
    /// How a run is computed (worker threads), never what it computes.
    Machine,
}

/// The kind of value an option takes, as a front end should ask for it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum OptionValue {
    /// A whole number, `>= 0`.
    Integer,
    /// Any finite number (its range is checked by the settings).
    Number,
    /// A number, or `off` for no limit ([`Limit`]).
    Limit,
    /// On when given (`--count-flight`, `count_flight=True`).
    Switch,
    /// One of `choices`, the first of which is the default unless the option's
    /// default depends on the settings under it.
    Choice {
        /// Every value the option takes.
        choices: &'static [&'static str],
    },
}

/// One option of [`SettingsOptions`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct OptionSpec {
    /// The field's name: the keyword (Python), the JSON key (the web app),
    /// and, with `-` for `_`, the long flag of `sinew evolve`.
    pub name: &'static str,
    /// Older names still read (`target` for `target_fitness`); the
    /// current name is the one to write.
    pub aliases: &'static [&'static str],
    /// Which calls take it.
    pub scope: OptionScope,
    /// What it takes.
    pub value: OptionValue,
    /// A short label for a form (`Upright gate`).
    pub label: &'static str,
    /// Its unit or form of value for a form (`° or off`); empty when none.
    pub unit: &'static str,
    /// One line saying what it does.
    pub summary: &'static str,
}

impl OptionSpec {
    /// The long flag of `sinew evolve` that gives it (`--max-tilt`).
    #[must_use]
    pub fn flag(&self) -> String {
        format!("--{}", self.name.replace('_', "-"))
    }

    /// `true` when `--resume` may take it: `generations` (to extend the run)
    /// and what never changes a result (threads). Every other option would
    /// make the resumed run another run, so `--resume` refuses it.
    #[must_use]
    pub fn resume_takes(&self) -> bool {
        self.scope == OptionScope::Machine || self.name == "generations"
    }

    /// `true` when a call that takes options of `scope` takes this one
    /// (`Task` takes `Task` and `Scoring` options; `Search` takes all but
    /// `Machine`; `Machine` takes all).
    #[must_use]
    pub fn within(&self, scope: OptionScope) -> bool {
        self.scope as u8 <= scope as u8
    }
}

const fn spec(
    name: &'static str,
    scope: OptionScope,
    value: OptionValue,
    label: &'static str,
    unit: &'static str,
    summary: &'static str,
) -> OptionSpec {
    OptionSpec {
        name,
        aliases: &[],
        scope,
        value,
        label,
        unit,
        summary,
    }
}

const fn choice(choices: &'static [&'static str]) -> OptionValue {
    OptionValue::Choice { choices }
}

impl SettingsOptions {
    /// Every option, in the struct's order. See the module's doc.
    pub const LIST: &'static [OptionSpec] = {
        use OptionScope::{Machine, Scoring, Search, Task};
        use OptionValue::{Integer, Limit, Number, Switch};
        &[
            spec(
                "preset",
                Task,
                choice(&["default", "paper"]),
                "Preset",
                "",
                "paper: the paper's model (docs/paper.md), under every other option given",
            ),
            spec(
                "task",
                Task,
                choice(&["walk", "jump", "climb"]),
                "Task",
                "",
                "what the creature is scored on",
            ),
            spec(
                "population",
                Search,
                Integer,
                "Population",
                "programs",
                "programs per generation over all islands (>= 2)",
            ),
            spec(
                "generations",
                Search,
                Integer,
                "Generations",
                "",
                "counting the random first one (>= 1)",
            ),
            OptionSpec {
                aliases: &["target"],
                ..spec(
                    "target_fitness",
                    Search,
                    Number,
                    "Target fitness",
                    "",
                    "stop early once the best fitness reaches this (blank: none)",
                )
            },
            spec(
                "seconds",
                Task,
                Number,
                "Seconds",
                "s",
                "simulated time of one evaluation",
            ),
            spec(
                "max_tilt",
                Scoring,
                Limit,
                "Upright gate",
                "° or off",
                "the playback ends when the body tilts past this",
            ),
            spec(
                "max_froude",
                Scoring,
                Limit,
                "Froude limit",
                "or off",
                "walk: no distance earned faster than this",
            ),
            spec(
                "count_flight",
                Scoring,
                Switch,
                "Count flight",
                "walk",
                "count the distance covered in flight (for hoppers and runners)",
            ),
            spec(
                "effort",
                Scoring,
                Number,
                "Effort weight",
                "",
                "fitness lost per metre of muscle work per body weight",
            ),
            spec(
                "target_speed",
                Scoring,
                Number,
                "Speed target",
                "m/s",
                "progress beyond it earns nothing (blank: none)",
            ),
            spec(
                "steady",
                Scoring,
                choice(&["on", "off"]),
                "Steady gait",
                "",
                "walk and climb: on scores the gait the body settles into, off the whole playback",
            ),
            spec(
                "seed",
                Search,
                Integer,
                "Seed",
                "",
                "the same seed gives the same run",
            ),
            spec(
                "threads",
                Machine,
                Integer,
                "Threads",
                "0: one per core",
                "worker threads; never changes the result",
            ),
            spec(
                "crossover",
                Search,
                Number,
                "Crossover",
                "0..1",
                "crossover probability per pair",
            ),
            spec(
                "mutation",
                Search,
                Number,
                "Mutation",
                "0..1",
                "probability of each of the four mutations per child (sets all four)",
            ),
            spec(
                "clones",
                Search,
                choice(&["mutate", "keep"]),
                "Clones",
                "",
                "a child identical to a parent: mutate it until it differs, or keep it",
            ),
            spec(
                "selection",
                Search,
                choice(&["tournament", "roulette", "rank"]),
                "Selection",
                "",
                "how parents are chosen",
            ),
            spec(
                "elitism",
                Search,
                Integer,
                "Elitism",
                "programs",
                "best programs copied unchanged into the next generation",
            ),
            spec(
                "islands",
                Search,
                Integer,
                "Islands",
                "",
                "populations bred apart, their best migrating (>= 1)",
            ),
            spec(
                "crossover_kind",
                Search,
                choice(&["aligned", "one-point"]),
                "Crossover kind",
                "",
                "aligned: both parents cut at the same index; one-point: each at its own (the paper's)",
            ),
            spec(
                "local_search",
                Search,
                choice(&["on", "off"]),
                "Local search",
                "",
                "on: the last island climbs from the best by edits that keep the timing (2 islands or more; default off)",
            ),
            spec(
                "terrain_score",
                Task,
                choice(&["mean", "min"]),
                "Several terrains",
                "",
                "a program's fitness: the mean over the terrains, or its worst",
            ),
            spec(
                "contraction_time",
                Task,
                Number,
                "Contraction time",
                "s",
                "every muscle's time to reach its new length, replacing the creature's (0: instant)",
            ),
            spec(
                "force_caps",
                Task,
                choice(&["creature", "off"]),
                "Force caps",
                "",
                "creature keeps the creature's muscle force caps; off removes them",
            ),
        ]
    };

    /// The option named `name` (or one of its older names), if there is one.
    #[must_use]
    pub fn spec(name: &str) -> Option<&'static OptionSpec> {
        Self::LIST
            .iter()
            .find(|o| o.name == name || o.aliases.contains(&name))
    }

    /// Every option's value in `settings` (resolved: a default shows as the
    /// value it stands for), so that applying them to the defaults gives the
    /// same run (`force_caps` is named even when the settings leave it to the
    /// default). `None` where the settings have none (no speed target), and
    /// for `mutation` unless the four mutation rates are equal; never
    /// `threads`, which is not part of a run.
    #[must_use]
    pub fn of(settings: &EvolveSettings) -> Self {
        let s = settings.resolved();
        let limit = |l: Option<Limit>| {
            l.map(|l| match l {
                Limit::Off => "off".to_owned(),
                Limit::At(v) => v.to_string(),
            })
        };
        let m = &s.ga.mutation;
        let one_rate = m.insert == m.remove && m.insert == m.replace && m.insert == m.swap;
        Self {
            preset: s.preset.map(|p| p.name().to_owned()),
            task: Some(s.task.name().to_owned()),
            population: Some(s.ga.population_size),
            generations: s.ga.termination.generations,
            target_fitness: s.ga.termination.target_fitness,
            seconds: s.seconds,
            max_tilt: limit(s.max_tilt),
            max_froude: limit(s.max_froude),
            count_flight: s.count_flight,
            effort: s.effort,
            target_speed: s.target_speed,
            steady: s.steady.map(|on| if on { "on" } else { "off" }.to_owned()),
            seed: Some(s.seed),
            threads: None,
            crossover: Some(s.ga.crossover_rate),
            mutation: one_rate.then_some(m.insert),
            clones: s.ga.clones.map(|c| c.name().to_owned()),
            selection: Some(s.ga.selection.name().to_owned()),
            elitism: Some(s.ga.elitism),
            islands: s.ga.islands,
            crossover_kind: s.ga.crossover_kind.map(|k| k.name().to_owned()),
            local_search: s
                .ga
                .local_search
                .map(|on| if on { "on" } else { "off" }.to_owned()),
            terrain_score: Some(s.terrain_score.name().to_owned()),
            contraction_time: s.contraction_time,
            force_caps: Some(s.force_caps.unwrap_or_default().name().to_owned()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// serde's own list of `SettingsOptions`' fields, aliases included.
    fn serde_fields() -> &'static [&'static str] {
        serde_aux::serde_introspection::serde_introspect::<SettingsOptions>()
    }

    #[test]
    fn the_list_is_the_structs_fields_in_order() {
        // serde lists an alias just before its field.
        let listed: Vec<&str> = SettingsOptions::LIST
            .iter()
            .flat_map(|o| o.aliases.iter().copied().chain([o.name]))
            .collect();
        assert_eq!(listed, serde_fields());
    }

    fn apply(options: &SettingsOptions) -> Result<EvolveSettings, crate::ApplyError> {
        let mut s = EvolveSettings::default();
        options.apply(&mut s).map(|()| s)
    }

    fn with(name: &str, value: serde_json::Value) -> SettingsOptions {
        serde_json::from_value(serde_json::json!({ name: value })).expect("a known option")
    }

    #[test]
    fn every_choice_is_taken_and_nothing_else() {
        for o in SettingsOptions::LIST {
            let OptionValue::Choice { choices } = o.value else {
                continue;
            };
            for c in choices {
                // Walk-only options are refused by other tasks, so a choice is
                // tried with the task that takes it.
                let mut opts = with(o.name, (*c).into());
                if o.name == "task" {
                    opts.task = Some((*c).to_owned());
                }
                assert!(apply(&opts).is_ok(), "{} = {c} is refused", o.name);
            }
            let err = apply(&with(o.name, "nonsense".into())).expect_err(o.name);
            assert!(err.to_string().contains(o.name), "{}: {err}", o.name);
        }
    }

    #[test]
    fn each_kind_of_value_is_what_serde_reads() {
        for o in SettingsOptions::LIST {
            let value = match o.value {
                OptionValue::Integer => serde_json::json!(3),
                OptionValue::Number => serde_json::json!(0.5),
                OptionValue::Limit => serde_json::json!("off"),
                OptionValue::Switch => serde_json::json!(true),
                OptionValue::Choice { choices } => serde_json::json!(choices[0]),
            };
            let read: Result<SettingsOptions, _> =
                serde_json::from_value(serde_json::json!({ o.name: value }));
            assert!(read.is_ok(), "{}: {read:?}", o.name);
            if o.value == OptionValue::Integer {
                let read: Result<SettingsOptions, _> =
                    serde_json::from_value(serde_json::json!({ o.name: 0.5 }));
                assert!(read.is_err(), "{} takes a fraction", o.name);
            }
        }
    }

    #[test]
    fn the_options_of_settings_give_those_settings_back() {
        let paper = apply(&SettingsOptions {
            preset: Some("paper".to_owned()),
            ..SettingsOptions::default()
        })
        .expect("the paper's settings");
        let mixed = apply(&SettingsOptions {
            task: Some("climb".to_owned()),
            population: Some(30),
            target_speed: Some(1.5),
            max_tilt: Some("72.5".to_owned()),
            mutation: Some(0.2),
            ..SettingsOptions::default()
        })
        .expect("valid settings");
        for s in [EvolveSettings::default(), paper, mixed] {
            let options = SettingsOptions::of(&s);
            let mut back = apply(&options).expect("valid settings").resolved();
            let mut s = s.resolved();
            // No force caps setting is the creature's own caps, which `of` names.
            assert!(back.force_caps.is_some());
            s.force_caps.get_or_insert_default();
            back.force_caps.get_or_insert_default();
            assert_eq!(back, s, "{options:?}");
        }
        assert_eq!(
            SettingsOptions::of(&EvolveSettings::default()).mutation,
            None
        );
    }

    #[test]
    fn resume_takes_the_generations_and_the_threads_alone() {
        let taken: Vec<&str> = SettingsOptions::LIST
            .iter()
            .filter(|o| o.resume_takes())
            .map(|o| o.name)
            .collect();
        assert_eq!(taken, ["generations", "threads"]);
    }

    #[test]
    fn scopes_nest() {
        let count = |scope| {
            SettingsOptions::LIST
                .iter()
                .filter(|o| o.within(scope))
                .count()
        };
        let counts = [
            OptionScope::Scoring,
            OptionScope::Task,
            OptionScope::Search,
            OptionScope::Machine,
        ]
        .map(count);
        assert_eq!(counts, [6, 12, 24, 25]);
        assert_eq!(
            SettingsOptions::spec("max_tilt").unwrap().flag(),
            "--max-tilt"
        );
        assert!(SettingsOptions::spec("nonsense").is_none());
        assert_eq!(
            SettingsOptions::spec("target").unwrap().name,
            "target_fitness"
        );
    }
}
