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

use crate::settings::{EvolveSettings, SettingsError};

/// Options on top of base settings (the defaults, or a config file); `None` keeps the base's.
///
/// The names are the long flags of `sinew evolve` with `_` for `-`. As JSON (the web app):
///
/// ```json
/// {"task": "walk", "population": 100, "generations": 50, "seconds": 5, "seed": 1,
///  "max_tilt": "60", "effort": 0.1, "selection": "roulette"}
/// ```
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SettingsOptions {
    /// The task: `walk`, `jump` or `climb`. Default walk.
    pub task: Option<String>,
    /// Programs per generation, `>= 2`. Default 60. A population too small for the base's
    /// elitism lowers elitism to half the population.
    pub population: Option<usize>,
    /// Generations to evaluate, `>= 1` (the first is generation 0). Default 50.
    pub generations: Option<u32>,
    /// Stop as soon as a best fitness reaches this. Default none.
    pub target: Option<f64>,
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
    /// With several terrains: `mean` or `min` of their fitness.
    pub terrain_score: Option<String>,
}

/// An option whose value cannot be a setting.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{option}: {problem}")]
pub struct OptionError {
    /// The option's name as in [`SettingsOptions`] (`generations`, `max_tilt`).
    pub option: &'static str,
    /// What is wrong with its value.
    pub problem: String,
    /// An example of a good value.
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
        settings.validate()?;
        Ok(())
    }

    fn apply_unvalidated(&self, s: &mut EvolveSettings) -> Result<(), OptionError> {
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
            s.ga.termination.max_generations = Some(g - 1);
        }
        if let Some(t) = self.target {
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
        if let Some(rule) = &self.terrain_score {
            s.terrain_score = rule
                .parse()
                .map_err(|e: String| OptionError::new("terrain_score", e, "mean or min"))?;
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
        assert_eq!(s.ga.termination.max_generations, Some(2));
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
        assert!(e.contains("seconds is -1"), "{e}");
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

    #[test]
    fn unknown_json_options_are_refused() {
        let e = serde_json::from_str::<SettingsOptions>(r#"{"populaton": 5}"#)
            .expect_err("typo refused");
        assert!(e.to_string().contains("unknown field `populaton`"), "{e}");
    }
}
