//! The simulation state and its fixed-step update.
//!
//! # Layout
//! Hot data lives in flat arrays indexed by particle or constraint, allocated
//! once in [`Simulation::new`] and reused by [`Simulation::reset`]: a step
//! walks each array front to back and allocates nothing. Particles are stored
//! as arrays of [`Vec2`] (interleaved x, y) rather than separate x and y
//! arrays: creatures are small (tens of particles), every constraint touches
//! both coordinates of a particle at once, and a pair in one cache line beats
//! two streams. Constraints store particle indices and precomputed constants
//! only, and everything fixed for a run lives in one shared `Model`;
//! per-step quantities (effective inverse mass, contact push) have their own
//! arrays so they can be cleared with one `fill`. Evolution steps many
//! simulations at once through [`Simulation::step_together`], which runs the
//! same step as vector lanes (`lanes.rs`), bit-identical to this scalar one.
//!
//! # The step
//! 1. Forces: gravity, springs (Hooke plus axial damping), torsion springs
//!    (the gradient of `½k(θ − θ_N)²`, so the three forces sum to zero).
//! 2. Position Verlet: `x' = x + (x − x_prev)·e^(−c·dt) + F/m·dt²` (the very
//!    first step from rest uses `½·F/m·dt²`, the exact start).
//! 3. `iterations` passes of relaxation, each: bones (mass-weighted distance
//!    projection), joint limits (a position-based angle constraint), then
//!    contacts (floor or terrain, then segments), so a pass always ends with
//!    every particle outside every surface. A terrain's ground is solid: a
//!    particle inside it moves to the nearest point of its surface.
//! 4. Coulomb friction on particles that were pushed out of a surface this
//!    step: the tangential motion of the step is cancelled up to `μ × push`
//!    (static when it is fully cancelled, kinetic otherwise).
//! 5. Claws: a sticky claw within `grip_distance` of a surface anchors where
//!    it is; an anchored particle has infinite mass until released.
//! 6. Stability check: any coordinate non-finite or beyond [`MAX_COORDINATE`],
//!    or any speed beyond [`MAX_SPEED`], marks the simulation unstable.

use crate::creature::{Creature, GroundProfile, bend_angle};
use crate::opcode::{Action, ClawCommand, MuscleState, Sense};
use crate::physics::hash::StateHasher;
use crate::physics::lanes::{LANE_WIDTH, LaneBuffers};
use crate::vec2::{Vec2, wrap_angle};
use std::sync::Arc;

/// A particle farther than this from the origin (m) makes the simulation unstable.
pub const MAX_COORDINATE: f64 = 1.0e6;
/// A particle faster than this (m/s) makes the simulation unstable.
pub const MAX_SPEED: f64 = 1.0e3;
/// Lengths below this (m) are treated as degenerate and skipped by constraints and forces.
pub(super) const EPSILON_LENGTH: f64 = 1.0e-12;

#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct BoneConstraint {
    pub(super) a: usize,
    pub(super) b: usize,
    /// Rest length squared, m².
    pub(super) rest2: f64,
    /// The inverse masses of `a` and `b` and their sum, 1/kg: the ends'
    /// weights while neither is anchored, which the vector lanes use
    /// instead of reading the weights (the same numbers, fewer loads).
    pub(super) free_weights: [f64; 2],
    pub(super) free_weight_sum: f64,
}

/// A joint limit, with the allowed range also stored as a cone (mid-angle
/// direction and the cosine of the half-width) so the common case, a bend
/// inside its limits, is decided with a few multiplications instead of an
/// `atan2`. The angle itself is computed only when the limit is violated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct JointConstraint {
    pub(super) a: usize,
    pub(super) b: usize,
    pub(super) c: usize,
    min: f64,
    max: f64,
    pub(super) cos_mid: f64,
    pub(super) sin_mid: f64,
    pub(super) cos_half: f64,
}

impl JointConstraint {
    fn new(particles: [usize; 3], min: f64, max: f64) -> Self {
        let mid = 0.5 * (min + max);
        let half = 0.5 * (max - min);
        Self {
            a: particles[0],
            b: particles[1],
            c: particles[2],
            min,
            max,
            cos_mid: libm::cos(mid),
            sin_mid: libm::sin(mid),
            cos_half: libm::cos(half),
        }
    }

