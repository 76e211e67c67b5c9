//! Every setting of an evolution run, with defaults that work on every example creature.

use serde::{Deserialize, Serialize};
use sinew_core::creature::MAX_CONTRACTION_TIME;
use sinew_core::terrain::Terrain;
use sinew_core::{Creature, CreatureError, Limit, Scoring, TaskKind};
use sinew_ga::{GaConfig, GaConfigError};

/// Most threads a run may ask for.
pub const MAX_THREADS: usize = 1024;
/// Longest evaluation time, s.
pub const MAX_SECONDS: f64 = 3600.0;
/// Largest tilt gate, degrees (ten full turns).
pub const MAX_TILT_DEG: f64 = 3600.0;

/// The settings of one run. As TOML (`sinew evolve --config FILE`):
///
/// ```toml
/// preset = "default"   # default | paper: the paper's model, under this file's own keys
/// task = "walk"        # walk | jump | climb
/// seconds = 5.0        # evaluation time; default 5 for walk and climb, 3 for jump
/// max_tilt = 60.0      # upright gate, degrees, or "off"; default 60 (walk, jump), off (climb)
/// max_froude = 0.5     # walk: no distance is earned beyond this Froude number, or "off"
/// count_flight = false # walk: distance covered in flight does not count
/// effort = 0.1         # walk: fitness lost per metre of muscle work per body weight
/// target_speed = 0.5   # m/s; progress beyond it earns nothing (walk, climb)
/// steady = true        # walk, climb: score the gait the body settles into (the loop closure)
/// seed = 1
/// threads = 0          # 0 = one per core; never changes the result
/// contraction_time = 0.0 # every muscle's, s, replacing the creature's; default: the creature's
/// force_caps = "off"   # "off" removes every muscle's cap; default "creature": the creature's
/// terrain_score = "mean" # with several terrains: "mean" or "min" of their fitness
///
/// [ga]
/// population_size = 50
/// selection = "roulette"
/// [ga.termination]
/// generations = 60       # generations 0 to 59
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EvolveSettings {
    /// The preset the run started from (`--preset`): `default` or `paper`
    /// ([`Preset`]). A record: the preset's settings are the other fields,
    /// set by [`SettingsOptions::apply`](crate::SettingsOptions::apply) (or
    /// [`EvolveSettings::from_toml`]), and a run stores it resolved
    /// (`default` when none was named). `None`: a run stored before presets.
    pub preset: Option<Preset>,
    /// What to evolve for. Default `walk`.
    pub task: TaskKind,
    /// Simulated time of one evaluation, s, `(0, 3600]`. Default: the task's (5 s walk, 3 s jump).
    pub seconds: Option<f64>,
    /// The upright gate: degrees `(0, 3600]`, or off. Default: the task's
    /// ([`TaskKind::default_scoring`]: 60° for walk and jump, off for climb).
    pub max_tilt: Option<Limit>,
    /// Walk's Froude limit: `> 0`, or off. Default: the task's (0.5 for walk, off otherwise).
    pub max_froude: Option<Limit>,
    /// Walk: whether distance covered in flight counts. Default: the task's
    /// (`false` for walk: a walk progresses on the ground).
    pub count_flight: Option<bool>,
    /// The effort weight, `>= 0`: fitness lost per metre of muscle work per
    /// body weight. Default: the task's (0.1 for walk, 0 otherwise).
    pub effort: Option<f64>,
    /// The speed target of walk and climb, m/s, `> 0`: progress beyond it
    /// times the time played earns nothing. Default none.
    pub target_speed: Option<f64>,
    /// Walk and climb: score the gait the body settles into, from the loop
    /// closure of the playback's last span ([`Scoring::steady`]). Default:
    /// the task's (`true` for walk and climb). A run stored before this
    /// setting existed has none and resumes without it
    /// ([`EvolveSettings::from_stored_json`]).
    pub steady: Option<bool>,
    /// Every muscle's contraction time, s, `0..=60`, replacing the
    /// creature's `[world] contraction_time` and each muscle's own; 0 is the
    /// paper's instant switch. Default `None`: the creature's own.
    pub contraction_time: Option<f64>,
    /// Whether the creature's force caps (`max_force`, `max_torque`,
    /// `[world] muscle_strength`) apply: `off` removes them all (the
    /// paper's). Default `None`: the creature's own, as `creature`.
    pub force_caps: Option<ForceCaps>,
    /// Seed of the run's one random generator, any `u64`. Default 1.
    pub seed: u64,
    /// Worker threads, `0..=1024`; 0 means one per core. Default 0. The result is the same for every value.
    pub threads: usize,
    /// The grounds every program is evaluated on, in order (`--terrain`):
    /// each replaces the creature's `[[world.terrain]]`. Empty (the
    /// default): the creature's own world only. At most [`MAX_TERRAINS`].
    pub terrains: Vec<TerrainSpec>,
    /// How the fitness on several terrains becomes one. Default `mean`.
    pub terrain_score: TerrainScore,
    /// The genetic algorithm's settings (see `docs/evolution.md`).
    pub ga: GaConfig,
}

