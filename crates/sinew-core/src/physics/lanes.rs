//! Stepping several simulations of one creature at once, as vector lanes.
//!
//! # Why
//! Evolution plays many programs on one creature. Those simulations do the
//! same arithmetic in the same order on different numbers, exactly the
//! shape SIMD wants: one vector operation does the same spring, bone, joint
//! check or contact for [`LANE_WIDTH`] programs. Eight lanes rather than
//! four because Gauss–Seidel relaxation is a chain of dependent updates (each
//! bone reads what the previous one wrote): eight lanes are two or four
//! independent vector chains, whose latencies overlap (measured in
//! `BENCHMARKS.md`: 4 lanes about 850, 8 about 920, 16 about 880
//! evaluations/s at the time).
//!
//! # Layout
//! [`LaneBuffers`] holds a step's state as structure-of-arrays by lane:
//! `particles[i].x` is a [`LaneF64`] of particle `i`'s x coordinate in every
//! lane, next to its y and weight (relaxation reads all three together), and
//! so on for previous positions, forces and contact bookkeeping. A step
//! copies each simulation's state in at the start and out before claws and
//! the stability check (a few hundred moves, about a tenth of the step), so
//! [`Simulation`] keeps its interleaved layout and its API.
//!
//! # Bit-identical to the scalar step
//! The per-element physics (springs, Verlet, bones, the joint-limit test,
//! segment contacts, friction, muscle rates) is written once in
//! `kernels.rs`, generic over the scalar `f64` and the lane type
//! [`LaneF64`] (`real.rs`), so each lane does exactly the IEEE-754
//! operations of the scalar step in the same order (no fused multiply-add:
//! Rust never contracts `a * b + c`), and every lane's result is
//! bit-identical to stepping that simulation alone. This file is the lane
//! driver: the structure-of-arrays layout, the loads and stores, and the
//! masks that stand for the scalar step's branches. The expensive rare
//! branches, a joint outside its limits and torsion springs (both need
//! `atan2`), run the scalar kernels lane by lane ([`joint_correction`],
//! [`torsion_forces`]), and so does the terrain's contact (a search along
//! its profile, [`ground_contact`]).
//!
//! The lane type needs no target-specific code (`real.rs`). The one piece of target-specific code is the
//! choice, at run time, of a copy of the step compiled for AVX2 on x86 CPUs
//! that have it ([`LaneBuffers::step`]); its one `unsafe` call is guarded by
//! the feature check.

use std::sync::Arc;

use super::ground_contact::ground_contact;
use super::kernels::{
    bone_ends, floor_push, friction_slip, joint_correction, move_towards, spring_pull,
    surface_push, torsion_forces, verlet,
};
use super::model::{BoneConstraint, JointConstraint, MAX_COORDINATE, MAX_SPEED, Model};
use super::real::{LANE_WIDTH, LaneF64, LaneMask, Real, lane_mask, select};
use super::simulation::{Simulation, StepSummary};
use crate::vec2::{Vec2, wrap_angle};

/// What [`LaneBuffers::summarize`] finds after a step, in every lane.
#[derive(Clone, Copy, Debug, Default)]
struct LaneSummary {
    com_x: LaneF64,
    com_y: LaneF64,
    cos_sum: LaneF64,
    sin_sum: LaneF64,
    touches: LaneMask,
    sane: LaneMask,
}

/// A particle's position and weight (inverse mass this step, 0 while
/// anchored) in every lane.
#[derive(Clone, Copy, Debug, Default)]
struct LaneParticle {
    x: LaneF64,
    y: LaneF64,
    weight: LaneF64,
}

