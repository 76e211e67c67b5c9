//! Hosting sinew in another program: the command line with a host's own
//! `evolve` options and evaluator ([`main`], [`EvolveHost`]), and the
//! command line's readers and rules for creatures, programs, runs and
//! settings, with its messages as plain [`Problems`].
//!
//! The Python package is such a host: `python -m sinew evolve --ray ADDRESS`
//! is this command line with a Ray evaluator, and `sinew.Creature.from_file`
//! raises the message `sinew check` prints. One home for each rule means
//! the CLI and Python cannot drift apart.

use std::ffi::OsString;
use std::fmt;
use std::path::Path;

use sinew_core::{Creature, Program, RunReport};
use sinew_evolve::{EvolveSettings, PopulationEvaluator};

pub use crate::cli::{ScoringArgs, SettingsArgs};
use crate::error::CliError;

/// An extra option a host adds to `evolve` (`--ray ADDRESS`): it takes one value.
#[derive(Clone, Copy, Debug)]
pub struct HostOption {
    /// The long name, without dashes (`ray`).
    pub long: &'static str,
    /// The value's name in `--help` (`ADDRESS`).
    pub value_name: &'static str,
    /// The help line.
    pub help: &'static str,
}

/// A program that hosts the command line and may evaluate generations itself.
pub trait EvolveHost {
    /// The name `--help` and usage messages show (`python -m sinew`).
    fn program_name(&self) -> &'static str;
    /// Options added to `evolve`.
    fn options(&self) -> Vec<HostOption>;
    /// The evaluator for an `evolve` run, given the host options the user
    /// set (long name, value); `None` evaluates on this machine's cores.
    ///
    /// # Errors
    /// A message for the user (bad option value, cluster unreachable): the
    /// command exits 2 before anything is written.
    fn evaluator(
        &mut self,
        values: &[(String, String)],
    ) -> Result<Option<Box<dyn PopulationEvaluator>>, String>;
}

/// Runs the command line `argv` (program name first), printing its output
/// and messages as the `sinew` binary does, and returns the exit code.
#[must_use]
pub fn main(argv: Vec<OsString>, host: Option<&mut dyn EvolveHost>) -> u8 {
    match crate::commands::run(argv, host) {
        Ok(()) => 0,
        Err(e) => e.report_and_exit_code_u8(),
    }
}

/// Whether a problem is the user's input (exit 2 on the command line) or
/// something else failing (exit 1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProblemKind {
    /// Bad input: arguments, settings, creature or program files.
    Input,
    /// Anything else: I/O while writing, a store that cannot be read.
    Failure,
}

/// One message, as the command line prints it, with its place if it has one.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problem {
    /// The message (`creature.toml: ... (at creature.toml:3:7)`).
    pub message: String,
    /// How to fix it, if known.
    pub help: Option<String>,
    /// The file, line and column (1-based) the message points at, if any.
    pub place: Option<(String, usize, usize)>,
}

/// Everything the command line would print for a failed command.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problems {
    /// Input or failure.
    pub kind: ProblemKind,
    /// The messages, in order (at least one).
    pub problems: Vec<Problem>,
}

impl fmt::Display for Problems {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, p) in self.problems.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "{}", p.message)?;
            if let Some(h) = &p.help {
                write!(f, "\n  help: {h}")?;
            }
        }
        Ok(())
    }
}

impl std::error::Error for Problems {}

impl From<CliError> for Problems {
    fn from(e: CliError) -> Self {
        let (kind, reports) = match e {
            CliError::Input(reports) => (ProblemKind::Input, reports),
            CliError::Failure(report) => (ProblemKind::Failure, vec![report]),
            CliError::Exit(code) => {
                return Self {
                    kind: ProblemKind::Failure,
                    problems: vec![Problem {
                        message: format!("the command ended with exit code {code}"),
                        help: None,
                        place: None,
                    }],
                };
            }
        };
        let mut problems: Vec<Problem> = reports
            .iter()
            .map(|r| {
                let message = r.to_string();
                Problem {
                    place: place_of(&message),
                    help: r.help().map(|h| h.to_string()),
                    message,
                }
            })
            .collect();
        if problems.is_empty() {
            problems.push(Problem {
                message: "invalid arguments".to_owned(),
                help: None,
                place: None,
            });
        }
        Self { kind, problems }
    }
}

/// The `(at FILE:LINE:COLUMN)` that the readers of [`crate::input`] end a message with.
fn place_of(message: &str) -> Option<(String, usize, usize)> {
    let inner = message.strip_suffix(')')?;
    let at = inner.rfind(" (at ")?;
    let place = &inner[at + 5..];
    let mut parts = place.rsplitn(3, ':');
    let column = parts.next()?.parse().ok()?;
    let line = parts.next()?.parse().ok()?;
    let file = parts.next()?.to_owned();
    Some((file, line, column))
}

/// Reads and validates a creature file, as every command does; returns
/// the creature and the file's text.
///
/// # Errors
/// The file cannot be read, or every problem of the creature, each with its place.
pub fn read_creature(path: &Path) -> Result<(Creature, String), Problems> {
    crate::input::load_creature(path).map_err(Problems::from)
}

