//! Every setting of an evolution run, with defaults that work on every example creature.

use serde::{Deserialize, Serialize};
use sinew_core::TaskKind;
use sinew_ga::{GaConfig, GaConfigError};

/// Most threads a run may ask for.
pub const MAX_THREADS: usize = 1024;
/// Longest evaluation time, s.
pub const MAX_SECONDS: f64 = 3600.0;

/// The settings of one run. As TOML (`sinew evolve --config FILE`):
///
/// ```toml
/// task = "walk"        # walk | jump
/// seconds = 5.0        # evaluation time; default 5 for walk, 3 for jump
/// seed = 1
/// threads = 0          # 0 = one per core; never changes the result
///
/// [ga]
/// population_size = 50
/// selection = "roulette"
/// [ga.termination]
/// max_generations = 60
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EvolveSettings {
    /// What to evolve for. Default `walk`.
    pub task: TaskKind,
    /// Simulated time of one evaluation, s, `(0, 3600]`. Default: the task's (5 s walk, 3 s jump).
    pub seconds: Option<f64>,
    /// Seed of the run's one random generator, any `u64`. Default 1.
    pub seed: u64,
    /// Worker threads, `0..=1024`; 0 means one per core. Default 0. The result is the same for every value.
    pub threads: usize,
    /// The genetic algorithm's settings (see `docs/evolution.md`).
    pub ga: GaConfig,
}

impl Default for EvolveSettings {
    fn default() -> Self {
        Self {
            task: TaskKind::Walk,
            seconds: None,
            seed: 1,
            threads: 0,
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
    pub fn from_toml(text: &str) -> Result<Self, SettingsError> {
        toml::from_str(text).map_err(|e| SettingsError::Parse {
            message: e.message().trim().to_owned(),
            span: e.span(),
        })
    }

    /// The evaluation time in seconds, resolved against the task's default.
    #[must_use]
    pub fn resolved_seconds(&self) -> f64 {
        self.seconds.unwrap_or_else(|| self.task.default_seconds())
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
        if self.threads > MAX_THREADS {
            return Err(SettingsError::Threads(self.threads));
        }
        self.ga.validate()?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
    fn toml_round_trip_and_partial_tables() {
        let s = EvolveSettings::from_toml(
            "task = \"jump\"\nseed = 9\n[ga]\npopulation_size = 12\n[ga.termination]\nmax_generations = 3\n",
        )
        .expect("valid");
        assert_eq!(s.task, TaskKind::Jump);
        assert_eq!(s.seed, 9);
        assert_eq!(s.ga.population_size, 12);
        assert_eq!(s.ga.termination.max_generations, Some(3));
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
}
