//! Peer comparison: the example quadruped walking for 5 s in sinew and in
//! rapier2d (and in pymunk and MuJoCo, when `python3` with `pymunk` or
//! `mujoco` is installed).
//!
//! Run with `cargo run --release -p sinew-bench --example peer`
//! (`-- --reps N` sets the repetitions, default 11; `-- --no-pymunk` and
//! `-- --no-mujoco` skip the Python peers, whose scripts in `peer/` describe
//! their models). Every engine runs the same simulated time (2,500 steps of
//! 1/500 s) with the same op-code schedule (the program's op-codes at 200 Hz,
//! issued before the same steps as sinew's playback). The repetitions of the
//! engines are interleaved, so that noise from other work on the machine falls
//! on all of them alike; the table gives medians. sinew is timed twice: one
//! `Evaluator::evaluate` (one program, the like-for-like row) and
//! `Evaluator::evaluate_batch` of eight programs as vector lanes divided by
//! eight (how evolution runs it; the peers have no counterpart).
//!
//! # How the rapier creature matches sinew's
//! Two models, both built from the validated [`Creature`], not by hand:
//!
//! - **links** (the closest): every bone is a dynamic rigid body (a rod).
//!   Each particle's mass is split equally among the bones that meet at it
//!   and put as a point mass at that end of each, so the rods carry exactly
//!   the particles' mass distribution (a pin makes the shares move as one
//!   point, so the body is mechanically the same as sinew's point masses on
//!   massless rigid bones). Rods meeting at a particle are pinned by revolute
//!   joints; a sinew joint (bend limit at `b` between bones `ab` and `bc`)
//!   becomes rapier's angular limit between the two rods, shifted by the rest
//!   bend (rapier measures the relative rotation from the start). Springs are
//!   rapier spring joints (force-based, same stiffness, damping and natural
//!   lengths) between the particle points, their target length switched by
//!   the op-codes. Each particle has a 1 cm ball collider (no mass of its own)
//!   colliding with the floor only, as sinew's particles do; the floor is
//!   lowered by the radius so a resting particle's centre is at sinew's floor
//!   height.
//! - **particles** (the paper's structure): every particle is a dynamic ball
//!   body with its mass and rotation locked; every bone is a spring joint at
//!   very high stiffness (rapier's coupled distance limit enforces only a
//!   maximum, so a rope would let bones shorten; its implicit spring at 10⁸ N/m
//!   acts as a hard two-sided distance constraint). Rapier has no
//!   three-body angle constraint, so joint limits are left out: this model
//!   shows the cost of the same particle count without them.
//!
//! The benchmark quadruped has no torsion springs, claws or segments, so the
//! builders do not map them (they count them as unmapped instead); a claw
//! would be a fixed joint to the floor made on grip and removed on release.
//!
//! Rapier's solver differs in kind from sinew's: an impulse solver (soft PGS
//! with `num_solver_iterations` iterations, default 4) in `f32`, continuous
//! collision detection off, sleeping off; sinew uses position-based relaxation
//! in `f64` with `[simulation] iterations` passes (the default, and a second
//! row at 10 passes). The behaviour therefore differs: where each
//! creature ends up is printed, and need not match (the links model comes
//! close, the particle model without joint limits does not); the comparison is
//! one of cost for the same creature, schedule and simulated time.

use std::path::Path;
use std::process::Command;

use rapier2d::prelude::*;
use sinew_bench::{
    OpcodeSchedule, Summary, WALK_SECONDS, quadruped, quadruped_program, quadruped_with_iterations,
    time_runs,
};
use sinew_core::{
    Action, Creature, Evaluator, LANE_WIDTH, MuscleState, OpcodeTable, Playback, Program, Scoring,
    Vec2, Walk, creature::bend_angle, steps_for_seconds,
};

/// Radius of the ball collider standing in for each particle, m.
const BALL_RADIUS: f32 = 0.01;
/// Stiffness of the spring joints standing in for bones in the particle model, N/m.
const BONE_STIFFNESS: f32 = 1.0e8;
/// Coordinates beyond this (m) or speeds beyond [`MAX_SPEED`] count as an explosion (sinew's own limits).
const MAX_COORDINATE: f64 = 1.0e6;
/// Speeds beyond this (m/s) count as an explosion.
const MAX_SPEED: f64 = 1.0e3;
/// Repetitions per engine when `--reps` is not given.
const DEFAULT_REPETITIONS: usize = 11;