/// Scratch state for stepping up to [`LANE_WIDTH`] simulations of one
/// creature side by side; pass the same one to every
/// [`Simulation::step_together`] call.
///
/// It grows to the largest creature it has been used with and never
/// shrinks, so after the first step nothing is allocated.
#[derive(Clone, Debug, Default)]
pub struct LaneBuffers {
    /// Per particle: what relaxation reads and writes, together, so one
    /// index (and one bounds check) reaches all three.
    particles: Vec<LaneParticle>,
    // Per particle: position one step ago, force.
    prev_x: Vec<LaneF64>,
    prev_y: Vec<LaneF64>,
    force_x: Vec<LaneF64>,
    force_y: Vec<LaneF64>,
    /// Total contact push this step, per particle.
    push: Vec<LaneF64>,
    /// Normal and friction of the last surface that pushed each particle;
    /// meaningful only where `push > 0`.
    normal_x: Vec<LaneF64>,
    normal_y: Vec<LaneF64>,
    friction: Vec<LaneF64>,
    /// Side of each (particle, segment), as in the simulation.
    side: Vec<LaneF64>,
    /// Natural length of each spring this step, m.
    spring_natural: Vec<LaneF64>,
    /// The natural length each spring's state commands, m: what a resident
    /// step ([`LaneBuffers::step`] with `resident`) moves `spring_natural`
    /// towards.
    spring_target: Vec<LaneF64>,
    /// Each spring's length at the start of the step and its force (after
    /// its cap), for the motion measures.
    spring_length: Vec<LaneF64>,
    spring_force: Vec<LaneF64>,
    /// Each torsion spring's bend at the start of the step and its torque
    /// (after its cap), written lane by lane.
    torsion_angle: Vec<LaneF64>,
    torsion_torque: Vec<LaneF64>,
    /// Acceleration-to-displacement factor of this step (`½dt²` on a lane's first step, `dt²` after).
    accel_scale: LaneF64,
    /// Whether any loaded particle is anchored (weight 0) in any lane this step.
    anchored: bool,
    /// The summary of the last step that asked for one.
    after: LaneSummary,
    /// Each lane's positive muscle work and largest muscle force since its
    /// simulation's start (J and N), summed by resident steps exactly as
    /// the motion measures sum them, and the same before the last step.
    muscle_work: LaneF64,
    peak_force: LaneF64,
    muscle_work_before: LaneF64,
    peak_force_before: LaneF64,
    /// The lanes whose simulation takes its first step now (no work yet).
    first: LaneMask,
}

impl LaneBuffers {
    /// Empty buffers; they size themselves on first use.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Makes room for `model`, clears the per-step flags and sets every lane's push to 0 for the new step.
    pub(super) fn prepare(&mut self, model: &Model) {
        let particles = model.particle_count();
        if self.particles.len() < particles {
            self.particles.resize(particles, LaneParticle::default());
        }
        for v in [
            &mut self.prev_x,
            &mut self.prev_y,
            &mut self.force_x,
            &mut self.force_y,
            &mut self.push,
            &mut self.normal_x,
            &mut self.normal_y,
            &mut self.friction,
        ] {
            if v.len() < particles {
                v.resize(particles, LaneF64::ZERO);
            }
        }
        let sides = particles * model.surfaces.len();
        if self.side.len() < sides {
            self.side.resize(sides, LaneF64::ZERO);
        }
        for v in [
            &mut self.spring_natural,
            &mut self.spring_target,
            &mut self.spring_length,
            &mut self.spring_force,
        ] {
            if v.len() < model.springs.len() {
                v.resize(model.springs.len(), LaneF64::ZERO);
            }
        }
        for v in [&mut self.torsion_angle, &mut self.torsion_torque] {
            if v.len() < model.torsions.len() {
                v.resize(model.torsions.len(), LaneF64::ZERO);
            }
        }
        self.push[..particles].fill(LaneF64::ZERO);
        self.anchored = false;
    }

    /// Copies one simulation's state into `lane`.
    pub(super) fn load(&mut self, lane: usize, sim: &Simulation, model: &Model) {
        let n = model.particle_count();
        let (pos, prev, weight) = (&sim.pos[..n], &sim.prev[..n], &sim.weight[..n]);
        let lanes = &mut self.particles[..n];
        let (prev_x, prev_y) = (&mut self.prev_x[..n], &mut self.prev_y[..n]);
        assert!(lane < LANE_WIDTH, "lane {lane} of {LANE_WIDTH}");
        for i in 0..n {
            lanes[i].x.0[lane] = pos[i].x;
            lanes[i].y.0[lane] = pos[i].y;
            lanes[i].weight.0[lane] = weight[i];
            prev_x[i].0[lane] = prev[i].x;
            prev_y[i].0[lane] = prev[i].y;
            self.anchored |= weight[i] == 0.0;
        }
        for (dst, s) in self.side.iter_mut().zip(&sim.side) {
            dst.0[lane] = *s;
        }
        for (dst, natural) in self.spring_natural.iter_mut().zip(&sim.spring_natural) {
            dst.0[lane] = *natural;
        }
        // A resident simulation is loaded whole only at its start (see
        // `Simulation::step_resident`), where nothing has been summed yet.
        self.muscle_work.0[lane] = 0.0;
        self.peak_force.0[lane] = 0.0;
        self.load_targets(lane, sim, model);
    }