    /// `true` when the bend whose (cosine, sine) direction is `(dot, cross)`
    /// (unnormalised) lies within the limits: `cos(θ − mid) >= cos(half)`,
    /// tested without a square root by comparing squares with signs.
    fn contains(&self, dot: f64, cross: f64) -> bool {
        let proj = dot * self.cos_mid + cross * self.sin_mid;
        let r2 = dot * dot + cross * cross;
        let bound2 = self.cos_half * self.cos_half * r2;
        if self.cos_half >= 0.0 {
            proj >= 0.0 && proj * proj >= bound2
        } else {
            proj >= 0.0 || proj * proj <= bound2
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct LinearMuscle {
    pub(super) a: usize,
    pub(super) b: usize,
    pub(super) stiffness: f64,
    pub(super) damping: f64,
    /// Natural length per state, indexed by `MuscleState::code()`.
    pub(super) lengths: [f64; 3],
    /// Largest change of the natural length in one step, m (`∞`: instant).
    pub(super) rate: f64,
    /// Force cap, N (`∞`: none).
    pub(super) max_force: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct AngularMuscle {
    pub(super) a: usize,
    pub(super) b: usize,
    pub(super) c: usize,
    pub(super) stiffness: f64,
    pub(super) damping: f64,
    /// Natural angle per state, indexed by `MuscleState::code()`.
    pub(super) angles: [f64; 3],
    /// Largest change of the natural angle in one step, radians (`∞`: instant).
    pub(super) rate: f64,
    /// Torque cap, N·m (`∞`: none).
    pub(super) max_torque: f64,
    /// `1 / shorter rest arm`, 1/m: the force at the end of that arm per
    /// unit torque (the motion measures' peak muscle force).
    pub(super) inv_arm: f64,
}

/// How far a muscle's natural length or angle may move in one step of `dt`
/// s: a full relaxed-to-contracted change (`contracted` from `relaxed`, or
/// the relaxed-to-stretched one when those two are equal) in
/// `contraction_time` s. Infinite for `contraction_time = 0`, the paper's
/// instant switch.
fn muscle_rate([contracted, relaxed, stretched]: [f64; 3], contraction_time: f64, dt: f64) -> f64 {
    if contraction_time == 0.0 {
        return f64::INFINITY;
    }
    let full = if contracted == relaxed {
        (stretched - relaxed).abs()
    } else {
        (relaxed - contracted).abs()
    };
    full * dt / contraction_time
}

/// `value` clamped to `[-cap, cap]`, keeping its exact bits inside (and NaN as NaN).
#[inline(always)]
pub(super) fn cap(value: f64, cap: f64) -> f64 {
    if value > cap {
        cap
    } else if value < -cap {
        -cap
    } else {
        value
    }
}

/// `value` moved towards `target` by at most `rate` (`rate >= 0`), landing
/// on `target`'s exact bits once within reach.
#[inline(always)]
fn move_towards(value: f64, target: f64, rate: f64) -> f64 {
    if value < target {
        let up = value + rate;
        if up < target { up } else { target }
    } else {
        let down = value - rate;
        if down > target { down } else { target }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Surface {
    pub(super) from: Vec2,
    pub(super) dir: Vec2,
    pub(super) inv_len2: f64,
    /// Unit normal, counter-clockwise of `dir` (the segment's "left" side).
    pub(super) normal: Vec2,
    pub(super) friction: f64,
}

/// The fixed part of a simulation: everything a step reads that never
/// changes during a run (world constants, masses, constraints, muscles and
/// surfaces).
///
/// Shared behind an `Arc` by every clone of a [`Simulation`], so
/// [`Simulation::step_together`] can tell with one pointer comparison that
/// its lanes simulate the same creature and may share one copy of it.
#[derive(Debug, PartialEq)]
pub(super) struct Model {
    pub(super) iterations: u32,
    /// Step length, s.
    pub(super) dt: f64,
    pub(super) dt2: f64,
    /// Physics frequency, Hz (`1/dt`).
    pub(super) inv_dt: f64,
    /// Fraction of velocity kept per step after air damping, `e^(−c·dt)`.
    pub(super) velocity_keep: f64,
    pub(super) gravity: Vec2,
    pub(super) ground: f64,
    /// The terrain's solid ground; `None`: the flat floor at `ground`.
    pub(super) terrain: Option<GroundProfile>,
    pub(super) friction: f64,
    pub(super) grip_distance: f64,
    pub(super) total_mass: f64,
    pub(super) initial: Vec<Vec2>,
    /// `mᵢ·(xᵢ⁰ − c₀)` of each particle, `xᵢ⁰` its starting position and
    /// `c₀` the starting centre of mass: the weights of the body's best-fit
    /// rotation ([`rotation_sums`]).
    pub(super) arms: Vec<Vec2>,
    pub(super) mass: Vec<f64>,
    pub(super) inv_mass: Vec<f64>,
    pub(super) bones: Vec<BoneConstraint>,
    pub(super) joints: Vec<JointConstraint>,
    pub(super) springs: Vec<LinearMuscle>,
    pub(super) torsions: Vec<AngularMuscle>,
    pub(super) claw_particle: Vec<usize>,
    pub(super) surfaces: Vec<Surface>,
}

impl Model {
    pub(super) fn new(creature: &Creature) -> Self {
        let settings = creature.simulation();
        let world = creature.world();
        let dt = 1.0 / f64::from(settings.physics_hz);
        let particles = creature.particles();
        let mass: Vec<f64> = particles.iter().map(|p| p.mass).collect();
        let total_mass: f64 = mass.iter().sum();
        let initial: Vec<Vec2> = particles.iter().map(|p| p.position).collect();
        let start = mass_centre(&initial, &mass, total_mass);
        let inv_mass: Vec<f64> = mass.iter().map(|m| 1.0 / m).collect();
        Self {
            iterations: settings.iterations,
            dt,
            dt2: dt * dt,
            inv_dt: f64::from(settings.physics_hz),
            velocity_keep: libm::exp(-world.air_damping * dt),
            gravity: world.gravity,
            ground: world.ground,
            terrain: world.ground_profile(),
            friction: world.friction,
            grip_distance: world.grip_distance,
            total_mass,
            arms: initial
                .iter()
                .zip(&mass)
                .map(|(p, m)| (*p - start) * *m)
                .collect(),
            initial,
            bones: creature
                .bones()
                .iter()
                .map(|b| BoneConstraint {
                    a: b.a,
                    b: b.b,
                    rest2: b.length * b.length,
                    free_weights: [inv_mass[b.a], inv_mass[b.b]],
                    free_weight_sum: inv_mass[b.a] + inv_mass[b.b],
                })
                .collect(),
            inv_mass,
            mass,
            joints: creature
                .joints()
                .iter()
                .map(|j| JointConstraint::new(j.particles, j.min_angle, j.max_angle))
                .collect(),
            springs: creature
                .springs()
                .iter()
                .map(|s| LinearMuscle {
                    a: s.a,
                    b: s.b,
                    stiffness: s.stiffness,
                    damping: s.damping,
                    lengths: s.natural_lengths(),
                    rate: muscle_rate(s.natural_lengths(), s.contraction_time, dt),
                    max_force: s.max_force.unwrap_or(f64::INFINITY),
                })
                .collect(),
            torsions: creature
                .torsion_springs()
                .iter()
                .map(|t| AngularMuscle {
                    a: t.particles[0],
                    b: t.particles[1],
                    c: t.particles[2],
                    stiffness: t.stiffness,
                    damping: t.damping,
                    angles: t.natural_angles(),
                    rate: muscle_rate(t.natural_angles(), t.contraction_time, dt),
                    max_torque: t.max_torque.unwrap_or(f64::INFINITY),
                    inv_arm: {
                        let [a, b, c] = t.particles.map(|i| particles[i].position);
                        1.0 / (b - a).length().min((c - b).length())
                    },
                })
                .collect(),
            claw_particle: creature.claws().iter().map(|c| c.particle).collect(),
            surfaces: world
                .segments
                .iter()
                .map(|s| {
                    let dir = s.to - s.from;
                    let len2 = dir.length_squared();
                    Surface {
                        from: s.from,
                        dir,
                        inv_len2: 1.0 / len2,
                        normal: dir.perp() * (1.0 / len2.sqrt()),
                        friction: s.friction,
                    }
                })
                .collect(),
        }
    }

    /// Number of particles.
    pub(super) fn particle_count(&self) -> usize {
        self.initial.len()
    }
}

/// The full dynamic state of one creature in its world.
#[derive(Clone, Debug)]
pub struct Simulation {
    /// The creature and world; shared by clones.
    pub(super) model: Arc<Model>,

    // Particles.
    pub(super) pos: Vec<Vec2>,
    pub(super) prev: Vec<Vec2>,
    pub(super) force: Vec<Vec2>,
    /// Inverse mass this step: `inv_mass`, or 0 while anchored by a claw.
    pub(super) weight: Vec<f64>,
    /// Total distance (m) contacts pushed each particle out this step.
    pub(super) push: Vec<f64>,
    /// Normal of the last surface that pushed each particle this step (read
    /// only by this step's friction, where the push is positive; a step of
    /// the lanes keeps its own and leaves these as they were).
    pub(super) contact_normal: Vec<Vec2>,
    /// Friction coefficient of that surface.
    pub(super) contact_friction: Vec<f64>,

    // Actuator and claw states.
    pub(super) spring_state: Vec<MuscleState>,
    pub(super) torsion_state: Vec<MuscleState>,
    /// Each spring's natural length now, m: moving towards its state's.
    pub(super) spring_natural: Vec<f64>,
    /// Each torsion spring's natural angle now, radians.
    pub(super) torsion_natural: Vec<f64>,

    // What each muscle did in the last step, for the motion measures.
    /// Spring length at the start of the last step, m.
    pub(super) spring_length: Vec<f64>,
    /// Axial force of each spring in the last step, N (positive pushes its ends apart).
    pub(super) spring_force: Vec<f64>,
    /// Bend of each torsion spring at the start of the last step, radians.
    pub(super) torsion_angle: Vec<f64>,
    /// Torque of each torsion spring in the last step, N·m (positive opens its bend).
    pub(super) torsion_torque: Vec<f64>,
    claw_sticky: Vec<bool>,
    claw_anchor: Vec<Option<Vec2>>,

    /// For each (particle, segment) the side (+1 or −1) the particle is on.
    pub(super) side: Vec<f64>,

    pub(super) steps: u64,
    pub(super) unstable: bool,
    /// Set by [`Simulation::stop`]: further steps do nothing.
    stopped: bool,
}

impl Simulation {
    /// The simulation of `creature` at rest in its initial pose, all muscles relaxed, all claws released.
    #[must_use]
    pub fn new(creature: &Creature) -> Self {
        let model = Model::new(creature);
        let n = model.particle_count();
        let mut sim = Self {
            pos: model.initial.clone(),
            prev: model.initial.clone(),
            force: vec![Vec2::ZERO; n],
            weight: model.inv_mass.clone(),
            push: vec![0.0; n],
            contact_normal: vec![Vec2::ZERO; n],
            contact_friction: vec![0.0; n],
            spring_state: vec![MuscleState::Relaxed; model.springs.len()],
            torsion_state: vec![MuscleState::Relaxed; model.torsions.len()],
            spring_natural: vec![0.0; model.springs.len()],
            torsion_natural: vec![0.0; model.torsions.len()],
            spring_length: vec![0.0; model.springs.len()],
            spring_force: vec![0.0; model.springs.len()],
            torsion_angle: vec![0.0; model.torsions.len()],
            torsion_torque: vec![0.0; model.torsions.len()],
            claw_sticky: vec![false; model.claw_particle.len()],
            claw_anchor: vec![None; model.claw_particle.len()],
            side: vec![1.0; n * model.surfaces.len()],
            steps: 0,
            unstable: false,
            stopped: false,
            model: Arc::new(model),
        };
        sim.reset();
        sim
    }

    /// Returns to the initial state without allocating: the same as a fresh [`Simulation::new`].
    pub fn reset(&mut self) {
        self.pos.copy_from_slice(&self.model.initial);
        self.prev.copy_from_slice(&self.model.initial);
        self.weight.copy_from_slice(&self.model.inv_mass);
        self.spring_state.fill(MuscleState::Relaxed);
        self.torsion_state.fill(MuscleState::Relaxed);
        let relaxed = MuscleState::Relaxed.code() as usize;
        for (n, s) in self.spring_natural.iter_mut().zip(&self.model.springs) {
            *n = s.lengths[relaxed];
        }
        for (n, t) in self.torsion_natural.iter_mut().zip(&self.model.torsions) {
            *n = t.angles[relaxed];
        }
        for v in [
            &mut self.spring_length,
            &mut self.spring_force,
            &mut self.torsion_angle,
            &mut self.torsion_torque,
        ] {
            v.fill(0.0);
        }
        self.claw_sticky.fill(false);
        self.claw_anchor.fill(None);
        let surfaces = self.model.surfaces.len();
        for (i, p) in self.model.initial.iter().enumerate() {
            for (s, surface) in self.model.surfaces.iter().enumerate() {
                // A particle exactly on a segment's line counts as on its left (normal) side.
                let d = (*p - surface.from).dot(surface.normal);
                self.side[i * surfaces + s] = if d < 0.0 { -1.0 } else { 1.0 };
            }
        }
        self.steps = 0;
        self.unstable = false;
        self.stopped = false;
    }

    /// Stops the simulation where it is: further steps, alone or together,
    /// do nothing until [`Simulation::reset`]. Playback uses it to end a run
    /// the moment the body tilts past a task's gate.
    pub fn stop(&mut self) {
        self.stopped = true;
    }

    /// `true` while steps advance the simulation: neither unstable nor stopped.
    #[must_use]
    pub fn is_running(&self) -> bool {
        !self.unstable && !self.stopped
    }

    /// `true` when, in the last step, a surface pushed any particle out or a
    /// claw held one: the body touches the floor or a segment.
    #[must_use]
    pub fn touches_a_surface(&self) -> bool {
        self.push.iter().any(|p| *p > 0.0) || self.claw_anchor.iter().any(Option::is_some)
    }

    /// For each particle (file order), `true` when in the last step a surface
    /// pushed it out or a claw held it there.
    pub fn contacts(&self) -> impl Iterator<Item = bool> + '_ {
        (0..self.pos.len()).map(|i| self.in_contact(i))
    }

    /// `true` when in the last step a surface pushed particle `i` out or its
    /// claw held it: what "touching" means for the motion measures and the
    /// touch sense. `false` for a particle the creature does not have.
    fn in_contact(&self, i: usize) -> bool {
        self.push.get(i).is_some_and(|p| *p > 0.0)
            || self
                .claw_anchor
                .iter()
                .zip(&self.model.claw_particle)
                .any(|(anchor, &p)| p == i && anchor.is_some())
    }

    /// Whether `sense` holds now, read from the state after the last step
    /// (allocation-free; what a conditional op-code asks). A sense naming a
    /// part the creature does not have never holds.
    #[must_use]
    pub fn senses(&self, sense: Sense) -> bool {
        match sense {
            Sense::Touch { particle } => self.in_contact(particle),
            Sense::JointAbove { index } => self.model.joints.get(index).is_some_and(|j| {
                let bend = bend_angle(self.pos[j.a], self.pos[j.b], self.pos[j.c]);
                bend > 0.5 * (j.min + j.max)
            }),
            Sense::TorsionAbove { index } => self.model.torsions.get(index).is_some_and(|t| {
                let relaxed = t.angles[MuscleState::Relaxed.code() as usize];
                let bend = bend_angle(self.pos[t.a], self.pos[t.b], self.pos[t.c]);
                wrap_angle(bend - relaxed) > 0.0
            }),
        }
    }

    /// The particle indices `[a, b]` of each spring, in file order.
    pub(crate) fn spring_ends(&self) -> impl Iterator<Item = [usize; 2]> + '_ {
        self.model.springs.iter().map(|s| [s.a, s.b])
    }

    /// The particle indices `[a, b, c]` of each torsion spring, in file order.
    pub(crate) fn torsion_particles(&self) -> impl Iterator<Item = [usize; 3]> + '_ {
        self.model.torsions.iter().map(|t| [t.a, t.b, t.c])
    }

    /// Physics step length, s.
    #[must_use]
    pub fn dt(&self) -> f64 {
        self.model.dt
    }

    /// Steps taken since the start.
    #[must_use]
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Simulated time since the start, s (`steps × dt`, computed without accumulation).
    #[must_use]
    pub fn time(&self) -> f64 {
        self.steps as f64 / self.model.inv_dt
    }

    /// `true` once the state has become non-finite or exploded; further steps do nothing.
    #[must_use]
    pub fn is_unstable(&self) -> bool {
        self.unstable
    }

    /// Current particle positions, m, in creature file order.
    #[must_use]
    pub fn positions(&self) -> &[Vec2] {
        &self.pos
    }

    /// Particle positions one step ago, m.
    #[must_use]
    pub fn previous_positions(&self) -> &[Vec2] {
        &self.prev
    }

    /// Particle velocities estimated from the last step, m/s.
    pub fn velocities(&self) -> impl Iterator<Item = Vec2> + '_ {
        self.pos
            .iter()
            .zip(&self.prev)
            .map(|(p, q)| (*p - *q) * self.model.inv_dt)
    }

    /// The height of the ground's surface at `x`, m: the flat floor, or the
    /// terrain's solid ground there ([`World::ground_height_at`](crate::creature::World::ground_height_at)
    /// without building the profile again).
    #[must_use]
    pub fn ground_height_at(&self, x: f64) -> f64 {
        self.model
            .terrain
            .as_ref()
            .map_or(self.model.ground, |g| g.height_at(x))
    }

    /// Gravitational acceleration, m/s².
    #[must_use]
    pub fn gravity(&self) -> Vec2 {
        self.model.gravity
    }

    /// Particle masses, kg, in creature file order.
    #[must_use]
    pub fn masses(&self) -> &[f64] {
        &self.model.mass
    }

    /// The centre of mass, m.
    #[must_use]
    pub fn center_of_mass(&self) -> Vec2 {
        mass_centre(&self.pos, &self.model.mass, self.model.total_mass)
    }

    /// `1 / shorter rest arm` of each torsion spring, 1/m, in file order:
    /// its force per unit torque at the end of that arm.
    pub(crate) fn torsion_inv_arms(&self) -> impl Iterator<Item = f64> + '_ {
        self.model.torsions.iter().map(|t| t.inv_arm)
    }

    /// What the resident lanes have summed of this simulation's muscle
    /// work and peak force since its start (see
    /// [`LaneBuffers::muscle_totals`]); `before_last_step` gives them as
    /// they were before the last step, for a simulation that blew up in it.
    pub(crate) fn lane_muscles(
        &self,
        buffers: &LaneBuffers,
        lane: usize,
        before_last_step: bool,
    ) -> (f64, f64) {
        buffers.muscle_totals(lane, before_last_step)
    }

    /// `mᵢ·(xᵢ⁰ − c₀)` of each particle: the weights of the body's best-fit
    /// rotation from its starting pose ([`rotation_sums`]).
    #[cfg(test)]
    pub(crate) fn rotation_arms(&self) -> &[Vec2] {
        &self.model.arms
    }

    /// What the motion measures read after a step: the centre of mass, the
    /// body's best-fit rotation sums and whether anything touched. (The
    /// vector lanes compute the same numbers for every lane at once.)
    pub(crate) fn summary(&self) -> StepSummary {
        StepSummary {
            com: self.center_of_mass(),
            rotation: rotation_sums(&self.model.arms, &self.pos),
            touches: self.touches_a_surface(),
        }
    }

    /// Current state of each spring, in file order.
    #[must_use]
    pub fn spring_states(&self) -> &[MuscleState] {
        &self.spring_state
    }

    /// Current state of each torsion spring, in file order.
    #[must_use]
    pub fn torsion_states(&self) -> &[MuscleState] {
        &self.torsion_state
    }

    /// Each spring's natural length now, m, in file order: with a
    /// `contraction_time` it moves towards its state's length at a limited
    /// rate, so it can lie between two states' lengths.
    #[must_use]
    pub fn spring_natural_lengths(&self) -> &[f64] {
        &self.spring_natural
    }

    /// Each torsion spring's natural angle now, radians, in file order (see
    /// [`Simulation::spring_natural_lengths`]).
    #[must_use]
    pub fn torsion_natural_angles(&self) -> &[f64] {
        &self.torsion_natural
    }

    /// Each spring's axial force in the last step, N, in file order: positive
    /// pushes its ends apart; after its `max_force` cap. 0 before the first step.
    #[must_use]
    pub fn spring_forces(&self) -> &[f64] {
        &self.spring_force
    }

    /// Each spring's length at the start of the last step, m (0 before the first step).
    #[must_use]
    pub fn spring_lengths(&self) -> &[f64] {
        &self.spring_length
    }

    /// Each torsion spring's torque in the last step, N·m, in file order:
    /// positive turns its bend counter-clockwise; after its `max_torque` cap.
    #[must_use]
    pub fn torsion_torques(&self) -> &[f64] {
        &self.torsion_torque
    }

    /// Each torsion spring's bend at the start of the last step, radians (0 before the first step).
    #[must_use]
    pub fn torsion_angles(&self) -> &[f64] {
        &self.torsion_angle
    }

    /// Whether each claw is sticky (told to grip), in file order.
    #[must_use]
    pub fn claws_sticky(&self) -> &[bool] {
        &self.claw_sticky
    }

    /// Where each claw is anchored, if it is, in file order.
    #[must_use]
    pub fn claw_anchors(&self) -> &[Option<Vec2>] {
        &self.claw_anchor
    }

    /// Kinetic plus gravitational potential energy, J, with the potential zero at the floor.
    ///
    /// Spring energy is not included; for a passive body without springs this is the total energy.
    #[must_use]
    pub fn mechanical_energy(&self) -> f64 {
        let mut e = 0.0;
        for ((p, v), m) in self.pos.iter().zip(self.velocities()).zip(&self.model.mass) {
            e += 0.5 * m * v.length_squared()
                - m * self
                    .model
                    .gravity
                    .dot(*p - Vec2::new(0.0, self.model.ground));
        }
        e
    }

    /// Carries out one op-code's command.
    pub fn apply(&mut self, action: Action) {
        match action {
            Action::Spring { index, state } => {
                if let Some(s) = self.spring_state.get_mut(index) {
                    *s = state;
                }
            }
            Action::TorsionSpring { index, state } => {
                if let Some(s) = self.torsion_state.get_mut(index) {
                    *s = state;
                }
            }
            Action::Claw { index, command } => {
                if index >= self.model.claw_particle.len() {
                    return;
                }
                match command {
                    ClawCommand::Grip => {
                        self.claw_sticky[index] = true;
                        self.try_anchor(index);
                    }
                    ClawCommand::Release => {
                        self.claw_sticky[index] = false;
                        if self.claw_anchor[index].take().is_some() {
                            let p = self.model.claw_particle[index];
                            self.weight[p] = self.model.inv_mass[p];
                        }
                    }
                }
            }
        }
    }

    /// Anchors claw `index` where it is if it is sticky, free and touching a surface.
    fn try_anchor(&mut self, index: usize) {
        if !self.claw_sticky[index] || self.claw_anchor[index].is_some() {
            return;
        }
        let p = self.model.claw_particle[index];
        if self.touching(p) {
            let at = self.pos[p];
            self.claw_anchor[index] = Some(at);
            self.prev[p] = at;
            self.weight[p] = 0.0;
        }
    }

    /// `true` when particle `i` is within `grip_distance` of the floor or of a segment.
    fn touching(&self, i: usize) -> bool {
        let p = self.pos[i];
        let on_ground = match &self.model.terrain {
            Some(ground) => ground.within(p, self.model.grip_distance),
            None => p.y - self.model.ground <= self.model.grip_distance,
        };
        if on_ground {
            return true;
        }
        self.model.surfaces.iter().any(|s| {
            let rel = p - s.from;
            let t = rel.dot(s.dir) * s.inv_len2;
            (0.0..=1.0).contains(&t) && rel.dot(s.normal).abs() <= self.model.grip_distance
        })
    }

    /// Advances one fixed step of `dt`. Does nothing once unstable or stopped.
    pub fn step(&mut self) {
        if !self.is_running() {
            return;
        }
        self.advance_muscles();
        self.begin_step();
        for _ in 0..self.model.iterations {
            self.relax_bones();
            self.relax_joints();
            self.resolve_contacts();
        }
        self.end_step();
    }

    /// Advances several simulations of the same creature by one step each,
    /// stepping them side by side as vector lanes.
    ///
    /// Up to [`LANE_WIDTH`] simulations at a time are copied into `buffers`
    /// as structure-of-arrays (for each particle, its coordinates in every
    /// lane), and each spring, integration, bone, joint check, contact and
    /// friction update is then one vector operation across the lanes (see
    /// [`LaneBuffers`]). Each lane
    /// still performs exactly the operations of [`Simulation::step`] in
    /// exactly the same order, so the result is bit-identical to stepping
    /// each simulation alone (tests check this bit for bit).
    ///
    /// Simulations that are unstable or stopped are left alone. Lanes share one copy of
    /// the constraints, so simulations of different creatures (or of equal
    /// creatures built separately with different constraints) are simply
    /// stepped alone. `buffers` grows to the largest creature it has seen and
    /// is reused: after the first call nothing is allocated.
    pub fn step_together<T>(
        items: &mut [T],
        sim: impl Fn(&mut T) -> &mut Simulation,
        buffers: &mut LaneBuffers,
    ) {
        for chunk in items.chunks_mut(LANE_WIDTH) {
            step_chunk(chunk, &sim, buffers);
        }
    }

    /// `true` when this simulation can be stepped with its state left in
    /// the vector lanes between steps ([`Simulation::step_resident`]):
    /// nothing but the step itself moves its particles or changes their
    /// weights, and the lanes compute everything its step ends with. That
    /// holds for a body without claws (which anchor particles after the
    /// step) in a world without segments (whose sides are updated after
    /// it).
    #[must_use]
    pub(crate) fn can_stay_in_lanes(&self) -> bool {
        self.model.claw_particle.is_empty()
            && self.model.surfaces.is_empty()
            && self.model.inv_mass.iter().all(|w| *w != 0.0)
    }

    /// Steps at most [`LANE_WIDTH`] simulations of one creature (the same
    /// `Arc`'d model; see [`Simulation::can_stay_in_lanes`]) by one step
    /// each, with their positions left in `buffers` between calls:
    /// `loaded[lane]` says `buffers` already holds that lane's simulation's
    /// state after its last step (the previous call's, with nothing moving
    /// its particles since), so only the natural length each spring's state
    /// commands is copied in (the lanes move the natural lengths towards
    /// it); a lane not loaded is copied in whole (a simulation just started
    /// there). Lanes may be at different steps.
    /// Each simulation gets its step count and its stability flag; its
    /// positions, springs' natural lengths and muscles' forces and lengths
    /// stay in the lanes until [`Simulation::take_lane`] copies them out,
    /// which this call does itself for a simulation that has just become
    /// unstable. The lanes also sum each simulation's muscle work and peak
    /// force, as the motion measures do ([`Simulation::lane_muscles`]). Returns each running lane's [`StepSummary`].
    ///
    /// Bit-identical to [`Simulation::step_together`]: the lanes do the same
    /// arithmetic; only the copies in and out are skipped.
    pub(crate) fn step_resident<T>(
        chunk: &mut [T],
        sim: impl Fn(&mut T) -> &mut Simulation,
        buffers: &mut LaneBuffers,
        loaded: [bool; LANE_WIDTH],
    ) -> [Option<StepSummary>; LANE_WIDTH] {
        let mut summaries = [None; LANE_WIDTH];
        assert!(chunk.len() <= LANE_WIDTH, "at most {LANE_WIDTH} lanes");
        let Some(first) = chunk.iter_mut().position(|item| sim(item).is_running()) else {
            return summaries;
        };
        let shared = Arc::clone(&sim(&mut chunk[first]).model);
        buffers.prepare(&shared);
        let mut live = [false; LANE_WIDTH];
        for (lane, item) in chunk.iter_mut().enumerate() {
            let s = sim(item);
            if s.is_running() {
                debug_assert!(Arc::ptr_eq(&s.model, &shared) && s.can_stay_in_lanes());
                // The lanes move the springs' natural lengths themselves.
                s.advance_torsions();
                if loaded[lane] {
                    buffers.load_targets(lane, s, &shared);
                } else {
                    buffers.load(lane, s, &shared);
                }
                live[lane] = true;
            }
        }
        buffers.fill_idle(first, live, &shared);
        step_lanes(chunk, &sim, buffers, (&shared, live), true);
        let after = buffers.summaries();
        for (lane, item) in chunk.iter_mut().enumerate() {
            if !live[lane] {
                continue;
            }
            let s = sim(item);
            // `finish_step` without segments or claws. The muscles' forces
            // and lengths stay in the lanes too: the lanes sum their work.
            let (summary, sane) = after[lane];
            s.steps += 1;
            s.unstable = !sane;
            if s.unstable {
                s.take_lane(buffers, lane);
            }
            summaries[lane] = Some(summary);
        }
        summaries
    }

    /// `true` when `other` is a clone of this simulation's creature (the
    /// same shared model).
    pub(crate) fn shares_model(&self, other: &Simulation) -> bool {
        Arc::ptr_eq(&self.model, &other.model)
    }

    /// Copies this simulation's state out of `lane` of `buffers`, where
    /// [`Simulation::step_resident`] left it.
    pub(crate) fn take_lane(&mut self, buffers: &LaneBuffers, lane: usize) {
        buffers.store(lane, self);
        buffers.store_naturals(lane, self);
    }

    /// Moves each muscle's natural length or angle towards the one its state
    /// commands, by at most its rate: the first thing a step does, in the
    /// scalar step and (per simulation) before the vector lanes alike.
    pub(super) fn advance_muscles(&mut self) {
        for ((n, s), state) in self
            .spring_natural
            .iter_mut()
            .zip(&self.model.springs)
            .zip(&self.spring_state)
        {
            *n = move_towards(*n, s.lengths[state.code() as usize], s.rate);
        }
        self.advance_torsions();
    }

    /// The torsion springs' part of [`Simulation::advance_muscles`] (a
    /// resident step moves the springs' natural lengths in the lanes).
    pub(super) fn advance_torsions(&mut self) {
        for ((n, t), state) in self
            .torsion_natural
            .iter_mut()
            .zip(&self.model.torsions)
            .zip(&self.torsion_state)
        {
            *n = move_towards(*n, t.angles[state.code() as usize], t.rate);
        }
    }

    /// Forces, integration and contact bookkeeping: everything before relaxation.
    fn begin_step(&mut self) {
        self.accumulate_forces();
        self.integrate();
        self.push.fill(0.0);
    }

    /// Friction, segment sides, claws, the step count and the stability check: everything after relaxation.
    fn end_step(&mut self) {
        self.apply_friction();
        self.finish_step();
    }

    /// Segment sides, claws, the step count and the stability check: everything after friction.
    pub(super) fn finish_step(&mut self) {
        self.update_sides();
        for c in 0..self.model.claw_particle.len() {
            self.try_anchor(c);
        }
        self.steps += 1;
        self.unstable = !self.is_sane();
    }

    fn accumulate_forces(&mut self) {
        for (f, m) in self.force.iter_mut().zip(&self.model.mass) {
            *f = self.model.gravity * *m;
        }
        for (i, s) in self.model.springs.iter().enumerate() {
            let d = self.pos[s.b] - self.pos[s.a];
            let len = d.length();
            self.spring_length[i] = len;
            self.spring_force[i] = 0.0;
            if len < EPSILON_LENGTH {
                continue;
            }
            let n = d * (1.0 / len);
            let rel_v = ((self.pos[s.b] - self.prev[s.b]) - (self.pos[s.a] - self.prev[s.a]))
                .dot(n)
                * self.model.inv_dt;
            let magnitude = cap(
                s.stiffness * (self.spring_natural[i] - len) - s.damping * rel_v,
                s.max_force,
            );
            self.spring_force[i] = magnitude;
            self.force[s.b] += n * magnitude;
            self.force[s.a] -= n * magnitude;
        }
        for (i, t) in self.model.torsions.iter().enumerate() {
            let at = [self.pos[t.a], self.pos[t.b], self.pos[t.c]];
            let before = [self.prev[t.a], self.prev[t.b], self.prev[t.c]];
            let natural = self.torsion_natural[i];
            let effect = torsion_forces(t, natural, at, before, self.model.inv_dt);
            self.torsion_angle[i] = effect.angle;
            self.torsion_torque[i] = effect.torque;
            if let Some([fa, fb, fc]) = effect.forces {
                self.force[t.a] += fa;
                self.force[t.b] += fb;
                self.force[t.c] += fc;
            }
        }
    }

    fn integrate(&mut self) {
        // The first step starts from rest with the Taylor term `½·a·dt²`; later
        // steps use the Verlet `a·dt²`. Without this, a body released from
        // rest would fall as if it had started with velocity `a·dt/2`
        // (Jakobsen's plain start), an O(dt) error that never goes away.
        let accel_scale = if self.steps == 0 {
            0.5 * self.model.dt2
        } else {
            self.model.dt2
        };
        for i in 0..self.pos.len() {
            if self.weight[i] == 0.0 {
                // Anchored: stays exactly where it is, with no velocity.
                self.prev[i] = self.pos[i];
                continue;
            }
            let p = self.pos[i];
            let v = (p - self.prev[i]) * self.model.velocity_keep;
            self.prev[i] = p;
            self.pos[i] = p + v + self.force[i] * (self.model.inv_mass[i] * accel_scale);
        }
    }

    fn relax_bones(&mut self) {
        for b in &self.model.bones {
            relax_bone(&mut self.pos, &self.weight, b);
        }
    }

    fn relax_joints(&mut self) {
        for j in &self.model.joints {
            relax_joint(&mut self.pos, &self.weight, j);
        }
    }

    fn resolve_contacts(&mut self) {
        let c = &*self.model;
        let surfaces = c.surfaces.len();
        for i in 0..self.pos.len() {
            if self.weight[i] == 0.0 {
                continue;
            }
            let mut p = self.pos[i];
            if let Some(ground) = &c.terrain {
                if let Some(hit) = ground.contact(p) {
                    self.push[i] += hit.depth;
                    self.contact_normal[i] = hit.normal;
                    self.contact_friction[i] = c.friction;
                    p = hit.point;
                }
            } else if p.y < c.ground {
                self.push[i] += c.ground - p.y;
                self.contact_normal[i] = Vec2::new(0.0, 1.0);
                self.contact_friction[i] = c.friction;
                p.y = c.ground;
            }
            for (s, surface) in c.surfaces.iter().enumerate() {
                let rel = p - surface.from;
                let t = rel.dot(surface.dir) * surface.inv_len2;
                if !(0.0..=1.0).contains(&t) {
                    continue;
                }
                let side = self.side[i * surfaces + s];
                let depth = -rel.dot(surface.normal) * side;
                if depth > 0.0 {
                    let n = surface.normal * side;
                    p += n * depth;
                    self.push[i] += depth;
                    self.contact_normal[i] = n;
                    self.contact_friction[i] = surface.friction;
                }
            }
            self.pos[i] = p;
        }
    }

    fn apply_friction(&mut self) {
        for i in 0..self.pos.len() {
            let push = self.push[i];
            if push <= 0.0 || self.weight[i] == 0.0 {
                continue;
            }
            let n = self.contact_normal[i];
            let motion = self.pos[i] - self.prev[i];
            let tangential = motion - n * motion.dot(n);
            let slide = tangential.length();
            let limit = self.contact_friction[i] * push;
            if slide <= limit {
                self.pos[i] -= tangential;
            } else {
                self.pos[i] -= tangential * (limit / slide);
            }
        }
    }

    fn update_sides(&mut self) {
        let surfaces = self.model.surfaces.len();
        if surfaces == 0 {
            return;
        }
        for (i, p) in self.pos.iter().enumerate() {
            for (s, surface) in self.model.surfaces.iter().enumerate() {
                let d = (*p - surface.from).dot(surface.normal);
                // On the line itself the particle keeps the side it came from.
                if d > 0.0 {
                    self.side[i * surfaces + s] = 1.0;
                } else if d < 0.0 {
                    self.side[i * surfaces + s] = -1.0;
                }
            }
        }
    }

    fn is_sane(&self) -> bool {
        let max_step = MAX_SPEED * self.model.dt;
        let max_step2 = max_step * max_step;
        self.pos.iter().zip(&self.prev).all(|(p, q)| {
            // Written so that NaN fails every comparison and so counts as insane.
            p.x.abs() <= MAX_COORDINATE
                && p.y.abs() <= MAX_COORDINATE
                && (*p - *q).length_squared() <= max_step2
        })
    }

    /// A hash of the bit patterns of the full dynamic state: step count,
    /// positions, previous positions, muscle states and claw states.
    ///
    /// Equal hashes mean (up to hash collisions) bit-identical states.
    #[must_use]
    pub fn state_hash(&self) -> u64 {
        let mut h = StateHasher::new();
        h.write_u64(self.steps);
        for (p, q) in self.pos.iter().zip(&self.prev) {
            h.write_f64(p.x);
            h.write_f64(p.y);
            h.write_f64(q.x);
            h.write_f64(q.y);
        }
        for s in self.spring_state.iter().chain(&self.torsion_state) {
            h.write_u64(s.code());
        }
        // A natural length or angle that has reached its state's value is a
        // function of the state, already hashed; one still on its way is
        // state of its own. (So with instant muscles, the paper's, the hash
        // covers exactly what it did before muscles had dynamics.)
        let springs = self.model.springs.iter().map(|s| &s.lengths);
        let torsions = self.model.torsions.iter().map(|t| &t.angles);
        let states = self.spring_state.iter().chain(&self.torsion_state);
        let naturals = self.spring_natural.iter().chain(&self.torsion_natural);
        for ((values, state), natural) in springs.chain(torsions).zip(states).zip(naturals) {
            if values[state.code() as usize].to_bits() != natural.to_bits() {
                h.write_f64(*natural);
            }
        }
        for (sticky, anchor) in self.claw_sticky.iter().zip(&self.claw_anchor) {
            h.write_u64(u64::from(*sticky));
            match anchor {
                Some(a) => {
                    h.write_u64(1);
                    h.write_f64(a.x);
                    h.write_f64(a.y);
                }
                None => h.write_u64(0),
            }
        }
        h.write_u64(u64::from(self.unstable));
        h.finish()
    }

    /// The bend angle at joint or torsion-spring particles `[a, b, c]`, radians.
    #[must_use]
    pub fn bend(&self, particles: [usize; 3]) -> f64 {
        bend_angle(
            self.pos[particles[0]],
            self.pos[particles[1]],
            self.pos[particles[2]],
        )
    }
}

/// What the motion measures read of a simulation after each step
/// ([`Simulation::summary`]), the same numbers whether the step ran alone or
/// in the vector lanes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct StepSummary {
    /// The centre of mass, m.
    pub(crate) com: Vec2,
    /// `(Σ mᵢ rᵢ⁰·xᵢ, Σ mᵢ rᵢ⁰×xᵢ)`: the unnormalised (cosine, sine) of the
    /// body's best-fit rotation from its starting pose ([`rotation_sums`]).
    pub(crate) rotation: (f64, f64),
    /// [`Simulation::touches_a_surface`].
    pub(crate) touches: bool,
}

