//! The validated creature: particles, bones, joints, muscles and claws, by index.

use core::f64::consts::PI;

use super::schema::{DEFAULT_AIR_DAMPING, DEFAULT_GROUND};
use crate::terrain::{GroundProfile, TerrainFeature};
use crate::vec2::{Vec2, signed_angle};

/// Gravity when `[world] gravity` is absent: Earth's, pointing down (m/s²).
pub const DEFAULT_GRAVITY: Vec2 = Vec2::new(0.0, -9.81);
/// Friction coefficient when `[world] friction` is absent.
pub const DEFAULT_FRICTION: f64 = 0.8;
/// Distance (m) within which a gripping claw catches a surface, when `[world] grip_distance` is absent.
pub const DEFAULT_GRIP_DISTANCE: f64 = 0.01;
/// Physics steps per second when `[simulation] physics_hz` is absent (the paper's `FIXED_DT = 1/500`).
pub const DEFAULT_PHYSICS_HZ: u32 = 500;
/// Op-codes per second when `[simulation] opcode_hz` is absent (the paper's `OPCODE_DT = 1/200`).
pub const DEFAULT_OPCODE_HZ: u32 = 200;
/// Constraint relaxation passes per physics step when `[simulation] iterations` is absent.
pub const DEFAULT_ITERATIONS: u32 = 4;
/// Contracted natural length of a spring, as a fraction of its rest length (the paper's "half").
pub const DEFAULT_CONTRACTED_RATIO: f64 = 0.5;
/// Stretched natural length of a spring, as a multiple of its rest length (the paper's "double").
pub const DEFAULT_STRETCHED_RATIO: f64 = 2.0;
/// How far (degrees) a torsion spring's contracted and stretched natural angles lie from its rest angle by default.
pub const DEFAULT_TORSION_SWING_DEGREES: f64 = 45.0;
/// Seconds a muscle takes for a full relaxed-to-contracted change when
/// `[world] contraction_time` is absent. `0` is the paper's instant switch.
pub const DEFAULT_CONTRACTION_TIME: f64 = 0.15;
/// Longest `contraction_time` a file may ask for, s.
pub const MAX_CONTRACTION_TIME: f64 = 60.0;

/// The environment a creature lives in.
#[derive(Clone, Debug, PartialEq)]
pub struct World {
    /// Gravitational acceleration, m/s². Default `[0, -9.81]`.
    pub gravity: Vec2,
    /// Height of the flat floor, m. Default 0. Particles never end a step below it.
    pub ground: f64,
    /// Coulomb friction coefficient of the floor (and of segments that set none), `0..=1`. Default 0.8.
    pub friction: f64,
    /// Velocity damping, per second, `>= 0`. Default 0 (none). Each step scales velocity by `exp(-air_damping·dt)`.
    pub air_damping: f64,
    /// Distance (m, `>= 0`) within which a gripping claw counts as touching a surface. Default 0.01.
    pub grip_distance: f64,
    /// Extra static surfaces: walls, steps, ledges.
    pub segments: Vec<Segment>,
    /// Ground features that reshape the floor (`[[world.terrain]]`): stairs,
    /// slopes, rough ground, gaps and walls. Empty (the default): the flat floor.
    pub terrain: Vec<TerrainFeature>,
    /// Default `contraction_time` of every spring and torsion spring, s,
    /// `0..=60`. Default [`DEFAULT_CONTRACTION_TIME`]; 0 is the paper's instant switch.
    pub contraction_time: f64,
    /// Default force cap of every muscle, as a multiple of the creature's
    /// weight (`> 0`); `None` (the default) leaves muscles uncapped. See
    /// [`Spring::max_force`] and [`TorsionSpring::max_torque`].
    pub muscle_strength: Option<f64>,
}

impl World {
    /// The solid ground of the terrain, or `None` for the flat floor at `ground`.
    #[must_use]
    pub fn ground_profile(&self) -> Option<GroundProfile> {
        (!self.terrain.is_empty()).then(|| GroundProfile::new(self.ground, &self.terrain))
    }

