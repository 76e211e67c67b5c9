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
//! same step as vector lanes (`lanes.rs`), bit-identical to this scalar one:
//! both run the kernels of `kernels.rs`.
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

use std::sync::Arc;

use super::ground_contact::ground_contact;
use super::hash::StateHasher;
use super::kernels::{
    bone_ends, floor_push, friction_slip, joint_correction, move_towards, spring_pull,
    surface_push, torsion_forces, verlet,
};
#[cfg(doc)]
use super::lanes::LaneBuffers;
use super::model::{MAX_COORDINATE, MAX_SPEED, Model, mass_centre};
use crate::creature::{Creature, bend_angle};
use crate::opcode::{Action, ClawCommand, MuscleState, Sense};
#[cfg(doc)]
use crate::terrain::GroundProfile;
use crate::vec2::{Vec2, wrap_angle};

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

    /// `true` when `other` is a clone of this simulation's creature (the
    /// same shared model).
    pub(crate) fn shares_model(&self, other: &Simulation) -> bool {
        Arc::ptr_eq(&self.model, &other.model)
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
            let xy = |v: Vec2| [v.x, v.y];
            let pull = spring_pull(
                [xy(self.pos[s.a]), xy(self.pos[s.b])],
                [xy(self.prev[s.a]), xy(self.prev[s.b])],
                self.spring_natural[i],
                s,
                self.model.inv_dt,
            );
            self.spring_length[i] = pull.len;
            self.spring_force[i] = 0.0;
            if !pull.acts {
                continue;
            }
            self.spring_force[i] = pull.magnitude;
            let on_b = Vec2::new(pull.on_b[0], pull.on_b[1]);
            self.force[s.b] += on_b;
            self.force[s.a] -= on_b;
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
            let (p, q, f) = (self.pos[i], self.prev[i], self.force[i]);
            let scale = self.model.inv_mass[i] * accel_scale;
            let keep = self.model.velocity_keep;
            self.prev[i] = p;
            self.pos[i] = Vec2::new(
                verlet(p.x, q.x, f.x, scale, keep),
                verlet(p.y, q.y, f.y, scale, keep),
            );
        }
    }

    fn relax_bones(&mut self) {
        for b in &self.model.bones {
            let (wa, wb) = (self.weight[b.a], self.weight[b.b]);
            let wsum = wa + wb;
            if wsum == 0.0 {
                continue;
            }
            let (pa, pb) = (self.pos[b.a], self.pos[b.b]);
            let [a, b_end] = bone_ends([[pa.x, pa.y], [pb.x, pb.y]], [wa, wb, wsum], b.rest2);
            self.pos[b.a] = Vec2::new(a[0], a[1]);
            self.pos[b.b] = Vec2::new(b_end[0], b_end[1]);
        }
    }

    /// Relaxes each joint limit: nothing when the bend is inside its limits,
    /// otherwise a position-based correction to the nearer limit.
    fn relax_joints(&mut self) {
        for j in &self.model.joints {
            let (pa, pb, pc) = (self.pos[j.a], self.pos[j.b], self.pos[j.c]);
            let (d1, d2) = (pb - pa, pc - pb);
            if j.contains(d1.dot(d2), d1.cross(d2)) {
                continue;
            }
            let w = [self.weight[j.a], self.weight[j.b], self.weight[j.c]];
            if let Some([da, db, dc]) = joint_correction(j, [pa, pb, pc], w) {
                self.pos[j.a] += da;
                self.pos[j.b] += db;
                self.pos[j.c] += dc;
            }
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
                if let Some(hit) = ground_contact(ground, p) {
                    self.push[i] += hit.depth;
                    self.contact_normal[i] = hit.normal;
                    self.contact_friction[i] = c.friction;
                    p = hit.point;
                }
            } else if let (true, depth) = floor_push(p.y, c.ground) {
                self.push[i] += depth;
                self.contact_normal[i] = Vec2::new(0.0, 1.0);
                self.contact_friction[i] = c.friction;
                p.y = c.ground;
            }
            for (s, surface) in c.surfaces.iter().enumerate() {
                let push = surface_push([p.x, p.y], surface, self.side[i * surfaces + s]);
                if push.hits {
                    let n = Vec2::new(push.normal[0], push.normal[1]);
                    p += n * push.depth;
                    self.push[i] += push.depth;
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
            let (p, q, n) = (self.pos[i], self.prev[i], self.contact_normal[i]);
            let limit = self.contact_friction[i] * push;
            let [x, y] = friction_slip([p.x, p.y], [q.x, q.y], [n.x, n.y], limit);
            self.pos[i] = Vec2::new(x, y);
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
