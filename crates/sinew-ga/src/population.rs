//! A generation of genomes, serializable for checkpoints.

use serde::{Deserialize, Serialize};

/// One generation: its genomes and its number (0 for the initial population).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Population<G> {
    /// The genomes, `population_size` of them in a running evolution.
    pub individuals: Vec<G>,
    /// The generation number, counted from 0 (the random initial population).
    pub generation: u32,
}

impl<G> Population<G> {
    /// A population of `individuals` at generation `generation`.
    #[must_use]
    pub fn new(individuals: Vec<G>, generation: u32) -> Self {
        Self {
            individuals,
            generation,
        }
    }

    /// The number of individuals.
    #[must_use]
    pub fn len(&self) -> usize {
        self.individuals.len()
    }

    /// `true` when there are no individuals.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.individuals.is_empty()
    }
}
