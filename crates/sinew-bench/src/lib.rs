//! Shared helpers for sinew's benchmarks and peer comparisons.
//!
//! - The benchmark creature, the example quadruped
//!   (`examples/creatures/quadruped.toml`), and its walking program
//!   (`examples/programs/quadruped.json`), compiled into the crate so that a
//!   benchmark measures the same bytes wherever it is run from.
//! - [`OpcodeSchedule`]: the op-code timing of sinew's playback (integer
//!   arithmetic, `⌊k · opcode_hz / physics_hz⌋` op-codes issued before physics
//!   step `k`), for driving another engine with exactly the op-codes sinew
//!   would issue at exactly the same steps.
//! - [`Summary`] and [`time_runs`]: wall-clock repetitions and their median,
//!   the figure `BENCHMARKS.md` reports on a noisy shared machine.
//!
//! The Criterion micro-benchmarks are in `benches/physics.rs` and the
//! rapier2d comparison in `examples/peer.rs`; `BENCHMARKS.md` at the
//! repository root records the commands and the figures.
#![warn(missing_docs)]

use std::hint::black_box;
use std::time::Instant;

use sinew_core::{Creature, CreatureError, Program, ProgramError};

/// The benchmark creature's TOML text: `examples/creatures/quadruped.toml`.
pub const QUADRUPED_TOML: &str = include_str!("../../../examples/creatures/quadruped.toml");

/// The benchmark program's JSON text: `examples/programs/quadruped.json` (a looped walking cycle).
pub const QUADRUPED_PROGRAM_JSON: &str = include_str!("../../../examples/programs/quadruped.json");

/// Simulated time of one benchmark walk evaluation, s (the walk task's default).
pub const WALK_SECONDS: f64 = 5.0;

/// The example quadruped, parsed and validated.
///
/// # Errors
/// The creature's validation errors, should the example file ever become invalid.
pub fn quadruped() -> Result<Creature, CreatureError> {
    Creature::from_toml(QUADRUPED_TOML)
}

/// The example quadruped with `iterations` relaxation passes per step instead of the
/// default (`sinew_core::creature::DEFAULT_ITERATIONS`).
///
/// Appends a `[simulation]` table to the creature text, so the example file
/// must not have one of its own (it does not); `iterations` must be in `1..=1000`.
///
/// # Errors
/// The creature's validation errors, for example for `iterations = 0`.
pub fn quadruped_with_iterations(iterations: u32) -> Result<Creature, CreatureError> {
    Creature::from_toml(&with_iterations(QUADRUPED_TOML, iterations))
}

/// `source` with a `[simulation] iterations = …` table appended.
///
/// The result is a valid creature only if `source` has no `[simulation]` table.
#[must_use]
pub fn with_iterations(source: &str, iterations: u32) -> String {
    format!("{source}\n[simulation]\niterations = {iterations}\n")
}

/// The example quadruped's walking program.
///
/// # Errors
/// The program's parse error, should the example file ever become invalid.
pub fn quadruped_program() -> Result<Program, ProgramError> {
    Program::from_json(QUADRUPED_PROGRAM_JSON)
}

/// The op-code timing of sinew's playback, for driving another engine.
///
/// Before physics step `k` (counted from 1) exactly `⌊k · opcode_hz /
/// physics_hz⌋` op-codes have been issued, in program order, wrapping round
/// when looped, as `sinew_core::Playback` does. Decode each issued op-code
/// with the creature's `OpcodeTable` to get its action.
#[derive(Clone, Debug)]
pub struct OpcodeSchedule<'a> {
    opcodes: &'a [u32],
    looped: bool,
    physics_hz: u64,
    opcode_hz: u64,
    issued: u64,
}

impl<'a> OpcodeSchedule<'a> {
    /// The schedule of `opcodes` at `opcode_hz` beside physics at `physics_hz`
    /// (both in Hz, from the creature's `[simulation]` settings).
    #[must_use]
    pub fn new(opcodes: &'a [u32], looped: bool, physics_hz: u32, opcode_hz: u32) -> Self {
        Self {
            opcodes,
            looped,
            physics_hz: u64::from(physics_hz.max(1)),
            opcode_hz: u64::from(opcode_hz),
            issued: 0,
        }
    }

    /// Op-codes issued so far, including "nothing" op-codes and the issues past
    /// the end of a program played once (which carry no op-code).
    #[must_use]
    pub fn issued(&self) -> u64 {
        self.issued
    }

    /// Calls `issue` with every op-code due before the next physics step,
    /// given the number of steps already taken (`0` before the first step).
    pub fn issue_due(&mut self, steps_taken: u64, mut issue: impl FnMut(u32)) {
        let due = (steps_taken + 1) * self.opcode_hz / self.physics_hz;
        let len = self.opcodes.len() as u64;
        while self.issued < due {
            let index = if len == 0 {
                None
            } else if self.looped {
                Some(self.issued % len)
            } else if self.issued < len {
                Some(self.issued)
            } else {
                None
            };
            self.issued += 1;
            if let Some(op) = index.and_then(|i| self.opcodes.get(i as usize)) {
                issue(*op);
            }
        }
    }
}