    /// Copies into `lane` what changes between two steps of a simulation
    /// whose state the lanes already hold (see
    /// [`Simulation::step_resident`]): the natural length each spring's
    /// state commands (op-codes change the states between steps), and the
    /// first step's start factor (as in `Simulation::integrate`).
    pub(super) fn load_targets(&mut self, lane: usize, sim: &Simulation, model: &Model) {
        for ((dst, spring), state) in self
            .spring_target
            .iter_mut()
            .zip(&model.springs)
            .zip(&sim.spring_state)
        {
            dst.0[lane] = spring.lengths[state.code() as usize];
        }
        self.accel_scale.0[lane] = if sim.steps == 0 {
            0.5 * model.dt2
        } else {
            model.dt2
        };
        self.first.0[lane] = lane_mask(sim.steps == 0);
    }

    /// `lane`'s muscle work (J) and largest muscle force (N) summed by
    /// resident steps since its simulation's start, or as they were before
    /// the last step (`before_last_step`).
    pub(super) fn muscle_totals(&self, lane: usize, before_last_step: bool) -> (f64, f64) {
        if before_last_step {
            (
                self.muscle_work_before.0[lane],
                self.peak_force_before.0[lane],
            )
        } else {
            (self.muscle_work.0[lane], self.peak_force.0[lane])
        }
    }

    /// Copies each spring's natural length out of `lane` into its
    /// simulation: with a resident step the lanes move them, and the
    /// simulation's own copy is behind until this is called.
    pub(super) fn store_naturals(&self, lane: usize, sim: &mut Simulation) {
        for (dst, src) in sim.spring_natural.iter_mut().zip(&self.spring_natural) {
            *dst = src.0[lane];
        }
    }

    /// Fills every lane not in `live` with a copy of lane `from`, so idle
    /// lanes compute harmless numbers (never NaN from stale data) and never
    /// trigger a lane's slow path.
    pub(super) fn fill_idle(&mut self, from: usize, live: [bool; LANE_WIDTH], model: &Model) {
        let particles = model.particle_count();
        let sides = particles * model.surfaces.len();
        let springs = model.springs.len();
        for lane in (0..LANE_WIDTH).filter(|&l| !live[l]) {
            for p in &mut self.particles[..particles] {
                for value in [&mut p.x, &mut p.y, &mut p.weight] {
                    value.0[lane] = value.0[from];
                }
            }
            for v in [
                &mut self.prev_x[..particles],
                &mut self.prev_y[..particles],
                &mut self.side[..sides],
                &mut self.spring_natural[..springs],
                &mut self.spring_target[..springs],
            ] {
                for value in v {
                    value.0[lane] = value.0[from];
                }
            }
            self.accel_scale.0[lane] = self.accel_scale.0[from];
        }
    }

    /// Copies `lane`'s new positions and this step's contact results back into its simulation.
    pub(super) fn store(&self, lane: usize, sim: &mut Simulation) {
        let n = sim.pos.len();
        let lanes = &self.particles[..n];
        let (prev_x, prev_y) = (&self.prev_x[..n], &self.prev_y[..n]);
        let push = &self.push[..n];
        let (pos, prev, sim_push) = (&mut sim.pos[..n], &mut sim.prev[..n], &mut sim.push[..n]);
        assert!(lane < LANE_WIDTH, "lane {lane} of {LANE_WIDTH}");
        for i in 0..n {
            pos[i] = Vec2::new(lanes[i].x.0[lane], lanes[i].y.0[lane]);
            prev[i] = Vec2::new(prev_x[i].0[lane], prev_y[i].0[lane]);
            // The push is what claws and senses read after the step. The
            // contact's normal and friction are not copied: friction, their
            // only reader, has already run in the lanes, and the scalar step
            // sets them afresh before it reads them.
            sim_push[i] = push[i].0[lane];
        }
        self.store_muscles(lane, sim);
    }

    /// Copies what each of `lane`'s muscles did this step into its
    /// simulation, for the motion measures: the part of
    /// [`LaneBuffers::store`] every step needs.
    pub(super) fn store_muscles(&self, lane: usize, sim: &mut Simulation) {
        // `zip` stops at the simulation's own muscle counts.
        for (dst, src) in [
            (&mut sim.spring_length, &self.spring_length),
            (&mut sim.spring_force, &self.spring_force),
            (&mut sim.torsion_angle, &self.torsion_angle),
            (&mut sim.torsion_torque, &self.torsion_torque),
        ] {
            for (d, s) in dst.iter_mut().zip(src) {
                *d = s.0[lane];
            }
        }
    }

