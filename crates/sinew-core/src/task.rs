//! Tasks: what a program is evolved for, and exactly how its fitness is measured.
//!
//! A task fixes how a program is played (looped or once, for how long) and
//! turns the run's measures into one fitness number, higher is better. An
//! unstable simulation always scores [`UNSTABLE_FITNESS`] (negative
//! infinity), the worst possible: blowing up the physics never wins. Each
//! task carries a [`Scoring`] that judges *how* the body moved, from the
//! run's motion measures: an upright gate that ends the run, a Froude limit,
//! whether flight counts, an effort term and a speed target.
//!
//! Evaluation is a pure function of (creature, op-codes, task): `evaluate.rs`.

use core::fmt;
use core::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::playback::RunReport;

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
    /// The largest tilt allowed, degrees: the run ends the moment the body
    /// tilts past it (see [`Playback::set_tilt_gate`]). `None`: no gate.
    fn tilt_gate(&self) -> Option<f64> {
        None
    }
    /// `true` when the fitness reads the loop closure ([`RunReport::closure`]),
    /// which the evaluator then asks the playback for at the end of the run.
    fn reads_closure(&self) -> bool {
        false
    }
    /// The fitness of a finished run; higher is better. Never NaN.
    fn fitness(&self, report: &RunReport) -> f64;
    /// One sentence saying exactly what the fitness measures, with its unit.
    fn fitness_description(&self) -> &'static str;
}

/// A limit of a task's scoring (the upright gate, the Froude limit): a number, or off.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Limit {
    /// No limit: for wheels, rollers and climbers that turn on purpose, or runners.
    Off,
    /// The limit, in the unit of the setting (degrees for the gate, none for Froude).
    At(f64),
}

impl Limit {
    /// The limit's value, `None` when off.
    #[must_use]
    pub fn value(self) -> Option<f64> {
        match self {
            Self::Off => None,
            Self::At(v) => Some(v),
        }
    }
}

impl fmt::Display for Limit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Off => f.write_str("off"),
            Self::At(d) => write!(f, "{d}"),
        }
    }
}

/// A limit that is neither `off` nor a number.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("`{0}` is neither a number nor `off`")]
pub struct BadLimit(pub String);

impl FromStr for Limit {
    type Err = BadLimit;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let word = s.trim();
        if word.eq_ignore_ascii_case("off") {
            return Ok(Self::Off);
        }
        word.parse::<f64>()
            .map(Self::At)
            .map_err(|_| BadLimit(s.to_owned()))
    }
}

impl Serialize for Limit {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self {
            Self::Off => serializer.serialize_str("off"),
            Self::At(d) => serializer.serialize_f64(*d),
        }
    }
}