/// How the rapier creature is built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Model {
    /// Bones as rigid rod bodies pinned by revolute joints, with angular limits.
    Links,
    /// Particles as ball bodies, bones as stiff spring joints, no joint limits.
    Particles,
}

/// One rapier configuration of the table.
#[derive(Clone, Copy, Debug)]
struct RapierConfig {
    label: &'static str,
    model: Model,
    solver_iterations: usize,
}

const RAPIER_CONFIGS: [RapierConfig; 3] = [
    RapierConfig {
        label: "rapier2d links+revolute, 4 it.",
        model: Model::Links,
        solver_iterations: 4,
    },
    RapierConfig {
        label: "rapier2d links+revolute, 10 it.",
        model: Model::Links,
        solver_iterations: 10,
    },
    RapierConfig {
        label: "rapier2d particles, 4 it.",
        model: Model::Particles,
        solver_iterations: 4,
    },
];

/// A sinew spring mapped onto a rapier spring joint.
#[derive(Clone, Copy, Debug)]
struct MappedSpring {
    joint: ImpulseJointHandle,
    /// Natural length per state: contracted, relaxed, stretched (m).
    lengths: [f32; 3],
    stiffness: f32,
    damping: f32,
}

/// What the builder could and could not map.
#[derive(Clone, Debug, Default)]
struct Mapping {
    bodies: usize,
    pins: usize,
    bone_joints: usize,
    limits: usize,
    springs: usize,
    unmapped_joints: usize,
    unmapped_torsion_springs: usize,
    unmapped_claws: usize,
}

/// The quadruped (or any creature) as a rapier world, ready to be driven by op-codes.
struct RapierCreature {
    world: PhysicsWorld,
    /// For each particle: the body it is on and its point in that body's frame.
    particle_at: Vec<(RigidBodyHandle, Vector)>,
    springs: Vec<MappedSpring>,
    mapping: Mapping,
}

fn v(p: Vec2) -> Vector {
    Vector::new(p.x as f32, p.y as f32)
}

fn state_index(state: MuscleState) -> usize {
    match state {
        MuscleState::Contracted => 0,
        MuscleState::Relaxed => 1,
        MuscleState::Stretched => 2,
    }
}

fn particle_collider(creature: &Creature, local: Vector) -> ColliderBuilder {
    ColliderBuilder::ball(BALL_RADIUS)
        .translation(local)
        .density(0.0)
        .friction(creature.world().friction as f32)
        .restitution(0.0)
        // The creature collides with the floor only, never with itself (as in sinew).
        .collision_groups(InteractionGroups::new(
            Group::GROUP_1,
            Group::GROUP_2,
            InteractionTestMode::And,
        ))
}

