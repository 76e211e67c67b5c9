//! The genetic algorithm of sinew: variable-length genomes bred by selection, crossover and mutation.
//!
//! This crate follows section 6 of Feijó, Pacheco and Luchini, *Procedural
//! Animation with Genetic Algorithms and Physics Simulation*: a chromosome is
//! a variable-length sequence of op-codes, the first generation is random,
//! parents are chosen in proportion to their fitness, one-point crossover
//! (each parent cut at its own random point) makes two children that replace
//! their parents, and four mutators (constructive, destructive, replacing,
//! swapping) perturb the children with low probability. Nothing here knows
//! about physics: the caller evaluates fitness.
//!
//! # Driving the algorithm
//!
//! The core is two pure functions, so the caller keeps control of (parallel)
//! evaluation and checkpointing:
//!
//! - [`initial_population`] makes generation 0 (`population_size` random
//!   programs, or `first_generation_size` when that is larger);
//! - [`next_generation`] turns a population and its fitness values into the
//!   next population of the same size. [`Evolution::step`] hands it the best
//!   `population_size` of a larger generation 0.
//!
//! With [`GaConfig::islands`], [`next_generation_of_islands`] splits the
//! generation into islands bred apart, each by [`next_generation`], with a
//! ring migration now and then, and with [`GaConfig::local_search`] the last
//! island climbs from the generation's best ([`local_search_island`]).
//!
//! [`Evolution`] wraps both, owning the configuration, the generator and the
//! current [`Population`]; [`Evolution::step`] takes an evaluation closure.
//!
//! ```
//! use sinew_ga::{Evolution, GaConfig, OpcodeGenome, OpcodeSampler, Termination};
//! use sinew_rng::SinewRng;
//!
//! let config = GaConfig {
//!     population_size: 20,
//!     termination: Termination { generations: Some(11), target_fitness: None },
//!     ..GaConfig::default()
//! };
//! // 2 springs and 3 claws: 3 * 2 + 2 * 3 = 12 valid op-codes.
//! let sampler = OpcodeSampler::new(12, config.nothing_ratio)?;
//! let mut evolution: Evolution<OpcodeGenome, _> =
//!     Evolution::new(config, sampler, SinewRng::from_seed(1))?;
//! while !evolution.is_finished() {
//!     // A stand-in objective: programs rich in op-code 0 are fitter.
//!     let stats = evolution.step(|programs| {
//!         programs.iter().map(|p| p.iter().filter(|&&op| op == 0).count() as f64).collect()
//!     })?;
//!     assert!(stats.best >= stats.mean);
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # Fitness
//!
//! Fitness values are `f64`, higher is better, and may be any finite number,
//! negative included. Non-finite values (NaN, `-inf` and also `+inf`, which in
//! a physics simulation usually means a blown-up body) are treated as the
//! worst possible fitness: they get zero weight on the roulette wheel, lose
//! every tournament against a finite value, are ranked last, are never chosen
//! as elites ahead of a finite value, and are left out of the statistics
//! (counted in [`GenerationStats::non_finite`]).
//!
//! # Determinism and draw order
//!
//! All randomness comes from a [`SinewRng`](sinew_rng::SinewRng) passed in by
//! the caller; no hash-map iteration or global state affects results. The same
//! configuration, inputs and generator state give the same population bit for
//! bit. [`next_generation`] draws in this fixed order:
//!
//! 1. Elites (the best `elitism` individuals, ties broken by lower index) are
//!    copied first, without drawing.
//! 2. Parent selection: all `2 * ceil((population_size - elitism) / 2)` parent
//!    indices are drawn at once by the selection strategy (roulette and rank:
//!    one [`unit`](sinew_rng::SinewRng::unit) per pick; tournament:
//!    `tournament_size` [`index`](sinew_rng::SinewRng::index) draws per pick).
//! 3. For each pair of parents, in order: one
//!    [`chance`](sinew_rng::SinewRng::chance)`(crossover_rate)`; if it
//!    crosses, the cut point in the first parent, then in the second.
//! 4. For the first child, then the second: padding genes if it is shorter
//!    than `min_length` (one gene-sampler call each), then the mutators in the
//!    fixed order insert, remove, replace, swap, each as one
//!    `chance(rate)` followed, if it fires and applies, by its position and
//!    gene draws (see each mutator). When the offspring count is odd the
//!    second child of the last pair is discarded before step 4, without draws.
//! 5. With [`ClonePolicy::Mutate`], if the child equals either parent of its
//!    pair: [`mutate_clone`]'s rounds, each the mutators of step 4 at
//!    [`CLONE_RATE_FACTOR`] times their rates, until it differs. Then the
//!    next child's step 4.
//!
//! [`SinewRng::chance`](sinew_rng::SinewRng::chance) consumes no draw when the
//! probability is exactly 0 or 1.
//!
//! With islands, each island draws as above in turn; with local search the
//! last island draws after every bred one, in the order its module gives
//! ([`local_search_island`]).
#![warn(missing_docs)]

mod bounds;
mod breed;
mod clones;
mod config;
mod crossover;
mod error;
mod evolution;
mod fitness;
mod generation_stats;
mod genome;
mod islands;
mod local_search;
mod mutation;
mod population;
mod repertoire;
mod sampler;
mod scaling;
mod selection;

pub use bounds::LengthBounds;
pub use breed::{initial_population, next_generation, random_genome};
pub use clones::{CLONE_RATE_FACTOR, ClonePolicy, MAX_CLONE_ROUNDS, mutate_clone};
pub use config::{
    DEFAULT_CONDITIONAL_RATIO, DEFAULT_CROSSOVER_KIND, DEFAULT_INITIAL_LENGTHS,
    DEFAULT_ISLAND_SIZE, DEFAULT_MAX_LENGTH, GaConfig, ScalingKind, SelectionKind, Termination,
};
pub use crossover::{AlignedCrossover, Crossover, CrossoverKind, OnePointCrossover};
pub use error::{GaConfigError, GaError};
pub use evolution::{Checkpoint, Evolution};
pub use fitness::{compare_fitness, rank_order};
pub use generation_stats::{GenerationStats, best_index};
pub use genome::{Genome, OpcodeGenome};
pub use islands::{island_range, migrates, next_generation_of_islands};
pub use local_search::{MAX_EDITS, local_search_island};
pub use mutation::{
    InsertMutation, MutationRates, MutationScope, Mutator, RemoveMutation, ReplaceMutation,
    SwapMutation,
};
pub use population::Population;
pub use repertoire::{Archive, Axis, Elite, Insertion, MAX_CELLS};
pub use sampler::{GeneSampler, OpcodeSampler};
pub use scaling::{FitnessScaling, LinearScaling, NoScaling};
pub use selection::{RankSelection, RouletteWheelSelection, Selection, TournamentSelection};