/// Most terrains one run may evaluate on.
pub const MAX_TERRAINS: usize = 16;

/// One ground of a run: a terrain file's name and text, kept whole so a
/// stored run resumes on exactly the ground it started on.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TerrainSpec {
    /// The terrain's name (its `name`, else the file's stem; `flat` for the flat floor).
    pub name: String,
    /// The terrain file's TOML text (`[[terrain]]` tables); empty for the flat floor.
    pub toml: String,
}

impl TerrainSpec {
    /// The flat floor: no features.
    #[must_use]
    pub fn flat() -> Self {
        Self {
            name: "flat".to_owned(),
            toml: String::new(),
        }
    }

    /// The terrain this spec describes.
    ///
    /// # Errors
    /// The terrain file's problems, each with its place in `toml`.
    pub fn terrain(&self) -> Result<Terrain, sinew_core::CreatureError> {
        Terrain::from_toml(&self.toml, &self.name)
    }
}

/// A named set of settings (`--preset`, `preset` in Python, the web form and
/// a config file): the preset's settings first, then every option given
/// beside it. What each sets is [`Preset::options`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Preset {
    /// sinew's own defaults: changes nothing.
    #[default]
    Default,
    /// The paper's model: instant muscles, no force caps, no upright gate,
    /// no Froude limit, flight counted, no effort term, roulette selection,
    /// crossover 0.9, clones kept, no elitism (`docs/paper.md`).
    Paper,
}

impl Preset {
    /// Every preset, in `--help` order.
    pub const ALL: [Self; 2] = [Self::Default, Self::Paper];

    /// The name as written in settings and flags: `default` or `paper`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Default => "default",
            Self::Paper => "paper",
        }
    }
}

impl core::fmt::Display for Preset {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

impl core::str::FromStr for Preset {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| format!("unknown preset `{s}`: use `default` or `paper`"))
    }
}

/// Whether a run keeps the creature's force caps.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ForceCaps {
    /// The creature's own caps, if it sets any (the default).
    #[default]
    Creature,
    /// Every muscle uncapped, whatever the creature sets: the paper's.
    Off,
}

impl ForceCaps {
    /// The option's word: `creature` or `off`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Creature => "creature",
            Self::Off => "off",
        }
    }
}

impl core::str::FromStr for ForceCaps {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "creature" => Ok(Self::Creature),
            "off" => Ok(Self::Off),
            other => Err(format!(
                "unknown force caps `{other}`: use `creature` (the creature's own) or `off`"
            )),
        }
    }
}

/// How a program's fitness on several terrains becomes one number.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TerrainScore {
    /// The mean over terrains (in their order): a program is paid for every ground.
    #[default]
    Mean,
    /// The worst terrain's: a program is only as good as on its hardest ground.
    Min,
}

impl TerrainScore {
    /// The name as written in settings: `mean` or `min`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Mean => "mean",
            Self::Min => "min",
        }
    }
}

impl core::str::FromStr for TerrainScore {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "mean" => Ok(Self::Mean),
            "min" => Ok(Self::Min),
            other => Err(format!(
                "unknown terrain score `{other}`: use `mean` or `min`"
            )),
        }
    }
}

impl Default for EvolveSettings {
    fn default() -> Self {
        Self {
            preset: None,
            task: TaskKind::Walk,
            seconds: None,
            max_tilt: None,
            max_froude: None,
            count_flight: None,
            effort: None,
            target_speed: None,
            steady: None,
            contraction_time: None,
            force_caps: None,
            seed: 1,
            threads: 0,
            terrains: Vec::new(),
            terrain_score: TerrainScore::Mean,
            ga: GaConfig::default(),
        }
    }
}

