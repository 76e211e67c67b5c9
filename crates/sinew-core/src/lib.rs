//! The deterministic heart of sinew: creatures, physics, programs and playback.
//!
//! - [`Creature`]: a body of particles, bones, joints, springs, torsion springs
//!   and claws, read from TOML with [`Creature::from_toml`] and validated.
//! - [`terrain`]: ground described in a few lines (stairs, slopes, rough
//!   ground, ledges, gaps, walls) and the solid profile it builds.
//! - [`Simulation`]: Verlet integration with iterative constraint relaxation
//!   after Jakobsen (2001), at a fixed step; muscles that move at a limited
//!   rate and may be force-capped.
//! - [`Program`]: the brain, a list of op-codes decoded by an [`OpcodeTable`].
//! - [`Playback`] and [`play`]: the paper's fixed-frequency deterministic loop;
//!   [`GameTick`] for real-time viewers.
//! - [`Motion`]: how a playback moved (tilt, turns, airborne share, Froude
//!   number, muscle work, cost of transport), measured after every step.
//! - [`Closure`]: whether a looped playback has settled into a cycle that
//!   goes on (the loop closure), and the pace it keeps.
//! - [`Task`]: what a program is evolved for ([`Walk`], [`Jump`], [`Climb`]),
//!   judged by a [`Scoring`], and [`evaluate`], the pure function any worker
//!   calls to score a program.
//!
//! This crate does no I/O, reads no clock and has no global random state: the
//! same inputs give bit-identical results on every run and every machine.
//! Transcendental functions come from `libm`, never from the platform.
#![warn(missing_docs)]

pub mod creature;
mod evaluate;
mod motion;
mod opcode;
pub mod physics;
mod playback;
mod program;
mod steady;
mod task;
pub mod terrain;
mod vec2;

pub use creature::{Creature, CreatureError, Problem, ProblemKind, line_column};
pub use evaluate::{Evaluation, Evaluator, evaluate};
pub use motion::{MAX_SAMPLES, Motion, SAMPLE_STEPS, STILL_DISTANCE};
pub use opcode::{Action, ClawCommand, Condition, Decoded, MuscleState, OpcodeTable, Sense};
pub use physics::{LANE_WIDTH, LaneBuffers, Simulation};
pub use playback::{GameTick, Playback, RunReport, play, steps_for_seconds};
pub use program::{Program, ProgramError};
pub use steady::{
    CLOSURE_HALF, Closure, MIN_SPAN_SECONDS, POSTURE_FLOOR, REST_SECONDS, VELOCITY_TIME, span_steps,
};
pub use task::{
    BadLimit, Climb, DEFAULT_EFFORT, DEFAULT_MAX_FROUDE, DEFAULT_MAX_TILT_DEG, Jump, Limit,
    Scoring, Task, TaskKind, UNSTABLE_FITNESS, UnknownTask, Walk,
};
pub use vec2::{Vec2, signed_angle, wrap_angle};
