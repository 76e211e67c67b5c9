//! `sinew program random` and `sinew program explain`.

use std::path::Path;

use sinew_core::{Decoded, OpcodeTable, Program};

use super::{format_seconds, print_out};
use crate::error::CliResult;
use crate::input::{load_creature, load_program_for};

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
    Ok(sinew_frontend::random_program(
        creature,
        length,
        seed,
        nothing_ratio,
        looped,
        sinew_frontend::Names::Flags,
    )?)
}

pub fn explain(creature: &Path, program: &Path) -> CliResult {
    let (creature, _) = load_creature(creature)?;
    let program = load_program_for(program, &creature)?;
    let table = OpcodeTable::new(&creature);
    let hz = f64::from(creature.simulation().opcode_hz);
    let mut out = String::new();
    // Each run of conditions indents the op-code it guards, one step per condition.
    let mut depth = 0;
    // A run of plain "nothing" is one line: its first time, its last, how many.
    let mut idle: Option<(f64, f64, usize)> = None;
    let flush = |idle: &mut Option<(f64, f64, usize)>, out: &mut String| match idle.take() {
        Some((first, _, 1)) => {
            out.push_str(&format!("t={} s  nothing\n", format_seconds(first)));
        }
        Some((first, last, n)) => out.push_str(&format!(
            "t={} to {} s  nothing ({n} op-codes)\n",
            format_seconds(first),
            format_seconds(last)
        )),
        None => {}
    };
    for (i, &op) in program.opcodes.iter().enumerate() {
        let t = (i as f64 + 1.0) / hz;
        if depth == 0 && matches!(table.decode_any(op), Decoded::Nothing) {
            idle = Some(idle.map_or((t, t, 1), |(first, _, n)| (first, t, n + 1)));
            continue;
        }
        flush(&mut idle, &mut out);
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
    flush(&mut idle, &mut out);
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
