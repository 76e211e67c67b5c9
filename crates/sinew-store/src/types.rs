//! The records a run store holds: run ids, statuses, runs, generations and checkpoints.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};
pub use sinew_ga::GenerationStats;
use thiserror::Error;

/// The id of one run in a store: a positive integer assigned by the store, shown by `sinew runs list`.
///
/// Ids are never reused within one store; a newer run always has a larger id.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(transparent)]
pub struct RunId(pub i64);

impl fmt::Display for RunId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0)
    }
}

/// The error of parsing a [`RunId`] from text that is not a positive whole number.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error(
    "`{input}` is not a run id: a run id is a positive whole number such as `3`; \
     run `sinew runs list` to see the ids of the runs in the store"
)]
pub struct ParseRunIdError {
    /// The text that was given.
    pub input: String,
}

impl FromStr for RunId {
    type Err = ParseRunIdError;

    /// Parses a decimal run id such as `"3"` (surrounding whitespace is ignored; must be ≥ 1).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().parse::<i64>() {
            Ok(id) if id >= 1 => Ok(RunId(id)),
            _ => Err(ParseRunIdError {
                input: s.to_owned(),
            }),
        }
    }
}

/// Where a run stands. Stored as the lowercase text of its [`Display`](fmt::Display) form.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RunStatus {
    /// The run is evolving now, or its process died without saying otherwise (kill -9, power loss).
    Running,
    /// The run completed all the generations it was asked for.
    Finished,
    /// The run was stopped (Ctrl-C) after a completed generation; it can be resumed.
    Interrupted,
}

impl RunStatus {
    /// The status as stored and displayed: `running`, `finished` or `interrupted`.
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            RunStatus::Running => "running",
            RunStatus::Finished => "finished",
            RunStatus::Interrupted => "interrupted",
        }
    }
}

impl fmt::Display for RunStatus {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The error of parsing a [`RunStatus`] from text other than `running`, `finished` or `interrupted`.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("`{input}` is not a run status: expected one of `running`, `finished`, `interrupted`")]
pub struct ParseRunStatusError {
    /// The text that was given.
    pub input: String,
}

impl FromStr for RunStatus {
    type Err = ParseRunStatusError;

    /// Parses `running`, `finished` or `interrupted` (exact, lowercase).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "running" => Ok(RunStatus::Running),
            "finished" => Ok(RunStatus::Finished),
            "interrupted" => Ok(RunStatus::Interrupted),
            _ => Err(ParseRunStatusError {
                input: s.to_owned(),
            }),
        }
    }
}

/// Everything needed to start recording a run; given to [`Store::create_run`](crate::Store::create_run).
///
/// The store keeps these as given (text, not parsed), so a run can be shown and resumed even if
/// the creature file changes or is deleted later.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct NewRun {
    /// The creature's name, shown by `sinew runs list`.
    pub creature_name: String,
    /// The full text of the creature file the run uses.
    pub creature_text: String,
    /// A hash of `creature_text`, as lowercase hex (the algorithm is the caller's choice).
    pub creature_hash: String,
    /// The name of the task the creature is evolved for (e.g. `walk`).
    pub task: String,
    /// The run's random seed; every `u64` (including `u64::MAX`) round-trips exactly.
    pub seed: u64,
    /// The version of sinew that started the run (e.g. `0.1.0`).
    pub sinew_version: String,
    /// The run's settings as a JSON document (opaque to the store).
    pub settings_json: String,
}

/// One line of `sinew runs list`: a run's identity, status and progress.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// The run's id.
    pub run_id: RunId,
    /// The run's status.
    pub status: RunStatus,
    /// The creature's name.
    pub creature_name: String,
    /// The task's name.
    pub task: String,
    /// The run's random seed.
    pub seed: u64,
    /// How many generations are recorded (0 before the first one is recorded).
    pub generations_done: u32,
    /// The highest best fitness of any recorded generation (with elitism,
    /// the latest one's); `None` before the first one.
    pub best_fitness: Option<f64>,
    /// When the run was created: ISO-8601 UTC with milliseconds, e.g. `2025-01-31T12:00:00.000Z`
    /// (taken from SQLite's clock).
    pub created_at: String,
    /// When the run last changed (generation recorded or status set), in the same format.
    pub updated_at: String,
}