impl RapierCreature {
    fn new(creature: &Creature, model: Model, solver_iterations: usize) -> Self {
        let mut world = PhysicsWorld::new();
        let world_settings = creature.world();
        world.gravity = v(world_settings.gravity);
        world.integration_parameters.dt = 1.0 / creature.simulation().physics_hz as f32;
        world.integration_parameters.num_solver_iterations = solver_iterations;
        // CCD off for the whole world (it is off per body by default too).
        world.integration_parameters.max_ccd_substeps = 0;

        // The floor: a wide fixed box whose top is one ball radius below sinew's floor.
        let floor = world
            .bodies
            .insert(RigidBodyBuilder::fixed().translation(Vector::new(
                0.0,
                world_settings.ground as f32 - BALL_RADIUS - 1.0,
            )));
        world.colliders.insert_with_parent(
            ColliderBuilder::cuboid(1000.0, 1.0)
                .friction(world_settings.friction as f32)
                .restitution(0.0)
                .collision_groups(InteractionGroups::new(
                    Group::GROUP_2,
                    Group::GROUP_1,
                    InteractionTestMode::And,
                )),
            floor,
            &mut world.bodies,
        );

        let mut mapping = Mapping {
            unmapped_torsion_springs: creature.torsion_springs().len(),
            unmapped_claws: creature.claws().len(),
            ..Mapping::default()
        };
        let particle_at = match model {
            Model::Links => build_links(creature, &mut world, &mut mapping),
            Model::Particles => build_particles(creature, &mut world, &mut mapping),
        };

        let mut springs = Vec::with_capacity(creature.springs().len());
        for s in creature.springs() {
            let (b1, a1) = particle_at[s.a];
            let (b2, a2) = particle_at[s.b];
            let rest = s.rest_length as f32;
            let joint = SpringJointBuilder::new(rest, s.stiffness as f32, s.damping as f32)
                .spring_model(MotorModel::ForceBased)
                .local_anchor1(a1)
                .local_anchor2(a2)
                .contacts_enabled(false);
            let handle = world.impulse_joints.insert(b1, b2, joint, true);
            springs.push(MappedSpring {
                joint: handle,
                lengths: [
                    (s.rest_length * s.contracted) as f32,
                    rest,
                    (s.rest_length * s.stretched) as f32,
                ],
                stiffness: s.stiffness as f32,
                damping: s.damping as f32,
            });
            mapping.springs += 1;
        }
        Self {
            world,
            particle_at,
            springs,
            mapping,
        }
    }

    /// World position and velocity of every particle, in `f64`.
    fn particle_states(&self, positions: &mut Vec<Vec2>, velocities: &mut Vec<Vec2>) {
        positions.clear();
        velocities.clear();
        for (body, local) in &self.particle_at {
            let rb = &self.world.bodies[*body];
            let p = rb.position().transform_point(*local);
            let vel = rb.velocity_at_point(p);
            positions.push(Vec2::new(f64::from(p.x), f64::from(p.y)));
            velocities.push(Vec2::new(f64::from(vel.x), f64::from(vel.y)));
        }
    }
}

fn set_spring(
    world: &mut PhysicsWorld,
    springs: &[MappedSpring],
    index: usize,
    state: MuscleState,
) {
    let Some(s) = springs.get(index) else {
        return;
    };
    if let Some(joint) = world.impulse_joints.get_mut(s.joint, false) {
        joint.data.set_motor_position(
            JointAxis::LinX,
            s.lengths[state_index(state)],
            s.stiffness,
            s.damping,
        );
    }
}