    /// The height of the ground's surface at `x`, m: the floor, or the
    /// terrain's top there. Builds the terrain's profile: callers that ask
    /// often keep a [`World::ground_profile`].
    #[must_use]
    pub fn ground_height_at(&self, x: f64) -> f64 {
        self.ground_profile()
            .map_or(self.ground, |g| g.height_at(x))
    }
}

impl Default for World {
    fn default() -> Self {
        Self {
            gravity: DEFAULT_GRAVITY,
            ground: DEFAULT_GROUND,
            friction: DEFAULT_FRICTION,
            air_damping: DEFAULT_AIR_DAMPING,
            grip_distance: DEFAULT_GRIP_DISTANCE,
            segments: Vec::new(),
            terrain: Vec::new(),
            contraction_time: DEFAULT_CONTRACTION_TIME,
            muscle_strength: None,
        }
    }
}

/// A static, two-sided line segment that particles collide with and claws grip.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    /// One end, m.
    pub from: Vec2,
    /// The other end, m. Never equal to `from`.
    pub to: Vec2,
    /// Coulomb friction coefficient, `0..=1`. Default: the world's friction.
    pub friction: f64,
}

/// Timing and solver settings: how the simulation is stepped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SimulationSettings {
    /// Physics steps per second, `1..=100000`. Default 500 (step `dt = 1/500 s`).
    pub physics_hz: u32,
    /// Op-codes issued per second, `1..=100000`. Default 200 (one every 1/200 s).
    pub opcode_hz: u32,
    /// Constraint relaxation passes per step, `1..=1000`. Default 4.
    pub iterations: u32,
}

impl Default for SimulationSettings {
    fn default() -> Self {
        Self {
            physics_hz: DEFAULT_PHYSICS_HZ,
            opcode_hz: DEFAULT_OPCODE_HZ,
            iterations: DEFAULT_ITERATIONS,
        }
    }
}

/// A point mass.
#[derive(Clone, Debug, PartialEq)]
pub struct Particle {
    /// Unique name.
    pub name: String,
    /// Initial position, m.
    pub position: Vec2,
    /// Mass, kg, `> 0`. Default 1.
    pub mass: f64,
}

/// A rigid distance constraint; its length is the initial distance of its particles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bone {
    /// Index of the first particle.
    pub a: usize,
    /// Index of the second particle.
    pub b: usize,
    /// Rest length, m, `> 0`.
    pub length: f64,
}

/// An angle limit at the middle particle of three.
///
/// The angle is the *bend*: the signed angle from the direction `a → b` to
/// the direction `b → c`, counter-clockwise positive, in `(-180°, 180°]`.
/// A straight limb has angle 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Joint {
    /// Particle indices `[a, b, c]`; `b` is the joint.
    pub particles: [usize; 3],
    /// Smallest allowed bend, radians, `-π..=max_angle`.
    pub min_angle: f64,
    /// Largest allowed bend, radians, `min_angle..=π`.
    pub max_angle: f64,
}

/// A linear muscle: Hooke's law with a natural length the brain sets.
#[derive(Clone, Debug, PartialEq)]
pub struct Spring {
    /// Name used in listings. Default `"a-b"` from the particle names.
    pub name: String,
    /// Index of the first particle.
    pub a: usize,
    /// Index of the second particle.
    pub b: usize,
    /// Stiffness `k`, N/m, `> 0`.
    pub stiffness: f64,
    /// Damping along the axis, N·s/m, `>= 0`. Default 0.
    pub damping: f64,
    /// Relaxed natural length: the initial distance, m, `> 0`.
    pub rest_length: f64,
    /// Contracted natural length as a fraction of `rest_length`, `(0, 1]`. Default 0.5.
    pub contracted: f64,
    /// Stretched natural length as a multiple of `rest_length`, `>= 1`, at most 100. Default 2.
    pub stretched: f64,
    /// Seconds for a full relaxed-to-contracted change of the natural length,
    /// `0..=60`; the natural length moves towards the commanded one at that
    /// constant rate. Default `[world] contraction_time`; 0 switches at once (the paper).
    pub contraction_time: f64,
    /// Largest axial force, N, `> 0`: the spring's force (elastic plus
    /// damping) is clamped to `±max_force`. Default: `[world] muscle_strength`
    /// times the creature's weight, or `None` (uncapped).
    pub max_force: Option<f64>,
}

