//! A creature as JSON for drawing: its parts at rest, its world and its op-code table.

use serde::Serialize;
use sinew_core::{Creature, OpcodeTable};

/// A particle at rest.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub(crate) struct ParticleJson {
    /// Its name.
    pub name: String,
    /// Initial position `[x, y]`, m.
    pub position: [f64; 2],
    /// Mass, kg.
    pub mass: f64,
}

/// A bone between two particles (indices into `particles`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub(crate) struct BoneJson {
    /// First particle.
    pub a: usize,
    /// Second particle.
    pub b: usize,
    /// Rest length, m.
    pub length: f64,
}

/// A joint limit at the middle of three particles.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub(crate) struct JointJson {
    /// `[a, b, c]`; `b` is the joint.
    pub particles: [usize; 3],
    /// Smallest bend, degrees.
    pub min_angle: f64,
    /// Largest bend, degrees.
    pub max_angle: f64,
}

/// A linear muscle.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub(crate) struct SpringJson {
    /// Its name.
    pub name: String,
    /// First particle.
    pub a: usize,
    /// Second particle.
    pub b: usize,
    /// Stiffness, N/m.
    pub stiffness: f64,
    /// Rest length, m.
    pub rest_length: f64,
    /// Contracted length as a fraction of rest.
    pub contracted: f64,
    /// Stretched length as a multiple of rest.
    pub stretched: f64,
}

/// An angular muscle.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub(crate) struct TorsionJson {
    /// Its name.
    pub name: String,
    /// `[a, b, c]`; `b` is where it acts.
    pub particles: [usize; 3],
    /// Stiffness, N·m/rad.
    pub stiffness: f64,
    /// Rest bend, degrees.
    pub rest_angle: f64,
    /// Contracted bend, degrees.
    pub contracted_angle: f64,
    /// Stretched bend, degrees.
    pub stretched_angle: f64,
}

/// A claw on one particle.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub(crate) struct ClawJson {
    /// Its name.
    pub name: String,
    /// The particle that grips.
    pub particle: usize,
}

/// A static segment of the world.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub(crate) struct SegmentJson {
    /// One end `[x, y]`, m.
    pub from: [f64; 2],
    /// The other end `[x, y]`, m.
    pub to: [f64; 2],
    /// Friction coefficient.
    pub friction: f64,
}

/// The world the creature lives in.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub(crate) struct WorldJson {
    /// Height of the floor, m.
    pub ground: f64,
    /// Gravity `[x, y]`, m/s².
    pub gravity: [f64; 2],
    /// Floor friction coefficient.
    pub friction: f64,
    /// Segments (walls, steps, ledges).
    pub segments: Vec<SegmentJson>,
    /// The terrain's surface, `[x, y]` vertices in order of x from x = −10 km
    /// to 10 km (solid below); empty for the flat floor at `ground`.
    pub terrain: Vec<[f64; 2]>,
}

/// One entry of the op-code table.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub(crate) struct OpcodeJson {
    /// The op-code.
    pub opcode: u32,
    /// What it does, e.g. `spring belly: contract`.
    pub text: String,
}

/// What `GET /api/runs/{id}/creature` returns.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub(crate) struct CreatureJson {
    /// The creature's name.
    pub name: String,
    /// Physics steps per second.
    pub physics_hz: u32,
    /// Op-codes per second.
    pub opcode_hz: u32,
    /// Total mass, kg.
    pub total_mass: f64,
    /// Width of the rest pose, m.
    pub body_length: f64,
    /// The world.
    pub world: WorldJson,
    /// Particles, in file order.
    pub particles: Vec<ParticleJson>,
    /// Bones.
    pub bones: Vec<BoneJson>,
    /// Joints.
    pub joints: Vec<JointJson>,
    /// Springs (file order numbers their op-codes).
    pub springs: Vec<SpringJson>,
    /// Torsion springs.
    pub torsion_springs: Vec<TorsionJson>,
    /// Claws.
    pub claws: Vec<ClawJson>,
    /// The valid op-codes; every op-code `>= opcodes.len()` is "nothing".
    pub opcodes: Vec<OpcodeJson>,
    /// The creature file's text, as recorded with the run.
    pub source: String,
}

impl CreatureJson {
    /// Describes `creature`, whose file text is `source`.
    #[must_use]
    pub(crate) fn new(creature: &Creature, source: &str) -> Self {
        let world = creature.world();
        let table = OpcodeTable::new(creature);
        Self {
            name: creature.name().to_owned(),
            physics_hz: creature.simulation().physics_hz,
            opcode_hz: creature.simulation().opcode_hz,
            total_mass: creature.total_mass(),
            body_length: creature.body_length(),
            world: WorldJson {
                ground: world.ground,
                gravity: [world.gravity.x, world.gravity.y],
                friction: world.friction,
                segments: world
                    .segments
                    .iter()
                    .map(|s| SegmentJson {
                        from: [s.from.x, s.from.y],
                        to: [s.to.x, s.to.y],
                        friction: s.friction,
                    })
                    .collect(),
                terrain: world.ground_profile().map_or_else(Vec::new, |g| {
                    g.outline(-1.0e4, 1.0e4)
                        .into_iter()
                        .map(|v| [v.x, v.y])
                        .collect()
                }),
            },
            particles: creature
                .particles()
                .iter()
                .map(|p| ParticleJson {
                    name: p.name.clone(),
                    position: [p.position.x, p.position.y],
                    mass: p.mass,
                })
                .collect(),
            bones: creature
                .bones()
                .iter()
                .map(|b| BoneJson {
                    a: b.a,
                    b: b.b,
                    length: b.length,
                })
                .collect(),
            joints: creature
                .joints()
                .iter()
                .map(|j| JointJson {
                    particles: j.particles,
                    min_angle: j.min_angle.to_degrees(),
                    max_angle: j.max_angle.to_degrees(),
                })
                .collect(),
            springs: creature
                .springs()
                .iter()
                .map(|s| SpringJson {
                    name: s.name.clone(),
                    a: s.a,
                    b: s.b,
                    stiffness: s.stiffness,
                    rest_length: s.rest_length,
                    contracted: s.contracted,
                    stretched: s.stretched,
                })
                .collect(),
            torsion_springs: creature
                .torsion_springs()
                .iter()
                .map(|t| TorsionJson {
                    name: t.name.clone(),
                    particles: t.particles,
                    stiffness: t.stiffness,
                    rest_angle: t.rest_angle.to_degrees(),
                    contracted_angle: t.contracted_angle.to_degrees(),
                    stretched_angle: t.stretched_angle.to_degrees(),
                })
                .collect(),
            claws: creature
                .claws()
                .iter()
                .map(|c| ClawJson {
                    name: c.name.clone(),
                    particle: c.particle,
                })
                .collect(),
            opcodes: table
                .entries()
                .map(|(opcode, text)| OpcodeJson {
                    opcode,
                    text: text.to_owned(),
                })
                .collect(),
            source: source.to_owned(),
        }
    }
}