/// Bones as rod bodies carrying their share of each end's mass; revolute pins; angular limits.
fn build_links(
    creature: &Creature,
    world: &mut PhysicsWorld,
    mapping: &mut Mapping,
) -> Vec<(RigidBodyHandle, Vector)> {
    let particles = creature.particles();
    let bones = creature.bones();
    let mut bones_at: Vec<Vec<usize>> = vec![Vec::new(); particles.len()];
    for (i, b) in bones.iter().enumerate() {
        bones_at[b.a].push(i);
        bones_at[b.b].push(i);
    }
    // Each bone's body sits at its first particle, unrotated.
    let mut links = Vec::with_capacity(bones.len());
    for b in bones {
        let pa = particles[b.a].position;
        let pb = particles[b.b].position;
        let share_a = particles[b.a].mass / bones_at[b.a].len() as f64;
        let share_b = particles[b.b].mass / bones_at[b.b].len() as f64;
        let end = pb - pa;
        let mass = share_a + share_b;
        let com = end * (share_b / mass);
        let inertia = share_a * com.length_squared() + share_b * (end - com).length_squared();
        let body = RigidBodyBuilder::dynamic()
            .translation(v(pa))
            .can_sleep(false)
            .ccd_enabled(false)
            .additional_mass_properties(MassProperties::new(v(com), mass as f32, inertia as f32));
        links.push((world.bodies.insert(body), v(end)));
        mapping.bodies += 1;
    }
    let local_of = |bone: usize, particle: usize| -> Vector {
        if bones[bone].a == particle {
            Vector::ZERO
        } else {
            links[bone].1
        }
    };

    let mut particle_at = Vec::with_capacity(particles.len());
    for (p, particle) in particles.iter().enumerate() {
        let at = &bones_at[p];
        let placed = if let Some(&first) = at.first() {
            let (body, local) = (links[first].0, local_of(first, p));
            for &other in &at[1..] {
                let pin = RevoluteJointBuilder::new()
                    .local_anchor1(local)
                    .local_anchor2(local_of(other, p))
                    .contacts_enabled(false);
                world.impulse_joints.insert(body, links[other].0, pin, true);
                mapping.pins += 1;
            }
            (body, local)
        } else {
            // A particle on no bone: a free ball of its own.
            let body = world.bodies.insert(
                RigidBodyBuilder::dynamic()
                    .translation(v(particle.position))
                    .can_sleep(false)
                    .lock_rotations()
                    .additional_mass_properties(MassProperties::new(
                        Vector::ZERO,
                        particle.mass as f32,
                        0.0,
                    )),
            );
            mapping.bodies += 1;
            (body, Vector::ZERO)
        };
        world.colliders.insert_with_parent(
            particle_collider(creature, placed.1),
            placed.0,
            &mut world.bodies,
        );
        particle_at.push(placed);
    }

    for j in creature.joints() {
        let [a, b, c] = j.particles;
        let find = |other: usize| {
            bones_at[b]
                .iter()
                .copied()
                .find(|&i| (bones[i].a == other) || (bones[i].b == other))
        };
        match (find(a), find(c)) {
            (Some(ab), Some(bc)) if ab != bc => {
                let rest = bend_angle(
                    particles[a].position,
                    particles[b].position,
                    particles[c].position,
                );
                let limit = GenericJointBuilder::new(JointAxesMask::empty())
                    .limits(
                        JointAxis::AngX,
                        [(j.min_angle - rest) as f32, (j.max_angle - rest) as f32],
                    )
                    .contacts_enabled(false);
                world
                    .impulse_joints
                    .insert(links[ab].0, links[bc].0, limit, true);
                mapping.limits += 1;
            }
            _ => mapping.unmapped_joints += 1,
        }
    }
    particle_at
}

/// Particles as rotation-locked ball bodies; bones as stiff spring joints; no joint limits.
fn build_particles(
    creature: &Creature,
    world: &mut PhysicsWorld,
    mapping: &mut Mapping,
) -> Vec<(RigidBodyHandle, Vector)> {
    let mut particle_at = Vec::with_capacity(creature.particles().len());
    for p in creature.particles() {
        let body = world.bodies.insert(
            RigidBodyBuilder::dynamic()
                .translation(v(p.position))
                .can_sleep(false)
                .ccd_enabled(false)
                .lock_rotations()
                .additional_mass_properties(MassProperties::new(Vector::ZERO, p.mass as f32, 0.0)),
        );
        world.colliders.insert_with_parent(
            particle_collider(creature, Vector::ZERO),
            body,
            &mut world.bodies,
        );
        mapping.bodies += 1;
        particle_at.push((body, Vector::ZERO));
    }
    for b in creature.bones() {
        let joint = SpringJointBuilder::new(b.length as f32, BONE_STIFFNESS, 0.0)
            .spring_model(MotorModel::ForceBased)
            .contacts_enabled(false);
        world
            .impulse_joints
            .insert(particle_at[b.a].0, particle_at[b.b].0, joint, true);
        mapping.bone_joints += 1;
    }
    mapping.unmapped_joints = creature.joints().len();
    particle_at
}

/// The timed part: `steps` rapier steps with the op-codes issued on sinew's schedule.
fn run_rapier(
    r: &mut RapierCreature,
    creature: &Creature,
    table: &OpcodeTable,
    opcodes: &[u32],
    steps: u64,
) {
    let settings = creature.simulation();
    let mut schedule = OpcodeSchedule::new(opcodes, true, settings.physics_hz, settings.opcode_hz);
    for k in 0..steps {
        let (world, springs) = (&mut r.world, &r.springs);
        schedule.issue_due(k, |op| {
            if let Some(Action::Spring { index, state }) = table.decode(op) {
                set_spring(world, springs, index, state);
            }
        });
        r.world.step();
    }
}