/// A setting outside its range, or a config file that cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum SettingsError {
    /// A GA setting is out of range.
    #[error("{0}")]
    Ga(#[from] GaConfigError),
    /// `seconds` is out of range.
    #[error("seconds is {0}, but it must be greater than 0 and at most {MAX_SECONDS}")]
    Seconds(f64),
    /// `max_tilt` is out of range.
    #[error(
        "max_tilt is {0} degrees, but it must be greater than 0 and at most {MAX_TILT_DEG}, or \"off\""
    )]
    MaxTilt(f64),
    /// `max_froude` is out of range or set for a task other than walk.
    #[error("{0}")]
    MaxFroude(String),
    /// `count_flight` is set for a task other than walk.
    #[error("{0}")]
    CountFlight(String),
    /// `effort` is out of range.
    #[error("effort is {0}, but it must be a finite number, 0 or more")]
    Effort(f64),
    /// `target_speed` is out of range or set for a task that has none.
    #[error("{0}")]
    TargetSpeed(String),
    /// `steady` is set for a task that plays once.
    #[error("{0}")]
    Steady(String),
    /// A terrain is invalid, or there are too many.
    #[error("{0}")]
    Terrain(String),
    /// `contraction_time` is out of range.
    #[error(
        "contraction_time is {0} s, but it must be from 0 to {MAX_CONTRACTION_TIME} s (0: the paper's instant switch)"
    )]
    ContractionTime(f64),
    /// `threads` is out of range.
    #[error("threads is {0}, but it must be from 0 (one per core) to {MAX_THREADS}")]
    Threads(usize),
    /// The config file is not valid TOML or has unknown or mistyped keys.
    #[error("{message}")]
    Parse {
        /// What is wrong, with the key where known.
        message: String,
        /// Byte span in the file.
        span: Option<core::ops::Range<usize>>,
    },
}

impl EvolveSettings {
    /// Reads settings from TOML; missing keys take their defaults.
    ///
    /// # Errors
    /// [`SettingsError::Parse`] for bad TOML, unknown keys or wrong types.
    ///
    /// A file naming a `preset` gets the preset's settings under its own
    /// keys: the preset first, then every key the file gives.
    pub fn from_toml(text: &str) -> Result<Self, SettingsError> {
        let parse = |e: toml::de::Error| SettingsError::Parse {
            message: e.message().trim().to_owned(),
            span: e.span(),
        };
        let given: Self = toml::from_str(text).map_err(parse)?;
        let Some(preset) = given.preset.filter(|p| *p != Preset::Default) else {
            return Ok(given);
        };
        let mut base = Self {
            task: given.task,
            ..Self::default()
        };
        crate::options::apply_preset(preset, &mut base).map_err(|e| SettingsError::Parse {
            message: e.to_string(),
            span: None,
        })?;
        let unspanned = |message: String| SettingsError::Parse {
            message,
            span: None,
        };
        let mut table = toml::Table::try_from(&base).map_err(|e| unspanned(e.to_string()))?;
        let file: toml::Table = toml::from_str(text).map_err(parse)?;
        merge_tables(&mut table, file);
        table
            .try_into()
            .map_err(|e: toml::de::Error| unspanned(e.message().trim().to_owned()))
    }

    /// The creature as this run plays it: `creature` with the settings'
    /// muscles (`contraction_time`, `force_caps`), unchanged when neither is set.
    ///
    /// # Errors
    /// A `contraction_time` outside `0..=60` s.
    pub fn run_creature(&self, creature: &Creature) -> Result<Creature, CreatureError> {
        let uncapped = self.force_caps == Some(ForceCaps::Off);
        if self.contraction_time.is_none() && !uncapped {
            return Ok(creature.clone());
        }
        creature.with_muscles(self.contraction_time, uncapped)
    }

    /// The evaluation time in seconds, resolved against the task's default.
    #[must_use]
    pub fn resolved_seconds(&self) -> f64 {
        self.seconds.unwrap_or_else(|| self.task.default_seconds())
    }

    /// The task's scoring: each setting given, else the task's default.
    #[must_use]
    pub fn scoring(&self) -> Scoring {
        let default = self.task.default_scoring();
        Scoring {
            max_tilt: self.max_tilt.unwrap_or(default.max_tilt),
            max_froude: self.max_froude.unwrap_or(default.max_froude),
            count_flight: self.count_flight.unwrap_or(default.count_flight),
            effort: self.effort.unwrap_or(default.effort),
            target_speed: self.target_speed.or(default.target_speed),
            steady: self.steady.unwrap_or(default.steady),
        }
    }

