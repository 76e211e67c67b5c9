//! Simulation core (work in progress).
#![warn(missing_docs)]
