//! Playback: a program run beside the physics on the paper's fixed-frequency deterministic loop.
//!
//! # Timing
//! Physics advances in steps of `dt = 1/physics_hz`; op-codes are issued at
//! `opcode_hz`. The paper's accumulator (`accumOpDT += dt; while accumOpDT >=
//! OPCODE_DT ...`) is computed here in exact integer arithmetic: before
//! physics step `k` (counted from 1) the number of op-codes issued so far is
//! `⌊k · opcode_hz / physics_hz⌋`. With the defaults (500 Hz and 200 Hz) that
//! is 0, 0, 1, 1, 2, 3, 3, 4, ... so op-code `i` (from 0) is issued when the
//! accumulated time reaches `(i + 1)/opcode_hz`, before the step that starts
//! at or after that moment's preceding step boundary. A float accumulator
//! would drift over long runs; integers do not.
//!
//! # Conditional op-codes
//! A conditional op-code (a creature with `[senses]`) takes its tick like
//! any other and does nothing itself. The next non-conditional op-code is
//! carried out only if every conditional op-code of the run just before it
//! holds *when it is issued*, so a sense switches behaviour at the first
//! op-code tick after the contact or angle changes. The program's rhythm
//! (one op-code per tick) never depends on what it senses, and nothing is
//! stored but the tick at which the run began.
//!
//! [`GameTick`] is the real-time form for viewers: it takes irregular frame
//! times and runs exactly the steps that are due, so a viewer reaches the
//! bit-identical state that offline playback reaches.

use core::time::Duration;

use crate::creature::Creature;
use crate::motion::{Motion, MotionTracker};
use crate::opcode::{Decoded, OpcodeTable};
use crate::physics::{LaneBuffers, Simulation, StepSummary};
use crate::program::Program;
use crate::steady::{Closure, ClosureWatch};
use crate::vec2::Vec2;

/// Measures of a finished (or stopped) playback.
///
/// Its JSON form (serde) is the one every front end gives (`sinew run
/// --json`, the web app's replay summary, Python's `sinew.run`): these
/// fields by these names, the state hash as 16 hex digits and the centre of
/// mass as `[x, y]`.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct RunReport {
    /// Simulated time actually played, s (`steps / physics_hz`).
    pub seconds: f64,
    /// Physics steps taken.
    pub steps: u64,
    /// Op-codes issued (including "nothing" op-codes).
    pub opcodes_issued: u64,
    /// Horizontal displacement of the centre of mass from its start, m (positive to the right).
    pub displacement: f64,
    /// Peak height gain of the centre of mass over its start, m, `>= 0`.
    pub max_height: f64,
    /// Height gain of the centre of mass at the end over its start, m (negative if it ends lower).
    pub height_gain: f64,
    /// `true` when the simulation became unstable; the measures are then those of the last stable step.
    pub unstable: bool,
    /// Simulated time at which it became unstable, s.
    pub unstable_at: Option<f64>,
    /// Simulated time at which the body tilted past the playback's tilt gate
    /// ([`Playback::set_tilt_gate`]) and the run stopped, s; `None` if it never did.
    pub tilted_at: Option<f64>,
    /// How the body moved: tilt, turns, airborne share, speed, effort ([`Motion`]).
    pub motion: Motion,
    /// How nearly the end of a looped playback repeats its state one span
    /// earlier, and the pace over that span ([`Closure`]); `None` unless the
    /// playback was asked for it ([`Playback::set_closure_end`]) and reached
    /// that step with a looped, non-empty program.
    pub closure: Option<Closure>,
    /// Hash of the full final state ([`Simulation::state_hash`]).
    #[serde(serialize_with = "hex_digits")]
    pub state_hash: u64,
    /// The centre of mass at the end (of the last stable step), m.
    #[serde(serialize_with = "x_y")]
    pub final_center_of_mass: Vec2,
}

/// A hash as 16 hex digits: a JSON number would lose its low bits in JavaScript.
fn hex_digits<S: serde::Serializer>(hash: &u64, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(&format!("{hash:016x}"))
}

/// A point as `[x, y]`.
fn x_y<S: serde::Serializer>(p: &Vec2, s: S) -> Result<S::Ok, S::Error> {
    serde::Serialize::serialize(&[p.x, p.y], s)
}

