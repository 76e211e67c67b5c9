//! Errors of an evolution run.

use sinew_store::{RunId, StoreError};

/// Why a run could not start, continue or finish.
#[derive(Debug, thiserror::Error)]
pub enum EvolveError {
    /// A setting is out of range.
    #[error(transparent)]
    Settings(#[from] crate::settings::SettingsError),
    /// The creature text is not a valid creature.
    #[error("the creature is invalid: {0}")]
    Creature(#[from] sinew_core::CreatureError),
    /// A terrain of the run is invalid, or the creature starts inside it.
    #[error("terrain `{name}`: {message}")]
    Terrain {
        /// The terrain's name.
        name: String,
        /// What is wrong.
        message: String,
    },
    /// The run store failed.
    #[error(transparent)]
    Store(#[from] StoreError),
    /// The genetic algorithm refused its configuration or inputs.
    #[error("genetic algorithm: {0}")]
    Ga(#[from] sinew_ga::GaError),
    /// The thread pool could not be built.
    #[error("could not start {threads} worker threads: {message}")]
    Threads {
        /// Threads asked for.
        threads: usize,
        /// What the OS said.
        message: String,
    },
    /// The creature has no muscle and no claw: every program plays as "nothing".
    #[error(
        "creature `{creature}` has no springs, torsion springs or claws, so every op-code is \
         \"nothing\" and there is nothing to evolve; add a [[spring]] between two particles \
         (a muscle across a joint) or a [[claw]] (docs/creature-format.md)"
    )]
    NothingToEvolve {
        /// The creature's name.
        creature: String,
    },
    /// A stored run cannot be resumed.
    #[error("run {run_id} cannot be resumed: {reason}")]
    NotResumable {
        /// The run.
        run_id: RunId,
        /// Why not.
        reason: String,
    },
    /// Every program of a generation made the simulation unstable.
    #[error(
        "every program in generation {generation} made the simulation unstable, so there is nothing to select from; the creature is probably too stiff for the time step: lower spring stiffness, raise masses, add damping or [simulation] iterations (check it with `sinew run`)"
    )]
    AllUnstable {
        /// The generation.
        generation: u32,
    },
    /// A generation was told a different number of fitness values than it has programs.
    #[error(
        "generation {generation} has {expected} programs but was told {got} fitness values; give one value per program of `ask()`, in the same order"
    )]
    FitnessCount {
        /// The generation.
        generation: u32,
        /// Programs in the generation.
        expected: usize,
        /// Fitness values given.
        got: usize,
    },
    /// A generation was told its fitness before it was asked for, or after the run finished.
    #[error("{0}")]
    OutOfTurn(&'static str),
    /// A repertoire run's settings or grid cannot make a repertoire.
    #[error("repertoire: {0}")]
    Repertoire(String),
    /// An outside evaluator (a cluster) failed to evaluate a generation.
    #[error("evaluation failed: {0}")]
    Evaluator(String),
}
