//! Replays: a program played with sinew-core's deterministic [`Playback`], sampled into frames.
//!
//! Frame `k` is the state after physics step `⌊k · physics_hz / fps⌋`, so frames are evenly
//! spaced in simulated time and every frame is a state the offline playback really reaches
//! (the same bits `sinew run` computes). The browser only draws them.

use serde::Serialize;
use sinew_core::{Creature, MuscleState, Playback, Program, RunReport, Task, steps_for_seconds};

/// Frames per second when `?fps=` is not given: 30.
pub const DEFAULT_FPS: u32 = 30;
/// Most frames per second a replay may ask for: 120.
pub const MAX_FPS: u32 = 120;
/// Longest replay, in simulated seconds: 120.
pub const MAX_SECONDS: f64 = 120.0;
/// Most physics steps one replay may take (it bounds the work of one request): 2,000,000.
pub const MAX_STEPS: u64 = 2_000_000;

/// A muscle's commanded state in a frame: `contracted`, `relaxed` or `stretched`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum FrameMuscle {
    /// Natural length (or angle) set to the contracted value.
    Contracted,
    /// Natural length (or angle) at rest.
    Relaxed,
    /// Natural length (or angle) set to the stretched value.
    Stretched,
}

impl From<MuscleState> for FrameMuscle {
    fn from(s: MuscleState) -> Self {
        match s {
            MuscleState::Contracted => Self::Contracted,
            MuscleState::Relaxed => Self::Relaxed,
            MuscleState::Stretched => Self::Stretched,
        }
    }
}

/// A claw's state in a frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum FrameClaw {
    /// Released (open): it moves like any particle.
    Released,
    /// Told to grip, but touching nothing yet: it anchors as soon as it touches a surface.
    Gripping,
    /// Gripping a surface: anchored where it touched, immovable until released.
    Anchored,
}

/// One sampled moment of a replay.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Frame {
    /// Simulated time of this state, s (`step / physics_hz`).
    pub t: f64,
    /// Physics steps taken to reach it.
    pub step: u64,
    /// Every particle's position `[x, y]`, m, in creature file order.
    pub positions: Vec<[f64; 2]>,
    /// Every spring's state, in file order.
    pub springs: Vec<FrameMuscle>,
    /// Every torsion spring's state, in file order.
    pub torsion_springs: Vec<FrameMuscle>,
    /// Every claw's state, in file order.
    pub claws: Vec<FrameClaw>,
    /// The centre of mass `[x, y]`, m.
    pub com: [f64; 2],
    /// Index into the program of the op-code issued most recently (`null` before the first).
    pub op: Option<usize>,
}

/// The measures of the whole replay (not only of the sampled frames): the
/// run report in its one JSON form, the form `sinew run --json` prints
/// ([`RunReport`]'s JSON form), and the task's fitness.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReplaySummary {
    /// The report's fields (seconds, steps, displacement, max height,
    /// instability, tilt, motion, loop closure, state hash, ...).
    #[serde(flatten)]
    pub report: RunReport,
    /// The task's fitness of this replay (`null` when unstable), m.
    pub fitness: Option<f64>,
}

/// A sampled replay: what `GET /api/runs/{id}/generations/{g}/replay` returns.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Replay {
    /// Frames per second of simulated time.
    pub fps: u32,
    /// Simulated seconds asked for.
    pub seconds: f64,
    /// Physics steps per second of the creature.
    pub physics_hz: u32,
    /// Op-codes issued per second of the creature.
    pub opcode_hz: u32,
    /// The frames, from the rest pose at `t = 0`, evenly spaced by `1/fps` s.
    pub frames: Vec<Frame>,
    /// Measures of the whole replay.
    pub summary: ReplaySummary,
}

/// Why a replay was not computed: the request asked for too much or for nonsense.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ReplayLimitError {
    /// `fps` is out of `1..=MAX_FPS`.
    #[error("fps is {0}, but it must be a whole number from 1 to {MAX_FPS}")]
    Fps(u32),
    /// `seconds` is out of `(0, MAX_SECONDS]`.
    #[error("seconds is {0}, but it must be greater than 0 and at most {MAX_SECONDS}")]
    Seconds(f64),
    /// The replay would take too many physics steps.
    #[error(
        "{steps} physics steps are too many for one replay (at most {MAX_STEPS}); ask for fewer seconds"
    )]
    Steps {
        /// The steps it would take.
        steps: u64,
    },
}

