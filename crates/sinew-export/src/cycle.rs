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
//!
//! A cycle that goes nowhere is refused ([`ExportError::StandsStill`]): a
//! looped program whose body has stopped has a perfect "cycle" (the body
//! standing still), which is no walk cycle. The bar is [`STILL_FRACTION`].

use sinew_core::{Creature, Program};

use crate::error::ExportError;

/// A cycle stands still when its centre of mass moves less than this share
/// of the body's size per second of cycle: 1 % of a body length per second.
/// Walking animals cover 0.5 to 3 body lengths a second and the slowest
/// example program (the caterpillar's) 0.08, so only a body that has
/// stopped (or creeps by millimetres, invisible in a game) falls below it.
pub const STILL_FRACTION: f64 = 0.01;

/// How far, as a share of the body's size, the centre of mass may wander
/// (beyond a cycle's own sway) and still count as standing still when
/// finding the moment it stopped: 5 % of its size.
const STOPPED_FRACTION: f64 = 0.05;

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
    /// The cycle's speed, m/s: the length of its root motion over its period.
    pub speed: f64,
    /// The playback's pace, m/s: the centre of mass's displacement from the
    /// start to the last state played, over the time played.
    pub pace: f64,
    /// Seconds played (the playback's last state; less than asked if the upright gate stopped it).
    pub played: f64,
}

/// The body's size, m: the larger side of its rest pose's bounding box
/// (its body length for a walker, its height for a tall one).
fn body_size(creature: &Creature) -> f64 {
    let ys = creature.particles().iter().map(|p| p.position.y);
    let height = ys.clone().fold(f64::NEG_INFINITY, f64::max) - ys.fold(f64::INFINITY, f64::min);
    creature
        .body_length()
        .max(if height.is_finite() { height } else { 0.0 })
}

fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (a[0] - b[0], a[1] - b[1]);
    libm::sqrt(dx * dx + dy * dy)
}

/// The step from which the centre of mass stays within `radius` of where it ends.
fn still_from(com: &[[f64; 2]], radius: f64) -> usize {
    let Some(&end) = com.last() else { return 0 };
    com.iter()
        .rposition(|&c| distance(c, end) > radius)
        .map_or(0, |s| s + 1)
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
///
/// # Errors
/// [`ExportError::NoCycle`] when the playback is too short to hold one;
/// [`ExportError::StandsStill`], unless `allow_still`, when the best cycle
/// moves less than [`STILL_FRACTION`] of the body's size per second.
pub fn find_cycle(
    creature: &Creature,
    program: &Program,
    positions: &[Vec<[f64; 2]>],
    com: &[[f64; 2]],
    allow_still: bool,
) -> Result<Cycle, ExportError> {
    let sim = creature.simulation();
    let hz = f64::from(sim.physics_hz);
    // An empty looped program does nothing, as a loop of one "nothing" op-code would.
    let program_seconds = program.len().max(1) as f64 / f64::from(sim.opcode_hz);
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
                    speed: distance(com[end], com[start]) / (period as f64 / hz),
                    pace: 0.0,
                    played: 0.0,
                });
            }
        }
    }
    let played = (states - 1) as f64 / hz;
    let mut cycle = best.ok_or(ExportError::NoCycle {
        needed: 2.0 * program_seconds,
        played,
    })?;
    cycle.pace = distance(com[states - 1], com[0]) / played;
    cycle.played = played;
    let size = body_size(creature);
    let moved = distance([cycle.root_motion[0], cycle.root_motion[1]], [0.0, 0.0]);
    if !allow_still && moved < STILL_FRACTION * size * cycle.period {
        // The cycle's own sway, so that a body rocking on the spot counts as still.
        let start = cycle.start_step as usize;
        let sway = (start..=start + cycle.period_steps as usize)
            .map(|s| distance(com[s], com[start]))
            .fold(0.0, f64::max);
        let from = still_from(com, STOPPED_FRACTION * size + 2.0 * sway);
        return Err(ExportError::StandsStill {
            still_from: from as f64 / hz,
            moved,
            period: cycle.period,
            size,
            played,
        });
    }
    Ok(cycle)
}

#[cfg(test)]
mod tests {
    use super::still_from;

    #[test]
    fn the_body_stands_still_from_the_first_step_it_stays_near_its_end() {
        let com: Vec<[f64; 2]> = [0.0, 0.1, 0.3, 0.6, 0.61, 0.6, 0.605, 0.6]
            .iter()
            .map(|&x| [x, 0.2])
            .collect();
        assert_eq!(still_from(&com, 0.02), 3);
        assert_eq!(still_from(&com, 0.5), 1);
        assert_eq!(still_from(&com, 1.0), 0);
        assert_eq!(still_from(&com, 0.0), 7);
    }
}