/// Median, minimum and maximum of repeated wall-clock measurements, s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summary {
    /// Median, s (the mean of the two middle values for an even count).
    pub median: f64,
    /// Fastest repetition, s.
    pub min: f64,
    /// Slowest repetition, s.
    pub max: f64,
    /// Number of repetitions.
    pub count: usize,
}

impl Summary {
    /// The summary of `samples` (seconds); `None` when there are none.
    #[must_use]
    pub fn of(samples: &[f64]) -> Option<Self> {
        if samples.is_empty() {
            return None;
        }
        let mut sorted = samples.to_vec();
        sorted.sort_by(f64::total_cmp);
        let n = sorted.len();
        let median = if n % 2 == 1 {
            sorted[n / 2]
        } else {
            0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
        };
        Some(Self {
            median,
            min: sorted[0],
            max: sorted[n - 1],
            count: n,
        })
    }

    /// The spread of the repetitions, `(max − min) / median`, as a fraction.
    #[must_use]
    pub fn spread(&self) -> f64 {
        if self.median > 0.0 {
            (self.max - self.min) / self.median
        } else {
            0.0
        }
    }
}

/// Runs `f` `repetitions` times and returns the wall-clock time of each run, s, and the last result.
///
/// The result passes through [`black_box`] so that the work cannot be optimised away.
pub fn time_runs<T>(repetitions: usize, mut f: impl FnMut() -> T) -> (Vec<f64>, Option<T>) {
    let mut times = Vec::with_capacity(repetitions);
    let mut last = None;
    for _ in 0..repetitions {
        let start = Instant::now();
        let value = black_box(f());
        times.push(start.elapsed().as_secs_f64());
        last = Some(value);
    }
    (times, last)
}

#[cfg(test)]
mod tests {
    use super::*;
    use sinew_core::{Action, MuscleState, OpcodeTable, Playback, steps_for_seconds};

    #[test]
    fn example_creature_and_program_load() {
        let creature = quadruped().expect("the example quadruped is valid");
        assert_eq!(creature.particles().len(), 12);
        assert_eq!(creature.springs().len(), 8);
        let program = quadruped_program().expect("the example program is valid");
        assert!(program.looped);
        assert!(!program.opcodes.is_empty());
    }

    #[test]
    fn iterations_override_is_applied() {
        let one = quadruped_with_iterations(1).expect("iterations = 1 is valid");
        assert_eq!(one.simulation().iterations, 1);
        assert_eq!(
            quadruped().expect("valid").simulation().iterations,
            sinew_core::creature::DEFAULT_ITERATIONS,
            "the example uses the default"
        );
        let ten = quadruped_with_iterations(10).expect("iterations = 10 is valid");
        assert_eq!(ten.simulation().iterations, 10);
        assert!(quadruped_with_iterations(0).is_err());
    }

    /// The schedule issues the same op-codes at the same steps as sinew's playback:
    /// the spring states it implies equal the simulation's after every step.
    #[test]
    fn schedule_matches_playback() {
        let creature = quadruped().expect("valid");
        let program = quadruped_program().expect("valid");
        let table = OpcodeTable::new(&creature);
        let settings = creature.simulation();
        let mut playback = Playback::new(&creature, &program);
        let mut schedule = OpcodeSchedule::new(
            &program.opcodes,
            program.looped,
            settings.physics_hz,
            settings.opcode_hz,
        );
        let mut states = vec![MuscleState::Relaxed; creature.springs().len()];
        let steps = steps_for_seconds(WALK_SECONDS, settings.physics_hz);
        let mut changes = 0;
        for k in 0..steps {
            schedule.issue_due(k, |op| {
                if let Some(Action::Spring { index, state }) = table.decode(op) {
                    changes += usize::from(states[index] != state);
                    states[index] = state;
                }
            });
            playback.step();
            assert_eq!(
                playback.simulation().spring_states(),
                &states[..],
                "step {k}"
            );
        }
        assert_eq!(schedule.issued(), playback.report().opcodes_issued);
        assert!(changes > 10, "the program changes muscle states");
    }

    #[test]
    fn schedule_played_once_stops_at_the_end() {
        let ops = [1, 2, 3];
        let mut schedule = OpcodeSchedule::new(&ops, false, 500, 200);
        let mut seen = Vec::new();
        for k in 0..100 {
            schedule.issue_due(k, |op| seen.push(op));
        }
        assert_eq!(seen, ops);
        assert_eq!(schedule.issued(), 40);
    }

    #[test]
    fn summary_median_and_spread() {
        let s = Summary::of(&[3.0, 1.0, 2.0]).expect("non-empty");
        assert_eq!((s.median, s.min, s.max, s.count), (2.0, 1.0, 3.0, 3));
        assert!((s.spread() - 1.0).abs() < 1e-12);
        let even = Summary::of(&[4.0, 1.0, 2.0, 3.0]).expect("non-empty");
        assert_eq!(even.median, 2.5);
        assert_eq!(Summary::of(&[]), None);
    }
}