/// How a run behaved: the sanity figures of the table.
#[derive(Clone, Debug)]
struct Behaviour {
    stable: bool,
    final_com: Vec2,
    displacement: f64,
    lowest_y: f64,
    max_speed: f64,
    max_bone_error: f64,
    max_limit_excess: f64,
}

/// Accumulates [`Behaviour`] from the particle states after each step.
struct Tracker<'a> {
    creature: &'a Creature,
    start_com_x: f64,
    b: Behaviour,
}

impl<'a> Tracker<'a> {
    fn new(creature: &'a Creature) -> Self {
        let com = center_of_mass(creature, &initial_positions(creature));
        Self {
            creature,
            start_com_x: com.x,
            b: Behaviour {
                stable: true,
                final_com: com,
                displacement: 0.0,
                lowest_y: f64::INFINITY,
                max_speed: 0.0,
                max_bone_error: 0.0,
                max_limit_excess: 0.0,
            },
        }
    }

    fn observe(&mut self, positions: &[Vec2], velocities: &[Vec2]) {
        if !self.b.stable {
            return;
        }
        let sane = positions.iter().zip(velocities).all(|(p, vel)| {
            p.x.abs() <= MAX_COORDINATE && p.y.abs() <= MAX_COORDINATE && vel.length() <= MAX_SPEED
        });
        if !sane {
            self.b.stable = false;
            return;
        }
        for (p, vel) in positions.iter().zip(velocities) {
            self.b.lowest_y = self.b.lowest_y.min(p.y - self.creature.world().ground);
            self.b.max_speed = self.b.max_speed.max(vel.length());
        }
        for bone in self.creature.bones() {
            let err = ((positions[bone.b] - positions[bone.a]).length() - bone.length).abs();
            self.b.max_bone_error = self.b.max_bone_error.max(err);
        }
        for j in self.creature.joints() {
            let [a, b, c] = j.particles;
            let bend = bend_angle(positions[a], positions[b], positions[c]);
            let excess = (j.min_angle - bend).max(bend - j.max_angle).max(0.0);
            self.b.max_limit_excess = self.b.max_limit_excess.max(excess);
        }
        self.b.final_com = center_of_mass(self.creature, positions);
        self.b.displacement = self.b.final_com.x - self.start_com_x;
    }
}

fn initial_positions(creature: &Creature) -> Vec<Vec2> {
    creature.particles().iter().map(|p| p.position).collect()
}

fn center_of_mass(creature: &Creature, positions: &[Vec2]) -> Vec2 {
    let mut sum = Vec2::ZERO;
    for (p, particle) in positions.iter().zip(creature.particles()) {
        sum += *p * particle.mass;
    }
    sum * (1.0 / creature.total_mass())
}

fn sinew_behaviour(creature: &Creature, opcodes: &[u32], steps: u64) -> Behaviour {
    let mut playback = Playback::new(creature, &Program::new(opcodes.to_vec(), true));
    let mut tracker = Tracker::new(creature);
    let mut velocities = Vec::new();
    for _ in 0..steps {
        playback.step();
        if playback.is_unstable() {
            tracker.b.stable = false;
            break;
        }
        velocities.clear();
        velocities.extend(playback.simulation().velocities());
        tracker.observe(playback.simulation().positions(), &velocities);
    }
    tracker.b
}

fn rapier_behaviour(
    creature: &Creature,
    config: RapierConfig,
    table: &OpcodeTable,
    opcodes: &[u32],
    steps: u64,
) -> (Behaviour, Mapping) {
    let mut r = RapierCreature::new(creature, config.model, config.solver_iterations);
    let settings = creature.simulation();
    let mut schedule = OpcodeSchedule::new(opcodes, true, settings.physics_hz, settings.opcode_hz);
    let mut tracker = Tracker::new(creature);
    let (mut positions, mut velocities) = (Vec::new(), Vec::new());
    for k in 0..steps {
        let (world, springs) = (&mut r.world, &r.springs);
        schedule.issue_due(k, |op| {
            if let Some(Action::Spring { index, state }) = table.decode(op) {
                set_spring(world, springs, index, state);
            }
        });
        r.world.step();
        r.particle_states(&mut positions, &mut velocities);
        tracker.observe(&positions, &velocities);
    }
    (tracker.b, r.mapping.clone())
}