/// Number of physics steps in `seconds` of simulated time at `physics_hz`, rounded to the nearest step.
///
/// Returns 0 for non-finite or non-positive `seconds`.
#[must_use]
pub fn steps_for_seconds(seconds: f64, physics_hz: u32) -> u64 {
    let steps = libm::round(seconds * f64::from(physics_hz));
    if steps.is_finite() && steps > 0.0 {
        steps as u64
    } else {
        0
    }
}

/// A program playing on a creature: the simulation plus the op-code schedule and running measures.
#[derive(Clone, Debug)]
pub struct Playback {
    sim: Simulation,
    table: OpcodeTable,
    opcodes: Vec<u32>,
    looped: bool,
    physics_hz: u64,
    opcode_hz: u64,
    issued: u64,
    /// `(steps · opcode_hz) mod physics_hz`: the paper's `accumOpDT` in exact units of `1/(physics_hz·opcode_hz)` s.
    accumulator: u64,
    last_opcode: Option<usize>,
    /// The tick (count of op-codes issued) at which the current run of
    /// conditional op-codes began; `None` when the last op-code was not conditional.
    guard_from: Option<u64>,
    start_com: Vec2,
    last_com: Vec2,
    max_height: f64,
    unstable_at: Option<u64>,
    motion: MotionTracker,
    /// Largest tilt allowed, radians; `None`: no gate.
    tilt_gate: Option<f64>,
    tilted_at: Option<u64>,
    /// The step at which the loop closure is read ([`Playback::set_closure_end`]).
    closure_end: Option<u64>,
    closure: ClosureWatch,
}

impl Playback {
    /// Starts `program` on `creature` at rest.
    #[must_use]
    pub fn new(creature: &Creature, program: &Program) -> Self {
        let sim = Simulation::new(creature);
        let com = sim.center_of_mass();
        let settings = creature.simulation();
        Self {
            table: OpcodeTable::new(creature),
            opcodes: program.opcodes.clone(),
            looped: program.looped,
            physics_hz: u64::from(settings.physics_hz),
            opcode_hz: u64::from(settings.opcode_hz),
            issued: 0,
            accumulator: 0,
            last_opcode: None,
            guard_from: None,
            start_com: com,
            last_com: com,
            max_height: 0.0,
            unstable_at: None,
            motion: MotionTracker::new(creature, &sim),
            tilt_gate: None,
            tilted_at: None,
            closure_end: None,
            closure: ClosureWatch::new(&sim),
            sim,
        }
    }

    /// Ends the run the moment the body's tilt (see [`Motion::max_tilt_deg`])
    /// exceeds `degrees` (`None`: never, the default). Holds across restarts.
    pub fn set_tilt_gate(&mut self, degrees: Option<f64>) {
        self.tilt_gate = degrees.map(f64::to_radians);
    }

    /// Reads the loop closure ([`RunReport::closure`]) after `steps` physics
    /// steps (`None`: never, the default): the state then is compared with
    /// the state a whole number of program periods earlier. Holds across
    /// restarts; a playback reports a closure only at exactly that step.
    pub fn set_closure_end(&mut self, steps: Option<u64>) {
        self.closure_end = steps;
        self.watch_closure();
    }

    fn watch_closure(&mut self) {
        self.closure.watch(
            self.closure_end,
            (self.opcodes.len(), self.looped),
            (self.physics_hz, self.opcode_hz),
            &self.sim,
        );
    }

    /// Restarts with another program on the same creature, reusing every buffer.
    pub fn restart(&mut self, program: &Program) {
        self.restart_with(&program.opcodes, program.looped);
    }

    /// Restarts with op-codes given as a slice (for evaluators that hold genomes, not programs).
    pub fn restart_with(&mut self, opcodes: &[u32], looped: bool) {
        self.opcodes.clear();
        self.opcodes.extend_from_slice(opcodes);
        self.looped = looped;
        self.reset();
        self.watch_closure();
    }

    /// Back to the starting pose at time 0, with the same program.
    pub fn reset(&mut self) {
        self.sim.reset();
        self.issued = 0;
        self.accumulator = 0;
        self.last_opcode = None;
        self.guard_from = None;
        self.start_com = self.sim.center_of_mass();
        self.last_com = self.start_com;
        self.max_height = 0.0;
        self.unstable_at = None;
        self.motion.reset();
        self.tilted_at = None;
        self.closure.reset(&self.sim);
    }

    /// Plays `program` from its first op-code at the next op-code tick,
    /// keeping the body, the time and the measures where they are (a game
    /// switching from a walk to a jump).
    pub fn switch_program(&mut self, program: &Program) {
        self.opcodes.clear();
        self.opcodes.extend_from_slice(&program.opcodes);
        self.looped = program.looped;
        self.issued = 0;
        self.last_opcode = None;
        self.guard_from = None;
    }