/// `Σ mᵢ·xᵢ / M`, summed in particle order: the centre of mass of `positions`.
fn mass_centre(positions: &[Vec2], mass: &[f64], total_mass: f64) -> Vec2 {
    let mut sum = Vec2::ZERO;
    for (p, m) in positions.iter().zip(mass) {
        sum += *p * *m;
    }
    sum * (1.0 / total_mass)
}

/// `(Σ armᵢ·xᵢ, Σ armᵢ×xᵢ)` in particle order, with `armᵢ = mᵢ·(xᵢ⁰ − c₀)`:
/// since `Σ armᵢ = 0` these equal the sums over positions relative to the
/// current centre of mass, the (cosine, sine) of the best-fit rotation
/// scaled by its size.
pub(crate) fn rotation_sums(arms: &[Vec2], positions: &[Vec2]) -> (f64, f64) {
    let (mut c, mut s) = (0.0, 0.0);
    for (arm, p) in arms.iter().zip(positions) {
        c += arm.dot(*p);
        s += arm.cross(*p);
    }
    (c, s)
}

/// [`LaneBuffers::step`] of the loaded lanes `live` of `chunk`, with each
/// running simulation's torsion springs' natural angles (torsion springs
/// are applied lane by lane and need them); `resident` as there.
fn step_lanes<T>(
    chunk: &mut [T],
    sim: &impl Fn(&mut T) -> &mut Simulation,
    buffers: &mut LaneBuffers,
    (model, live): (&Model, [bool; LANE_WIDTH]),
    resident: bool,
) {
    let mut naturals: [Option<&[f64]>; LANE_WIDTH] = [None; LANE_WIDTH];
    for (slot, item) in naturals.iter_mut().zip(chunk.iter_mut()) {
        let s: &Simulation = sim(item);
        if s.is_running() {
            *slot = Some(&s.torsion_natural[..]);
        }
    }
    buffers.step(model, live, &naturals, resident);
}