    /// What the motion measures and the stability check read after this
    /// step, for every lane at once, kept for [`LaneBuffers::summaries`]:
    /// the sums of each lane's [`StepSummary`] (bit for bit
    /// [`Simulation::summary`] of that lane's simulation, for a body without
    /// claws) and whether its state is sane (as `is_sane` in
    /// `simulation.rs`: every coordinate within [`MAX_COORDINATE`] and every
    /// step shorter than [`MAX_SPEED`]` · dt`, NaN failing both).
    #[inline(always)]
    fn summarize(&mut self, model: &Model) {
        let max_step = MAX_SPEED * model.dt;
        let max_step2 = LaneF64::splat(max_step * max_step);
        let max_coordinate = LaneF64::splat(MAX_COORDINATE);
        let (mut sum_x, mut sum_y) = (LaneF64::ZERO, LaneF64::ZERO);
        let (mut cos_sum, mut sin_sum) = (LaneF64::ZERO, LaneF64::ZERO);
        let mut touches = LaneMask::from_bools([false; LANE_WIDTH]);
        let mut sane = LaneMask::from_bools([true; LANE_WIDTH]);
        for ((i, m), arm) in model.mass.iter().enumerate().zip(&model.arms) {
            let LaneParticle { x, y, .. } = self.particles[i];
            // `mass_centre` (model.rs) and `rotation_sums` (simulation.rs), in particle order.
            let m = LaneF64::splat(*m);
            sum_x = sum_x + x * m;
            sum_y = sum_y + y * m;
            let (arm_x, arm_y) = (LaneF64::splat(arm.x), LaneF64::splat(arm.y));
            cos_sum = cos_sum + (arm_x * x + arm_y * y);
            sin_sum = sin_sum + (arm_x * y - arm_y * x);
            touches = touches | self.push[i].gt(LaneF64::ZERO);
            let (dx, dy) = (x - self.prev_x[i], y - self.prev_y[i]);
            sane = sane
                & x.abs().le(max_coordinate)
                & y.abs().le(max_coordinate)
                & (dx * dx + dy * dy).le(max_step2);
        }
        let inv_mass = LaneF64::splat(1.0 / model.total_mass);
        self.after = LaneSummary {
            com_x: sum_x * inv_mass,
            com_y: sum_y * inv_mass,
            cos_sum,
            sin_sum,
            touches,
            sane,
        };
    }

    /// Each lane's [`StepSummary`] after the last step that was asked for
    /// it ([`LaneBuffers::step`] with `resident`), and whether its state is sane.
    pub(super) fn summaries(&self) -> [(StepSummary, bool); LANE_WIDTH] {
        let a = &self.after;
        core::array::from_fn(|lane| {
            (
                StepSummary {
                    com: Vec2::new(a.com_x.0[lane], a.com_y.0[lane]),
                    rotation: (a.cos_sum.0[lane], a.sin_sum.0[lane]),
                    touches: a.touches.lane(lane),
                },
                a.sane.lane(lane),
            )
        })
    }

    /// One step up to friction for every lane: forces, integration,
    /// `model.iterations` passes of bones, joints and contacts, then
    /// friction; `live` marks the lanes that hold a real simulation and
    /// `torsion_states` gives the torsion-spring states of those lanes.
    /// `resident` (the state stays in the lanes between steps, see
    /// [`Simulation::step_resident`]): the lanes first move the springs'
    /// natural lengths towards their targets themselves, and end with the
    /// step's summary ([`LaneBuffers::summaries`]).
    ///
    /// On x86 CPUs with AVX2 the same code runs compiled for AVX2 (256-bit
    /// floating-point and integer vectors, so the masks and selects are
    /// 256 bits wide too; three-operand instructions), chosen at run time,
    /// so one binary is fast on new CPUs and still runs on any x86-64.
    /// AVX's add, subtract, multiply, divide, square root, compare and
    /// bitwise operations are the same IEEE-754 operations as SSE2's, and
    /// fused multiply-add (a separate feature) is neither enabled nor ever
    /// formed by the compiler, so both give the same bits (a test runs both
    /// and compares them).
    pub(super) fn step(
        &mut self,
        model: &Model,
        live: [bool; LANE_WIDTH],
        torsion_naturals: &[Option<&[f64]>; LANE_WIDTH],
        resident: bool,
    ) {
        #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
        if std::arch::is_x86_feature_detected!("avx2") {
            #[allow(unsafe_code)]
            // SAFETY: `step_avx2`'s only requirement is a CPU with AVX2, which
            // the line above has just confirmed.
            unsafe {
                self.step_avx2(model, live, torsion_naturals, resident);
            }
            return;
        }
        self.step_portable(model, live, torsion_naturals, resident);
    }

