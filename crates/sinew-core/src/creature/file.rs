//! The on-disk TOML shape of a creature file, kept apart from the validated model.
//!
//! Every field keeps its source span (`Spanned`) so that validation can point
//! at the exact place of a mistake. Lists are read as `Vec` and their length
//! checked by validation, so that "a position of three numbers" gets a sinew
//! message instead of a serde one.

use serde::Deserialize;
use toml::Spanned;

pub(crate) type Name = Spanned<String>;
pub(crate) type Numbers = Spanned<Vec<Spanned<f64>>>;
pub(crate) type Names = Spanned<Vec<Name>>;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct CreatureFile {
    pub name: Name,
    #[serde(default)]
    pub world: Option<Spanned<WorldFile>>,
    #[serde(default)]
    pub simulation: Option<Spanned<SimulationFile>>,
    #[serde(default, rename = "particle")]
    pub particles: Vec<Spanned<ParticleFile>>,
    #[serde(default, rename = "bone")]
    pub bones: Vec<Spanned<BoneFile>>,
    #[serde(default, rename = "joint")]
    pub joints: Vec<Spanned<JointFile>>,
    #[serde(default, rename = "spring")]
    pub springs: Vec<Spanned<SpringFile>>,
    #[serde(default, rename = "torsion_spring")]
    pub torsion_springs: Vec<Spanned<TorsionSpringFile>>,
    #[serde(default, rename = "claw")]
    pub claws: Vec<Spanned<ClawFile>>,
    #[serde(default)]
    pub senses: Option<Spanned<SensesFile>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SensesFile {
    pub touch: Option<Names>,
    pub joints: Option<Spanned<bool>>,
    pub torsion_springs: Option<Spanned<bool>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct WorldFile {
    pub gravity: Option<Numbers>,
    pub ground: Option<Spanned<f64>>,
    pub friction: Option<Spanned<f64>>,
    pub air_damping: Option<Spanned<f64>>,
    pub grip_distance: Option<Spanned<f64>>,
    pub contraction_time: Option<Spanned<f64>>,
    pub muscle_strength: Option<Spanned<f64>>,
    #[serde(default, rename = "segment")]
    pub segments: Vec<Spanned<SegmentFile>>,
    #[serde(default)]
    pub terrain: Vec<Spanned<TerrainFeatureFile>>,
}

/// One `[[world.terrain]]` (or `[[terrain]]` of a terrain file): every key of
/// every kind, optional, so that validation can say which keys a kind takes.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct TerrainFeatureFile {
    pub kind: Name,
    pub at: Option<Spanned<f64>>,
    pub step_height: Option<Spanned<f64>>,
    pub step_depth: Option<Spanned<f64>>,
    pub count: Option<Spanned<i64>>,
    pub height: Option<Spanned<f64>>,
    pub length: Option<Spanned<f64>>,
    pub angle: Option<Spanned<f64>>,
    pub amplitude: Option<Spanned<f64>>,
    pub spacing: Option<Spanned<f64>>,
    pub seed: Option<Spanned<i64>>,
    pub width: Option<Spanned<f64>>,
    pub depth: Option<Spanned<f64>>,
    pub thickness: Option<Spanned<f64>>,
}

/// A terrain file: an optional name and its `[[terrain]]` features.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct TerrainFile {
    pub name: Option<Name>,
    #[serde(default)]
    pub terrain: Vec<Spanned<TerrainFeatureFile>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SegmentFile {
    pub from: Numbers,
    pub to: Numbers,
    pub friction: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SimulationFile {
    pub physics_hz: Option<Spanned<i64>>,
    pub opcode_hz: Option<Spanned<i64>>,
    pub iterations: Option<Spanned<i64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ParticleFile {
    pub name: Name,
    pub position: Numbers,
    pub mass: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct BoneFile {
    pub between: Names,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct JointFile {
    pub particles: Names,
    pub min_angle: Spanned<f64>,
    pub max_angle: Spanned<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SpringFile {
    pub name: Option<Name>,
    pub between: Names,
    pub stiffness: Spanned<f64>,
    pub damping: Option<Spanned<f64>>,
    pub contracted: Option<Spanned<f64>>,
    pub stretched: Option<Spanned<f64>>,
    pub contraction_time: Option<Spanned<f64>>,
    pub max_force: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct TorsionSpringFile {
    pub name: Option<Name>,
    pub particles: Names,
    pub stiffness: Spanned<f64>,
    pub damping: Option<Spanned<f64>>,
    pub contracted_angle: Option<Spanned<f64>>,
    pub stretched_angle: Option<Spanned<f64>>,
    pub contraction_time: Option<Spanned<f64>>,
    pub max_torque: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ClawFile {
    pub name: Option<Name>,
    pub particle: Name,
}
