//! Terrain: ground described in a few lines (stairs, slopes, rough ground,
//! ledges, gaps, walls), read from `[[world.terrain]]` or a terrain file and
//! checked (`read.rs`), and the solid ground profile it builds (`profile.rs`).
//! How a particle is pushed out of that ground is physics
//! (`physics/ground_contact.rs`).

mod feature;
mod profile;
mod read;

pub use feature::{MAX_TERRAIN_VERTICES, Terrain, TerrainFeature};
pub use profile::GroundProfile;