impl<'de> Deserialize<'de> for Limit {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = Limit;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a number or \"off\"")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Limit, E> {
                Ok(Limit::At(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Limit, E> {
                Ok(Limit::At(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Limit, E> {
                Ok(Limit::At(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Limit, E> {
                v.parse().map_err(|e: BadLimit| E::custom(e))
            }
        }
        deserializer.deserialize_any(Visitor)
    }
}

/// How a task judges a run beyond its raw distance or height: the upright
/// gate, the Froude limit, whether flight counts, the effort term and the
/// speed target. See `docs/evolution.md`, "Believable gaits".
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scoring {
    /// The upright gate, degrees: the run ends the moment the body tilts
    /// past it. Default: [`DEFAULT_MAX_TILT_DEG`] for walk and jump, off for climb.
    pub max_tilt: Limit,
    /// Walk: the largest Froude number that earns distance, `> 0`: a walk
    /// faster than the Froude number `F` scores the distance it would have
    /// covered at `F`. Default [`DEFAULT_MAX_FROUDE`] for walk, off otherwise.
    pub max_froude: Limit,
    /// Walk: `true` if distance covered in flight (no particle touching a
    /// surface, [`Motion::flight_distance`](crate::Motion::flight_distance))
    /// counts. Default `false` for walk: a walk progresses on the ground, so
    /// hopping and leaping do not pay. `true` in [`Scoring::PAPER`].
    pub count_flight: bool,
    /// Metres of fitness lost per metre of `muscle_work_per_weight` (the
    /// muscles' positive work over the body's weight), `>= 0`. Default
    /// [`DEFAULT_EFFORT`] for walk, 0 otherwise.
    pub effort: f64,
    /// Walk and climb: progress beyond this speed times the time played
    /// earns nothing, m/s, `> 0`. Default `None` (no target).
    pub target_speed: Option<f64>,
    /// Walk and climb: `true` scores the gait the body settles into, not the
    /// whole playback: the progress over the last span of whole program
    /// periods ([`Closure`](crate::Closure)) scaled to the task's time, paid
    /// in proportion to how nearly that span repeats itself
    /// ([`Closure::factor`](crate::Closure::factor)) and, for a walk, to the
    /// posture held ([`Closure::posture_factor`](crate::Closure::posture_factor)).
    /// A run the gate ended, or too short for a span, progresses nothing.
    /// Default `true` for walk and climb; `false` for jump and in [`Scoring::PAPER`].
    pub steady: bool,
}

/// The default upright gate of walk and jump, degrees.
pub const DEFAULT_MAX_TILT_DEG: f64 = 60.0;
/// The default effort weight of walk: a gait whose cost of transport is 10 scores nothing.
pub const DEFAULT_EFFORT: f64 = 0.1;
/// The default Froude limit of walk: animals change from walking to running near 0.5.
pub const DEFAULT_MAX_FROUDE: f64 = 0.5;

impl Scoring {
    /// The paper's scoring: no gate, no effort term, no speed target.
    pub const PAPER: Self = Self {
        max_tilt: Limit::Off,
        max_froude: Limit::Off,
        count_flight: true,
        effort: 0.0,
        target_speed: None,
        steady: false,
    };

    /// `progress` (m), capped by the speed target for `seconds` played,
    /// less the effort term: walk's and climb's fitness.
    fn progress(&self, report: &RunReport, progress: f64) -> f64 {
        let capped = match self.target_speed {
            Some(v) => progress.min(v * report.seconds),
            None => progress,
        };
        capped - self.effort_cost(report)
    }

    /// Walk's progress: the displacement (less what was covered in flight,
    /// unless flight counts), scaled down to the distance it would have
    /// covered at the Froude limit when it went faster. (Distance is
    /// proportional to speed and the Froude number to its square, so at `F`
    /// instead of `f` it is `d·√(F/f)`.)
    fn walked(&self, report: &RunReport, seconds: f64) -> f64 {
        if self.steady {
            return self.steady_walked(report, seconds);
        }
        let d = if self.count_flight {
            report.displacement
        } else {
            report.displacement - report.motion.flight_distance
        };
        match (self.max_froude, report.motion.froude) {
            (Limit::At(limit), Some(froude)) if froude > limit => d * (limit / froude).sqrt(),
            _ => d,
        }
    }

    /// A steady walk's progress: the distance the pace of the closure's span
    /// covers in `seconds` (less flight unless flight counts), scaled to the
    /// Froude limit by the span's own Froude number, times the closure's and
    /// the posture's factors. 0 without a closure.
    fn steady_walked(&self, report: &RunReport, seconds: f64) -> f64 {
        let Some(c) = report.closure else {
            return 0.0;
        };
        let d = if self.count_flight {
            c.advance
        } else {
            c.advance - c.flight_distance
        };
        let mut distance = d * seconds / c.span_seconds;
        if let (Limit::At(limit), Some(froude)) = (self.max_froude, c.froude) {
            if froude > limit {
                distance *= (limit / froude).sqrt();
            }
        }
        distance * c.factor(true) * c.posture_factor()
    }

    /// A steady climb's progress: the rise over the closure's span scaled to
    /// `seconds`, times the closure's factor (without the height term). 0 without a closure.
    fn steady_climbed(report: &RunReport, seconds: f64) -> f64 {
        report
            .closure
            .map_or(0.0, |c| c.rise * seconds / c.span_seconds * c.factor(false))
    }

    /// `effort × muscle work per weight`, m (0 without weight).
    fn effort_cost(&self, report: &RunReport) -> f64 {
        if self.effort == 0.0 {
            return 0.0;
        }
        self.effort * report.motion.muscle_work_per_weight.unwrap_or(0.0)
    }
}

/// The paper's walking cycle: the program loops; fitness is the horizontal
/// displacement of the centre of mass after the evaluation time, in metres
/// (positive to the right), judged by [`Scoring`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Walk {
    /// Evaluation time, s. Default 5.
    pub seconds: f64,
    /// Gate, effort and speed target.
    pub scoring: Scoring,
}

/// The paper's jumping animation: the program plays once; fitness is the peak
/// height gain of the centre of mass over its starting height during the
/// evaluation time, in metres, judged by [`Scoring`] (a jump that tilts past
/// the gate scores 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jump {
    /// Evaluation time, s. Default 3.
    pub seconds: f64,
    /// Gate and effort (a jump has no speed target).
    pub scoring: Scoring,
}

/// Climbing: the program loops; fitness is the height gain of the centre of
/// mass at the end of the evaluation time over its start, in metres: a
/// climber must stay up, not just leap.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Climb {
    /// Evaluation time, s. Default 5.
    pub seconds: f64,
    /// Gate, effort and speed target (upwards).
    pub scoring: Scoring,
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
    fn tilt_gate(&self) -> Option<f64> {
        self.scoring.max_tilt.value()
    }
    fn reads_closure(&self) -> bool {
        self.scoring.steady
    }
    fn fitness(&self, report: &RunReport) -> f64 {
        let climbed = if self.scoring.steady {
            Scoring::steady_climbed(report, self.seconds)
        } else {
            report.height_gain
        };
        unless_unstable(report, self.scoring.progress(report, climbed))
    }
    fn fitness_description(&self) -> &'static str {
        if self.scoring.steady {
            "height the climb the body settles into gains in the evaluation time, m (program looped): the rise over the playback's last whole program periods, paid by how nearly they repeat, less the effort term and capped by the speed target, as set"
        } else {
            "height gain of the centre of mass at the end of the evaluation time, m (program looped), less the effort term and capped by the speed target, as set"
        }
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
    fn tilt_gate(&self) -> Option<f64> {
        self.scoring.max_tilt.value()
    }
    fn reads_closure(&self) -> bool {
        self.scoring.steady
    }
    fn fitness(&self, report: &RunReport) -> f64 {
        let walked = self.scoring.walked(report, self.seconds);
        unless_unstable(report, self.scoring.progress(report, walked))
    }
    fn fitness_description(&self) -> &'static str {
        if self.scoring.steady {
            "distance the gait the body settles into covers in the evaluation time, m (program looped): the pace over the playback's last whole program periods, paid by how nearly they repeat and by the posture held, nothing if the upright gate ended the run, without flight, scaled to the Froude limit, less the effort term, as set"
        } else {
            "horizontal displacement of the centre of mass, m (program looped), judged by the task's scoring: ended by the upright gate, without flight, scaled to the Froude limit, less the effort term, as set"
        }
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
    fn tilt_gate(&self) -> Option<f64> {
        self.scoring.max_tilt.value()
    }
    fn fitness(&self, report: &RunReport) -> f64 {
        let peak = if report.tilted_at.is_some() {
            0.0
        } else {
            report.max_height
        };
        unless_unstable(report, peak - self.scoring.effort_cost(report))
    }
    fn fitness_description(&self) -> &'static str {
        "peak height gain of the centre of mass during the evaluation time, m (program played once), or 0 if the body tilted past the upright gate, less the effort term, as set"
    }
}

/// The built-in tasks, by name; serializes as `"walk"`, `"jump"` or `"climb"`.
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

    /// The default scoring of this task. Walk: a [`DEFAULT_MAX_TILT_DEG`]
    /// gate, a [`DEFAULT_MAX_FROUDE`] Froude limit, flight not counted and a
    /// [`DEFAULT_EFFORT`] effort weight. Jump: the gate only. Climb: nothing (its climbers turn
    /// to face a wall). No task has a speed target by default.
    #[must_use]
    pub fn default_scoring(self) -> Scoring {
        match self {
            Self::Walk => Scoring {
                max_tilt: Limit::At(DEFAULT_MAX_TILT_DEG),
                max_froude: Limit::At(DEFAULT_MAX_FROUDE),
                count_flight: false,
                effort: DEFAULT_EFFORT,
                target_speed: None,
                steady: true,
            },
            Self::Jump => Scoring {
                max_tilt: Limit::At(DEFAULT_MAX_TILT_DEG),
                ..Scoring::PAPER
            },
            Self::Climb => Scoring {
                steady: true,
                ..Scoring::PAPER
            },
        }
    }

    /// The task with the given evaluation time (`None`: the default) and its default scoring.
    #[must_use]
    pub fn build(self, seconds: Option<f64>) -> Box<dyn Task> {
        self.build_with(seconds, self.default_scoring())
    }

    /// The task with the given evaluation time (`None`: the default) and scoring.
    #[must_use]
    pub fn build_with(self, seconds: Option<f64>, scoring: Scoring) -> Box<dyn Task> {
        let seconds = seconds.unwrap_or_else(|| self.default_seconds());
        match self {
            Self::Walk => Box::new(Walk { seconds, scoring }),
            Self::Jump => Box::new(Jump { seconds, scoring }),
            Self::Climb => Box::new(Climb { seconds, scoring }),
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