/// Validates creature text; `name` labels the messages as a path would.
///
/// # Errors
/// Every problem of the creature, each with its place.
pub fn parse_creature(name: &str, text: &[u8]) -> Result<(Creature, String), Problems> {
    crate::input::creature_from_bytes(name, text).map_err(Problems::from)
}

/// Reads a program file (JSON), as every command does.
///
/// # Errors
/// The file cannot be read, or it is not a valid program (with the place).
pub fn read_program(path: &Path) -> Result<Program, Problems> {
    crate::input::load_program(path).map_err(Problems::from)
}

/// Reads program JSON text; `name` labels the messages as a path would.
///
/// # Errors
/// It is not a valid program (with the place).
pub fn parse_program(name: &str, text: &str) -> Result<Program, Problems> {
    crate::input::program_from_bytes(name, text.as_bytes().to_vec()).map_err(Problems::from)
}

/// The settings `sinew evolve` would use with these flags: `--config`
/// first, each flag on top, validated.
///
/// # Errors
/// A bad setting or config file, with the message `sinew evolve` prints.
pub fn evolve_settings(args: &SettingsArgs) -> Result<EvolveSettings, Problems> {
    crate::commands::evolve::settings_from_args(args).map_err(Problems::from)
}

/// A run played as `sinew run` plays it.
pub struct PlayedRun {
    played: crate::commands::run::Played,
}

impl fmt::Debug for PlayedRun {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("PlayedRun")
            .field("report", &self.played.report)
            .field("fitness", &self.played.fitness)
            .finish_non_exhaustive()
    }
}

impl PlayedRun {
    /// The run's report.
    #[must_use]
    pub fn report(&self) -> &RunReport {
        &self.played.report
    }

    /// The task's fitness, if a task scored the run.
    #[must_use]
    pub fn fitness(&self) -> Option<f64> {
        self.played.fitness
    }

    /// The object `sinew run --json` prints, field for field.
    ///
    /// # Errors
    /// Never in practice (every field is plain data); a failure if JSON encoding fails.
    pub fn json(&self) -> Result<serde_json::Value, Problems> {
        serde_json::to_value(self.played.json())
            .map_err(|e| Problems::from(CliError::failure(format!("could not encode JSON: {e}"))))
    }
}

/// Plays `program` on `creature` for `seconds` (0 < s <= 1e6), scored as
/// `task` would score it with `scoring`, exactly as `sinew run --task` does.
///
/// # Errors
/// A bad time, task or scoring flag, with the message `sinew run` prints.
pub fn play(
    creature: &Creature,
    program: &Program,
    seconds: f64,
    task: Option<&str>,
    scoring: &ScoringArgs,
) -> Result<PlayedRun, Problems> {
    crate::commands::run::play(creature, program, seconds, task, scoring)
        .map(|played| PlayedRun { played })
        .map_err(Problems::from)
}

/// A random program of `length` op-codes (at most 1,000,000) with a share
/// `nothing_ratio` (0 <= r < 1) of "nothing" op-codes, as `sinew program
/// random` makes it: the same seed gives the same program.
///
/// # Errors
/// A length or ratio out of range, with the message the command line prints.
pub fn random_program(
    creature: &Creature,
    length: usize,
    seed: u64,
    nothing_ratio: f64,
    looped: bool,
) -> Result<Program, Problems> {
    crate::commands::program::random_program(creature, length, seed, nothing_ratio, looped)
        .map_err(Problems::from)
}

/// Checks a number of simulated seconds as every command does (0 < s <= 1e6).
///
/// # Errors
/// The message `--seconds` gets on the command line.
pub fn check_seconds(seconds: f64) -> Result<f64, Problems> {
    crate::input::check_seconds(seconds).map_err(Problems::from)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn places_are_read_from_the_message_end() {
        assert_eq!(
            place_of("c.toml: unknown key `x` (at dir/c.toml:3:7)"),
            Some(("dir/c.toml".to_owned(), 3, 7))
        );
        assert_eq!(
            place_of("c:\\x.toml: bad (at c:\\x.toml:12:1)"),
            Some(("c:\\x.toml".to_owned(), 12, 1))
        );
        assert_eq!(place_of("no place here"), None);
        assert_eq!(place_of("odd (at file)"), None);
    }

    #[test]
    fn creature_problems_carry_their_place() {
        let err = parse_creature("bad.toml", b"[world]\ngravity = \"down\"\n").unwrap_err();
        assert_eq!(err.kind, ProblemKind::Input);
        let p = &err.problems[0];
        assert!(p.message.starts_with("bad.toml: "), "{}", p.message);
        let (file, line, _) = p.place.clone().expect("a place");
        assert_eq!((file.as_str(), line), ("bad.toml", 2));
    }

    #[test]
    fn settings_follow_the_command_line_rules() {
        let args = SettingsArgs {
            population: Some(4),
            generations: Some(0),
            ..SettingsArgs::default()
        };
        let err = evolve_settings(&args).unwrap_err();
        assert!(
            err.to_string().contains("--generations: 0 generations"),
            "{err}"
        );
        let args = SettingsArgs {
            population: Some(4),
            ..SettingsArgs::default()
        };
        let s = evolve_settings(&args).unwrap();
        assert_eq!(s.ga.population_size, 4);
        assert_eq!(s.ga.elitism, 2);
    }
}