    /// [`LaneBuffers::step`] compiled for AVX2.
    #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
    #[target_feature(enable = "avx,avx2")]
    fn step_avx2(
        &mut self,
        model: &Model,
        live: [bool; LANE_WIDTH],
        torsion_naturals: &[Option<&[f64]>; LANE_WIDTH],
        resident: bool,
    ) {
        self.step_portable(model, live, torsion_naturals, resident);
    }

    /// [`LaneBuffers::step`] for the compilation target's baseline
    /// instructions; inlined, with everything it calls, into
    /// [`LaneBuffers::step_avx2`] so that copy is compiled for AVX2.
    #[inline(always)]
    fn step_portable(
        &mut self,
        model: &Model,
        live: [bool; LANE_WIDTH],
        torsion_naturals: &[Option<&[f64]>; LANE_WIDTH],
        resident: bool,
    ) {
        if resident {
            self.advance_springs(model);
            self.muscle_work_before = self.muscle_work;
            self.peak_force_before = self.peak_force;
        }
        self.accumulate_forces(model, live, torsion_naturals, resident);
        self.integrate(model);
        let live = LaneMask::from_bools(live);
        for _ in 0..model.iterations {
            // Only anchored claws make a bone's total weight 0, so a step
            // without them skips the per-lane guard against that.
            if self.anchored {
                for b in &model.bones {
                    self.relax_bone::<true>(b);
                }
            } else {
                for b in &model.bones {
                    self.relax_bone::<false>(b);
                }
            }
            for j in &model.joints {
                self.relax_joint(j, live);
            }
            // The terrain is decided once per pass, not per particle: the
            // flat-floor step stays the vector code it was before terrain.
            if model.terrain.is_some() {
                self.resolve_contacts::<true>(model);
            } else {
                self.resolve_contacts::<false>(model);
            }
        }
        self.apply_friction(model);
        if resident {
            self.summarize(model);
        }
    }

    /// The springs' part of `Simulation::advance_muscles`, lane by lane:
    /// each natural length moved towards its target by at most the spring's
    /// rate ([`move_towards`], the scalar step's kernel).
    #[inline(always)]
    fn advance_springs(&mut self, model: &Model) {
        for ((natural, target), spring) in self
            .spring_natural
            .iter_mut()
            .zip(&self.spring_target)
            .zip(&model.springs)
        {
            *natural = move_towards(*natural, *target, LaneF64::splat(spring.rate));
        }
    }

    /// The lane form of `Simulation::accumulate_forces`: gravity, then
    /// springs as vectors, then torsion springs lane by lane (they need
    /// `atan2`), adding to each particle in the scalar order.
    #[inline(always)]
    fn accumulate_forces(
        &mut self,
        model: &Model,
        live: [bool; LANE_WIDTH],
        torsion_naturals: &[Option<&[f64]>; LANE_WIDTH],
        resident: bool,
    ) {
        for (i, m) in model.mass.iter().enumerate() {
            let g = model.gravity * *m;
            self.force_x[i] = LaneF64::splat(g.x);
            self.force_y[i] = LaneF64::splat(g.y);
        }
        for (s, spring) in model.springs.iter().enumerate() {
            let natural = &self.spring_natural[s];
            let (a, b) = (spring.a, spring.b);
            let at = |i: usize| [self.particles[i].x, self.particles[i].y];
            let before = |i: usize| [self.prev_x[i], self.prev_y[i]];
            let pull = spring_pull(
                [at(a), at(b)],
                [before(a), before(b)],
                *natural,
                spring,
                model.inv_dt,
            );
            let (len, long_enough) = (pull.len, pull.acts);
            let force = select(long_enough, pull.magnitude, LaneF64::ZERO);
            if resident {
                // `MotionTracker::track_muscles`: the trapezoid rule over the
                // last step, counted when positive, then the peak.
                let work = LaneF64::splat(0.5)
                    * (self.spring_force[s] + force)
                    * (len - self.spring_length[s]);
                let counts = work.gt(LaneF64::ZERO) & !self.first;
                self.muscle_work = select(counts, self.muscle_work + work, self.muscle_work);
                let size = force.abs();
                self.peak_force = select(size.gt(self.peak_force), size, self.peak_force);
            }
            self.spring_length[s] = len;
            self.spring_force[s] = force;
            let [fx, fy] = pull.on_b;
            self.force_x[b] = select(long_enough, self.force_x[b] + fx, self.force_x[b]);
            self.force_y[b] = select(long_enough, self.force_y[b] + fy, self.force_y[b]);
            self.force_x[a] = select(long_enough, self.force_x[a] - fx, self.force_x[a]);
            self.force_y[a] = select(long_enough, self.force_y[a] - fy, self.force_y[a]);
        }
        if model.torsions.is_empty() {
            return;
        }
        for lane in (0..LANE_WIDTH).filter(|&l| live[l]) {
            let Some(naturals) = torsion_naturals[lane] else {
                continue;
            };
            for (k, (t, natural)) in model.torsions.iter().zip(naturals).enumerate() {
                let p =
                    |i: usize| Vec2::new(self.particles[i].x.0[lane], self.particles[i].y.0[lane]);
                let q = |i: usize| Vec2::new(self.prev_x[i].0[lane], self.prev_y[i].0[lane]);
                let at = [p(t.a), p(t.b), p(t.c)];
                let before = [q(t.a), q(t.b), q(t.c)];
                let effect = torsion_forces(t, *natural, at, before, model.inv_dt);
                if resident {
                    // As for the springs above, after them (the tracker's order).
                    let torque = 0.5 * (self.torsion_torque[k].0[lane] + effect.torque);
                    let work = torque * wrap_angle(effect.angle - self.torsion_angle[k].0[lane]);
                    if work > 0.0 && !self.first.lane(lane) {
                        self.muscle_work.0[lane] += work;
                    }
                    self.peak_force.0[lane] =
                        self.peak_force.0[lane].max(effect.torque.abs() * t.inv_arm);
                }
                self.torsion_angle[k].0[lane] = effect.angle;
                self.torsion_torque[k].0[lane] = effect.torque;
                if let Some(forces) = effect.forces {
                    for (i, f) in [t.a, t.b, t.c].into_iter().zip(forces) {
                        self.force_x[i].0[lane] += f.x;
                        self.force_y[i].0[lane] += f.y;
                    }
                }
            }
        }
    }

