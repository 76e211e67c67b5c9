//! Named changes to a run's settings: the one rule behind `sinew evolve`'s flags, Python's
//! keyword arguments and the web app's evolve form.
//!
//! Each front end reads its own syntax (clap flags, keyword arguments, a JSON object) into
//! [`SettingsOptions`], and [`SettingsOptions::apply`] turns it into settings the same way for
//! all three, so a run started from the browser is the run `sinew evolve` would start with the
//! same options. Terrains are not here: each front end finds terrain files its own way (paths,
//! a server's examples) and sets [`EvolveSettings::terrains`] itself.

use serde::{Deserialize, Serialize};
use sinew_core::{Limit, TaskKind};
use sinew_ga::{ClonePolicy, SelectionKind};

use crate::settings::{EvolveSettings, ForceCaps, Preset, SettingsError};

/// Options on top of base settings (the defaults, or a config file); `None` keeps the base's.
///
/// The names are the long flags of `sinew evolve` with `_` for `-`. As JSON (the web app):
///
/// ```json
/// {"task": "walk", "population": 100, "generations": 50, "seconds": 5, "seed": 1,
///  "max_tilt": "60", "effort": 0.1, "selection": "roulette"}
/// ```
///
/// A `preset` ([`Preset`], `{"preset": "paper"}`) puts its options
/// ([`Preset::options`]) under the others: every option given beside it wins.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SettingsOptions {
    /// A named set of options under the others: `default` (none) or `paper`
    /// (the paper's model, [`Preset::options`]). Default `default`.
    pub preset: Option<String>,
    /// The task: `walk`, `jump` or `climb`. Default walk.
    pub task: Option<String>,
    /// Programs per generation over all islands, `>= 2`. Default 480. A population too
    /// small for the base's elitism lowers elitism to half the population.
    pub population: Option<usize>,
    /// Generations to evaluate, `>= 1` (the first is generation 0). Default 50.
    pub generations: Option<u32>,
    /// Stop as soon as a best fitness reaches this. Default none. (`target`,
    /// the older name, is read too.)
    #[serde(alias = "target")]
    pub target_fitness: Option<f64>,
    /// Simulated seconds of one evaluation, `(0, 3600]`. Default: the task's.
    pub seconds: Option<f64>,
    /// The upright gate in degrees, or `off`. Default: the task's.
    pub max_tilt: Option<String>,
    /// Walk's Froude limit, or `off`. Default: the task's.
    pub max_froude: Option<String>,
    /// Walk: `true` counts distance covered in flight. Default false.
    pub count_flight: Option<bool>,
    /// The effort weight, `>= 0`. Default: the task's.
    pub effort: Option<f64>,
    /// The speed target, m/s, `> 0`. Default none.
    pub target_speed: Option<f64>,
    /// Walk and climb: `on` scores the gait the body settles into (the loop
    /// closure; the default), `off` the whole playback.
    pub steady: Option<String>,
    /// The run's seed, any `u64`. Default 1.
    pub seed: Option<u64>,
    /// Worker threads, 0 = one per core; never changes the result. Default 0.
    pub threads: Option<usize>,
    /// Crossover probability per pair, `[0, 1]`.
    pub crossover: Option<f64>,
    /// Probability of each of the four mutations, `[0, 1]`: per child, or per op-code with
    /// `ga.mutation.per = "opcode"` in the base settings.
    pub mutation: Option<f64>,
    /// What to do with a child identical to a parent: `mutate` it until it differs (the
    /// default) or `keep` it (the paper's GA).
    pub clones: Option<String>,
    /// Parent selection: `roulette`, `tournament` or `rank`.
    pub selection: Option<String>,
    /// Best programs copied unchanged into the next generation, `< population`.
    pub elitism: Option<usize>,
    /// Islands bred apart, `>= 1` (`ga.islands`). Default: one per 60
    /// programs of the population, at least 1 (8 at the default 480;
    /// `sinew_ga::GaConfig::default_islands`).
    pub islands: Option<usize>,
    /// Which crossover: `aligned` (both parents cut at the same index, the
    /// default) or `one-point` (each cut at its own point, the paper's)
    /// (`ga.crossover_kind`).
    pub crossover_kind: Option<String>,
    /// `on`: the last island climbs from the generation's best by edits that
    /// keep the timing of the rest of the program (`ga.local_search`; needs
    /// 2 islands or more); `off` (the default): every island breeds.
    pub local_search: Option<String>,
    /// With several terrains: `mean` or `min` of their fitness.
    pub terrain_score: Option<String>,
    /// Every muscle's contraction time, s, `0..=60`, replacing the creature's. Default: the
    /// creature's own.
    pub contraction_time: Option<f64>,
    /// `off` removes every force cap of the creature; `creature` keeps them. Default
    /// `creature`.
    pub force_caps: Option<String>,
}