/// One row of the timing table.
struct Row {
    label: String,
    summary: Summary,
    behaviour: Behaviour,
}

/// A peer engine timed by a Python script in `peer/`, which prints the
/// tab-separated `RESULT`, `VERSION` and `NOTE` lines [`python_rows`] reads.
struct PythonPeer {
    /// The engine's name in notes.
    name: &'static str,
    /// The Python module the script needs (and its pip package).
    module: &'static str,
    /// The script, relative to this crate.
    script: &'static str,
}

/// pymunk (Chipmunk2D): `peer/pymunk_quadruped.py`.
const PYMUNK: PythonPeer = PythonPeer {
    name: "pymunk",
    module: "pymunk",
    script: "peer/pymunk_quadruped.py",
};

/// MuJoCo: `peer/mujoco_quadruped.py`.
const MUJOCO: PythonPeer = PythonPeer {
    name: "mujoco",
    module: "mujoco",
    script: "peer/mujoco_quadruped.py",
};

/// Runs the pymunk peer script if python3 and pymunk are there; no rows (and a note saying why) otherwise.
fn pymunk_rows(repetitions: usize) -> Vec<Row> {
    python_rows(&PYMUNK, repetitions)
}

/// Runs the MuJoCo peer script if python3 and mujoco are there; no rows (and a note saying why) otherwise.
fn mujoco_rows(repetitions: usize) -> Vec<Row> {
    python_rows(&MUJOCO, repetitions)
}

/// Runs a Python peer's script with `--machine` and turns its `RESULT` lines into rows.
fn python_rows(peer: &PythonPeer, repetitions: usize) -> Vec<Row> {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join(peer.script);
    let probe = Command::new("python3")
        .args(["-c", &format!("import {}", peer.module)])
        .output();
    match probe {
        Ok(out) if out.status.success() => {}
        _ => {
            println!(
                "{}: skipped (needs python3 with {}: `python3 -m pip install {}`)",
                peer.name, peer.module, peer.module
            );
            return Vec::new();
        }
    }
    let output = Command::new("python3")
        .arg(&script)
        .args(["--reps", &repetitions.to_string(), "--machine"])
        .output();
    let output = match output {
        Ok(o) if o.status.success() => o,
        Ok(o) => {
            println!(
                "{}: the script failed ({}): {}",
                peer.name,
                o.status,
                String::from_utf8_lossy(&o.stderr).trim()
            );
            return Vec::new();
        }
        Err(e) => {
            println!("{}: could not run {}: {e}", peer.name, script.display());
            return Vec::new();
        }
    };
    let text = String::from_utf8_lossy(&output.stdout);
    let mut rows = Vec::new();
    for line in text.lines() {
        let Some(rest) = line.strip_prefix("RESULT\t") else {
            continue;
        };
        let f: Vec<&str> = rest.split('\t').collect();
        let num = |i: usize| f.get(i).and_then(|s| s.parse::<f64>().ok());
        let (Some(median), Some(min), Some(max), Some(count)) = (num(1), num(2), num(3), num(4))
        else {
            continue;
        };
        let behaviour = Behaviour {
            stable: f.get(5) == Some(&"1"),
            final_com: Vec2::new(num(6).unwrap_or(f64::NAN), num(7).unwrap_or(f64::NAN)),
            displacement: num(8).unwrap_or(f64::NAN),
            lowest_y: num(9).unwrap_or(f64::NAN),
            max_speed: num(10).unwrap_or(f64::NAN),
            max_bone_error: num(11).unwrap_or(f64::NAN),
            max_limit_excess: num(12).unwrap_or(f64::NAN),
        };
        rows.push(Row {
            label: f.first().copied().unwrap_or(peer.name).to_owned(),
            summary: Summary {
                median,
                min,
                max,
                count: count as usize,
            },
            behaviour,
        });
    }
    for line in text.lines() {
        if let Some(version) = line.strip_prefix("VERSION\t") {
            println!("{}: {version}", peer.name);
        } else if let Some(note) = line.strip_prefix("NOTE\t") {
            println!("{note}");
        }
    }
    rows
}