    /// The simulation being played.
    #[must_use]
    pub fn simulation(&self) -> &Simulation {
        &self.sim
    }

    /// The creature's op-code table.
    #[must_use]
    pub fn table(&self) -> &OpcodeTable {
        &self.table
    }

    /// Index into the program of the op-code issued most recently, if any.
    #[must_use]
    pub fn last_opcode_index(&self) -> Option<usize> {
        self.last_opcode
    }

    /// `true` once the simulation has become unstable.
    #[must_use]
    pub fn is_unstable(&self) -> bool {
        self.unstable_at.is_some()
    }

    /// `true` once the run has ended early: unstable, or tilted past the gate.
    #[must_use]
    pub fn is_stopped(&self) -> bool {
        self.unstable_at.is_some() || self.tilted_at.is_some()
    }

    /// Physics steps taken so far.
    #[must_use]
    pub fn steps(&self) -> u64 {
        self.sim.steps()
    }

    /// Op-code ticks so far (one every `physics_hz / opcode_hz` steps on
    /// average), counted from the start or the last program switch.
    #[must_use]
    pub fn opcodes_issued(&self) -> u64 {
        self.issued
    }

    /// Issues the op-codes due before the next step, then takes it. Does nothing once stopped.
    pub fn step(&mut self) {
        if self.is_stopped() {
            return;
        }
        self.issue_due();
        self.sim.step();
        self.after_step();
    }

    /// Steps several playbacks of the same creature together (see
    /// [`Simulation::step_together`]): bit-identical to calling
    /// [`Playback::step`] on each, several times faster. Reuse one
    /// `buffers` for every call.
    pub fn step_together(playbacks: &mut [Playback], buffers: &mut LaneBuffers) {
        for p in playbacks.iter_mut() {
            if !p.is_stopped() {
                p.issue_due();
            }
        }
        Simulation::step_together(playbacks, simulation_of, buffers);
        for p in playbacks.iter_mut() {
            if !p.is_stopped() {
                p.after_step();
            }
        }
    }

    /// Plays programs for `steps` steps each (or until each stops) on
    /// `lanes`, clones of one playback, at most
    /// [`LANE_WIDTH`](crate::LANE_WIDTH) at a time side by side, and hands
    /// each finished one to `finish` with its program's index. `next` gives
    /// the index of the next program to play (`None`: no more), and `start`
    /// restarts a lane with program `i`. A lane whose program has ended (it
    /// ran its steps, tilted past the gate or blew up) takes the next
    /// program at once, so no lane idles while programs wait. Each program's result is bit-identical to playing it alone:
    /// lanes at different steps are stepped together exactly as alone.
    ///
    /// When the body has no claws and no segments and no program holds a
    /// conditional op-code (`plain`, see [`Playback::can_stay_in_lanes`]),
    /// each simulation's state stays in the lanes from step to step
    /// ([`Simulation::step_resident`]): the motion measures read the lanes'
    /// own [`StepSummary`], and positions are copied out only when something
    /// reads them (the start of the loop closure's span, the end). Otherwise
    /// the lanes step as [`Playback::step_together`] does.
    pub(crate) fn play_queue(
        lanes: &mut [Playback],
        buffers: &mut LaneBuffers,
        (steps, plain): (u64, bool),
        mut next: impl FnMut() -> Option<usize>,
        mut start: impl FnMut(&mut Playback, usize),
        mut finish: impl FnMut(usize, &Playback),
    ) {
        let width = lanes.len().min(crate::LANE_WIDTH);
        let lanes = &mut lanes[..width];
        // The program each lane plays, and whether its state is in the lanes.
        let mut held = [None; crate::LANE_WIDTH];
        let mut loaded = [false; crate::LANE_WIDTH];
        let mut take_next = |p: &mut Playback, held: &mut Option<usize>| {
            *held = next();
            match *held {
                Some(i) => start(p, i),
                // Nothing left to play: a stopped lane is never stepped.
                None => p.sim.stop(),
            }
        };
        for (p, h) in lanes.iter_mut().zip(&mut held) {
            take_next(p, h);
        }
        loop {
            for (lane, p) in lanes.iter_mut().enumerate() {
                while let Some(i) = held[lane] {
                    if !p.is_stopped() && p.sim.steps() < steps {
                        break;
                    }
                    // A lane's state leaves the lanes at its end (an
                    // unstable one's did when it blew up), with the muscle
                    // work the lanes summed (as it was before the step that
                    // blew up, which the measures never count).
                    if loaded[lane] {
                        let unstable = p.sim.is_unstable();
                        if !unstable {
                            p.sim.take_lane(buffers, lane);
                        }
                        let totals = p.sim.lane_muscles(buffers, lane, unstable);
                        p.motion.set_muscles(totals, &p.sim);
                    }
                    loaded[lane] = false;
                    finish(i, p);
                    take_next(p, &mut held[lane]);
                }
            }
            if held.iter().all(Option::is_none) {
                return;
            }
            if plain {
                for p in lanes.iter_mut() {
                    if !p.is_stopped() {
                        p.issue_due();
                    }
                }
                let summaries = Simulation::step_resident(lanes, simulation_of, buffers, loaded);
                for (lane, (p, summary)) in lanes.iter_mut().zip(summaries).enumerate() {
                    let Some(summary) = summary else { continue };
                    if p.closure.keeps_at(p.sim.steps()) {
                        p.sim.take_lane(buffers, lane);
                    }
                    p.after_step_with(&summary, false);
                    loaded[lane] = true;
                }
            } else {
                Self::step_together(lanes, buffers);
            }
        }
    }

