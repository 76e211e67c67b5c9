//! Parallel evaluation of a population, bit-identical at any thread count.
//!
//! Each program's fitness is a pure function of (creature, op-codes, task),
//! so which thread computes it cannot matter; results are collected in
//! population order. Each rayon worker holds one [`Evaluator`], whose
//! simulation buffers are reused from program to program.

use std::sync::OnceLock;
use std::sync::atomic::{AtomicUsize, Ordering};

use sinew_core::{Creature, Evaluation, Evaluator, Task};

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
    evaluate_kept(pool, template, task, programs, |e| e.fitness)
}

/// What `keep` takes from each program's [`Evaluation`], in order: the
/// queue of [`evaluate_with`] (which keeps the fitness alone), for callers
/// that need the run's measures too (a repertoire places each program by
/// its motion). Each result lands in its program's own slot, so the order
/// of the results does not depend on which worker played what.
pub(crate) fn evaluate_kept<T: Send + Sync>(
    pool: &rayon::ThreadPool,
    template: &Evaluator,
    task: &dyn Task,
    programs: &[Vec<u32>],
    keep: impl Fn(Evaluation) -> T + Sync,
) -> Vec<T> {
    let slots: Vec<OnceLock<T>> = programs.iter().map(|_| OnceLock::new()).collect();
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
            // The counter hands each index out once, so each slot is set once.
            |i, e| {
                let _ = slots[i].set(keep(e));
            },
        );
    });
    // `broadcast` has joined every worker, and the queue plays every program.
    slots
        .into_iter()
        .map(|slot| slot.into_inner().expect("the queue plays every program"))
        .collect()
}