    /// Reads the settings a run stored (JSON). A run stored before a
    /// setting existed ran without it, so it resumes without it: such a
    /// walk or climb has no `steady` key and reads as `steady = false`.
    ///
    /// # Errors
    /// The JSON's own errors: not an object, unknown keys, wrong types.
    pub fn from_stored_json(text: &str) -> Result<Self, serde_json::Error> {
        let mut value: serde_json::Value = serde_json::from_str(text)?;
        if let Some(map) = value.as_object_mut() {
            map.entry("steady")
                .or_insert(serde_json::Value::Bool(false));
        }
        serde_json::from_value(value)
    }

    /// The GA's settings with the task's program lengths filled in where
    /// none are given ([`ProgramLengths::for_task`]).
    #[must_use]
    pub fn resolved_ga(&self) -> GaConfig {
        let lengths = ProgramLengths::for_task(self.task);
        let mut ga = self.ga.clone();
        ga.initial_min_length = ga.initial_min_length.or(Some(lengths.initial_min));
        ga.initial_max_length = ga.initial_max_length.or(Some(lengths.initial_max));
        ga.max_length = ga.max_length.or(Some(lengths.max));
        ga
    }

    /// These settings with every default made explicit (evaluation time,
    /// gate, effort, program lengths), as a run stores them so that a resume
    /// never depends on a later version's defaults.
    #[must_use]
    pub fn resolved(&self) -> Self {
        let scoring = self.scoring();
        let mut ga = self.resolved_ga();
        // Filled in here, not in `resolved_ga`, which a resume also uses: a
        // run stored without it keeps drawing every op-code alike.
        ga.conditional_ratio = ga
            .conditional_ratio
            .or(Some(sinew_ga::DEFAULT_CONDITIONAL_RATIO));
        // Likewise: a run stored without `clones` keeps its clones, one
        // without `islands` breeds one population, one without
        // `crossover_kind` cuts each parent at its own point.
        ga.clones = ga.clones.or(Some(sinew_ga::ClonePolicy::Mutate));
        ga.islands = ga.islands.or(Some(ga.default_islands()));
        ga.crossover_kind = ga.crossover_kind.or(Some(sinew_ga::DEFAULT_CROSSOVER_KIND));
        // And one without `local_search` breeds every island, as a new run
        // does unless asked (measured no gain: docs/evolution.md).
        ga.local_search = ga.local_search.or(Some(false));
        Self {
            ga,
            preset: Some(self.preset.unwrap_or_default()),
            seconds: Some(self.resolved_seconds()),
            max_tilt: Some(scoring.max_tilt),
            max_froude: Some(scoring.max_froude),
            // Only a walk has the rule; other tasks store none.
            count_flight: (self.task == TaskKind::Walk).then_some(scoring.count_flight),
            effort: Some(scoring.effort),
            target_speed: scoring.target_speed,
            // A jump plays once and has no loop to close; it stores none.
            steady: (self.task != TaskKind::Jump).then_some(scoring.steady),
            ..self.clone()
        }
    }

    /// The task these settings evolve for, with its time and scoring.
    #[must_use]
    pub fn build_task(&self) -> Box<dyn sinew_core::Task> {
        self.task
            .build_with(Some(self.resolved_seconds()), self.scoring())
    }

