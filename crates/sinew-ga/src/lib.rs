//! Genetic algorithm (work in progress).
#![warn(missing_docs)]