    /// `true` when [`Playback::play_queue`] may keep the state of these
    /// playbacks, playing these programs, in the lanes: the playbacks are
    /// clones of one (they share its model), the body has no claws and its
    /// world no segments ([`Simulation::can_stay_in_lanes`]), and no program
    /// holds a conditional op-code (senses read the state between steps).
    pub(crate) fn can_stay_in_lanes<P: AsRef<[u32]>>(lanes: &[Playback], programs: &[P]) -> bool {
        let Some(first) = lanes.first() else {
            return false;
        };
        first.sim.can_stay_in_lanes()
            && lanes.iter().all(|p| p.sim.shares_model(&first.sim))
            && programs.iter().all(|p| {
                p.as_ref()
                    .iter()
                    .all(|&o| first.table.condition(o).is_none())
            })
    }

    /// The paper's op-code accumulator, in integers: after step k it holds
    /// (k·opcode_hz) mod physics_hz, and one op-code is issued each time it
    /// wraps, so exactly ⌊k·opcode_hz/physics_hz⌋ are issued before step k.
    fn issue_due(&mut self) {
        self.accumulator += self.opcode_hz;
        while self.accumulator >= self.physics_hz {
            self.accumulator -= self.physics_hz;
            self.issue_next();
        }
    }

    /// Updates the running measures after the simulation stepped.
    fn after_step(&mut self) {
        let summary = self.sim.summary();
        self.after_step_with(&summary, true);
    }

    /// [`Playback::after_step`] with the simulation's [`StepSummary`]
    /// already computed (by the vector lanes, for every lane at once);
    /// `muscles: false` when the lanes also sum the muscles' work.
    fn after_step_with(&mut self, summary: &StepSummary, muscles: bool) {
        if self.sim.is_unstable() {
            self.unstable_at = Some(self.sim.steps());
            return;
        }
        let com = summary.com;
        self.max_height = self.max_height.max(com.y - self.start_com.y);
        self.motion
            .after_step(&self.sim, summary, com.x - self.last_com.x, muscles);
        self.closure
            .after_step(&self.sim, self.motion.flight_distance());
        self.last_com = com;
        if self
            .tilt_gate
            .is_some_and(|gate| self.motion.max_tilt() > gate)
        {
            self.tilted_at = Some(self.sim.steps());
            self.sim.stop();
        }
    }

    fn issue_next(&mut self) {
        let len = self.opcodes.len() as u64;
        let index = if len == 0 {
            None
        } else if self.looped {
            Some((self.issued % len) as usize)
        } else if self.issued < len {
            Some(self.issued as usize)
        } else {
            None
        };
        let tick = self.issued;
        self.issued += 1;
        let Some(i) = index else { return };
        self.last_opcode = Some(i);
        match self.table.decode_any(self.opcodes[i]) {
            Decoded::If(_) => {
                self.guard_from.get_or_insert(tick);
            }
            Decoded::Act(action) => {
                if self.guards_hold(tick) {
                    self.sim.apply(action);
                }
            }
            Decoded::Nothing => {
                self.guard_from = None;
            }
        }
    }

