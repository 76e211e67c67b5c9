//! `sinew evaluator`: the other end of `sinew evolve --evaluator`, answering
//! its requests on stdin and stdout with this machine's cores, so a run
//! can be evaluated on another machine (`--evaluator "ssh HOST sinew evaluator"`).

use std::io::{BufRead, Write};

use sinew_core::Task;
use sinew_evolve::{EvolveSettings, Grounds, thread_pool};

use crate::command_evaluator::{Answer, Request};
use crate::error::{CliError, CliResult};

/// The creature and task of the run being evaluated.
struct Run {
    grounds: Grounds,
    task: Box<dyn Task>,
}

fn begin(creature: &str, settings_json: &str) -> Result<Run, String> {
    let (creature, _) = sinew_frontend::creature_from_bytes("<creature>", creature.as_bytes())
        .map_err(|p| p.to_string())?;
    let settings = EvolveSettings::from_stored_json(settings_json)
        .map_err(|e| format!("the settings are not valid JSON settings: {e}"))?;
    settings.validate().map_err(|e| e.to_string())?;
    let grounds = Grounds::new(&creature, &settings).map_err(|e| e.to_string())?;
    Ok(Run {
        grounds,
        task: settings.build_task(),
    })
}

fn error(why: impl Into<String>) -> Answer {
    Answer {
        error: Some(why.into()),
        ..Answer::default()
    }
}

pub fn run(threads: usize) -> CliResult {
    let pool = thread_pool(threads).map_err(|e| CliError::failure(e.to_string()))?;
    let stdin = std::io::stdin();
    let mut out = std::io::stdout().lock();
    let mut say = |answer: &Answer| -> CliResult {
        let line = serde_json::to_string(answer)
            .map_err(|e| CliError::failure(format!("could not encode an answer: {e}")))?;
        writeln!(out, "{line}")
            .and_then(|()| out.flush())
            .map_err(|e| CliError::failure(format!("could not answer on stdout: {e}")))
    };
    say(&Answer {
        ready: Some(true),
        ..Answer::default()
    })?;
    let mut current: Option<Run> = None;
    for line in stdin.lock().lines() {
        let line = line.map_err(|e| CliError::failure(format!("could not read stdin: {e}")))?;
        let answer = match serde_json::from_str::<Request>(&line) {
            Err(e) => error(format!("not a request of sinew evolve --evaluator: {e}")),
            Ok(Request::Begin {
                creature,
                settings_json,
            }) => match begin(&creature, &settings_json) {
                Ok(run) => {
                    current = Some(run);
                    Answer {
                        ok: Some(true),
                        ..Answer::default()
                    }
                }
                Err(why) => error(why),
            },
            Ok(Request::Evaluate(programs)) => match &current {
                Some(run) => Answer {
                    fitness: Some(
                        run.grounds
                            .evaluate(&pool, run.task.as_ref(), &programs)
                            .into_iter()
                            .map(f64::to_bits)
                            .collect(),
                    ),
                    ..Answer::default()
                },
                None => error("evaluate came before begin"),
            },
        };
        say(&answer)?;
    }
    Ok(())
}
