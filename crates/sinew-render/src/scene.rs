//! Sampling a playback into poses: the one place rendering touches the simulation.
//!
//! # Sampling rule
//! A scene plays `program` on `creature` with [`sinew_core::Playback`] for
//! `N = steps_for_seconds(seconds, physics_hz)` physics steps (`round(seconds × physics_hz)`, the
//! same count as `sinew run` and evaluation use) and records a [`Pose`] every
//! `k = max(1, round(physics_hz / fps))` steps (rounded half up, in integers): after steps
//! `0, k, 2k, …` while below `N`, then after step `N`. So there are `⌈N / k⌉ + 1` poses
//! (1 when `N = 0`), the first is the rest pose and the last is the final state. With the
//! defaults (500 Hz, 30 fps, 5 s): `k = 17`, `N = 2500`, 149 poses.
//!
//! Rendering only reads the simulation: it steps the same deterministic playback and copies
//! positions and states out, so the final state (and its `state_hash`) is exactly what
//! [`sinew_core::play`] reaches. If the simulation becomes unstable, sampling stops there and the
//! poses end with the last one sampled before it.

use sinew_core::{Creature, MuscleState, Playback, Program, RunReport, Vec2, steps_for_seconds};

use crate::error::RenderError;
use crate::limits::MAX_FRAMES;
use crate::options::{check_fps, check_seconds};

/// The state of the creature at one sampled moment.
#[derive(Clone, Debug, PartialEq)]
pub struct Pose {
    /// Physics steps taken before this pose (0 for the rest pose).
    pub step: u64,
    /// Simulated time, s (`step / physics_hz`).
    pub time: f64,
    /// Particle positions, m, in creature file order.
    pub positions: Vec<Vec2>,
    /// State of each spring, in file order.
    pub springs: Vec<MuscleState>,
    /// State of each torsion spring, in file order.
    pub torsion_springs: Vec<MuscleState>,
    /// Whether each claw is sticky (told to grip), in file order.
    pub claws_sticky: Vec<bool>,
    /// Where each claw is anchored (gripping a surface), if it is, m.
    pub claw_anchors: Vec<Option<Vec2>>,
    /// The centre of mass, m.
    pub center_of_mass: Vec2,
}

impl Pose {
    fn of(playback: &Playback, physics_hz: u32) -> Self {
        let sim = playback.simulation();
        Self {
            step: sim.steps(),
            time: sim.steps() as f64 / f64::from(physics_hz),
            positions: sim.positions().to_vec(),
            springs: sim.spring_states().to_vec(),
            torsion_springs: sim.torsion_states().to_vec(),
            claws_sticky: sim.claws_sticky().to_vec(),
            claw_anchors: sim.claw_anchors().to_vec(),
            center_of_mass: sim.center_of_mass(),
        }
    }

    /// The pose's axis-aligned bounding box `(min, max)`, m, over its finite positions.
    #[must_use]
    pub fn bounds(&self) -> Option<(Vec2, Vec2)> {
        self.positions.iter().filter(|p| p.is_finite()).fold(
            None,
            |acc: Option<(Vec2, Vec2)>, p| {
                Some(match acc {
                    None => (*p, *p),
                    Some((lo, hi)) => (
                        Vec2::new(lo.x.min(p.x), lo.y.min(p.y)),
                        Vec2::new(hi.x.max(p.x), hi.y.max(p.y)),
                    ),
                })
            },
        )
    }
}

/// Physics steps between two sampled poses: `max(1, round(physics_hz / fps))`, rounded half up.
///
/// Returns 1 for `fps = 0` (which [`Scene::new`] refuses anyway).
#[must_use]
pub fn steps_per_frame(physics_hz: u32, fps: u32) -> u64 {
    if fps == 0 {
        return 1;
    }
    let (hz, fps) = (u64::from(physics_hz), u64::from(fps));
    ((2 * hz + fps) / (2 * fps)).max(1)
}

/// Poses a scene of `total_steps` steps sampled every `steps_per_frame` steps has: `⌈N / k⌉ + 1`
/// (1 when `N = 0`), when the simulation stays stable.
#[must_use]
pub fn frame_count(total_steps: u64, steps_per_frame: u64) -> u64 {
    let k = steps_per_frame.max(1);
    if total_steps == 0 {
        1
    } else {
        total_steps.div_ceil(k) + 1
    }
}

/// A program played on a creature, sampled into poses (see the module docs for the exact rule).
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    poses: Vec<Pose>,
    steps_per_frame: u64,
    total_steps: u64,
    physics_hz: u32,
    report: RunReport,
}

impl Scene {
    /// Plays `program` on `creature` for `seconds` of simulated time and samples poses at `fps`.
    ///
    /// # Errors
    /// [`RenderError::InvalidSeconds`] unless `0 < seconds <= 3600`; [`RenderError::InvalidFps`]
    /// unless `1 <= fps <= 50`; [`RenderError::TooManyFrames`] beyond 20,000 poses.
    pub fn new(
        creature: &Creature,
        program: &Program,
        seconds: f64,
        fps: u32,
    ) -> Result<Self, RenderError> {
        check_seconds(seconds)?;
        check_fps(fps)?;
        let physics_hz = creature.simulation().physics_hz;
        let total_steps = steps_for_seconds(seconds, physics_hz);
        let k = steps_per_frame(physics_hz, fps);
        let frames = frame_count(total_steps, k);
        if frames > MAX_FRAMES {
            return Err(RenderError::TooManyFrames { frames });
        }
        let mut playback = Playback::new(creature, program);
        // The report of `sinew_core::play`, loop closure included.
        playback.set_closure_end(Some(total_steps));
        let mut poses = Vec::with_capacity(frames as usize);
        poses.push(Pose::of(&playback, physics_hz));
        while playback.steps() < total_steps {
            let next = (playback.steps() + k).min(total_steps);
            playback.run_steps(next - playback.steps());
            if playback.is_unstable() {
                break;
            }
            poses.push(Pose::of(&playback, physics_hz));
        }
        Ok(Self {
            poses,
            steps_per_frame: k,
            total_steps,
            physics_hz,
            report: playback.report(),
        })
    }

    /// The sampled poses, in time order; never empty (the first is the rest pose).
    #[must_use]
    pub fn poses(&self) -> &[Pose] {
        &self.poses
    }

    /// Physics steps between two poses (the last interval may be shorter).
    #[must_use]
    pub fn steps_per_frame(&self) -> u64 {
        self.steps_per_frame
    }

    /// Physics steps the scene plays: `round(seconds × physics_hz)`.
    #[must_use]
    pub fn total_steps(&self) -> u64 {
        self.total_steps
    }

    /// The creature's physics steps per second.
    #[must_use]
    pub fn physics_hz(&self) -> u32 {
        self.physics_hz
    }

    /// The measures of the whole playback, identical to [`sinew_core::play`]'s for the same
    /// creature, program and seconds (same `state_hash`).
    #[must_use]
    pub fn report(&self) -> &RunReport {
        &self.report
    }

    /// The centre of mass at the start, m.
    #[must_use]
    pub fn start_center_of_mass(&self) -> Vec2 {
        self.poses.first().map_or(Vec2::ZERO, |p| p.center_of_mass)
    }
}
