//! Parallel evaluation of a population, bit-identical at any thread count.
//!
//! Each program's fitness is a pure function of (creature, op-codes, task),
//! so which thread computes it cannot matter; results are collected in
//! population order. Each rayon worker holds one [`Evaluator`], whose
//! simulation buffers are reused from program to program.

use rayon::prelude::*;
use sinew_core::{Creature, Evaluator, LANE_WIDTH, Task};

use crate::error::EvolveError;

/// A pool of `threads` workers (0: one per core).
///
/// # Errors
/// [`EvolveError::Threads`] if the OS refuses the threads.
pub fn thread_pool(threads: usize) -> Result<rayon::ThreadPool, EvolveError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .thread_name(|i| format!("sinew-worker-{i}"))
        .build()
        .map_err(|e| EvolveError::Threads {
            threads,
            message: e.to_string(),
        })
}

/// The fitness of each program, in order, computed on `pool`.
///
/// Work items are groups of [`LANE_WIDTH`] programs, which one [`Evaluator`]
/// plays side by side ([`Evaluator::evaluate_batch`]).
#[must_use]
pub fn evaluate_population(
    pool: &rayon::ThreadPool,
    creature: &Creature,
    task: &dyn Task,
    programs: &[Vec<u32>],
) -> Vec<f64> {
    evaluate_with(pool, &Evaluator::new(creature), task, programs)
}

/// [`evaluate_population`] with each worker's [`Evaluator`] cloned from
/// `template`. The clones share what an evaluator finds once for its
/// creature (the resting height a steady walk is judged against), so a
/// template kept for a whole run finds it once, not once per worker and
/// generation.
pub(crate) fn evaluate_with(
    pool: &rayon::ThreadPool,
    template: &Evaluator,
    task: &dyn Task,
    programs: &[Vec<u32>],
) -> Vec<f64> {
    let groups: Vec<Vec<f64>> = pool.install(|| {
        programs
            .par_chunks(LANE_WIDTH)
            .map_init(
                || (template.clone(), Vec::with_capacity(LANE_WIDTH)),
                |(evaluator, results), group| {
                    results.clear();
                    evaluator.evaluate_batch(group, task, results);
                    results.iter().map(|e| e.fitness).collect()
                },
            )
            .collect()
    });
    groups.concat()
}