    /// The lane form of `Simulation::integrate`, and the push reset.
    #[inline(always)]
    fn integrate(&mut self, model: &Model) {
        let keep = LaneF64::splat(model.velocity_keep);
        for (i, inv_mass) in model.inv_mass.iter().enumerate() {
            let (x, y) = (self.particles[i].x, self.particles[i].y);
            let scale = LaneF64::splat(*inv_mass) * self.accel_scale;
            let moved_x = verlet(x, self.prev_x[i], self.force_x[i], scale, keep);
            let moved_y = verlet(y, self.prev_y[i], self.force_y[i], scale, keep);
            // An anchored particle stays where it is with no velocity; either way prev becomes the position.
            let free = self.particles[i].weight.ne(LaneF64::ZERO);
            self.particles[i].x = select(free, moved_x, x);
            self.particles[i].y = select(free, moved_y, y);
            self.prev_x[i] = x;
            self.prev_y[i] = y;
        }
    }

    /// The lane form of `Simulation::apply_friction`.
    #[inline(always)]
    fn apply_friction(&mut self, model: &Model) {
        for i in 0..model.particle_count() {
            let push = self.push[i];
            let applies = !push.le(LaneF64::ZERO) & self.particles[i].weight.ne(LaneF64::ZERO);
            if !applies.any() {
                continue;
            }
            let (x, y) = (self.particles[i].x, self.particles[i].y);
            let limit = self.friction[i] * push;
            let [moved_x, moved_y] = friction_slip(
                [x, y],
                [self.prev_x[i], self.prev_y[i]],
                [self.normal_x[i], self.normal_y[i]],
                limit,
            );
            self.particles[i].x = select(applies, moved_x, x);
            self.particles[i].y = select(applies, moved_y, y);
        }
    }

    /// The lane form of `relax_bone` in `simulation.rs`.
    #[inline(always)]
    fn relax_bone<const GUARD_ANCHORED: bool>(&mut self, b: &BoneConstraint) {
        let (pa, pb) = (self.particles[b.a], self.particles[b.b]);
        let (xa, ya) = (pa.x, pa.y);
        let (xb, yb) = (pb.x, pb.y);
        // Without anchors every weight is its particle's inverse mass, a
        // constant of the bone: nothing to load.
        let (wa, wb, wsum) = if GUARD_ANCHORED {
            (pa.weight, pb.weight, pa.weight + pb.weight)
        } else {
            let [wa, wb] = b.free_weights;
            (
                LaneF64::splat(wa),
                LaneF64::splat(wb),
                LaneF64::splat(b.free_weight_sum),
            )
        };
        let [[mut nxa, mut nya], [mut nxb, mut nyb]] = bone_ends(
            [[xa, ya], [xb, yb]],
            [wa, wb, wsum],
            LaneF64::splat(b.rest2),
        );
        if GUARD_ANCHORED {
            // The scalar code returns early when both ends are anchored.
            let moves = wsum.ne(LaneF64::ZERO);
            nxa = select(moves, nxa, xa);
            nya = select(moves, nya, ya);
            nxb = select(moves, nxb, xb);
            nyb = select(moves, nyb, yb);
        }
        let pa = &mut self.particles[b.a];
        (pa.x, pa.y) = (nxa, nya);
        let pb = &mut self.particles[b.b];
        (pb.x, pb.y) = (nxb, nyb);
    }