/// One [`Simulation::step_together`] call for at most [`LANE_WIDTH`] simulations.
fn step_chunk<T>(
    chunk: &mut [T],
    sim: &impl Fn(&mut T) -> &mut Simulation,
    buffers: &mut LaneBuffers,
) {
    debug_assert!(chunk.len() <= LANE_WIDTH);
    let Some(first) = chunk.iter_mut().position(|item| sim(item).is_running()) else {
        return;
    };
    let shared = Arc::clone(&sim(&mut chunk[first]).model);
    let one_creature = chunk.iter_mut().all(|item| {
        let s = sim(item);
        !s.is_running() || Arc::ptr_eq(&s.model, &shared) || *s.model == *shared
    });
    if !one_creature {
        for item in chunk.iter_mut() {
            sim(item).step();
        }
        return;
    }
    buffers.prepare(&shared);
    let mut live = [false; LANE_WIDTH];
    for (lane, item) in chunk.iter_mut().enumerate() {
        let s = sim(item);
        if s.is_running() {
            s.advance_muscles();
            buffers.load(lane, s, &shared);
            live[lane] = true;
        }
    }
    buffers.fill_idle(first, live, &shared);
    step_lanes(chunk, sim, buffers, (&shared, live), false);
    for (lane, item) in chunk.iter_mut().enumerate() {
        if live[lane] {
            let s = sim(item);
            buffers.store(lane, s);
            s.finish_step();
        }
    }
}

