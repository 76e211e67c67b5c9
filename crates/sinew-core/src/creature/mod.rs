//! Creatures: the TOML file format, its validation, and the validated model.
//!
//! The file format is documented key by key in `docs/creature-format.md`.

mod error;
pub(crate) mod file;
mod model;
pub(crate) mod parse;
mod random;
pub(crate) mod schema;

pub use error::{CreatureError, Problem, ProblemKind, line_column};
pub use model::{
    Bone, Claw, Creature, DEFAULT_CONTRACTED_RATIO, DEFAULT_CONTRACTION_TIME, DEFAULT_FRICTION,
    DEFAULT_GRAVITY, DEFAULT_GRIP_DISTANCE, DEFAULT_ITERATIONS, DEFAULT_OPCODE_HZ,
    DEFAULT_PHYSICS_HZ, DEFAULT_STRETCHED_RATIO, DEFAULT_TORSION_SWING_DEGREES, Joint,
    MAX_CONTRACTION_TIME, Particle, Segment, Senses, SimulationSettings, Spring, TorsionSpring,
    World, bend_angle,
};
pub use random::{
    BodyKind, BodyPlan, MAX_ATTEMPTS, MAX_LEGS, MAX_SEGMENTS, MAX_SIZE, MIN_LEGS, MIN_SEGMENTS,
    MIN_SIZE, RandomCreature, RandomCreatureError, RandomOptions, STAND_DRIFT, STAND_FRACTION,
    STAND_SECONDS, SegmentClaws, SegmentMuscles, Standing, random_creature,
    random_creature_from_seed, standing,
};
pub use schema::{
    Key, KeyDefault, KeyType, SCHEMA, Schema, TABLES, TERRAIN_COMMON, TERRAIN_FILE_LIST,
    TERRAIN_KINDS, Table, TableForm, TerrainKind,
};
