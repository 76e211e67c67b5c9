//! Parallel evaluation of a population, bit-identical at any thread count.
//!
//! Each program's fitness is a pure function of (creature, op-codes, task),
//! so which thread computes it cannot matter; results are collected in
//! population order. Each rayon work item holds one [`Evaluator`], whose
//! simulation buffers are reused from program to program.

use rayon::prelude::*;
use sinew_core::{Creature, Evaluator, Task};

use crate::error::EvolveError;

/// Programs per rayon work item: enough to reuse an evaluator many times, few enough to balance two cores.
const MIN_PROGRAMS_PER_ITEM: usize = 4;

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
#[must_use]
pub fn evaluate_population(
    pool: &rayon::ThreadPool,
    creature: &Creature,
    task: &dyn Task,
    programs: &[Vec<u32>],
) -> Vec<f64> {
    pool.install(|| {
        programs
            .par_iter()
            .with_min_len(MIN_PROGRAMS_PER_ITEM)
            .map_init(
                || Evaluator::new(creature),
                |evaluator, program| evaluator.evaluate(program, task).fitness,
            )
            .collect()
    })
}
