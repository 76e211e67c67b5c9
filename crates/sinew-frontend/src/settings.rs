//! Run settings from what a user gives: a config file, terrain files and
//! options on top ([`SettingsInput`]), by one set of rules for the command
//! line, Python and the web app, with messages naming the options as the
//! user spelled them ([`Names`]).

use std::path::{Path, PathBuf};

use sinew_evolve::{ApplyError, EvolveSettings, OptionScope, SettingsError, SettingsOptions};

use crate::problem::{Names, Problems};
use crate::read::{load_terrain, read_bytes};

/// Everything that makes a run's settings: `config` (a TOML file of
/// settings, docs/evolution.md) first, `terrains` (terrain files or `flat`)
/// replacing the creature's ground, and `options` on top of both.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SettingsInput {
    /// The options, each overriding the config file. Default: none given.
    pub options: SettingsOptions,
    /// Terrain arguments (a terrain file's path, or `flat`), in order.
    /// Default: none (the creature's own ground).
    pub terrains: Vec<String>,
    /// A TOML file of settings under the options. Default: none (sinew's defaults).
    pub config: Option<PathBuf>,
}

impl SettingsInput {
    /// The names of everything a call that takes options of `scope` takes:
    /// those options ([`SettingsOptions::LIST`]), then, from
    /// [`OptionScope::Task`] up, `terrains` and `config`, which this input
    /// reads itself. Python's keyword lists are these.
    #[must_use]
    pub fn names(scope: OptionScope) -> Vec<&'static str> {
        let own = ["terrains", "config"];
        SettingsOptions::LIST
            .iter()
            .filter(|o| o.within(scope))
            .map(|o| o.name)
            .chain(own.into_iter().filter(|_| scope != OptionScope::Scoring))
            .collect()
    }

    /// The settings: the config file, the terrains, then each option on top, validated.
    ///
    /// # Errors
    /// A config file that cannot be read or is invalid (with its place), a
    /// terrain that cannot be read, or a bad option, named as `names` spells it.
    pub fn resolve(&self, names: Names) -> Result<EvolveSettings, Problems> {
        let mut s = match &self.config {
            Some(path) => {
                let bytes = read_bytes(path, "config")?;
                let text = String::from_utf8(bytes).map_err(|_| {
                    Problems::input(
                        format!("config file `{}` is not UTF-8 text", path.display()),
                        None,
                    )
                })?;
                EvolveSettings::from_toml(&text)
                    .map_err(|e| settings_problem(&e, Some((path, &text)), names))?
            }
            None => EvolveSettings::default(),
        };
        if !self.terrains.is_empty() {
            s.terrains = self
                .terrains
                .iter()
                .map(|t| load_terrain(t))
                .collect::<Result<_, _>>()?;
        }
        self.options
            .apply(&mut s)
            .map_err(|e| apply_problem(&e, names))?;
        Ok(s)
    }
}

/// An option's or a setting's problem, options named as `names` spells them.
#[must_use]
pub fn apply_problem(e: &ApplyError, names: Names) -> Problems {
    match e {
        ApplyError::Option(o) => {
            let option = names.option(o.option);
            // A settings problem names the option in backticks: the user's own spelling, here.
            let quoted = format!("`{}`", o.option);
            let message = if o.problem.contains(&quoted) {
                o.problem.replace(&quoted, &option)
            } else {
                format!("{option}: {}", o.problem)
            };
            let help = if o.help.is_empty() {
                names.options_help().to_owned()
            } else {
                format!("for {option}: {}", o.help)
            };
            Problems::input(message, Some(help))
        }
        ApplyError::Settings(s) => settings_problem(s, None, names),
    }
}

