//! Typed errors of configuration validation and breeding.

use thiserror::Error;

/// A [`GaConfig`](crate::GaConfig) (or operator parameter) that cannot be used.
///
/// Every variant names the offending field and the allowed range.
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum GaConfigError {
    /// A numeric field is outside its allowed range (or NaN).
    #[error("`{field}` must be {allowed}, got {value}")]
    OutOfRange {
        /// The field name as written in the configuration, e.g. `crossover_rate`.
        field: &'static str,
        /// The allowed range in words, e.g. `in 0..=1`.
        allowed: &'static str,
        /// The rejected value, formatted.
        value: String,
    },
    /// `elitism` is not smaller than `population_size`.
    #[error(
        "`elitism` must be in 0..population_size (0..{population_size}), got {elitism}: \
         at least one child must be bred"
    )]
    ElitismTooLarge {
        /// The configured number of elites.
        elitism: usize,
        /// The configured population size.
        population_size: usize,
    },
    /// `elitism` fills an island: every island must breed at least one child.
    #[error(
        "`elitism` ({elitism}, per island) must be smaller than every island: {islands} islands \
         of population_size {population_size}, the smallest of {smallest} programs; lower \
         `elitism`, set fewer `islands` (1 is one population), or raise `population_size`"
    )]
    ElitismFillsIsland {
        /// The configured number of elites per island.
        elitism: usize,
        /// The islands.
        islands: usize,
        /// The configured population size, over all islands.
        population_size: usize,
        /// The programs of the smallest island.
        smallest: usize,
    },
    /// `min_length` is greater than `max_length`.
    #[error("`min_length` ({min_length}) must not exceed `max_length` ({max_length})")]
    LengthBoundsInverted {
        /// The configured minimum genome length.
        min_length: usize,
        /// The configured maximum genome length.
        max_length: usize,
    },
    /// The initial length range is empty or not inside `min_length..=max_length`.
    #[error(
        "`initial_min_length..=initial_max_length` ({initial_min_length}..={initial_max_length}) \
         must be non-empty and lie within `min_length..=max_length` ({min_length}..={max_length})"
    )]
    InitialLengthOutOfBounds {
        /// The configured shortest initial program.
        initial_min_length: usize,
        /// The configured longest initial program.
        initial_max_length: usize,
        /// The configured minimum genome length.
        min_length: usize,
        /// The configured maximum genome length.
        max_length: usize,
    },
    /// Neither `termination.generations` nor `termination.target_fitness` is set.
    #[error(
        "`termination` needs at least one of `generations` (1..=4294967295) \
         or `target_fitness` (any finite number)"
    )]
    NoTermination,
    /// A selection name other than `roulette`, `tournament` or `rank`.
    #[error(
        "unknown `selection` \"{name}\": expected one of \"roulette\", \"tournament\", \"rank\""
    )]
    UnknownSelection {
        /// The rejected name.
        name: String,
    },
    /// A scaling name other than `linear` or `none`.
    #[error("unknown `scaling` \"{name}\": expected one of \"linear\", \"none\"")]
    UnknownScaling {
        /// The rejected name.
        name: String,
    },
    /// A clone policy other than `mutate` or `keep`.
    #[error("unknown `clones` \"{name}\": expected one of \"mutate\", \"keep\"")]
    UnknownClonePolicy {
        /// The rejected name.
        name: String,
    },
}

/// A probability must be a number in `0..=1`: the rule of every rate of
/// the configuration (mutation rates, crossover, the conditional ratio).
pub(crate) fn check_rate(field: &'static str, rate: f64) -> Result<(), GaConfigError> {
    if (0.0..=1.0).contains(&rate) {
        Ok(())
    } else {
        Err(GaConfigError::out_of_range(field, "in 0..=1", rate))
    }
}

impl GaConfigError {
    pub(crate) fn out_of_range(
        field: &'static str,
        allowed: &'static str,
        value: impl std::fmt::Display,
    ) -> Self {
        Self::OutOfRange {
            field,
            allowed,
            value: value.to_string(),
        }
    }
}

/// A breeding or evolution step that cannot proceed.
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum GaError {
    /// The configuration failed [`GaConfig::validate`](crate::GaConfig::validate).
    #[error("invalid GA configuration: {0}")]
    Config(#[from] GaConfigError),
    /// The fitness slice and the population have different lengths.
    #[error("got {fitness} fitness values for {individuals} individuals")]
    FitnessLengthMismatch {
        /// Number of individuals.
        individuals: usize,
        /// Number of fitness values.
        fitness: usize,
    },
    /// The population does not have `population_size` individuals.
    #[error("the population has {actual} individuals but `population_size` is {expected}")]
    PopulationSizeMismatch {
        /// The configured `population_size`.
        expected: usize,
        /// The number of individuals supplied.
        actual: usize,
    },
    /// [`Evolution::step`](crate::Evolution::step) was called after the
    /// termination condition was met.
    #[error("the evolution has already met its termination condition")]
    Finished,
}
