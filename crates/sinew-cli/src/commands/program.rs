//! `sinew program random` and `sinew program explain`.

use std::path::Path;

use sinew_core::{Decoded, OpcodeTable, Program};
use sinew_ga::{GeneSampler, OpcodeSampler};
use sinew_rng::SinewRng;

use super::{format_seconds, print_out};
use crate::error::{CliError, CliResult};
use crate::input::{load_creature, load_program};

/// Longest random program `program random` makes.
const MAX_LENGTH: usize = 1_000_000;

pub fn random(
    creature: &Path,
    length: usize,
    seed: u64,
    nothing_ratio: f64,
    once: bool,
) -> CliResult {
    let (creature, _) = load_creature(creature)?;
    let program = random_program(&creature, length, seed, nothing_ratio, !once)?;
    print_out(&(program.to_json() + "\n"))
}

/// A random program of `length` op-codes, as `sinew program random` makes it.
pub fn random_program(
    creature: &sinew_core::Creature,
    length: usize,
    seed: u64,
    nothing_ratio: f64,
    looped: bool,
) -> CliResult<Program> {
    if length > MAX_LENGTH {
        return Err(CliError::input(
            format!("--length must be at most {MAX_LENGTH}, not {length}"),
            None,
        ));
    }
    let sampler = OpcodeSampler::new(creature.opcode_count(), nothing_ratio).map_err(|e| {
        CliError::input(
            format!("--nothing-ratio: {e}"),
            Some("the paper's ratio is one third: --nothing-ratio 0.3333".to_owned()),
        )
    })?;
    let mut rng = SinewRng::from_seed(seed);
    let opcodes = (0..length).map(|_| sampler.sample(&mut rng)).collect();
    Ok(Program::new(opcodes, looped))
}

pub fn explain(creature: &Path, program: &Path) -> CliResult {
    let (creature, _) = load_creature(creature)?;
    let program = load_program(program)?;
    let table = OpcodeTable::new(&creature);
    let hz = f64::from(creature.simulation().opcode_hz);
    let mut out = String::new();
    // Each run of conditions indents the op-code it guards, one step per condition.
    let mut depth = 0;
    for (i, &op) in program.opcodes.iter().enumerate() {
        let t = (i as f64 + 1.0) / hz;
        let indent = "  ".repeat(depth);
        let line = match table.decode_any(op) {
            Decoded::If(_) => {
                depth += 1;
                format!("{}, then:", table.describe(op))
            }
            Decoded::Act(_) if depth > 0 => {
                let guards = std::mem::take(&mut depth);
                let which = if guards == 1 {
                    "the condition above holds"
                } else {
                    "all the conditions above hold"
                };
                format!("{} (only if {which})", table.describe(op))
            }
            Decoded::Nothing if depth > 0 => {
                depth = 0;
                "nothing (the condition above guards nothing)".to_owned()
            }
            _ => table.describe(op).to_owned(),
        };
        out.push_str(&format!("t={} s  {indent}{line}\n", format_seconds(t)));
    }
    if depth > 0 {
        out.push_str(if program.looped {
            "(the conditions at the end guard the first op-code of the next loop)\n"
        } else {
            "(the conditions at the end guard nothing: the program ends)\n"
        });
    }
    let period = program.opcodes.len() as f64 / hz;
    if program.looped && !program.opcodes.is_empty() {
        out.push_str(&format!(
            "(loops: repeats every {} s)\n",
            format_seconds(period)
        ));
    } else {
        out.push_str("(plays once, then does nothing)\n");
    }
    print_out(&out)
}
