//! Finding a loopable cycle of a looped program in its steady state.
//!
//! A looped program repeats every `L / opcode_hz` seconds (L op-codes), so
//! a gait that has settled repeats with a period that is a whole number of
//! program periods (one, or more if the body needs several passes of the
//! program to return to the same pose). The search looks at the second half
//! of the playback (the steady state: the first half lets the body settle
//! from its starting pose), tries periods of 1 to 4 program periods, and
//! for each every start in the steady state, and keeps the pair whose end
//! pose is closest to its start pose, both taken relative to the centre of
//! mass. That distance is the loop error: the largest distance, over the
//! particles, between where a particle is at the end of the cycle and where
//! it was at its start, in metres. A loop with an error of a millimetre
//! plays without a visible pop.

use sinew_core::{Creature, Program};

use crate::error::ExportError;

/// A cycle found in a playback.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Cycle {
    /// The physics step the cycle starts at (from the start of the playback).
    pub start_step: u64,
    /// Its length in physics steps.
    pub period_steps: u64,
    /// Its start, s from the start of the playback.
    pub start: f64,
    /// Its length, s.
    pub period: f64,
    /// Program periods per cycle (1 to 4).
    pub program_periods: u32,
    /// The loop error, m: the largest distance of a particle's end pose from
    /// its start pose, both relative to the centre of mass.
    pub loop_error: f64,
    /// Root motion per cycle: the centre of mass's displacement over one cycle, m (x, y).
    pub root_motion: [f64; 2],
}

/// The largest distance between the poses at steps `a` and `b`, relative to the centre of mass.
fn pose_error(positions: &[Vec<[f64; 2]>], com: &[[f64; 2]], a: usize, b: usize) -> f64 {
    let (ca, cb) = (com[a], com[b]);
    positions[a]
        .iter()
        .zip(&positions[b])
        .map(|(p, q)| {
            let dx = (p[0] - ca[0]) - (q[0] - cb[0]);
            let dy = (p[1] - ca[1]) - (q[1] - cb[1]);
            libm::sqrt(dx * dx + dy * dy)
        })
        .fold(0.0, f64::max)
}

/// Finds the best cycle in the recorded states (`positions[step]`, `com[step]`).
pub fn find_cycle(
    creature: &Creature,
    program: &Program,
    positions: &[Vec<[f64; 2]>],
    com: &[[f64; 2]],
) -> Result<Cycle, ExportError> {
    let sim = creature.simulation();
    let hz = f64::from(sim.physics_hz);
    let program_seconds = program.len() as f64 / f64::from(sim.opcode_hz);
    let states = positions.len();
    let steady_from = states / 2;
    let mut best: Option<Cycle> = None;
    for m in 1..=4u32 {
        let period = libm::round(f64::from(m) * program_seconds * hz) as usize;
        if period == 0 || steady_from + period >= states {
            continue;
        }
        for start in steady_from..states - period {
            let error = pose_error(positions, com, start, start + period);
            // Prefer the shorter period unless a longer one closes the loop clearly better.
            let better = match &best {
                None => true,
                Some(b) => {
                    error < b.loop_error * 0.5 || (b.program_periods == m && error < b.loop_error)
                }
            };
            if better {
                let end = start + period;
                best = Some(Cycle {
                    start_step: start as u64,
                    period_steps: period as u64,
                    start: start as f64 / hz,
                    period: period as f64 / hz,
                    program_periods: m,
                    loop_error: error,
                    root_motion: [com[end][0] - com[start][0], com[end][1] - com[start][1]],
                });
            }
        }
    }
    best.ok_or_else(|| ExportError::NoCycle {
        needed: 2.0 * program_seconds,
        played: (states - 1) as f64 / hz,
    })
}
