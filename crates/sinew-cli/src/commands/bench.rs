//! `sinew bench`: measure physics and evaluation throughput.

use std::path::{Path, PathBuf};
use std::time::Duration;

use sinew_evolve::BenchReport;

use super::{json_line, print_out};
use crate::cli::BenchArgs;
use crate::error::{CliError, CliResult};
use crate::input::{creature_from_bytes, load_creature, load_program, program_from_bytes};

const EXAMPLES: &str = "examples";

/// The reference quadruped and its program, built in: `sinew bench` with no
/// arguments measures the same body anywhere, not only inside the checkout.
const QUADRUPED: &str = include_str!("../../../../examples/creatures/quadruped.toml");
const QUADRUPED_PROGRAM: &str = include_str!("../../../../examples/programs/quadruped.json");

/// The program to play on a creature file, with the hint for the example's one.
fn load_program_of(program_path: &Path, args: &BenchArgs) -> CliResult<sinew_core::Program> {
    load_program(program_path).map_err(|e| {
        if args.program.is_some() || e.fault != sinew_frontend::Fault::Input {
            return CliError::from(e);
        }
        CliError::from(e.with(sinew_frontend::Problem::new(
            format!(
                "sinew bench plays the example program of a creature; give one with --program (looked for {})",
                program_path.display()
            ),
            None,
        )))
    })
}

pub fn run(args: &BenchArgs) -> CliResult {
    if !(args.sample_seconds.is_finite()
        && args.sample_seconds > 0.0
        && args.sample_seconds <= 600.0)
    {
        return Err(CliError::input(
            format!(
                "--sample-seconds must be greater than 0 and at most 600, not {}",
                args.sample_seconds
            ),
            None,
        ));
    }
    let pairs = if args.all {
        example_pairs()?
    } else {
        let creature = args
            .creature
            .clone()
            .unwrap_or_else(|| Path::new(EXAMPLES).join("creatures/quadruped.toml"));
        let program = match &args.program {
            Some(p) => p.clone(),
            None => default_program(&creature),
        };
        vec![(creature, program)]
    };
    let mut reports = Vec::new();
    for (creature_path, program_path) in &pairs {
        let built_in = !args.all
            && args.creature.is_none()
            && args.program.is_none()
            && !creature_path.exists();
        let (creature, program) = if built_in {
            (
                creature_from_bytes("quadruped.toml (built in)", QUADRUPED.as_bytes())?.0,
                program_from_bytes(
                    "quadruped.json (built in)",
                    QUADRUPED_PROGRAM.as_bytes().to_vec(),
                )?,
            )
        } else {
            (
                load_creature(creature_path)?.0,
                load_program_of(program_path, args)?,
            )
        };
        if !args.json {
            eprintln!("measuring {} ...", creature.name());
        }
        let report = sinew_evolve::bench(
            &creature,
            &program.opcodes,
            args.threads,
            usize::try_from(args.repeats).unwrap_or(usize::MAX),
            Duration::from_secs_f64(args.sample_seconds),
        )
        .map_err(|e| CliError::failure(e.to_string()))?;
        if !args.json {
            print_out(&text(&report))?;
        }
        reports.push(report);
    }
    if args.json {
        let out = if args.all {
            json_line(&reports)?
        } else {
            json_line(&reports[0])?
        };
        print_out(&out)?;
    }
    Ok(())
}

fn default_program(creature: &Path) -> PathBuf {
    let stem = creature
        .file_stem()
        .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
    let folder = creature
        .parent()
        .and_then(Path::parent)
        .map_or_else(|| PathBuf::from(EXAMPLES), Path::to_path_buf);
    folder.join("programs").join(format!("{stem}.json"))
}

fn example_pairs() -> CliResult<Vec<(PathBuf, PathBuf)>> {
    let folder = Path::new(EXAMPLES).join("creatures");
    let entries = std::fs::read_dir(&folder).map_err(|e| {
        CliError::input(
            format!("could not list `{}`: {e}", folder.display()),
            Some("run `sinew bench --all` from the sinew folder, where examples/ is".to_owned()),
        )
    })?;
    let mut creatures: Vec<PathBuf> = entries
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    creatures.sort();
    Ok(creatures
        .into_iter()
        .map(|c| {
            let p = default_program(&c);
            (c, p)
        })
        .collect())
}

fn text(r: &BenchReport) -> String {
    format!(
        "{}: {} particles, {} constraints\n  physics steps/s per core   {:>12.0}\n  walk evaluations/s, 1 thread {:>10.1}\n  walk evaluations/s, {} threads {:>9.1}  (speed-up {:.2}x)\n",
        r.creature,
        r.particles,
        r.constraints,
        r.steps_per_second_per_core,
        r.evaluations_per_second_1_thread,
        r.threads,
        r.evaluations_per_second,
        r.speedup
    )
}