impl Spring {
    /// Natural length in each state, m: `[contracted, relaxed, stretched]`.
    #[must_use]
    pub fn natural_lengths(&self) -> [f64; 3] {
        [
            self.rest_length * self.contracted,
            self.rest_length,
            self.rest_length * self.stretched,
        ]
    }
}

/// An angular muscle at the middle particle of three.
///
/// Its angle is the bend defined as for [`Joint`].
#[derive(Clone, Debug, PartialEq)]
pub struct TorsionSpring {
    /// Name used in listings. Default: the middle particle's name.
    pub name: String,
    /// Particle indices `[a, b, c]`; `b` is where the torque acts.
    pub particles: [usize; 3],
    /// Stiffness `k`, N·m/rad, `> 0`.
    pub stiffness: f64,
    /// Angular damping, N·m·s/rad, `>= 0`. Default 0.
    pub damping: f64,
    /// Relaxed natural angle: the initial bend, radians.
    pub rest_angle: f64,
    /// Contracted natural angle, radians, `-π..=π`. Default `rest_angle − 45°` (clamped).
    pub contracted_angle: f64,
    /// Stretched natural angle, radians, `-π..=π`. Default `rest_angle + 45°` (clamped).
    pub stretched_angle: f64,
    /// Seconds for a full relaxed-to-contracted change of the natural angle,
    /// `0..=60`, as for [`Spring::contraction_time`]. Default `[world] contraction_time`.
    pub contraction_time: f64,
    /// Largest torque, N·m, `> 0`: the torque (elastic plus damping) is
    /// clamped to `±max_torque`. Default: `[world] muscle_strength` times the
    /// creature's weight times the mean of the two arms' rest lengths, or `None`.
    pub max_torque: Option<f64>,
}

impl TorsionSpring {
    /// Natural angle in each state, radians: `[contracted, relaxed, stretched]`.
    #[must_use]
    pub fn natural_angles(&self) -> [f64; 3] {
        [self.contracted_angle, self.rest_angle, self.stretched_angle]
    }
}

/// A gripping extremity on one particle.
#[derive(Clone, Debug, PartialEq)]
pub struct Claw {
    /// Name used in listings. Default: the particle's name.
    pub name: String,
    /// Index of the particle that grips.
    pub particle: usize,
}

/// What the creature's program can sense (`[senses]`): each sense adds two
/// conditional op-codes after the actuators' (see `docs/programs.md`).
///
/// Fixed when the creature is read, from its own starting pose: a creature
/// moved onto another terrain ([`Creature::with_terrain`]) keeps the same
/// senses, so a program means the same on every ground.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Senses {
    /// Particles whose touch the program feels, in this order. Default: the
    /// feet (every particle within `grip_distance` of the ground in the
    /// starting pose) and every claw's particle, in particle file order.
    pub touch: Vec<usize>,
    /// Whether each joint's bend (above or below the middle of its range) is
    /// sensed, in joint file order. Default `true`.
    pub joints: bool,
    /// Whether each torsion spring's bend (above or below its relaxed angle)
    /// is sensed, in file order. Default `true`.
    pub torsion_springs: bool,
}

/// A validated creature: every index is in range, every number finite and in range.
///
/// Build one with [`Creature::from_toml`] (or [`Creature::from_toml_bytes`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Creature {
    pub(crate) name: String,
    pub(crate) world: World,
    pub(crate) simulation: SimulationSettings,
    pub(crate) particles: Vec<Particle>,
    pub(crate) bones: Vec<Bone>,
    pub(crate) joints: Vec<Joint>,
    pub(crate) springs: Vec<Spring>,
    pub(crate) torsion_springs: Vec<TorsionSpring>,
    pub(crate) claws: Vec<Claw>,
    pub(crate) senses: Option<Senses>,
}

