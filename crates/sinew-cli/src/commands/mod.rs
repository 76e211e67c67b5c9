//! The subcommands, one file each; [`run`] dispatches to them.

mod bench;
mod check;
mod creature;
mod evaluator;
pub mod evolve;
mod export;
mod plot;
pub mod program;
mod render;
mod repertoire;
mod report_text;
pub mod run;
mod runs;
mod serve;
mod trace;

use std::ffi::OsString;

use crate::cli::{Cli, Command, CreatureCommand, ProgramCommand};
use crate::error::{CliError, CliResult};

/// Parses `argv` (program name first) and runs the chosen command.
pub fn run(argv: Vec<OsString>) -> CliResult {
    let cli = match Cli::parse_argv(argv) {
        Ok(cli) => cli,
        Err(e) => {
            // --help and --version print and succeed; usage errors exit 2.
            let code = e.exit_code();
            let _ = e.print();
            if code == 0 {
                return Ok(());
            }
            return Err(CliError::Input(Vec::new()));
        }
    };
    match cli.command {
        Command::Check { creature, json } => check::run(&creature, json),
        Command::Run {
            creature,
            program,
            seconds,
            terrain,
            task,
            scoring,
            json,
        } => run::run(
            &creature,
            &program,
            seconds,
            terrain.as_deref(),
            task.as_deref(),
            &scoring,
            json,
        ),
        Command::Trace {
            creature,
            program,
            seconds,
            every,
            terrain,
            output,
        } => trace::run(
            &creature,
            &program,
            seconds,
            every,
            terrain.as_deref(),
            &output,
        ),
        Command::Program(ProgramCommand::Random {
            creature,
            length,
            seed,
            nothing_ratio,
            once,
        }) => program::random(&creature, length, seed, nothing_ratio, once),
        Command::Program(ProgramCommand::Explain {
            creature,
            program,
            program_file,
        }) => match program.or(program_file) {
            Some(program) => program::explain(&creature, &program),
            None => Err(CliError::input(
                "give the program to explain with -p/--program",
                Some("for example: sinew program explain CREATURE.toml -p best.json".to_owned()),
            )),
        },
        Command::Creature(CreatureCommand::Random {
            seed,
            kind,
            legs,
            segments,
            size,
            output,
        }) => creature::random(&creature::RandomArgs {
            seed,
            kind: &kind,
            legs,
            segments,
            size,
            output: output.as_deref(),
        }),
        Command::Evolve(args) => match &args.evaluator {
            Some(command) => {
                let mut evaluator = crate::command_evaluator::CommandEvaluator::start(command)?;
                evolve::run(&args, Some(&mut evaluator))
            }
            None => evolve::run(&args, None),
        },
        Command::Repertoire(args) => repertoire::run(&args),
        Command::Runs(command) => runs::run(&command),
        Command::Serve {
            store,
            host,
            port,
            allow_edit,
            creatures,
        } => serve::run(&store, &host, port, allow_edit, creatures.as_deref()),
        Command::Bench(args) => bench::run(&args),
        Command::Evaluator { threads } => evaluator::run(threads),
        Command::Render(args) => render::run(&args),
        Command::Export(args) => export::run(&args),
        Command::Plot {
            run,
            store,
            output,
            kind,
            generation,
            every,
            size,
        } => plot::run(&plot::PlotArgs {
            run_id: run.id(),
            store: &store,
            output: &output,
            kind: &kind,
            generation,
            every,
            size: size.as_deref(),
        }),
    }
}

/// Formats a time in seconds with at least three decimals and no float noise (`0.005`, `0.010`, `0.0033`).
pub fn format_seconds(t: f64) -> String {
    let s = format!("{t:.6}");
    let trimmed = s.trim_end_matches('0');
    let decimals = trimmed.split_once('.').map_or(0, |(_, d)| d.len());
    if decimals < 3 {
        format!("{t:.3}")
    } else {
        trimmed.to_owned()
    }
}

/// The format an output file's extension names, from `formats` (lower-case extension, format).
/// `kind` and `verb` word the error (`picture`, `writes`), `help` says which extensions work.
pub fn format_by_extension<F: Copy>(
    path: &std::path::Path,
    formats: &[(&str, F)],
    (kind, verb): (&str, &str),
    help: &str,
) -> CliResult<F> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if let Some(&(_, format)) = formats.iter().find(|(e, _)| Some(*e) == ext.as_deref()) {
        return Ok(format);
    }
    Err(CliError::input(
        format!(
            "cannot tell the {kind} format of `{}`{}",
            path.display(),
            ext.map_or_else(String::new, |e| format!(
                ": `.{e}` is not a format sinew {verb}"
            ))
        ),
        Some(help.to_owned()),
    ))
}

/// Writes text to stdout, treating a closed pipe as success.
pub fn print_out(text: &str) -> CliResult {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(CliError::failure(format!("could not write to stdout: {e}"))),
    }
}

/// Serializes a value as pretty JSON followed by a newline.
pub fn json_line<T: serde::Serialize>(value: &T) -> CliResult<String> {
    serde_json::to_string_pretty(value)
        .map(|s| s + "\n")
        .map_err(|e| CliError::failure(format!("could not encode JSON: {e}")))
}

#[cfg(test)]
mod tests {
    use super::format_seconds;

    #[test]
    fn seconds_format() {
        assert_eq!(format_seconds(0.005), "0.005");
        assert_eq!(format_seconds(0.01), "0.010");
        assert_eq!(format_seconds(1.0 / 300.0), "0.003333");
        assert_eq!(format_seconds(2.0), "2.000");
    }
}