impl Preset {
    /// The options this preset stands for, for `task` (the walk-only
    /// settings are left out of other tasks, which refuse them).
    ///
    /// `paper`, each row of `docs/paper.md` whose paper's behaviour is a
    /// setting: `contraction_time = 0` (1) and `force_caps = off` (2), the
    /// paper's instant, uncapped muscles; `max_tilt = off` (3);
    /// `max_froude = off`, `count_flight = true` (walk) and `effort = 0`
    /// (4); `elitism = 0` (7); `selection = roulette` (14, with the default
    /// linear scaling: the paper says nothing of scaling, and GALib, which
    /// it used, scales linearly by default); `crossover = 0.9` and `clones =
    /// keep` (15); one population (`islands = 1`) crossed at one point each
    /// (`crossover_kind = one-point`) (16). What the paper leaves open
    /// (population, generations, evaluation time, mutation rates) keeps
    /// sinew's defaults.
    #[must_use]
    pub fn options(self, task: TaskKind) -> SettingsOptions {
        match self {
            Self::Default => SettingsOptions::default(),
            Self::Paper => {
                let walk = task == TaskKind::Walk;
                SettingsOptions {
                    // The paper scores the whole playback; a jump has no loop to close.
                    steady: (task != TaskKind::Jump).then(|| "off".to_owned()),
                    contraction_time: Some(0.0),
                    force_caps: Some("off".to_owned()),
                    max_tilt: Some("off".to_owned()),
                    max_froude: walk.then(|| "off".to_owned()),
                    count_flight: walk.then_some(true),
                    effort: Some(0.0),
                    elitism: Some(0),
                    selection: Some("roulette".to_owned()),
                    crossover: Some(0.9),
                    clones: Some("keep".to_owned()),
                    islands: Some(1),
                    crossover_kind: Some("one-point".to_owned()),
                    ..SettingsOptions::default()
                }
            }
        }
    }
}

/// Puts `preset`'s options for `settings.task` into `settings`, and records the preset.
pub(crate) fn apply_preset(
    preset: Preset,
    settings: &mut EvolveSettings,
) -> Result<(), OptionError> {
    preset.options(settings.task).apply_fields(settings)?;
    settings.preset = Some(preset);
    Ok(())
}

/// An option whose value cannot be a setting.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{option}: {problem}")]
pub struct OptionError {
    /// The option's name as in [`SettingsOptions`] (`generations`, `max_tilt`).
    pub option: &'static str,
    /// What is wrong with its value.
    pub problem: String,
    /// An example of a good value; empty when `problem` already says what is allowed.
    pub help: String,
}

impl OptionError {
    fn new(option: &'static str, problem: impl Into<String>, help: impl Into<String>) -> Self {
        Self {
            option,
            problem: problem.into(),
            help: help.into(),
        }
    }
}

impl SettingsOptions {
    /// Puts every option given into `settings`, in a fixed order (elitism after population),
    /// then validates the result.
    ///
    /// # Errors
    /// [`ApplyError::Option`] for a value no setting can take (an unknown task, 0 generations,
    /// a tilt gate that is neither a number nor `off`); [`ApplyError::Settings`] when the
    /// settings that result are out of range.
    pub fn apply(&self, settings: &mut EvolveSettings) -> Result<(), ApplyError> {
        self.apply_unvalidated(settings)?;
        settings
            .validate()
            .map_err(|e| match self.blame_option(&e) {
                Some(option) => ApplyError::Option(option),
                None => ApplyError::Settings(e),
            })
    }

