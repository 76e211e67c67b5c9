//! The physics: position Verlet with iterative constraint relaxation, after Jakobsen (2001).
//!
//! See [`Simulation`] for the step, [`Simulation::step_together`] and
//! [`LaneBuffers`] for stepping many programs at once as vector lanes, and
//! `docs/physics.md` for the model and its choices.

mod hash;
mod lanes;
mod simulation;

pub use hash::StateHasher;
pub use lanes::{LANE_WIDTH, LaneBuffers};
pub(crate) use simulation::StepSummary;
#[cfg(test)]
pub(crate) use simulation::rotation_sums;
pub use simulation::{MAX_COORDINATE, MAX_SPEED, Simulation};
