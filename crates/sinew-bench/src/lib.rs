//! Benchmarks (work in progress).
#![warn(missing_docs)]