/// Relaxes one bone. Bones use Jakobsen's square-root-free projection: the
/// correction factor `(d² − r²)/(d² + r²)` replaces the exact `1 − r/|d|`.
/// Both are 0 exactly when `|d| = r`, so the fixed point the passes converge
/// to is the same; they differ by `O(ε²)` for a bone stretched by a fraction
/// `ε`, which only changes how fast the passes converge, not where. It saves
/// a square root per bone per pass.
#[inline(always)]
fn relax_bone(pos: &mut [Vec2], weight: &[f64], b: &BoneConstraint) {
    let (wa, wb) = (weight[b.a], weight[b.b]);
    let wsum = wa + wb;
    if wsum == 0.0 {
        return;
    }
    let d = pos[b.b] - pos[b.a];
    let d2 = d.length_squared();
    let k = (d2 - b.rest2) / ((d2 + b.rest2) * wsum);
    pos[b.a] += d * (wa * k);
    pos[b.b] -= d * (wb * k);
}

/// Relaxes one joint limit: nothing when the bend is inside its limits,
/// otherwise a position-based correction to the nearer limit.
#[inline(always)]
fn relax_joint(pos: &mut [Vec2], weight: &[f64], j: &JointConstraint) {
    let (pa, pb, pc) = (pos[j.a], pos[j.b], pos[j.c]);
    let (d1, d2) = (pb - pa, pc - pb);
    if j.contains(d1.dot(d2), d1.cross(d2)) {
        return;
    }
    let w = [weight[j.a], weight[j.b], weight[j.c]];
    if let Some([da, db, dc]) = joint_correction(j, [pa, pb, pc], w) {
        pos[j.a] += da;
        pos[j.b] += db;
        pos[j.c] += dc;
    }
}

