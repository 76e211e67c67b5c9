//! The physics: position Verlet with iterative constraint relaxation, after Jakobsen (2001).
//!
//! See [`Simulation`] for the step, [`Simulation::step_together`] and
//! [`LaneBuffers`] for stepping many programs at once as vector lanes, and
//! `docs/physics.md` for the model and its choices.
//!
//! What lives where: `model.rs` the fixed part of a simulation (constraints,
//! muscles, surfaces); `kernels.rs` what one spring, bone, joint, contact or
//! particle does in a step, written once over `real.rs`'s [`f64`]-or-lanes
//! number; `simulation.rs` the scalar step (one simulation, interleaved
//! positions); `lanes.rs` the lane step (eight simulations as
//! structure-of-arrays vectors); `ground_contact.rs` the push out of a
//! terrain's ground; `hash.rs` the state hash. Each driver depends on the
//! kernels, the lanes on the scalar type they load and store, and nothing
//! on the lanes.

pub(crate) mod ground_contact;
mod hash;
mod kernels;
mod lanes;
mod model;
mod real;
mod simulation;

pub use hash::StateHasher;
pub use lanes::LaneBuffers;
pub use model::{MAX_COORDINATE, MAX_SPEED};
pub use real::LANE_WIDTH;
pub use simulation::Simulation;
pub(crate) use simulation::StepSummary;
#[cfg(test)]
pub(crate) use simulation::rotation_sums;