/// Plays `program` on `creature` for `seconds` and samples `fps` frames per second.
///
/// # Errors
/// [`ReplayLimitError`] when `fps`, `seconds` or the resulting step count are out of range.
pub fn replay(
    creature: &Creature,
    program: &Program,
    task: &dyn Task,
    fps: u32,
    seconds: f64,
) -> Result<Replay, ReplayLimitError> {
    if !(1..=MAX_FPS).contains(&fps) {
        return Err(ReplayLimitError::Fps(fps));
    }
    if !(seconds.is_finite() && seconds > 0.0 && seconds <= MAX_SECONDS) {
        return Err(ReplayLimitError::Seconds(seconds));
    }
    let settings = creature.simulation();
    let physics_hz = settings.physics_hz;
    let total = steps_for_seconds(seconds, physics_hz);
    if total > MAX_STEPS {
        return Err(ReplayLimitError::Steps { steps: total });
    }
    let mut playback = Playback::new(creature, program);
    playback.set_tilt_gate(task.tilt_gate());
    let hz = u64::from(physics_hz);
    let per_second = u64::from(fps);
    let mut frames = Vec::new();
    let mut k: u64 = 0;
    loop {
        let target = k * hz / per_second;
        if target > total {
            break;
        }
        playback.run_steps(target - playback.steps());
        if playback.is_stopped() {
            break;
        }
        frames.push(frame(&playback, physics_hz));
        k += 1;
    }
    playback.run_steps(total.saturating_sub(playback.steps()));
    let report = playback.report();
    let fitness = task.fitness(&report);
    Ok(Replay {
        fps,
        seconds,
        physics_hz,
        opcode_hz: settings.opcode_hz,
        frames,
        summary: ReplaySummary {
            report,
            fitness: fitness.is_finite().then_some(fitness),
        },
    })
}

fn frame(playback: &Playback, physics_hz: u32) -> Frame {
    let sim = playback.simulation();
    let com = sim.center_of_mass();
    Frame {
        t: sim.steps() as f64 / f64::from(physics_hz),
        step: sim.steps(),
        positions: sim.positions().iter().map(|p| [p.x, p.y]).collect(),
        springs: sim.spring_states().iter().map(|&s| s.into()).collect(),
        torsion_springs: sim.torsion_states().iter().map(|&s| s.into()).collect(),
        claws: sim
            .claws_sticky()
            .iter()
            .zip(sim.claw_anchors())
            .map(|(&sticky, anchor)| match (sticky, anchor) {
                (_, Some(_)) => FrameClaw::Anchored,
                (true, None) => FrameClaw::Gripping,
                (false, None) => FrameClaw::Released,
            })
            .collect(),
        com: [com.x, com.y],
        op: playback.last_opcode_index(),
    }
}

#[cfg(test)]
mod tests {
    use sinew_core::{Walk, play};

    use super::*;

    const INCHWORM: &str = include_str!("../../../examples/creatures/inchworm.toml");

    fn worm() -> Creature {
        Creature::from_toml(INCHWORM).expect("the example inchworm is valid")
    }

    #[test]
    fn frames_are_evenly_spaced_and_end_where_offline_playback_ends() {
        let creature = worm();
        let program = Program::new(vec![5, 4, 0, 7, 7, 7, 3, 6, 2, 7, 7, 7], true);
        let task = Walk {
            seconds: 2.0,
            scoring: sinew_core::Scoring::PAPER,
        };
        let r = replay(&creature, &program, &task, 30, 2.0).expect("in range");
        assert_eq!(r.frames.len(), 61);
        assert_eq!(r.frames[0].t, 0.0);
        assert_eq!(r.frames[0].op, None);
        assert_eq!(r.frames[60].step, 1000);
        for w in r.frames.windows(2) {
            let dt = w[1].t - w[0].t;
            assert!((dt - 1.0 / 30.0).abs() < 0.002 + 1e-9, "{dt}");
        }
        let offline = play(&creature, &program, 2.0);
        assert_eq!(r.summary.report.state_hash, offline.state_hash);
        assert_eq!(r.summary.report.displacement, offline.displacement);
        assert_eq!(r.summary.fitness, Some(offline.displacement));
        assert!(r.frames.iter().all(|f| f.positions.len() == 3));
        assert!(
            r.frames
                .iter()
                .any(|f| f.claws.contains(&FrameClaw::Anchored))
        );
        assert!(
            r.frames
                .iter()
                .any(|f| f.springs == [FrameMuscle::Contracted])
        );
        assert!(r.frames.iter().any(|f| f.op.is_some_and(|i| i > 0)));
    }

    #[test]
    fn limits_are_refused() {
        let creature = worm();
        let program = Program::new(vec![], true);
        let task = Walk {
            seconds: 1.0,
            scoring: sinew_core::Scoring::PAPER,
        };
        assert_eq!(
            replay(&creature, &program, &task, 0, 1.0),
            Err(ReplayLimitError::Fps(0))
        );
        assert_eq!(
            replay(&creature, &program, &task, 121, 1.0),
            Err(ReplayLimitError::Fps(121))
        );
        for s in [0.0, -1.0, f64::NAN, 1000.0] {
            assert!(matches!(
                replay(&creature, &program, &task, 30, s),
                Err(ReplayLimitError::Seconds(_))
            ));
        }
    }
}
