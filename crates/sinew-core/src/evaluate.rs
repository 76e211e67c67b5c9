//! Evaluating programs: a pure function of (creature, op-codes, task),
//! [`evaluate`] for one program, or an [`Evaluator`] that reuses its buffers
//! and plays up to [`LANE_WIDTH`] programs side by side as vector lanes.

use crate::creature::Creature;
use crate::physics::{LANE_WIDTH, LaneBuffers};
use crate::playback::RunReport;
use crate::playback::{Playback, steps_for_seconds};
use crate::program::Program;
use crate::task::Task;
#[cfg(doc)]
use crate::task::UNSTABLE_FITNESS;

/// The result of one evaluation.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// The task's fitness; [`UNSTABLE_FITNESS`] if the run blew up.
    pub fitness: f64,
    /// The run's measures.
    pub report: RunReport,
}

/// Plays `program`'s op-codes on `creature` the way `task` says and scores them.
///
/// The program's own `loop` flag is ignored: the task decides.
#[must_use]
pub fn evaluate(creature: &Creature, opcodes: &[u32], task: &dyn Task) -> Evaluation {
    Evaluator::new(creature).evaluate(opcodes, task)
}

/// Evaluates many programs on one creature, reusing the simulation's buffers:
/// nothing is allocated per step, and per evaluation only if a program is
/// longer than any before it.
#[derive(Clone, Debug)]
pub struct Evaluator {
    lanes: Vec<Playback>,
    buffers: LaneBuffers,
    physics_hz: u32,
    /// Each program's result as it finishes (in any order), kept between
    /// batches so a batch allocates nothing once it has seen as many programs.
    finished: Vec<Option<Evaluation>>,
}

impl Evaluator {
    /// An evaluator for `creature`.
    #[must_use]
    pub fn new(creature: &Creature) -> Self {
        let idle = Playback::new(creature, &Program::new(Vec::new(), true));
        Self {
            lanes: vec![idle; LANE_WIDTH],
            buffers: LaneBuffers::new(),
            physics_hz: creature.simulation().physics_hz,
            finished: Vec::new(),
        }
    }

    /// Scores `opcodes` for `task`. Bit-identical to [`evaluate`] with the same arguments.
    pub fn evaluate(&mut self, opcodes: &[u32], task: &dyn Task) -> Evaluation {
        let steps = steps_for_seconds(task.seconds(), self.physics_hz);
        let lane = &mut self.lanes[0];
        lane.set_tilt_gate(task.tilt_gate());
        lane.set_closure_end(task.reads_closure().then_some(steps));
        lane.restart_with(opcodes, task.looped());
        lane.run_steps(steps);
        let report = lane.report();
        Evaluation {
            fitness: task.fitness(&report),
            report,
        }
    }

    /// Scores each program for `task`, appending the results to `out` in
    /// order. Plays up to [`LANE_WIDTH`] programs side by side, and a lane
    /// whose program has ended early takes the next waiting one; each
    /// result is bit-identical to [`Evaluator::evaluate`] of that program
    /// alone.
    pub fn evaluate_batch<P: AsRef<[u32]>>(
        &mut self,
        programs: &[P],
        task: &dyn Task,
        out: &mut Vec<Evaluation>,
    ) {
        let mut finished = std::mem::take(&mut self.finished);
        finished.clear();
        finished.resize(programs.len(), None);
        let mut next = 0..programs.len();
        self.evaluate_each(programs, task, || next.next(), |i, e| finished[i] = Some(e));
        out.extend(finished.drain(..).flatten());
        self.finished = finished;
    }

    /// Scores the programs `next` names, in the order it names them, and
    /// hands each result to `finish` with its program's index as soon as it
    /// is known (not in order): `next` returns the index into `programs` of
    /// the next one to play, or `None` when there are no more. Several
    /// evaluators on several threads can share one `next` (an atomic
    /// counter) and so share out one population as they go. Plays up to
    /// [`LANE_WIDTH`] programs side by side, and a lane whose program has
    /// ended (it ran its time, tilted past the gate or blew up) takes the
    /// next one at once (`Playback::play_queue`); each result is
    /// bit-identical to [`Evaluator::evaluate`] of that program alone.
    ///
    /// # Panics
    /// If `next` returns an index past the end of `programs`.
    pub fn evaluate_each<P: AsRef<[u32]>>(
        &mut self,
        programs: &[P],
        task: &dyn Task,
        next: impl FnMut() -> Option<usize>,
        mut finish: impl FnMut(usize, Evaluation),
    ) {
        let steps = steps_for_seconds(task.seconds(), self.physics_hz);
        let plain = Playback::can_stay_in_lanes(&self.lanes, programs);
        Playback::play_queue(
            &mut self.lanes,
            &mut self.buffers,
            (steps, plain),
            next,
            |lane, i| {
                lane.set_tilt_gate(task.tilt_gate());
                lane.set_closure_end(task.reads_closure().then_some(steps));
                lane.restart_with(programs[i].as_ref(), task.looped());
            },
            |i, lane| {
                let report = lane.report();
                finish(
                    i,
                    Evaluation {
                        fitness: task.fitness(&report),
                        report,
                    },
                );
            },
        );
    }
}