/// A settings problem, with the config file's place when it came from one.
#[must_use]
pub fn settings_problem(e: &SettingsError, file: Option<(&Path, &str)>, names: Names) -> Problems {
    let (place, help) = match (e, file) {
        (
            SettingsError::Parse {
                span: Some(span), ..
            },
            Some((path, text)),
        ) => {
            let (line, col) = sinew_core::line_column(text.get(..span.start).unwrap_or(text));
            (
                format!("{}:{line}:{col}: ", path.display()),
                "see docs/evolution.md for every setting".to_owned(),
            )
        }
        (_, Some((path, _))) => (
            format!("{}: ", path.display()),
            "see docs/evolution.md for every setting".to_owned(),
        ),
        (_, None) => (
            String::new(),
            format!("{} and docs/evolution.md", names.options_help()),
        ),
    };
    Problems::input(format!("{place}invalid setting: {e}"), Some(help))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input(options: SettingsOptions) -> SettingsInput {
        SettingsInput {
            options,
            ..SettingsInput::default()
        }
    }

    #[test]
    fn the_names_of_each_scope() {
        let scoring = SettingsInput::names(OptionScope::Scoring);
        assert!(scoring.contains(&"max_tilt") && !scoring.contains(&"terrains"));
        let task = SettingsInput::names(OptionScope::Task);
        assert!(task.contains(&"terrains") && task.contains(&"config"));
        assert!(task.contains(&"max_tilt") && !task.contains(&"seed"));
        let all = SettingsInput::names(OptionScope::Machine);
        assert_eq!(all.len(), SettingsOptions::LIST.len() + 2);
        assert!(all.contains(&"threads"));
        assert!(!SettingsInput::names(OptionScope::Search).contains(&"threads"));
    }

    #[test]
    fn options_go_on_top_of_the_defaults() {
        let s = input(SettingsOptions {
            population: Some(4),
            ..SettingsOptions::default()
        })
        .resolve(Names::Flags)
        .unwrap();
        assert_eq!(s.ga.population_size, 4);
        assert_eq!(s.ga.elitism, 2);
    }

    #[test]
    fn bad_options_are_named_as_the_user_spelled_them() {
        let bad = input(SettingsOptions {
            population: Some(1),
            max_tilt: Some("sideways".to_owned()),
            ..SettingsOptions::default()
        });
        let flags = bad.resolve(Names::Flags).unwrap_err().to_string();
        assert!(flags.starts_with("--max-tilt"), "{flags}");
        let keywords = bad.resolve(Names::Keywords).unwrap_err().to_string();
        assert!(keywords.starts_with("max_tilt"), "{keywords}");
        assert!(!keywords.contains("--"), "{keywords}");
        let small = input(SettingsOptions {
            population: Some(1),
            ..SettingsOptions::default()
        });
        assert_eq!(
            small.resolve(Names::Flags).unwrap_err().problems[0].message,
            "--population must be >= 2, got 1"
        );
        assert_eq!(
            small.resolve(Names::Keywords).unwrap_err().problems[0].message,
            "population must be >= 2, got 1"
        );
    }

    #[test]
    fn terrains_given_replace_the_ground_and_none_given_keep_it() {
        let on_flat = SettingsInput {
            terrains: vec!["flat".to_owned(), "flat".to_owned()],
            ..SettingsInput::default()
        }
        .resolve(Names::Flags)
        .unwrap();
        assert_eq!(on_flat.terrains.len(), 2);
        assert_eq!(on_flat.terrains[0], sinew_evolve::TerrainSpec::flat());
        let own = SettingsInput::default().resolve(Names::Flags).unwrap();
        assert!(own.terrains.is_empty(), "the creature's own ground");
        let err = SettingsInput {
            terrains: vec!["no/such.toml".to_owned()],
            ..SettingsInput::default()
        }
        .resolve(Names::Flags)
        .unwrap_err();
        assert!(
            err.to_string().contains("could not read terrain file"),
            "{err}"
        );
    }

    #[test]
    fn a_config_file_is_under_the_options_and_its_problems_have_a_place() {
        let dir = tempfile::tempdir().unwrap();
        let config = dir.path().join("run.toml");
        std::fs::write(&config, "seed = 7\n[ga]\npopulation_size = 12\n").unwrap();
        let s = SettingsInput {
            options: SettingsOptions {
                seed: Some(9),
                ..SettingsOptions::default()
            },
            config: Some(config.clone()),
            ..SettingsInput::default()
        }
        .resolve(Names::Flags)
        .unwrap();
        assert_eq!((s.seed, s.ga.population_size), (9, 12));
        std::fs::write(&config, "seed = 7\nnot_a_setting = 1\n").unwrap();
        let err = SettingsInput {
            config: Some(config.clone()),
            ..SettingsInput::default()
        }
        .resolve(Names::Flags)
        .unwrap_err();
        let message = &err.problems[0].message;
        assert!(
            message.starts_with(&format!("{}:2:", config.display())),
            "{message}"
        );
    }
}
