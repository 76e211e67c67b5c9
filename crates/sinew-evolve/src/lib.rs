//! Evolution runs: the genetic algorithm driving parallel, deterministic
//! evaluation of programs on a creature, with every generation checkpointed
//! in the run store so a run survives a crash and resumes bit for bit.
//!
//! - [`EvolveSettings`]: every setting of a run (task, time, seed, threads,
//!   and the GA's [`GaConfig`](sinew_ga::GaConfig)), read from TOML with
//!   [`EvolveSettings::from_toml`] and checked with [`EvolveSettings::validate`].
//! - [`evaluate_population`]: the fitness of many programs at once on a rayon
//!   pool; the result does not depend on the number of threads.
//! - [`start`] and [`resume`]: run generations, record each one (statistics,
//!   best program, checkpoint) in one transaction, and report progress to an
//!   [`Observer`], which can also ask the run to stop after a generation.
//!   [`start_with`] and [`resume_with`] evaluate through another
//!   [`PopulationEvaluator`] (a cluster) with the same result.
//! - [`Driver`]: the same run one generation at a time, `ask` then `tell`,
//!   for callers that evaluate programs themselves (the Python package).
//! - [`Repertoire`]: a repertoire run (MAP-Elites): the best walk of each
//!   cell of a [`Grid`] over the steady speed and a style.
//! - [`RunStats`], [`percentile`], [`Bins`] and [`measure_generations`]: the
//!   statistics of a stored run's populations (percentiles, histograms on one
//!   set of bins per run, program length, the motion measures of each
//!   generation's best), shared by the web app and `sinew plot`.
#![warn(missing_docs)]

mod bench;
mod error;
mod evaluate;
mod grounds;
mod option_list;
mod options;
mod repertoire;
mod run;
mod run_stats;
mod settings;

pub use bench::{BENCH_SECONDS, BenchReport, bench};
pub use error::EvolveError;
pub use evaluate::{evaluate_population, thread_pool};
pub use grounds::Grounds;
pub use option_list::{OptionScope, OptionSpec, OptionValue};
pub use options::{ApplyError, OptionError, SettingsOptions};
pub use repertoire::{
    Cell, Descriptor, Grid, MAX_AXIS_CELLS, PLAY_SECONDS, Repertoire, RepertoireGeneration,
};
pub use run::{
    Driver, GenerationReport, LocalEvaluator, Observer, Outcome, PopulationEvaluator, Told,
    best_generation, creature_hash, extend, extend_with, resume, resume_with, start, start_with,
};
pub use run_stats::{
    Bins, Counts, FENCE_IQR, GenerationMeasures, MAX_BINS, MAX_MEASURED, MAX_MEASURED_STEPS,
    MIN_BINS, PERCENTILES, PopulationStats, RunStats, StatsError, measure_generations, percentile,
    pick_generations, steps_per_replay, stored_creature, stored_task,
};
pub use settings::{
    EvolveSettings, ForceCaps, MAX_TERRAINS, Preset, ProgramLengths, SettingsError, TerrainScore,
    TerrainSpec,
};