    /// `true` when every conditional op-code issued since `guard_from`
    /// (the run just before tick `tick`) holds now; ends the run.
    fn guards_hold(&mut self, tick: u64) -> bool {
        let Some(from) = self.guard_from.take() else {
            return true;
        };
        let len = self.opcodes.len() as u64;
        (from..tick).all(|t| {
            let i = if self.looped { t % len } else { t } as usize;
            self.table
                .condition(self.opcodes[i])
                .is_none_or(|c| self.sim.senses(c.sense) == c.holds)
        })
    }

    /// Takes `steps` steps (stopping early if the simulation becomes unstable or tilts past the gate).
    pub fn run_steps(&mut self, steps: u64) {
        for _ in 0..steps {
            if self.is_stopped() {
                break;
            }
            self.step();
        }
    }

    /// The measures so far.
    #[must_use]
    pub fn report(&self) -> RunReport {
        let seconds = self.sim.steps() as f64 / self.physics_hz as f64;
        let displacement = self.last_com.x - self.start_com.x;
        RunReport {
            seconds,
            steps: self.sim.steps(),
            opcodes_issued: self.issued,
            displacement,
            max_height: self.max_height,
            height_gain: self.last_com.y - self.start_com.y,
            unstable: self.unstable_at.is_some(),
            unstable_at: self.unstable_at.map(|s| s as f64 / self.physics_hz as f64),
            tilted_at: self.tilted_at.map(|s| s as f64 / self.physics_hz as f64),
            motion: self
                .motion
                .measures(&self.sim, seconds, displacement, self.max_height),
            closure: self.closure.closure(
                &self.sim,
                self.physics_hz,
                self.motion.flight_distance(),
            ),
            state_hash: self.sim.state_hash(),
            final_center_of_mass: self.last_com,
        }
    }
}

fn simulation_of(p: &mut Playback) -> &mut Simulation {
    &mut p.sim
}

/// Plays `program` on `creature` for `seconds` of simulated time and reports
/// the measures, the loop closure at the end included.
///
/// A pure function of its inputs: the same arguments give the bit-identical report on every run.
#[must_use]
pub fn play(creature: &Creature, program: &Program, seconds: f64) -> RunReport {
    let steps = steps_for_seconds(seconds, creature.simulation().physics_hz);
    let mut playback = Playback::new(creature, program);
    playback.set_closure_end(Some(steps));
    playback.run_steps(steps);
    playback.report()
}

/// The paper's `GameTick`: real-time playback driven by irregular frame times.
///
/// Frame times are accumulated in integer nanoseconds and the number of steps
/// due is `⌊elapsed_ns · physics_hz / 10⁹⌋`, so any sequence of frames that
/// adds up to the same time has taken the same steps, bit for bit, as long
/// as no frame meets the cap on steps per frame
/// ([`GameTick::set_max_steps_per_advance`]).
#[derive(Clone, Debug)]
pub struct GameTick {
    playback: Playback,
    elapsed_ns: u128,
    physics_hz: u128,
    // At most this many steps per `advance`; the time beyond them is dropped.
    max_steps: Option<u64>,
}

impl GameTick {
    /// Wraps a playback to be driven in real time.
    #[must_use]
    pub fn new(playback: Playback) -> Self {
        let physics_hz = u128::from(playback.physics_hz);
        Self {
            playback,
            elapsed_ns: 0,
            physics_hz,
            max_steps: None,
        }
    }

    /// Caps the steps one [`GameTick::advance`] runs (`None`: no cap, the
    /// default). A frame longer than the cap allows (a debugger pause, a
    /// level load) runs the cap's steps and drops the rest of its time, so
    /// the body falls behind the wall clock instead of freezing the game
    /// while thousands of steps run; `alpha` is then 0.
    pub fn set_max_steps_per_advance(&mut self, max: Option<u64>) {
        self.max_steps = max;
    }

    /// The cap on steps per [`GameTick::advance`], if any.
    #[must_use]
    pub fn max_steps_per_advance(&self) -> Option<u64> {
        self.max_steps
    }