    /// Checks every setting against its range.
    ///
    /// # Errors
    /// The first setting out of range.
    pub fn validate(&self) -> Result<(), SettingsError> {
        let s = self.resolved_seconds();
        if !(s.is_finite() && s > 0.0 && s <= MAX_SECONDS) {
            return Err(SettingsError::Seconds(s));
        }
        let scoring = self.scoring();
        if let Limit::At(d) = scoring.max_tilt {
            if !(d > 0.0 && d <= MAX_TILT_DEG) {
                return Err(SettingsError::MaxTilt(d));
            }
        }
        if let Limit::At(f) = scoring.max_froude {
            if !(f.is_finite() && f > 0.0) {
                return Err(SettingsError::MaxFroude(format!(
                    "max_froude is {f}, but it must be greater than 0, or \"off\""
                )));
            }
            if self.task != TaskKind::Walk {
                return Err(SettingsError::MaxFroude(format!(
                    "max_froude applies to walk only, not to {}; remove it",
                    self.task
                )));
            }
        }
        if self.count_flight.is_some() && self.task != TaskKind::Walk {
            return Err(SettingsError::CountFlight(format!(
                "count_flight applies to walk only, not to {}; remove it",
                self.task
            )));
        }
        if self.steady == Some(true) && self.task == TaskKind::Jump {
            return Err(SettingsError::Steady(
                "steady applies to walk and climb, not to jump (a jump plays once and has no loop to close); remove it"
                    .to_owned(),
            ));
        }
        if !(scoring.effort.is_finite() && scoring.effort >= 0.0) {
            return Err(SettingsError::Effort(scoring.effort));
        }
        if let Some(v) = scoring.target_speed {
            if !(v.is_finite() && v > 0.0) {
                return Err(SettingsError::TargetSpeed(format!(
                    "target_speed is {v} m/s, but it must be greater than 0"
                )));
            }
            if self.task == TaskKind::Jump {
                return Err(SettingsError::TargetSpeed(
                    "target_speed applies to walk and climb, not to jump (a jump has no speed); remove it"
                        .to_owned(),
                ));
            }
        }
        if let Some(t) = self.contraction_time {
            if !(0.0..=MAX_CONTRACTION_TIME).contains(&t) {
                return Err(SettingsError::ContractionTime(t));
            }
        }
        if self.threads > MAX_THREADS {
            return Err(SettingsError::Threads(self.threads));
        }
        if self.terrains.len() > MAX_TERRAINS {
            return Err(SettingsError::Terrain(format!(
                "{} terrains were given, but a run takes at most {MAX_TERRAINS}",
                self.terrains.len()
            )));
        }
        for t in &self.terrains {
            t.terrain().map_err(|e| {
                SettingsError::Terrain(format!("terrain `{}` is invalid: {e}", t.name))
            })?;
        }
        let mut ga = self.resolved_ga();
        if ga.islands.is_none() {
            // A new run fills in the default islands (`resolved`); check with
            // them, so that `--elitism` or `--local-search on` is refused, or
            // accepted, before anything starts as the run will breed.
            ga.islands = Some(ga.default_islands());
        }
        ga.validate()?;
        Ok(())
    }
}

/// Puts every key of `over` into `base`, table by table (a value that is not
/// a table, an array of tables included, replaces the base's whole).
fn merge_tables(base: &mut toml::Table, over: toml::Table) {
    for (key, value) in over {
        match (base.get_mut(&key), value) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => merge_tables(b, o),
            (_, value) => {
                base.insert(key, value);
            }
        }
    }
}

/// The program lengths a task's runs use unless the settings give them
/// (`ga.initial_min_length`, `ga.initial_max_length`, `ga.max_length`), in
/// op-codes.
///
/// Walk and jump start from random programs of 16 to 64 op-codes (0.08 to
/// 0.32 s), at most 256 long: the GA's own defaults. A climb starts from 64 to
/// 256 (0.32 to 1.28 s), at most 512: with muscles that take 0.15 s to
/// contract, a clawed climber needs a loop long enough to grip, pull and
/// let go with each limb, which the short programs rarely hold. Measured in
/// `docs/evolution.md` ("Program lengths of a climb"): the wall climber
/// evolved to 0.10 m with the short programs and to 0.37 to 1.0 m with these,
/// 2.7 to 4.5 times the best of as many random programs of the same
/// lengths; on the walkers and the jumper longer programs made random
/// search as strong as the GA, so they keep the short ones.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ProgramLengths {
    /// Shortest random program of generation 0.
    pub initial_min: usize,
    /// Longest random program of generation 0.
    pub initial_max: usize,
    /// Longest program the GA may breed.
    pub max: usize,
}

