//! Throughput measurement: physics steps per second per core and walk evaluations per second.
//!
//! Measures real evaluations (the same [`Evaluator`] and thread pool that
//! evolution uses) of a fixed workload, repeated, and reports medians. Wall
//! time is noisy on shared machines; these figures belong in `BENCHMARKS.md`
//! with the command that produced them, never in assertions.

use std::time::{Duration, Instant};

use sinew_core::{Creature, Evaluator, Scoring, Walk};

use crate::error::EvolveError;
use crate::evaluate::{evaluate_population, thread_pool};

/// Simulated seconds of one benchmark evaluation (the paper's walk).
pub const BENCH_SECONDS: f64 = 5.0;

/// What `sinew bench` measured for one creature.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct BenchReport {
    /// The creature's name.
    pub creature: String,
    /// Its particle count.
    pub particles: usize,
    /// Its constraint count per relaxation pass (bones + joints).
    pub constraints: usize,
    /// Physics steps per second on one core (median), counting the steps of the 1-thread evaluations.
    pub steps_per_second_per_core: f64,
    /// 5 s walk evaluations per second on one thread (median).
    pub evaluations_per_second_1_thread: f64,
    /// 5 s walk evaluations per second on `threads` threads (median).
    pub evaluations_per_second: f64,
    /// Threads used for `evaluations_per_second`.
    pub threads: usize,
    /// `evaluations_per_second / evaluations_per_second_1_thread`.
    pub speedup: f64,
    /// Measurements taken of each figure (the median is reported).
    pub repeats: usize,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => 0.0,
        n if n % 2 == 1 => v[n / 2],
        n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

/// Measures `program` (played as a 5 s walk) on `creature`: `repeats` samples
/// of at least `sample` wall time each, on one thread and on `threads`
/// threads (0: one per core).
///
/// # Errors
/// [`EvolveError::Threads`] if the thread pool cannot be built.
pub fn bench(
    creature: &Creature,
    program: &[u32],
    threads: usize,
    repeats: usize,
    sample: Duration,
) -> Result<BenchReport, EvolveError> {
    // No gate: every evaluation plays its full time, whatever the program does.
    let task = Walk {
        seconds: BENCH_SECONDS,
        scoring: Scoring::PAPER,
    };
    let repeats = repeats.max(1);
    let pool = thread_pool(threads)?;
    let threads = pool.current_num_threads();

    // Both figures use evolution's own path: `evaluate_population` on a pool.
    let single_pool = thread_pool(1)?;
    let steps_per_evaluation = {
        let mut evaluator = Evaluator::new(creature);
        evaluator.evaluate(program, &task).report.steps
    };
    let batch: Vec<Vec<u32>> = vec![program.to_vec(); 16 * threads];
    let measure = |pool: &rayon::ThreadPool| {
        // Warm up caches, the branch predictor and the pool's threads.
        let _ = evaluate_population(pool, creature, &task, &batch);
        let mut rates = Vec::with_capacity(repeats);
        for _ in 0..repeats {
            let start = Instant::now();
            let mut evaluations = 0u64;
            while start.elapsed() < sample {
                evaluations += evaluate_population(pool, creature, &task, &batch).len() as u64;
            }
            rates.push(evaluations as f64 / start.elapsed().as_secs_f64());
        }
        rates
    };
    let single_rate = measure(&single_pool);
    let parallel_rate = measure(&pool);
    let steps_rate: Vec<f64> = single_rate
        .iter()
        .map(|r| r * steps_per_evaluation as f64)
        .collect();

    let single = median(single_rate);
    let parallel = median(parallel_rate);
    Ok(BenchReport {
        creature: creature.name().to_owned(),
        particles: creature.particles().len(),
        constraints: creature.bones().len() + creature.joints().len(),
        steps_per_second_per_core: median(steps_rate),
        evaluations_per_second_1_thread: single,
        evaluations_per_second: parallel,
        threads,
        speedup: if single > 0.0 { parallel / single } else { 0.0 },
        repeats,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_of_odd_and_even() {
        assert_eq!(median(vec![3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(vec![4.0, 1.0, 2.0, 3.0]), 2.5);
        assert_eq!(median(Vec::new()), 0.0);
    }

    #[test]
    fn bench_reports_consistent_figures() {
        let c = Creature::from_toml(
            "name = \"dot\"\n[[particle]]\nname = \"p\"\nposition = [0.0, 0.0]\n",
        )
        .expect("valid");
        let r = bench(&c, &[0], 2, 1, Duration::from_millis(20)).expect("runs");
        assert_eq!(r.creature, "dot");
        assert_eq!(r.threads, 2);
        assert!(r.evaluations_per_second_1_thread > 0.0 && r.evaluations_per_second > 0.0);
        // Every evaluation is 2500 steps, so the two single-thread figures agree.
        let implied = r.steps_per_second_per_core / 2500.0;
        assert!(r.speedup > 0.0);
        assert!((implied - r.evaluations_per_second_1_thread).abs() / implied < 1e-9);
    }
}
