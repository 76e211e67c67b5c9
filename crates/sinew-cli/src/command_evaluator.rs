//! `sinew evolve --evaluator COMMAND`: a generation's programs evaluated by
//! another program (a Ray cluster's driver, a user's own farm), spoken to
//! in JSON lines over its stdin and stdout.
//!
//! The protocol, one JSON object per line each way:
//!
//! 1. The evaluator starts and says `{"ready": true}`, or `{"error": "why"}`
//!    (sinew then exits 2, before writing anything).
//! 2. sinew says `{"begin": {"creature": TOML, "settings_json": JSON}}`
//!    once; the evaluator answers `{"ok": true}`. The settings are the
//!    run's resolved settings, as `sinew runs show --json` stores them.
//! 3. For each batch, sinew says `{"evaluate": [[op-code, ...], ...]}`;
//!    the evaluator answers `{"fitness": [BITS, ...]}`, one per program in
//!    order, each the IEEE-754 bits of the f64 as an unsigned integer, so
//!    every value (`-inf` for an unstable program) comes back bit for bit.
//! 4. sinew closes the evaluator's stdin when the run ends.
//!
//! Any answer may instead be `{"error": "why"}`: the run stops there, with
//! its store consistent and resumable. The evaluator's stderr is the user's.

use std::io::{BufRead, BufReader, Write};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};

use serde::{Deserialize, Serialize};
use sinew_core::Task;
use sinew_evolve::{EvolveError, EvolveSettings, Grounds, PopulationEvaluator};

use crate::error::{CliError, CliResult};

/// A running evaluator process.
pub struct CommandEvaluator {
    command: String,
    child: Child,
    stdin: Option<ChildStdin>,
    stdout: BufReader<ChildStdout>,
}

/// What sinew asks of an evaluator: one line each.
#[derive(Debug, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Request {
    /// Build the creature and task of this run.
    Begin {
        /// The creature file's text (TOML).
        creature: String,
        /// The run's resolved settings (JSON).
        settings_json: String,
    },
    /// The fitness of each program, in order.
    Evaluate(Vec<Vec<u32>>),
}

/// One answer of the evaluator: exactly one field is set.
#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Answer {
    /// The first line: the evaluator can take requests.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ready: Option<bool>,
    /// `begin` succeeded.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ok: Option<bool>,
    /// The fitness of each program, as the bits of each f64 ([`f64::to_bits`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fitness: Option<Vec<u64>>,
    /// Why the request cannot be answered.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

impl CommandEvaluator {
    /// Starts `command` with the system shell and waits for it to be ready.
    ///
    /// # Errors
    /// Bad input (exit 2): the command cannot start, or says it cannot evaluate.
    pub fn start(command: &str) -> CliResult<Self> {
        let mut shell = shell(command);
        let mut child = shell
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .map_err(|e| {
                CliError::input(
                    format!("--evaluator: could not start `{command}`: {e}"),
                    None,
                )
            })?;
        let (Some(stdin), Some(stdout)) = (child.stdin.take(), child.stdout.take()) else {
            return Err(CliError::failure(
                "--evaluator: the evaluator's pipes were not opened",
            ));
        };
        let mut evaluator = Self {
            command: command.to_owned(),
            child,
            stdin: Some(stdin),
            stdout: BufReader::new(stdout),
        };
        match evaluator.answer() {
            Ok(Answer {
                ready: Some(true), ..
            }) => Ok(evaluator),
            Ok(Answer {
                error: Some(why), ..
            }) => Err(CliError::input(why, None)),
            Ok(_) => Err(CliError::input(
                format!("--evaluator: `{command}` did not start with {{\"ready\": true}}"),
                Some("see the protocol in docs/evolution.md, \"Evaluating elsewhere\"".to_owned()),
            )),
            Err(e) => Err(CliError::input(e.to_string(), None)),
        }
    }

    fn say(&mut self, request: &Request) -> Result<(), EvolveError> {
        let mut line = serde_json::to_string(request)
            .map_err(|e| EvolveError::Evaluator(format!("could not encode a request: {e}")))?;
        line.push('\n');
        let written = match self.stdin.as_mut() {
            Some(stdin) => stdin
                .write_all(line.as_bytes())
                .and_then(|()| stdin.flush()),
            None => return Err(self.lost("its input is closed")),
        };
        written.map_err(|e| self.lost(&format!("could not write to it: {e}")))
    }

    fn answer(&mut self) -> Result<Answer, EvolveError> {
        let mut line = String::new();
        match self.stdout.read_line(&mut line) {
            Ok(0) => Err(self.lost("it exited")),
            Ok(_) => serde_json::from_str(&line).map_err(|e| {
                EvolveError::Evaluator(format!(
                    "the evaluator `{}` answered what is not a protocol line ({e}): {}",
                    self.command,
                    line.trim_end()
                ))
            }),
            Err(e) => Err(self.lost(&format!("could not read from it: {e}"))),
        }
    }

    fn lost(&self, what: &str) -> EvolveError {
        EvolveError::Evaluator(format!("the evaluator `{}` is gone: {what}", self.command))
    }
}

/// `command` run by the system's shell.
fn shell(command: &str) -> Command {
    if cfg!(windows) {
        let mut c = Command::new("cmd");
        c.args(["/C", command]);
        c
    } else {
        let mut c = Command::new("sh");
        c.args(["-c", command]);
        c
    }
}

impl PopulationEvaluator for CommandEvaluator {
    fn begin(&mut self, creature_text: &str, settings: &EvolveSettings) -> Result<(), EvolveError> {
        let settings_json = serde_json::to_string(settings)
            .map_err(|e| EvolveError::Evaluator(format!("could not encode settings: {e}")))?;
        self.say(&Request::Begin {
            creature: creature_text.to_owned(),
            settings_json,
        })?;
        match self.answer()? {
            Answer { ok: Some(true), .. } => Ok(()),
            Answer {
                error: Some(why), ..
            } => Err(EvolveError::Evaluator(why)),
            _ => Err(EvolveError::Evaluator(format!(
                "the evaluator `{}` did not answer begin with {{\"ok\": true}}",
                self.command
            ))),
        }
    }

    fn evaluate(
        &mut self,
        _grounds: &Grounds,
        _task: &dyn Task,
        programs: &[Vec<u32>],
    ) -> Result<Vec<f64>, EvolveError> {
        self.say(&Request::Evaluate(programs.to_vec()))?;
        match self.answer()? {
            Answer {
                fitness: Some(bits),
                ..
            } if bits.len() == programs.len() => Ok(bits.into_iter().map(f64::from_bits).collect()),
            Answer {
                fitness: Some(bits),
                ..
            } => Err(EvolveError::Evaluator(format!(
                "the evaluator `{}` returned {} fitness values for {} programs",
                self.command,
                bits.len(),
                programs.len()
            ))),
            Answer {
                error: Some(why), ..
            } => Err(EvolveError::Evaluator(why)),
            _ => Err(EvolveError::Evaluator(format!(
                "the evaluator `{}` did not answer with {{\"fitness\": [...]}}",
                self.command
            ))),
        }
    }
}

impl Drop for CommandEvaluator {
    fn drop(&mut self) {
        // Closing its input tells the evaluator the run is over.
        drop(self.stdin.take());
        let _ = self.child.wait();
    }
}