/// The command line: `--reps N`, `--no-pymunk`, `--no-mujoco`.
struct Options {
    repetitions: usize,
    pymunk: bool,
    mujoco: bool,
}

fn parse_args() -> Options {
    let mut options = Options {
        repetitions: DEFAULT_REPETITIONS,
        pymunk: true,
        mujoco: true,
    };
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--reps" => {
                options.repetitions = args
                    .next()
                    .and_then(|n| n.parse().ok())
                    .filter(|&n| n > 0)
                    .expect("--reps takes a positive whole number");
            }
            "--no-pymunk" => options.pymunk = false,
            "--no-mujoco" => options.mujoco = false,
            other => {
                panic!(
                    "unknown argument `{other}`; the arguments are --reps N, --no-pymunk and --no-mujoco"
                )
            }
        }
    }
    options
}

fn main() {
    let options = parse_args();
    let repetitions = options.repetitions;
    let creature = quadruped().expect("the example quadruped is valid");
    let program = quadruped_program().expect("the example program is valid");
    let table = OpcodeTable::new(&creature);
    let steps = steps_for_seconds(WALK_SECONDS, creature.simulation().physics_hz);
    let task = Walk {
        seconds: WALK_SECONDS,
        scoring: Scoring::PAPER,
    };

    println!(
        "Peer comparison: example quadruped, walking program looped, {WALK_SECONDS} s simulated = {steps} steps of 1/{} s, op-codes at {} Hz",
        creature.simulation().physics_hz,
        creature.simulation().opcode_hz
    );
    println!(
        "{repetitions} repetitions per engine, interleaved, after one untimed warm-up round; rapier2d {}",
        rapier2d::VERSION
    );

    // sinew as the example is (the default passes), and at 10 passes, the
    // most rapier iterations in the table, when the default is not 10.
    let mut sinews = vec![creature.clone()];
    if creature.simulation().iterations != 10 {
        sinews.push(quadruped_with_iterations(10).expect("the modified quadruped is valid"));
    }
    let mut evaluators: Vec<Evaluator> = sinews.iter().map(Evaluator::new).collect();

    // Timing: sinew's evaluations and each rapier configuration, interleaved.
    let mut sinew_times = vec![Vec::with_capacity(repetitions); sinews.len()];
    // And as evolution runs it: LANE_WIDTH programs side by side as vector
    // lanes, timed per evaluation (the batch's time / LANE_WIDTH).
    let batch = vec![program.opcodes.clone(); LANE_WIDTH];
    let mut batch_results = Vec::with_capacity(LANE_WIDTH);
    let mut lane_times = Vec::with_capacity(repetitions);
    let mut rapier_times = vec![Vec::with_capacity(repetitions); RAPIER_CONFIGS.len()];
    for round in 0..=repetitions {
        for (evaluator, times) in evaluators.iter_mut().zip(&mut sinew_times) {
            let (t, _) = time_runs(1, || evaluator.evaluate(&program.opcodes, &task).fitness);
            if round > 0 {
                times.extend(t);
            }
        }
        let (t, _) = time_runs(1, || {
            batch_results.clear();
            evaluators[0].evaluate_batch(&batch, &task, &mut batch_results);
            batch_results.len()
        });
        if round > 0 {
            lane_times.extend(t.iter().map(|t| t / LANE_WIDTH as f64));
        }
        for (config, times) in RAPIER_CONFIGS.iter().zip(&mut rapier_times) {
            // Building the world is not timed: sinew's evaluator also reuses a built simulation.
            let mut r = RapierCreature::new(&creature, config.model, config.solver_iterations);
            let (t, _) = time_runs(1, || {
                run_rapier(&mut r, &creature, &table, &program.opcodes, steps);
                r.world.bodies.len()
            });
            if round > 0 {
                times.extend(t);
            }
        }
    }

    // Rapier's fixed cost per step: the same number of steps of an empty world.
    let (empty_times, _) = time_runs(repetitions, || {
        let mut empty = PhysicsWorld::new();
        empty.integration_parameters.dt = 1.0 / creature.simulation().physics_hz as f32;
        for _ in 0..steps {
            empty.step();
        }
        empty.bodies.len()
    });
    if let Some(empty) = Summary::of(&empty_times) {
        println!(
            "rapier2d: {:.3} ms of each figure is its fixed cost (the same steps of an empty world)",
            empty.median * 1e3
        );
    }

    let mut rows = Vec::new();
    let evaluation = evaluators[0].evaluate(&program.opcodes, &task);
    let sinew = Summary::of(&sinew_times[0]).expect("at least one repetition");
    for (c, times) in sinews.iter().zip(&sinew_times) {
        rows.push(Row {
            label: format!("sinew evaluate, {} passes", c.simulation().iterations),
            summary: Summary::of(times).expect("at least one repetition"),
            behaviour: sinew_behaviour(c, &program.opcodes, steps),
        });
    }
    rows.push(Row {
        label: format!("sinew {LANE_WIDTH} lanes, per evaluation"),
        summary: Summary::of(&lane_times).expect("at least one repetition"),
        // Bit-identical to the scalar evaluation (tested in sinew-core).
        behaviour: sinew_behaviour(&creature, &program.opcodes, steps),
    });
    let mut mappings = Vec::new();
    for (config, times) in RAPIER_CONFIGS.iter().zip(&rapier_times) {
        let (behaviour, mapping) =
            rapier_behaviour(&creature, *config, &table, &program.opcodes, steps);
        mappings.push((config.label, mapping));
        rows.push(Row {
            label: config.label.to_owned(),
            summary: Summary::of(times).expect("at least one repetition"),
            behaviour,
        });
    }
    if options.pymunk {
        rows.extend(pymunk_rows(repetitions));
    }
    if options.mujoco {
        rows.extend(mujoco_rows(repetitions));
    }

    println!();
    println!(
        "{:<34} {:>10} {:>17} {:>12} {:>8} {:>7}",
        "engine, model", "median ms", "min–max ms", "steps/s", "spread", "ratio"
    );
    for row in &rows {
        let s = row.summary;
        println!(
            "{:<34} {:>10.3} {:>8.3}–{:<8.3} {:>12.0} {:>7.0}% {:>7.2}",
            row.label,
            s.median * 1e3,
            s.min * 1e3,
            s.max * 1e3,
            steps as f64 / s.median,
            s.spread() * 100.0,
            s.median / sinew.median
        );
    }
    println!(
        "ratio = engine median / median of the first sinew row (higher: slower than sinew); spread = (max − min) / median"
    );

    println!();
    println!(
        "{:<34} {:>6} {:>17} {:>9} {:>10} {:>9} {:>10} {:>10}",
        "behaviour over the 5 s",
        "stable",
        "final COM x, y m",
        "Δx m",
        "lowest mm",
        "max m/s",
        "bone mm",
        "limit °"
    );
    for row in &rows {
        let b = &row.behaviour;
        println!(
            "{:<34} {:>6} {:>8.3}, {:<7.3} {:>9.3} {:>10.2} {:>9.2} {:>10.3} {:>10.2}",
            row.label,
            if b.stable { "yes" } else { "NO" },
            b.final_com.x,
            b.final_com.y,
            b.displacement,
            b.lowest_y * 1e3,
            b.max_speed,
            b.max_bone_error * 1e3,
            b.max_limit_excess.to_degrees()
        );
    }
    println!(
        "lowest = lowest particle centre above the floor (rapier balls rest on a floor lowered by their {} cm radius);",
        BALL_RADIUS * 100.0
    );
    println!(
        "bone = largest bone-length error; limit = largest bend past a joint limit. The engines solve differently, so where"
    );
    println!(
        "each creature ends differs: only sanity (stable, above the floor, bones held) is expected to agree. sinew fitness: {:.3} m",
        evaluation.fitness
    );

    println!();
    for (label, m) in &mappings {
        println!(
            "{label}: {} bodies, {} revolute pins, {} bone joints, {} angular limits, {} springs; not mapped: {} joint limits, {} torsion springs, {} claws",
            m.bodies,
            m.pins,
            m.bone_joints,
            m.limits,
            m.springs,
            m.unmapped_joints,
            m.unmapped_torsion_springs,
            m.unmapped_claws
        );
    }
}