impl Creature {
    /// The creature's name.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }
    /// What its program senses; `None` (no `[senses]` table): a blind
    /// program, the paper's model, whose op-codes are actuators only.
    #[must_use]
    pub fn senses(&self) -> Option<&Senses> {
        self.senses.as_ref()
    }
    /// Its world: gravity, floor, friction, segments.
    #[must_use]
    pub fn world(&self) -> &World {
        &self.world
    }
    /// Its timing and solver settings.
    #[must_use]
    pub fn simulation(&self) -> &SimulationSettings {
        &self.simulation
    }
    /// Its particles, in file order.
    #[must_use]
    pub fn particles(&self) -> &[Particle] {
        &self.particles
    }
    /// Its bones, in file order.
    #[must_use]
    pub fn bones(&self) -> &[Bone] {
        &self.bones
    }
    /// Its joints, in file order.
    #[must_use]
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }
    /// Its springs, in file order (this order numbers their op-codes).
    #[must_use]
    pub fn springs(&self) -> &[Spring] {
        &self.springs
    }
    /// Its torsion springs, in file order (this order numbers their op-codes).
    #[must_use]
    pub fn torsion_springs(&self) -> &[TorsionSpring] {
        &self.torsion_springs
    }
    /// Its claws, in file order (this order numbers their op-codes).
    #[must_use]
    pub fn claws(&self) -> &[Claw] {
        &self.claws
    }
    /// Total mass, kg.
    #[must_use]
    pub fn total_mass(&self) -> f64 {
        self.particles.iter().map(|p| p.mass).sum()
    }
    /// Number of valid op-codes: `3·springs + 3·torsion springs + 2·claws + 2·senses`.
    #[must_use]
    pub fn opcode_count(&self) -> u32 {
        let actuators =
            3 * self.springs.len() + 3 * self.torsion_springs.len() + 2 * self.claws.len();
        u32::try_from(actuators + self.conditional_codes()).unwrap_or(u32::MAX)
    }
    /// Number of conditional op-codes, two per sense (0 for a blind
    /// creature): the last ones of the [`opcode_count`](Self::opcode_count) valid op-codes.
    #[must_use]
    pub fn conditional_opcode_count(&self) -> u32 {
        u32::try_from(self.conditional_codes()).unwrap_or(u32::MAX)
    }
    fn conditional_codes(&self) -> usize {
        2 * self.sense_count()
    }
    /// Number of senses (each gives two conditional op-codes): 0 for a blind creature.
    #[must_use]
    pub fn sense_count(&self) -> usize {
        self.senses.as_ref().map_or(0, |s| {
            s.touch.len()
                + if s.joints { self.joints.len() } else { 0 }
                + if s.torsion_springs {
                    self.torsion_springs.len()
                } else {
                    0
                }
        })
    }
    /// Weight, N: total mass times the magnitude of gravity.
    #[must_use]
    pub fn weight(&self) -> f64 {
        self.total_mass() * self.world.gravity.length()
    }
    /// Width of the axis-aligned bounding box of the rest pose, m (the "body length" of a walker).
    #[must_use]
    pub fn body_length(&self) -> f64 {
        let (lo, hi) = self
            .particles
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.position.x), hi.max(p.position.x))
            });
        if hi >= lo { hi - lo } else { 0.0 }
    }
}

/// The bend at `b`: signed angle from `a → b` to `b → c`, radians in `(-π, π]`.
#[must_use]
pub fn bend_angle(a: Vec2, b: Vec2, c: Vec2) -> f64 {
    signed_angle(b - a, c - b)
}

/// Clamps an angle in radians to `[-π, π]` (used for default torsion angles).
pub(crate) fn clamp_angle(a: f64) -> f64 {
    a.clamp(-PI, PI)
}
