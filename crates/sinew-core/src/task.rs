//! Tasks: what a program is evolved for, and exactly how its fitness is measured.
//!
//! A task fixes how a program is played (looped or once, for how long) and
//! turns the run's measures into one fitness number, higher is better. An
//! unstable simulation always scores [`UNSTABLE_FITNESS`] (negative
//! infinity), the worst possible: blowing up the physics never wins.
//!
//! Evaluation is a pure function of (creature, op-codes, task): [`evaluate`]
//! or, reusing buffers across many evaluations, an [`Evaluator`].

use core::fmt;
use core::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::creature::Creature;
use crate::physics::{LANE_WIDTH, LaneBuffers};
use crate::playback::{Playback, RunReport, steps_for_seconds};
use crate::program::Program;

/// The fitness of a run that became unstable: the worst value there is.
pub const UNSTABLE_FITNESS: f64 = f64::NEG_INFINITY;

/// `value`, or [`UNSTABLE_FITNESS`] if the run blew up: every task scores through this.
fn unless_unstable(report: &RunReport, value: f64) -> f64 {
    if report.unstable {
        UNSTABLE_FITNESS
    } else {
        value
    }
}

/// A goal to evolve for.
pub trait Task: Send + Sync + fmt::Debug {
    /// Short name, as typed on the command line (`walk`).
    fn name(&self) -> &'static str;
    /// `true` if programs loop (a cycle), `false` if they play once.
    fn looped(&self) -> bool;
    /// Simulated time of one evaluation, s.
    fn seconds(&self) -> f64;
    /// The fitness of a finished run; higher is better. Never NaN.
    fn fitness(&self, report: &RunReport) -> f64;
    /// One sentence saying exactly what the fitness measures, with its unit.
    fn fitness_description(&self) -> &'static str;
}

/// The paper's walking cycle: the program loops; fitness is the horizontal
/// displacement of the centre of mass after the evaluation time, in metres
/// (positive to the right).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Walk {
    /// Evaluation time, s. Default 5.
    pub seconds: f64,
}

/// The paper's jumping animation: the program plays once; fitness is the peak
/// height gain of the centre of mass over its starting height during the
/// evaluation time, in metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jump {
    /// Evaluation time, s. Default 3.
    pub seconds: f64,
}

/// Climbing: the program loops; fitness is the height gain of the centre of
/// mass at the end of the evaluation time over its start, in metres: a
/// climber must stay up, not just leap.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Climb {
    /// Evaluation time, s. Default 5.
    pub seconds: f64,
}

impl Task for Climb {
    fn name(&self) -> &'static str {
        "climb"
    }
    fn looped(&self) -> bool {
        true
    }
    fn seconds(&self) -> f64 {
        self.seconds
    }
    fn fitness(&self, report: &RunReport) -> f64 {
        unless_unstable(report, report.height_gain)
    }
    fn fitness_description(&self) -> &'static str {
        "height gain of the centre of mass at the end of the evaluation time, m (program looped)"
    }
}

impl Task for Walk {
    fn name(&self) -> &'static str {
        "walk"
    }
    fn looped(&self) -> bool {
        true
    }
    fn seconds(&self) -> f64 {
        self.seconds
    }
    fn fitness(&self, report: &RunReport) -> f64 {
        unless_unstable(report, report.displacement)
    }
    fn fitness_description(&self) -> &'static str {
        "horizontal displacement of the centre of mass after the evaluation time, m (program looped)"
    }
}

impl Task for Jump {
    fn name(&self) -> &'static str {
        "jump"
    }
    fn looped(&self) -> bool {
        false
    }
    fn seconds(&self) -> f64 {
        self.seconds
    }
    fn fitness(&self, report: &RunReport) -> f64 {
        unless_unstable(report, report.max_height)
    }
    fn fitness_description(&self) -> &'static str {
        "peak height gain of the centre of mass during the evaluation time, m (program played once)"
    }
}

/// The built-in tasks, by name; serializes as `"walk"` or `"jump"`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TaskKind {
    /// [`Walk`].
    Walk,
    /// [`Jump`].
    Jump,
    /// [`Climb`].
    Climb,
}

impl TaskKind {
    /// Every built-in task.
    pub const ALL: [TaskKind; 3] = [TaskKind::Walk, TaskKind::Jump, TaskKind::Climb];

    /// The default evaluation time of this task, s: 5 for walk and climb, 3 for jump.
    #[must_use]
    pub fn default_seconds(self) -> f64 {
        match self {
            Self::Walk | Self::Climb => 5.0,
            Self::Jump => 3.0,
        }
    }

    /// The task with the given evaluation time (`None`: the default).
    #[must_use]
    pub fn build(self, seconds: Option<f64>) -> Box<dyn Task> {
        let seconds = seconds.unwrap_or_else(|| self.default_seconds());
        match self {
            Self::Walk => Box::new(Walk { seconds }),
            Self::Jump => Box::new(Jump { seconds }),
            Self::Climb => Box::new(Climb { seconds }),
        }
    }

    /// The name, as typed on the command line.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Walk => "walk",
            Self::Jump => "jump",
            Self::Climb => "climb",
        }
    }
}

impl fmt::Display for TaskKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// An unknown task name.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown task `{0}`; the tasks are: walk, jump, climb")]
pub struct UnknownTask(pub String);

impl FromStr for TaskKind {
    type Err = UnknownTask;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "walk" => Ok(Self::Walk),
            "jump" => Ok(Self::Jump),
            "climb" => Ok(Self::Climb),
            other => Err(UnknownTask(other.to_owned())),
        }
    }
}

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
        }
    }

    /// Scores `opcodes` for `task`. Bit-identical to [`evaluate`] with the same arguments.
    pub fn evaluate(&mut self, opcodes: &[u32], task: &dyn Task) -> Evaluation {
        let lane = &mut self.lanes[0];
        lane.restart_with(opcodes, task.looped());
        lane.run_steps(steps_for_seconds(task.seconds(), self.physics_hz));
        let report = lane.report();
        Evaluation {
            fitness: task.fitness(&report),
            report,
        }
    }

    /// Scores each program for `task`, appending the results to `out` in
    /// order. Plays up to [`LANE_WIDTH`] programs side by side
    /// ([`Playback::step_together`]); each result is bit-identical to
    /// [`Evaluator::evaluate`] of that program alone.
    pub fn evaluate_batch<P: AsRef<[u32]>>(
        &mut self,
        programs: &[P],
        task: &dyn Task,
        out: &mut Vec<Evaluation>,
    ) {
        let steps = steps_for_seconds(task.seconds(), self.physics_hz);
        for chunk in programs.chunks(LANE_WIDTH) {
            let lanes = &mut self.lanes[..chunk.len()];
            for (lane, program) in lanes.iter_mut().zip(chunk) {
                lane.restart_with(program.as_ref(), task.looped());
            }
            for _ in 0..steps {
                if lanes.iter().all(Playback::is_unstable) {
                    break;
                }
                Playback::step_together(lanes, &mut self.buffers);
            }
            out.extend(lanes.iter().map(|lane| {
                let report = lane.report();
                Evaluation {
                    fitness: task.fitness(&report),
                    report,
                }
            }));
        }
    }
}
