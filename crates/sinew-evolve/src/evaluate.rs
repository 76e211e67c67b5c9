//! Parallel evaluation of a population, bit-identical at any thread count.
//!
//! Each program's fitness is a pure function of (creature, op-codes, task),
//! so which thread computes it cannot matter; results are collected in
//! population order. Each rayon worker holds one [`Evaluator`], whose
//! simulation buffers are reused from program to program.

use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};

use sinew_core::{Creature, Evaluator, Task};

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
/// Each worker plays its programs [`LANE_WIDTH`](sinew_core::LANE_WIDTH)
/// at a time side by side (see `evaluate_with`).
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
///
/// Every worker of `pool` takes the next program waiting from one shared
/// counter whenever one of its lanes is free ([`Evaluator::evaluate_each`]),
/// so no worker idles while programs wait and no lane waits for a group's
/// slowest program. Which worker plays a program cannot change its
/// fitness, and each lands in its own slot: the result is the same at any
/// thread count.
pub(crate) fn evaluate_with(
    pool: &rayon::ThreadPool,
    template: &Evaluator,
    task: &dyn Task,
    programs: &[Vec<u32>],
) -> Vec<f64> {
    let fitness: Vec<AtomicU64> = programs.iter().map(|_| AtomicU64::new(0)).collect();
    let next = AtomicUsize::new(0);
    pool.broadcast(|_| {
        let mut evaluator = template.clone();
        evaluator.evaluate_each(
            programs,
            task,
            || {
                let i = next.fetch_add(1, Ordering::Relaxed);
                (i < programs.len()).then_some(i)
            },
            |i, e| fitness[i].store(e.fitness.to_bits(), Ordering::Relaxed),
        );
    });
    // `broadcast` has joined every worker, so every store is visible here.
    fitness
        .into_iter()
        .map(|f| f64::from_bits(f.into_inner()))
        .collect()
}