/// What one torsion spring does in one step.
pub(super) struct TorsionEffect {
    /// The bend, radians (0 when an arm is degenerate).
    pub(super) angle: f64,
    /// The torque after the cap, N·m (0 when an arm is degenerate).
    pub(super) torque: f64,
    /// The forces on particles `a`, `b` and `c`; `None` when an arm is degenerate.
    pub(super) forces: Option<[Vec2; 3]>,
}

/// What torsion spring `t` with natural angle `natural` does to its
/// particles `a`, `b` and `c`, given their positions now and one step ago.
/// Shared by the scalar step and the vector lanes.
pub(super) fn torsion_forces(
    t: &AngularMuscle,
    natural: f64,
    [pa, pb, pc]: [Vec2; 3],
    [qa, qb, qc]: [Vec2; 3],
    inv_dt: f64,
) -> TorsionEffect {
    let Some((theta, ga, gb, gc)) = angle_gradients(pa, pb, pc) else {
        return TorsionEffect {
            angle: 0.0,
            torque: 0.0,
            forces: None,
        };
    };
    let rate = (ga.dot(pa - qa) + gb.dot(pb - qb) + gc.dot(pc - qc)) * inv_dt;
    let torque = cap(
        t.stiffness * wrap_angle(natural - theta) - t.damping * rate,
        t.max_torque,
    );
    TorsionEffect {
        angle: theta,
        torque,
        forces: Some([ga * torque, gb * torque, gc * torque]),
    }
}