/// Everything about a run except its history: what `sinew runs show` prints above the history,
/// and what resuming needs besides the checkpoint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunDetail {
    /// The run's summary.
    pub summary: RunSummary,
    /// The run's settings as the JSON document given to `create_run`.
    pub settings_json: String,
    /// The full text of the creature file the run uses.
    pub creature_text: String,
    /// The hash of `creature_text`, as given to `create_run`.
    pub creature_hash: String,
    /// The version of sinew that started the run.
    pub sinew_version: String,
}

/// The statistics and best program of one generation of a run.
///
/// Every `f64` must be finite: NaN and ±infinity are refused by
/// [`Store::record_generation`](crate::Store::record_generation) (SQLite cannot store NaN, and
/// infinities have no CSV or JSON form). Finite values, including `-0.0`,
/// read back bit for bit, those of the [`Distribution`] included.
///
/// Its JSON form (`sinew runs show --json`) is flat: the statistics' fields,
/// then `best_program_json` and `distribution`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GenerationRecord {
    /// The generation's statistics, as the GA computed them ([`GenerationStats`]).
    /// `stats.best` becomes the run's `best_fitness`; `stats.non_finite` is kept
    /// as the [`Distribution`]'s `unstable` count (0 for a generation recorded
    /// without one).
    #[serde(flatten)]
    pub stats: GenerationStats,
    /// The best program of this generation, as a JSON document (opaque to the store).
    pub best_program_json: String,
    /// The whole population's fitness and program lengths, for histograms and percentiles;
    /// `None` for generations recorded by a sinew before schema version 2, which kept only the
    /// statistics above.
    pub distribution: Option<Distribution>,
}

/// The whole population of one generation, sorted: what a histogram or a percentile needs.
///
/// Recorded with every generation since schema version 2. The values are outputs of a run,
/// never read back into evolution (a resume reads only the [`Checkpoint`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Distribution {
    /// The finite fitness of every individual, sorted ascending. Non-finite values (an
    /// unstable simulation scores −∞) are not in the list but counted in `unstable`.
    pub fitness: Vec<f64>,
    /// How many individuals had a non-finite fitness (NaN or ±∞), `>= 0`.
    pub unstable: u32,
    /// Every individual's program length, in op-codes, sorted ascending; as many as there are
    /// individuals (`fitness.len() + unstable`).
    pub lengths: Vec<u32>,
}

impl Distribution {
    /// The distribution of a population whose individual `i` scored `fitness[i]` and has a
    /// program of `lengths[i]` op-codes (the two may be in any order: both are sorted here).
    ///
    /// Non-finite fitness values are counted in [`Distribution::unstable`], not listed.
    #[must_use]
    pub fn from_population(fitness: &[f64], lengths: &[u32]) -> Self {
        let mut finite: Vec<f64> = fitness.iter().copied().filter(|f| f.is_finite()).collect();
        finite.sort_by(f64::total_cmp);
        let unstable = u32::try_from(fitness.len() - finite.len()).unwrap_or(u32::MAX);
        let mut lengths = lengths.to_vec();
        lengths.sort_unstable();
        Self {
            fitness: finite,
            unstable,
            lengths,
        }
    }

    /// How many individuals the generation had: the listed fitness values and the unstable ones.
    #[must_use]
    pub fn population(&self) -> usize {
        self.fitness.len() + self.unstable as usize
    }
}

/// The saved state of a run after one generation (population and RNG state), as opaque bytes.
///
/// A run has at most one checkpoint: each recorded generation replaces it.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// The generation after which the state was saved; equals the [`GenerationRecord::generation`]
    /// it is recorded with.
    pub generation: u32,
    /// The serialized state (format chosen by the caller).
    pub data: Vec<u8>,
}