    /// A settings problem as the problem of the option the user gave, so
    /// that a front end names its own flag or keyword (`--population`), not
    /// the setting it sets (`population_size`): `None` when the setting came
    /// from the base (a config file) instead.
    ///
    /// The problem names the option in backticks (`` `population` must be
    /// >= 2, got 0 ``) for the front end to replace.
    fn blame_option(&self, e: &SettingsError) -> Option<OptionError> {
        // Each option, whether it was given, and how the messages of the
        // settings it sets name them (GA fields in backticks, the run's own
        // settings as a sentence's subject).
        let given: [(&'static str, bool, &[&str]); 15] = [
            (
                "population",
                self.population.is_some(),
                &["`population_size`"],
            ),
            (
                "generations",
                self.generations.is_some(),
                &["`termination.generations`"],
            ),
            (
                "target_fitness",
                self.target_fitness.is_some(),
                &["`termination.target_fitness`"],
            ),
            ("crossover", self.crossover.is_some(), &["`crossover_rate`"]),
            (
                "mutation",
                self.mutation.is_some(),
                &[
                    "`mutation.insert`",
                    "`mutation.remove`",
                    "`mutation.replace`",
                    "`mutation.swap`",
                ],
            ),
            ("elitism", self.elitism.is_some(), &["`elitism`"]),
            ("islands", self.islands.is_some(), &["`islands`"]),
            (
                "local_search",
                self.local_search.is_some(),
                &["`local_search`"],
            ),
            ("seconds", self.seconds.is_some(), &["seconds is"]),
            ("max_tilt", self.max_tilt.is_some(), &["max_tilt is"]),
            ("max_froude", self.max_froude.is_some(), &["max_froude is"]),
            ("effort", self.effort.is_some(), &["effort is"]),
            (
                "target_speed",
                self.target_speed.is_some(),
                &["target_speed is"],
            ),
            (
                "contraction_time",
                self.contraction_time.is_some(),
                &["contraction_time is"],
            ),
            ("threads", self.threads.is_some(), &["threads is"]),
        ];
        let message = e.to_string();
        // The setting the message is about (its subject), else one it names
        // (`--islands 100` makes every island smaller than `elitism`).
        let about = |option: &(&'static str, bool, &[&str]), whole: bool| {
            let &(option, was_given, names) = option;
            let name = names.iter().find(|n| {
                if whole {
                    message.contains(*n)
                } else {
                    message.starts_with(*n)
                }
            })?;
            was_given.then(|| {
                let subject = name
                    .strip_suffix(" is")
                    .map_or_else(|| format!("`{option}`"), |_| format!("`{option}` is"));
                // The message says the allowed values: no example to add.
                OptionError::new(option, message.replacen(name, &subject, 1), "")
            })
        };
        given
            .iter()
            .find_map(|o| about(o, false))
            .or_else(|| given.iter().find_map(|o| about(o, true)))
    }

    fn apply_unvalidated(&self, s: &mut EvolveSettings) -> Result<(), OptionError> {
        let Some(name) = &self.preset else {
            return self.apply_fields(s);
        };
        let preset = name.parse::<Preset>().map_err(|e| {
            OptionError::new(
                "preset",
                e,
                "default (sinew's own settings) or paper (the paper's model, docs/paper.md)",
            )
        })?;
        // The task first: the preset's walk-only options depend on it.
        let task = match &self.task {
            Some(task) => task
                .parse::<TaskKind>()
                .map_err(|e| OptionError::new("task", e.to_string(), "walk, jump or climb"))?,
            None => s.task,
        };
        self.over(preset.options(task)).apply_fields(s)?;
        // `default` changes nothing, its name included (a run stores `default` when it names none).
        if preset != Preset::Default {
            s.preset = Some(preset);
        }
        Ok(())
    }

    /// These options with `base`'s filling every one not given.
    fn over(&self, base: Self) -> Self {
        macro_rules! or {
            ($($field:ident),*) => {
                Self { $($field: self.$field.clone().or(base.$field)),* }
            };
        }
        or!(
            preset,
            task,
            population,
            generations,
            target_fitness,
            seconds,
            max_tilt,
            max_froude,
            count_flight,
            effort,
            target_speed,
            steady,
            seed,
            threads,
            crossover,
            mutation,
            clones,
            selection,
            elitism,
            islands,
            crossover_kind,
            local_search,
            terrain_score,
            contraction_time,
            force_caps
        )
    }

    fn apply_fields(&self, s: &mut EvolveSettings) -> Result<(), OptionError> {
        if let Some(task) = &self.task {
            s.task = task
                .parse::<TaskKind>()
                .map_err(|e| OptionError::new("task", e.to_string(), "walk, jump or climb"))?;
        }
        if let Some(n) = self.population {
            s.ga.population_size = n;
            if s.ga.elitism >= n && n >= 2 {
                // Keep the default elitism valid for tiny populations.
                s.ga.elitism = n / 2;
            }
        }
        if let Some(g) = self.generations {
            if g == 0 {
                return Err(OptionError::new(
                    "generations",
                    "0 generations, but at least one generation must be evaluated",
                    "for example 50",
                ));
            }
            s.ga.termination.generations = Some(g);
        }
        if let Some(t) = self.target_fitness {
            s.ga.termination.target_fitness = Some(t);
        }
        if let Some(sec) = self.seconds {
            s.seconds = Some(sec);
        }
        if let Some(gate) = &self.max_tilt {
            s.max_tilt = Some(limit(
                gate,
                "max_tilt",
                "for example 60, or off for wheels and rollers",
            )?);
        }
        if let Some(froude) = &self.max_froude {
            s.max_froude = Some(limit(
                froude,
                "max_froude",
                "for example 0.5, or off for runners",
            )?);
        }
        if self.count_flight == Some(true) {
            s.count_flight = Some(true);
        }
        if let Some(w) = self.effort {
            s.effort = Some(w);
        }
        if let Some(v) = self.target_speed {
            s.target_speed = Some(v);
        }
        if let Some(word) = &self.steady {
            s.steady = Some(match word.trim() {
                "on" | "true" => true,
                "off" | "false" => false,
                other => {
                    return Err(OptionError::new(
                        "steady",
                        format!("`{other}` is neither `on` nor `off`"),
                        "on (score the gait the body settles into; the default) or off (the whole playback)",
                    ));
                }
            });
        }
        if let Some(seed) = self.seed {
            s.seed = seed;
        }
        if let Some(t) = self.threads {
            s.threads = t;
        }
        if let Some(p) = self.crossover {
            s.ga.crossover_rate = p;
        }
        if let Some(p) = self.mutation {
            s.ga.mutation.insert = p;
            s.ga.mutation.remove = p;
            s.ga.mutation.replace = p;
            s.ga.mutation.swap = p;
        }
        if let Some(policy) = &self.clones {
            s.ga.clones = Some(policy.parse::<ClonePolicy>().map_err(|e| {
                OptionError::new("clones", e.to_string(), "mutate (the default) or keep")
            })?);
        }
        if let Some(sel) = &self.selection {
            s.ga.selection = sel.parse::<SelectionKind>().map_err(|e| {
                OptionError::new("selection", e.to_string(), "roulette, tournament or rank")
            })?;
        }
        if let Some(k) = self.elitism {
            s.ga.elitism = k;
        }
        if let Some(n) = self.islands {
            s.ga.islands = Some(n);
        }
        if let Some(kind) = &self.crossover_kind {
            s.ga.crossover_kind = Some(kind.parse().map_err(|e: String| {
                OptionError::new(
                    "crossover_kind",
                    e,
                    "aligned (the default) or one-point (the paper's)",
                )
            })?);
        }
        if let Some(word) = &self.local_search {
            s.ga.local_search = Some(match word.trim() {
                "on" | "true" => true,
                "off" | "false" => false,
                other => {
                    return Err(OptionError::new(
                        "local_search",
                        format!("`{other}` is neither `on` nor `off`"),
                        "on (the last island climbs from the best; needs 2 islands or more) or off (the default)",
                    ));
                }
            });
        }
        if let Some(rule) = &self.terrain_score {
            s.terrain_score = rule
                .parse()
                .map_err(|e: String| OptionError::new("terrain_score", e, "mean or min"))?;
        }
        if let Some(t) = self.contraction_time {
            s.contraction_time = Some(t);
        }
        if let Some(caps) = &self.force_caps {
            s.force_caps =
                Some(caps.parse::<ForceCaps>().map_err(|e| {
                    OptionError::new("force_caps", e, "creature (the default) or off")
                })?);
        }
        Ok(())
    }

    /// `true` when any scoring option (gate, Froude, flight, effort, speed target) is given.
    #[must_use]
    pub fn sets_scoring(&self) -> bool {
        self.max_tilt.is_some()
            || self.max_froude.is_some()
            || self.count_flight == Some(true)
            || self.effort.is_some()
            || self.target_speed.is_some()
            || self.steady.is_some()
    }
}

fn limit(text: &str, option: &'static str, example: &str) -> Result<Limit, OptionError> {
    text.parse()
        .map_err(|e: sinew_core::BadLimit| OptionError::new(option, e.to_string(), example))
}

/// Why options could not become settings.
#[derive(Debug, thiserror::Error)]
pub enum ApplyError {
    /// One option's value is not a setting at all.
    #[error(transparent)]
    Option(#[from] OptionError),
    /// The settings that result are out of range.
    #[error(transparent)]
    Settings(#[from] SettingsError),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn options_become_settings() {
        let options = SettingsOptions {
            task: Some("jump".to_owned()),
            population: Some(4),
            generations: Some(3),
            seed: Some(9),
            max_tilt: Some("off".to_owned()),
            ..SettingsOptions::default()
        };
        let mut s = EvolveSettings::default();
        options.apply(&mut s).expect("valid");
        assert_eq!(s.task, TaskKind::Jump);
        assert_eq!(s.ga.population_size, 4);
        assert_eq!(s.ga.elitism, 2, "elitism lowered to half a tiny population");
        assert_eq!(s.ga.termination.generations, Some(3));
        assert_eq!(s.seed, 9);
        assert_eq!(s.max_tilt, Some(Limit::Off));
    }

    #[test]
    fn bad_values_name_their_option() {
        let bad = |o: SettingsOptions| {
            let mut s = EvolveSettings::default();
            o.apply(&mut s).expect_err("invalid").to_string()
        };
        let e = bad(SettingsOptions {
            generations: Some(0),
            ..SettingsOptions::default()
        });
        assert!(e.starts_with("generations: 0 generations"), "{e}");
        let e = bad(SettingsOptions {
            task: Some("swim".to_owned()),
            ..SettingsOptions::default()
        });
        assert!(e.starts_with("task: "), "{e}");
        let e = bad(SettingsOptions {
            seconds: Some(-1.0),
            ..SettingsOptions::default()
        });
        assert!(e.contains("`seconds` is -1"), "{e}");
        // A setting out of range is the problem of the option that set it.
        let e = bad(SettingsOptions {
            population: Some(1),
            ..SettingsOptions::default()
        });
        assert!(
            e.starts_with("population: `population` must be >= 2"),
            "{e}"
        );
        let e = bad(SettingsOptions {
            mutation: Some(2.0),
            ..SettingsOptions::default()
        });
        assert!(
            e.starts_with("mutation: `mutation` must be in 0..=1"),
            "{e}"
        );
        // The same setting from the base (a config file) keeps its own name.
        let mut s = EvolveSettings::default();
        s.ga.population_size = 1;
        let e = SettingsOptions::default()
            .apply(&mut s)
            .expect_err("invalid")
            .to_string();
        assert!(e.starts_with("`population_size` must be >= 2"), "{e}");
        let e = bad(SettingsOptions {
            clones: Some("sometimes".to_owned()),
            ..SettingsOptions::default()
        });
        assert!(
            e.starts_with("clones: unknown `clones` \"sometimes\""),
            "{e}"
        );
    }

    #[test]
    fn the_web_form_may_keep_clones() {
        let options: SettingsOptions =
            serde_json::from_str(r#"{"clones": "keep", "crossover": 0.9}"#).expect("valid JSON");
        let mut s = EvolveSettings::default();
        options.apply(&mut s).expect("valid");
        assert_eq!(s.ga.clones, Some(ClonePolicy::Keep));
        assert_eq!(s.ga.crossover_rate, 0.9);
    }

    fn paper(options: SettingsOptions) -> EvolveSettings {
        let mut s = EvolveSettings::default();
        SettingsOptions {
            preset: Some("paper".to_owned()),
            ..options
        }
        .apply(&mut s)
        .expect("valid");
        s
    }

    /// The paper's settings of a walk, written out by hand, as `docs/paper.md` lists them.
    fn the_papers_walk() -> EvolveSettings {
        let mut s = EvolveSettings {
            preset: Some(Preset::Paper),
            contraction_time: Some(0.0),
            force_caps: Some(ForceCaps::Off),
            max_tilt: Some(Limit::Off),
            max_froude: Some(Limit::Off),
            count_flight: Some(true),
            effort: Some(0.0),
            steady: Some(false),
            ..EvolveSettings::default()
        };
        s.ga.elitism = 0;
        s.ga.selection = SelectionKind::Roulette;
        s.ga.crossover_rate = 0.9;
        s.ga.clones = Some(ClonePolicy::Keep);
        s.ga.islands = Some(1);
        s.ga.crossover_kind = Some(sinew_ga::CrossoverKind::OnePoint);
        s
    }

    #[test]
    fn the_paper_preset_is_the_papers_settings_and_nothing_else() {
        // Every field compared: the preset changes these and no other.
        assert_eq!(paper(SettingsOptions::default()), the_papers_walk());
        // Linear scaling and the per-child mutation rates stay (the paper is silent).
        let s = paper(SettingsOptions::default());
        assert_eq!(s.ga.scaling, sinew_ga::ScalingKind::Linear);
        assert_eq!(s.ga.mutation, sinew_ga::GaConfig::default().mutation);
        // A jump has no Froude limit or flight rule: the preset leaves them out.
        let jump = paper(SettingsOptions {
            task: Some("jump".to_owned()),
            ..SettingsOptions::default()
        });
        assert_eq!(jump.count_flight, None);
        assert_eq!(jump.max_froude, None);
        assert_eq!(jump.scoring(), sinew_core::Scoring::PAPER);
        assert_eq!(jump.contraction_time, Some(0.0));
        // `default` is sinew's own settings.
        let mut s = EvolveSettings::default();
        SettingsOptions {
            preset: Some("default".to_owned()),
            ..SettingsOptions::default()
        }
        .apply(&mut s)
        .expect("valid");
        assert_eq!(s, EvolveSettings::default());
        assert_eq!(s.resolved().preset, Some(Preset::Default));
    }

    #[test]
    fn options_given_beside_the_preset_win() {
        let s = paper(SettingsOptions {
            crossover: Some(0.8),
            max_tilt: Some("45".to_owned()),
            selection: Some("tournament".to_owned()),
            contraction_time: Some(0.05),
            force_caps: Some("creature".to_owned()),
            elitism: Some(1),
            ..SettingsOptions::default()
        });
        let mut want = the_papers_walk();
        want.ga.crossover_rate = 0.8;
        want.max_tilt = Some(Limit::At(45.0));
        want.ga.selection = SelectionKind::Tournament;
        want.contraction_time = Some(0.05);
        want.force_caps = Some(ForceCaps::Creature);
        want.ga.elitism = 1;
        assert_eq!(s, want);
        // Over a config file, the preset sets its keys and keeps the file's others.
        let mut base = EvolveSettings::from_toml(
            "seed = 7
[ga]
crossover_rate = 0.6
",
        )
        .expect("valid");
        SettingsOptions {
            preset: Some("paper".to_owned()),
            ..SettingsOptions::default()
        }
        .apply(&mut base)
        .expect("valid");
        assert_eq!(base.seed, 7);
        assert_eq!(base.ga.crossover_rate, 0.9);
    }

    #[test]
    fn a_config_file_naming_the_preset_gets_it_under_its_own_keys() {
        let s = EvolveSettings::from_toml("preset = \"paper\"\n[ga]\ncrossover_rate = 0.8\n")
            .expect("valid");
        let mut want = the_papers_walk();
        want.ga.crossover_rate = 0.8;
        assert_eq!(s, want);
        let jump =
            EvolveSettings::from_toml("preset = \"paper\"\ntask = \"jump\"\n").expect("valid");
        assert_eq!(jump.count_flight, None);
        jump.validate().expect("a paper jump is valid");
        // Stored settings read back as they were, preset and all.
        let stored = the_papers_walk().resolved();
        let text = toml::to_string(&stored).expect("serializes");
        assert_eq!(
            EvolveSettings::from_toml(&text).expect("reads back"),
            stored
        );
        let e = EvolveSettings::from_toml("preset = \"papr\"\n").expect_err("unknown preset");
        assert!(e.to_string().contains("papr"), "{e}");
    }

    #[test]
    fn an_unknown_preset_names_the_option_and_the_presets() {
        let mut s = EvolveSettings::default();
        let e = SettingsOptions {
            preset: Some("galib".to_owned()),
            ..SettingsOptions::default()
        }
        .apply(&mut s)
        .expect_err("unknown");
        let ApplyError::Option(o) = &e else {
            panic!("{e}")
        };
        assert_eq!(o.option, "preset");
        assert_eq!(
            o.problem,
            "unknown preset `galib`: use `default` or `paper`"
        );
        assert!(o.help.contains("paper"), "{}", o.help);
        let e = bad_force_caps();
        assert!(
            e.starts_with("force_caps: unknown force caps `some`"),
            "{e}"
        );
    }

    fn bad_force_caps() -> String {
        let mut s = EvolveSettings::default();
        SettingsOptions {
            force_caps: Some("some".to_owned()),
            ..SettingsOptions::default()
        }
        .apply(&mut s)
        .expect_err("unknown")
        .to_string()
    }

    #[test]
    fn unknown_json_options_are_refused() {
        let e = serde_json::from_str::<SettingsOptions>(r#"{"populaton": 5}"#)
            .expect_err("typo refused");
        assert!(e.to_string().contains("unknown field `populaton`"), "{e}");
    }
}