/// The moves of particles `a`, `b` and `c` that bring a joint whose bend is
/// outside its limits to the nearer limit, given their positions and
/// weights (inverse masses, 0 when anchored); `None` when no move is
/// possible (a degenerate arm, or all three anchored). Shared by
/// [`relax_joint`] and the vector lanes, which call it for the lanes whose
/// bend is outside.
pub(super) fn joint_correction(
    j: &JointConstraint,
    [pa, pb, pc]: [Vec2; 3],
    [wa, wb, wc]: [f64; 3],
) -> Option<[Vec2; 3]> {
    let (theta, ga, gb, gc) = angle_gradients(pa, pb, pc)?;
    // Distance to each limit the short way round; move to the nearer one.
    let to_min = wrap_angle(theta - j.min);
    let to_max = wrap_angle(theta - j.max);
    let error = if to_min.abs() < to_max.abs() {
        to_min
    } else {
        to_max
    };
    let denom = wa * ga.length_squared() + wb * gb.length_squared() + wc * gc.length_squared();
    if denom < EPSILON_LENGTH {
        return None;
    }
    let lambda = -error / denom;
    Some([ga * (wa * lambda), gb * (wb * lambda), gc * (wc * lambda)])
}

/// The bend angle `θ` at `b` and its gradients with respect to `a`, `b` and `c`.
///
/// `θ = angle(c − b) − angle(b − a)`, so `∂θ/∂a = ⊥(b − a)/|b − a|²`,
/// `∂θ/∂c = ⊥(c − b)/|c − b|²`, and `∂θ/∂b = −∂θ/∂a − ∂θ/∂c` (the three sum
/// to zero, so forces along them carry no net force). `None` when an arm is
/// degenerate.
fn angle_gradients(a: Vec2, b: Vec2, c: Vec2) -> Option<(f64, Vec2, Vec2, Vec2)> {
    let d1 = b - a;
    let d2 = c - b;
    let l1 = d1.length_squared();
    let l2 = d2.length_squared();
    if l1 < EPSILON_LENGTH || l2 < EPSILON_LENGTH {
        return None;
    }
    let theta = libm::atan2(d1.cross(d2), d1.dot(d2));
    let ga = d1.perp() * (1.0 / l1);
    let gc = d2.perp() * (1.0 / l2);
    let gb = -(ga + gc);
    Some((theta, ga, gb, gc))
}