    /// The lane form of `relax_joint` in `simulation.rs`: the limit check is
    /// vectorised; lanes outside their limits get the scalar correction.
    #[inline(always)]
    fn relax_joint(&mut self, j: &JointConstraint, live: LaneMask) {
        let (pa, pb, pc) = (
            self.particles[j.a],
            self.particles[j.b],
            self.particles[j.c],
        );
        let (xa, ya, xb, yb, xc, yc) = (pa.x, pa.y, pb.x, pb.y, pc.x, pc.y);
        let (d1x, d1y) = (xb - xa, yb - ya);
        let (d2x, d2y) = (xc - xb, yc - yb);
        let dot = d1x * d2x + d1y * d2y;
        let cross = d1x * d2y - d1y * d2x;
        let outside = !j.contains(dot, cross) & live;
        if !outside.any() {
            return;
        }
        for lane in (0..LANE_WIDTH).filter(|&l| outside.lane(l)) {
            let at = |i: usize| &self.particles[i];
            let p = |i: usize| Vec2::new(at(i).x.0[lane], at(i).y.0[lane]);
            let w = [
                at(j.a).weight.0[lane],
                at(j.b).weight.0[lane],
                at(j.c).weight.0[lane],
            ];
            if let Some(moves) = joint_correction(j, [p(j.a), p(j.b), p(j.c)], w) {
                for (i, d) in [j.a, j.b, j.c].into_iter().zip(moves) {
                    self.particles[i].x.0[lane] += d.x;
                    self.particles[i].y.0[lane] += d.y;
                }
            }
        }
    }

    /// The lane form of `resolve_contacts` in `simulation.rs`; `TERRAIN`:
    /// whether the model has a terrain (then the floor is its profile).
    #[inline(always)]
    fn resolve_contacts<const TERRAIN: bool>(&mut self, c: &Model) {
        let ground = LaneF64::splat(c.ground);
        let floor_friction = LaneF64::splat(c.friction);
        let surfaces = c.surfaces.len();
        for i in 0..c.particle_count() {
            let LaneParticle {
                mut x,
                mut y,
                weight,
            } = self.particles[i];
            let free = weight.ne(LaneF64::ZERO);
            if let Some(terrain) = c.terrain.as_ref().filter(|_| TERRAIN) {
                // The terrain's contact is scalar per lane (a search along the
                // profile); the same function as the scalar step, so the same bits.
                let mut touched = false;
                for lane in (0..LANE_WIDTH).filter(|&l| free.lane(l)) {
                    let p = Vec2::new(x.0[lane], y.0[lane]);
                    if let Some(hit) = ground_contact(terrain, p) {
                        touched = true;
                        self.push[i].0[lane] += hit.depth;
                        self.normal_x[i].0[lane] = hit.normal.x;
                        self.normal_y[i].0[lane] = hit.normal.y;
                        self.friction[i].0[lane] = c.friction;
                        x.0[lane] = hit.point.x;
                        y.0[lane] = hit.point.y;
                    }
                }
                if touched {
                    let p = &mut self.particles[i];
                    (p.x, p.y) = (x, y);
                }
            }
            // With a terrain the floor is its profile, handled above.
            let (below, depth) = if TERRAIN {
                (LaneMask::from_bools([false; LANE_WIDTH]), LaneF64::ZERO)
            } else {
                let (under, depth) = floor_push(y, ground);
                (under & free, depth)
            };
            let mut touched = below.any();
            if surfaces == 0 && !touched {
                // Nothing touches this particle in any lane: nothing to write.
                continue;
            }
            let mut push = self.push[i];
            let (mut nx, mut ny) = (self.normal_x[i], self.normal_y[i]);
            let mut friction = self.friction[i];

            if touched {
                push = select(below, push + depth, push);
                nx = select(below, LaneF64::ZERO, nx);
                ny = select(below, LaneF64::splat(1.0), ny);
                friction = select(below, floor_friction, friction);
                y = select(below, ground, y);
            }

            for (s, surface) in c.surfaces.iter().enumerate() {
                let push_out = surface_push([x, y], surface, self.side[i * surfaces + s]);
                let hit = push_out.hits & free;
                if !hit.any() {
                    continue;
                }
                touched = true;
                let depth = push_out.depth;
                let [n_x, n_y] = push_out.normal;
                x = select(hit, x + n_x * depth, x);
                y = select(hit, y + n_y * depth, y);
                push = select(hit, push + depth, push);
                nx = select(hit, n_x, nx);
                ny = select(hit, n_y, ny);
                friction = select(hit, LaneF64::splat(surface.friction), friction);
            }

            if touched {
                let p = &mut self.particles[i];
                (p.x, p.y) = (x, y);
                self.push[i] = push;
                self.normal_x[i] = nx;
                self.normal_y[i] = ny;
                self.friction[i] = friction;
            }
        }
    }
}