impl ProgramLengths {
    /// The defaults of `task`: 16..=64 and 256 for walk and jump, 64..=256
    /// and 512 for climb.
    #[must_use]
    pub fn for_task(task: TaskKind) -> Self {
        match task {
            TaskKind::Walk | TaskKind::Jump => Self {
                initial_min: sinew_ga::DEFAULT_INITIAL_LENGTHS.0,
                initial_max: sinew_ga::DEFAULT_INITIAL_LENGTHS.1,
                max: sinew_ga::DEFAULT_MAX_LENGTH,
            },
            TaskKind::Climb => Self {
                initial_min: 64,
                initial_max: 256,
                max: 512,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_new_run_stores_the_conditional_ratio_and_a_resume_keeps_what_was_stored() {
        let settings = EvolveSettings::default();
        assert_eq!(
            settings.resolved().ga.conditional_ratio,
            Some(sinew_ga::DEFAULT_CONDITIONAL_RATIO)
        );
        // What a resume builds its GA from: a run stored without the
        // setting (before it existed) stays without it.
        assert_eq!(settings.resolved_ga().conditional_ratio, None);
        let mut given = EvolveSettings::default();
        given.ga.conditional_ratio = Some(0.4);
        assert_eq!(given.resolved().ga.conditional_ratio, Some(0.4));
        given.ga.conditional_ratio = Some(1.5);
        let err = given.validate().expect_err("out of range");
        assert!(err.to_string().contains("conditional_ratio"), "{err}");
    }

    #[test]
    fn a_new_run_mutates_clones_and_a_run_stored_before_keeps_them() {
        use sinew_ga::ClonePolicy;
        // A config file that does not name `clones` gets the default.
        let given = EvolveSettings::from_toml("[ga]\ncrossover_rate = 0.9\n").unwrap();
        assert_eq!(given.ga.clones, None);
        assert_eq!(given.resolved().ga.clones, Some(ClonePolicy::Mutate));
        let kept = EvolveSettings::from_toml("[ga]\nclones = \"keep\"\n").unwrap();
        assert_eq!(kept.resolved().ga.resolved_clones(), ClonePolicy::Keep);
        let err = EvolveSettings::from_toml("[ga]\nclones = \"maybe\"\n").unwrap_err();
        assert!(err.to_string().contains("keep"), "{err}");
        // A new run stores the policy; settings stored without it (a run from
        // before it existed) resume keeping clones, as that run did.
        let stored = serde_json::to_string(&EvolveSettings::default().resolved()).unwrap();
        assert!(stored.contains("\"clones\":\"mutate\""), "{stored}");
        let old: EvolveSettings =
            serde_json::from_str(&stored.replace(",\"clones\":\"mutate\"", "")).unwrap();
        assert_eq!(old.resolved_ga().resolved_clones(), ClonePolicy::Keep);
    }

    #[test]
    fn a_climb_starts_from_longer_programs_unless_told_otherwise() {
        let lengths = |s: &EvolveSettings| {
            let ga = s.resolved().ga;
            (ga.initial_min_length, ga.initial_max_length, ga.max_length)
        };
        let walk = EvolveSettings::default();
        assert_eq!(lengths(&walk), (Some(16), Some(64), Some(256)));
        let jump = EvolveSettings {
            task: TaskKind::Jump,
            ..EvolveSettings::default()
        };
        assert_eq!(lengths(&jump), (Some(16), Some(64), Some(256)));
        let climb = EvolveSettings {
            task: TaskKind::Climb,
            ..EvolveSettings::default()
        };
        assert_eq!(lengths(&climb), (Some(64), Some(256), Some(512)));
        // A length given in the settings wins; the others keep the task's.
        let mut told = climb.clone();
        told.ga.initial_max_length = Some(100);
        assert_eq!(lengths(&told), (Some(64), Some(100), Some(512)));
        // A run stores them resolved, so a later default cannot change its resume.
        let stored = serde_json::to_string(&climb.resolved()).expect("encodes");
        let back: EvolveSettings = serde_json::from_str(&stored).expect("decodes");
        assert_eq!(back.ga.max_length, Some(512));
        assert_eq!(back.resolved_ga(), climb.resolved().ga);
    }

    #[test]
    fn a_bound_below_the_task_lengths_is_refused_with_the_lengths_it_met() {
        let mut s =
            EvolveSettings::from_toml("task = \"climb\"\n[ga]\nmax_length = 100\n").expect("reads");
        let err = s
            .validate()
            .expect_err("256-long first programs do not fit in 100");
        let text = err.to_string();
        assert!(
            text.contains("64..=256") && text.contains("1..=100"),
            "{text}"
        );
        s.ga.initial_max_length = Some(100);
        s.validate()
            .expect("fits once the first programs are shorter");
    }

    #[test]
    fn stored_settings_read_back_to_the_same_bits() {
        // A run resumes from the settings it stored as JSON: every float must come back exact
        // (serde_json's `float_roundtrip`; its default parser may be one ulp off).
        let mut rng_state: u64 = 0x2545_f491_4f6c_dd1d;
        for _ in 0..2000 {
            rng_state ^= rng_state << 13;
            rng_state ^= rng_state >> 7;
            rng_state ^= rng_state << 17;
            let awkward = f64::from_bits(rng_state >> 12 | 0x3fe0_0000_0000_0000) - 0.5;
            let mut s = EvolveSettings::default();
            s.ga.crossover_rate = awkward;
            s.ga.nothing_ratio = awkward / 3.0;
            s.effort = Some(awkward * 1e-7);
            let back: EvolveSettings =
                serde_json::from_str(&serde_json::to_string(&s).expect("writes")).expect("reads");
            assert_eq!(
                back.ga.crossover_rate.to_bits(),
                s.ga.crossover_rate.to_bits()
            );
            assert_eq!(
                back.ga.nothing_ratio.to_bits(),
                s.ga.nothing_ratio.to_bits()
            );
            assert_eq!(back.effort.map(f64::to_bits), s.effort.map(f64::to_bits));
        }
    }

    #[test]
    fn defaults_are_valid() {
        let s = EvolveSettings::default();
        s.validate().expect("defaults validate");
        assert_eq!(s.resolved_seconds(), 5.0);
        let jump = EvolveSettings {
            task: TaskKind::Jump,
            ..s
        };
        assert_eq!(jump.resolved_seconds(), 3.0);
    }

    #[test]
    fn generations_is_a_count_and_the_older_key_is_read_but_not_both() {
        let s = EvolveSettings::from_toml("[ga.termination]\ngenerations = 7\n").expect("valid");
        assert_eq!(s.ga.termination.generations, Some(7));
        let text = toml::to_string(&s).expect("serializes");
        assert!(text.contains("generations = 7"), "{text}");
        assert!(!text.contains("max_generations"), "{text}");
        let both =
            EvolveSettings::from_toml("[ga.termination]\ngenerations = 7\nmax_generations = 6\n")
                .expect_err("both keys");
        assert!(both.to_string().contains("not both"), "{both}");
        let zero =
            EvolveSettings::from_toml("[ga.termination]\ngenerations = 0\n").map(|s| s.validate());
        assert!(
            !matches!(zero, Ok(Ok(()))),
            "0 generations must be refused, got {zero:?}"
        );
    }

    #[test]
    fn toml_round_trip_and_partial_tables() {
        let s = EvolveSettings::from_toml(
            "task = \"jump\"\nseed = 9\n[ga]\npopulation_size = 12\n[ga.termination]\nmax_generations = 3\n",
        )
        .expect("valid");
        assert_eq!(s.task, TaskKind::Jump);
        assert_eq!(s.seed, 9);
        assert_eq!(s.ga.population_size, 12);
        assert_eq!(
            s.ga.termination.generations,
            Some(4),
            "the older `max_generations` is the last generation's number"
        );
        assert_eq!(s.ga.elitism, GaConfig::default().elitism);
        let text = toml::to_string(&s).expect("serializes");
        assert_eq!(EvolveSettings::from_toml(&text).expect("reads back"), s);
    }

    #[test]
    fn bad_settings_are_refused() {
        let e = EvolveSettings::from_toml("populaton = 3\n").expect_err("unknown key");
        assert!(e.to_string().contains("populaton"), "{e}");
        let e = EvolveSettings::from_toml("task = \"swim\"\n").expect_err("unknown task");
        assert!(e.to_string().contains("swim"), "{e}");
        let bad = EvolveSettings {
            seconds: Some(-1.0),
            ..EvolveSettings::default()
        };
        assert!(matches!(bad.validate(), Err(SettingsError::Seconds(_))));
        let bad = EvolveSettings {
            threads: 5000,
            ..EvolveSettings::default()
        };
        assert!(matches!(bad.validate(), Err(SettingsError::Threads(5000))));
        let mut bad = EvolveSettings::default();
        bad.ga.population_size = 0;
        assert!(matches!(bad.validate(), Err(SettingsError::Ga(_))));
    }

    #[test]
    fn a_run_stored_before_steady_scoring_resumes_without_it() {
        let now = EvolveSettings::default().resolved();
        let json = serde_json::to_string(&now).expect("encodes");
        assert_eq!(
            EvolveSettings::from_stored_json(&json).expect("reads"),
            now,
            "a stored steady setting is kept"
        );
        let mut old: serde_json::Value = serde_json::from_str(&json).expect("json");
        old.as_object_mut().expect("an object").remove("steady");
        let old = EvolveSettings::from_stored_json(&old.to_string()).expect("reads");
        assert_eq!(old.steady, Some(false));
        assert!(!old.scoring().steady);
        assert!(old.build_task().reads_closure() != now.build_task().reads_closure());
        assert!(EvolveSettings::from_stored_json("[1]").is_err());
    }

    #[test]
    fn scoring_settings_resolve_to_the_tasks_defaults_and_are_checked() {
        let walk = EvolveSettings::default();
        assert_eq!(walk.scoring(), TaskKind::Walk.default_scoring());
        let resolved = walk.resolved();
        assert_eq!(resolved.max_tilt, Some(Limit::At(60.0)));
        assert_eq!(resolved.max_froude, Some(Limit::At(0.5)));
        assert_eq!(resolved.effort, Some(0.1));
        assert_eq!(resolved.scoring(), walk.scoring());
        let climb = EvolveSettings {
            task: TaskKind::Climb,
            ..EvolveSettings::default()
        };
        assert_eq!(
            climb.scoring(),
            Scoring {
                steady: true,
                ..Scoring::PAPER
            }
        );
        assert_eq!(resolved.steady, Some(true));
        let jump = EvolveSettings {
            task: TaskKind::Jump,
            ..EvolveSettings::default()
        };
        assert_eq!(jump.resolved().steady, None, "a jump stores no steady");
        assert!(!jump.scoring().steady);
        let steady_jump = EvolveSettings {
            steady: Some(true),
            ..jump
        };
        assert!(matches!(
            steady_jump.validate(),
            Err(SettingsError::Steady(_))
        ));

        let toml = EvolveSettings::from_toml("max_tilt = \"off\"\nmax_froude = 2\neffort = 0.5\n")
            .expect("valid");
        assert_eq!(toml.max_tilt, Some(Limit::Off));
        assert_eq!(toml.max_froude, Some(Limit::At(2.0)));
        let text = toml::to_string(&toml.resolved()).expect("serializes");
        assert_eq!(
            EvolveSettings::from_toml(&text).expect("reads back"),
            toml.resolved()
        );
        let e = EvolveSettings::from_toml("max_tilt = \"sideways\"\n").expect_err("not a limit");
        assert!(e.to_string().contains("sideways"), "{e}");

        let with = |f: fn(&mut EvolveSettings)| {
            let mut s = EvolveSettings::default();
            f(&mut s);
            s.validate()
        };
        assert!(matches!(
            with(|s| s.max_tilt = Some(Limit::At(0.0))),
            Err(SettingsError::MaxTilt(_))
        ));
        assert!(matches!(
            with(|s| s.max_tilt = Some(Limit::At(f64::NAN))),
            Err(SettingsError::MaxTilt(_))
        ));
        assert!(matches!(
            with(|s| s.max_froude = Some(Limit::At(-1.0))),
            Err(SettingsError::MaxFroude(_))
        ));
        assert!(matches!(
            with(|s| s.effort = Some(-0.1)),
            Err(SettingsError::Effort(_))
        ));
        assert!(matches!(
            with(|s| s.effort = Some(f64::INFINITY)),
            Err(SettingsError::Effort(_))
        ));
        assert!(matches!(
            with(|s| s.target_speed = Some(0.0)),
            Err(SettingsError::TargetSpeed(_))
        ));
        let jump = |f: fn(&mut EvolveSettings)| {
            let mut s = EvolveSettings {
                task: TaskKind::Jump,
                ..EvolveSettings::default()
            };
            f(&mut s);
            s.validate()
        };
        assert!(matches!(
            jump(|s| s.target_speed = Some(1.0)),
            Err(SettingsError::TargetSpeed(_))
        ));
        assert!(matches!(
            jump(|s| s.max_froude = Some(Limit::At(1.0))),
            Err(SettingsError::MaxFroude(_))
        ));
        assert!(jump(|s| s.max_tilt = Some(Limit::At(30.0))).is_ok());
        assert!(matches!(
            jump(|s| s.count_flight = Some(true)),
            Err(SettingsError::CountFlight(_))
        ));
        assert_eq!(walk.resolved().count_flight, Some(false));
        assert_eq!(climb.resolved().count_flight, None);
    }
}
