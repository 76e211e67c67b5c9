//! Animations out of sinew, for game engines and DCC tools: a recorded
//! playback ([`record`], [`Animation`]) written as glTF 2.0 ([`to_glb`],
//! [`to_gltf`]) or as the documented `sinew-animation` keyframe JSON
//! ([`to_json`]), optionally as one loopable cycle of a walk ([`Cycle`]).
//!
//! Keyframes fall on simulated states (never between them), so a track at a
//! keyframe time is exactly the state `sinew trace` has at that step, up to
//! the float32 glTF stores. Pure functions: the same inputs give the same
//! bytes.

mod cycle;
mod error;
mod gltf;
mod json;
mod record;

pub use cycle::{Cycle, STILL_FRACTION};
pub use error::ExportError;
pub use gltf::{GltfOptions, to_glb, to_gltf};
pub use json::{FORMAT, VERSION, to_json};
pub use record::{ActuatorFrame, Animation, BoneTrack, ExportOptions, ParticleTrack, record};