impl Simulation {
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

    /// Copies this simulation's state out of `lane` of `buffers`, where
    /// [`Simulation::step_resident`] left it.
    pub(crate) fn take_lane(&mut self, buffers: &LaneBuffers, lane: usize) {
        buffers.store(lane, self);
        buffers.store_naturals(lane, self);
    }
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

#[cfg(test)]
mod tests {
    use super::{LANE_WIDTH, LaneBuffers, LaneF64};

    /// Every number the lanes hold after a step, as bits.
    fn state_bits(b: &LaneBuffers, particles: usize) -> Vec<u64> {
        let lanes = |v: &[LaneF64]| -> Vec<u64> {
            v[..particles]
                .iter()
                .flat_map(|l| l.0.map(f64::to_bits))
                .collect()
        };
        let positions: Vec<LaneF64> = b.particles.iter().flat_map(|p| [p.x, p.y]).collect();
        [
            lanes(&positions[..2 * particles]),
            lanes(&b.prev_x),
            lanes(&b.prev_y),
            lanes(&b.force_x),
            lanes(&b.force_y),
            lanes(&b.push),
            // The summary of the step.
            [
                b.after.com_x,
                b.after.com_y,
                b.after.cos_sum,
                b.after.sin_sum,
            ]
            .iter()
            .flat_map(|l| l.0.map(f64::to_bits))
            .collect(),
            b.after.touches.0.to_vec(),
            b.after.sane.0.to_vec(),
        ]
        .concat()
    }

    #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
    #[test]
    fn the_avx2_step_gives_the_portable_steps_bits() {
        use super::super::simulation::Simulation;
        use crate::{Creature, OpcodeTable};

        if !std::arch::is_x86_feature_detected!("avx2") {
            eprintln!("this CPU has no AVX2, so only the portable step runs here");
            return;
        }
        for name in [
            "quadruped",
            "wall_climber",
            "torsion_crawler",
            "caterpillar",
            "biped",
        ] {
            let path = format!(
                "{}/../../examples/creatures/{name}.toml",
                env!("CARGO_MANIFEST_DIR")
            );
            let text = std::fs::read_to_string(&path).expect("example exists");
            let creature = Creature::from_toml(&text).expect("valid example");
            let table = OpcodeTable::new(&creature);
            let mut sims = vec![Simulation::new(&creature); LANE_WIDTH];
            let model = std::sync::Arc::clone(&sims[0].model);
            let (mut portable, mut avx) = (LaneBuffers::new(), LaneBuffers::new());
            let live = [true; LANE_WIDTH];
            let mut opcode = 0u32;
            for step in 0..1500 {
                if step % 10 == 0 {
                    for sim in &mut sims {
                        opcode = (opcode * 7 + 3) % (table.len() + 2);
                        if let Some(action) = table.decode(opcode) {
                            sim.apply(action);
                        }
                    }
                }
                portable.prepare(&model);
                avx.prepare(&model);
                for (lane, sim) in sims.iter().enumerate() {
                    portable.load(lane, sim, &model);
                    avx.load(lane, sim, &model);
                }
                {
                    for sim in &mut sims {
                        sim.advance_muscles();
                    }
                    let states: [Option<&[f64]>; LANE_WIDTH] =
                        core::array::from_fn(|lane| Some(&sims[lane].torsion_natural[..]));
                    portable.step_portable(&model, live, &states, true);
                    #[allow(unsafe_code)]
                    // SAFETY: the CPU has AVX2 (checked at the top of the test).
                    unsafe {
                        avx.step_avx2(&model, live, &states, true);
                    }
                }
                assert_eq!(
                    state_bits(&portable, model.particle_count()),
                    state_bits(&avx, model.particle_count()),
                    "{name}: the AVX2 step differs from the portable one at step {step}"
                );
                for (lane, sim) in sims.iter_mut().enumerate() {
                    portable.store(lane, sim);
                    sim.finish_step();
                }
            }
        }
    }
}