    /// Accounts for one frame of `frame` wall time and runs every step now
    /// due, up to the cap. Returns the steps run.
    pub fn advance(&mut self, frame: Duration) -> u64 {
        self.elapsed_ns = self.elapsed_ns.saturating_add(frame.as_nanos());
        let due = self.elapsed_ns * self.physics_hz / 1_000_000_000;
        let due = u64::try_from(due).unwrap_or(u64::MAX);
        let before = self.playback.steps();
        let due = match self.max_steps {
            Some(max) if due.saturating_sub(before) > max => {
                let capped = before.saturating_add(max);
                // The time of exactly `capped` steps, rounded up: the steps
                // due are then `capped`, and the rest of the frame is dropped.
                self.elapsed_ns = (u128::from(capped) * 1_000_000_000).div_ceil(self.physics_hz);
                capped
            }
            _ => due,
        };
        while self.playback.steps() < due && !self.playback.is_stopped() {
            self.playback.step();
        }
        self.playback.steps() - before
    }

    /// Fraction of a step accumulated beyond the last step, `0..1`, for interpolating drawings.
    #[must_use]
    pub fn alpha(&self) -> f64 {
        let step_ns_times_hz = self.elapsed_ns * self.physics_hz % 1_000_000_000;
        step_ns_times_hz as f64 / 1.0e9
    }

    /// Back to the starting pose and time 0, with the same program.
    pub fn reset(&mut self) {
        self.playback.reset();
        self.elapsed_ns = 0;
    }

    /// Switches program without moving the body (see [`Playback::switch_program`]).
    pub fn switch_program(&mut self, program: &Program) {
        self.playback.switch_program(program);
    }

    /// The playback being driven.
    #[must_use]
    pub fn playback(&self) -> &Playback {
        &self.playback
    }
}

#[cfg(test)]
mod tests {
    use super::Playback;
    use crate::creature::Creature;
    use crate::program::Program;

    fn example(name: &str) -> Creature {
        let path = format!(
            "{}/../../examples/creatures/{name}.toml",
            env!("CARGO_MANIFEST_DIR")
        );
        let text = std::fs::read_to_string(&path).expect("example exists");
        Creature::from_toml(&text).expect("valid example")
    }

    #[test]
    fn only_plain_bodies_playing_plain_programs_stay_in_the_lanes() {
        let plain = vec![vec![0_u32, 3, 5], vec![1, 2]];
        let quadruped = example("quadruped");
        let lanes = vec![Playback::new(&quadruped, &Program::new(Vec::new(), true)); 8];
        assert!(Playback::can_stay_in_lanes(&lanes, &plain));
        assert!(!Playback::can_stay_in_lanes(&[], &plain), "no lanes");
        // Lanes of separately built playbacks do not share one model.
        let mut mixed = lanes.clone();
        mixed[3] = Playback::new(&quadruped, &Program::new(Vec::new(), true));
        assert!(!Playback::can_stay_in_lanes(&mixed, &plain));
        // Claws anchor particles between steps; segments have sides.
        for name in ["inchworm", "wall_climber"] {
            let body = example(name);
            let lanes = vec![Playback::new(&body, &Program::new(Vec::new(), true)); 8];
            assert!(!Playback::can_stay_in_lanes(&lanes, &plain), "{name}");
        }
        // A conditional op-code reads the state between steps.
        let text = format!(
            "{}\n[senses]\n",
            std::fs::read_to_string(format!(
                "{}/../../examples/creatures/quadruped.toml",
                env!("CARGO_MANIFEST_DIR")
            ))
            .expect("example exists")
        );
        let sensing = Creature::from_toml(&text).expect("valid");
        let lanes = vec![Playback::new(&sensing, &Program::new(Vec::new(), true)); 8];
        let first_condition = lanes[0].table.actuator_count();
        assert!(Playback::can_stay_in_lanes(&lanes, &plain));
        let with_condition = vec![vec![0_u32, first_condition, 5]];
        assert!(lanes[0].table.condition(first_condition).is_some());
        assert!(!Playback::can_stay_in_lanes(&lanes, &with_condition));
    }

    #[test]
    fn a_report_in_json_has_its_hash_as_hex_and_its_centre_as_x_y() {
        let mut playback = Playback::new(&example("inchworm"), &Program::new(vec![0, 1, 2], true));
        playback.run_steps(500);
        let report = playback.report();
        let json = serde_json::to_value(&report).expect("plain data");
        assert_eq!(json["state_hash"], format!("{:016x}", report.state_hash));
        assert_eq!(json["state_hash"].as_str().map(str::len), Some(16));
        let com = &json["final_center_of_mass"];
        assert_eq!(com[0].as_f64(), Some(report.final_center_of_mass.x));
        assert_eq!(com[1].as_f64(), Some(report.final_center_of_mass.y));
        assert_eq!(json["steps"], 500);
        assert!(json["motion"]["max_tilt_deg"].is_number());
    }
}
