//! Per-generation statistics of fitness, program length and diversity.

use std::collections::BTreeSet;

use serde::{Deserialize, Serialize};

use crate::error::GaError;
use crate::fitness::{pow2_normaliser, rank_order};
use crate::genome::Genome;

/// Summary of one evaluated generation: the one statistics type of sinew.
/// The GA computes it, the run store records it
/// (`sinew_store::GenerationRecord::stats`) and a run's history shows it
/// (`sinew evolve --json`, `sinew runs show`, the web app, Python's
/// `Evolution.history`), field for field and with these meanings. Its JSON
/// form is these fields by these names.
///
/// Fitness statistics cover the finite fitness values only; non-finite values
/// are counted in `non_finite`. With at least one finite value none of the
/// fitness fields is NaN; with none, `best`, `mean`, `median`, `worst` and
/// `std_dev` are all NaN.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GenerationStats {
    /// The generation number, from 0.
    pub generation: u32,
    /// The highest finite fitness.
    pub best: f64,
    /// The mean of the finite fitness values.
    pub mean: f64,
    /// The median of the finite fitness values (mean of the two middle values
    /// for an even count).
    pub median: f64,
    /// The lowest finite fitness.
    pub worst: f64,
    /// The population standard deviation (divide by `n`, not `n - 1`) of the
    /// finite fitness values, `>= 0`.
    pub std_dev: f64,
    /// Mean genome length over all individuals, in genes (0 for an empty population).
    pub mean_length: f64,
    /// Number of distinct genomes, `0..=population size`; [`Evolution`](crate::Evolution)
    /// counts genomes that play differently (every "nothing" op-code alike,
    /// [`GeneSampler::canonical`](crate::GeneSampler::canonical)).
    pub diversity: usize,
    /// Cumulative fitness evaluations, as supplied by the caller.
    pub evaluations: u64,
    /// Number of non-finite fitness values (NaN or infinite) left out of the statistics.
    pub non_finite: usize,
    /// Wall-clock seconds the generation took, filled in by the caller; `compute` sets 0.
    pub wall_seconds: f64,
}

impl GenerationStats {
    /// Computes the statistics of generation `generation` with genomes
    /// `individuals` and their `fitness`; `evaluations` is the cumulative
    /// evaluation count the caller wants recorded (usually including this
    /// generation's).
    ///
    /// # Errors
    ///
    /// [`GaError::FitnessLengthMismatch`] when the slices differ in length.
    pub fn compute<G: Genome>(
        generation: u32,
        individuals: &[G],
        fitness: &[f64],
        evaluations: u64,
    ) -> Result<Self, GaError> {
        if individuals.len() != fitness.len() {
            return Err(GaError::FitnessLengthMismatch {
                individuals: individuals.len(),
                fitness: fitness.len(),
            });
        }
        let mut finite: Vec<f64> = fitness.iter().copied().filter(|f| f.is_finite()).collect();
        finite.sort_by(f64::total_cmp);
        let non_finite = fitness.len() - finite.len();
        let (best, mean, median, worst, std_dev) = summarise(&finite);
        let diversity = individuals.iter().collect::<BTreeSet<_>>().len();
        let mean_length = if individuals.is_empty() {
            0.0
        } else {
            let total: usize = individuals.iter().map(Genome::len).sum();
            #[allow(clippy::cast_precision_loss)]
            let mean = total as f64 / individuals.len() as f64;
            mean
        };
        Ok(Self {
            generation,
            best,
            mean,
            median,
            worst,
            std_dev,
            mean_length,
            diversity,
            evaluations,
            non_finite,
            wall_seconds: 0.0,
        })
    }
}

/// The index of the best individual of `fitness`: the lowest index among
/// equal bests, as elitism keeps them; 0 when no fitness is finite.
#[must_use]
pub fn best_index(fitness: &[f64]) -> usize {
    rank_order(fitness).first().copied().unwrap_or(0)
}

/// (best, mean, median, worst, population std dev) of sorted finite values.
fn summarise(sorted: &[f64]) -> (f64, f64, f64, f64, f64) {
    let (Some(&worst), Some(&best)) = (sorted.first(), sorted.last()) else {
        return (f64::NAN, f64::NAN, f64::NAN, f64::NAN, f64::NAN);
    };
    let n = sorted.len();
    let mid = n / 2;
    let median = if n % 2 == 1 {
        sorted[mid]
    } else {
        // Halving first cannot overflow.
        sorted[mid - 1] / 2.0 + sorted[mid] / 2.0
    };
    // Exact power-of-two rescaling keeps sums and squares finite for any finite input.
    let p = pow2_normaliser(worst.abs().max(best.abs()));
    #[allow(clippy::cast_precision_loss)]
    let count = n as f64;
    let scaled_mean = sorted.iter().map(|&x| x * p).sum::<f64>() / count;
    let variance = sorted
        .iter()
        .map(|&x| (x * p - scaled_mean).powi(2))
        .sum::<f64>()
        / count;
    let mean = (scaled_mean / p).clamp(worst, best);
    let std_dev = variance.sqrt() / p;
    (best, mean, median, worst, std_dev)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_computed_example() {
        let pop: Vec<Vec<u32>> = vec![vec![1, 2], vec![3], vec![1, 2], vec![4, 5, 6]];
        let fitness = [2.0, 4.0, 4.0, 6.0];
        let s = GenerationStats::compute(3, &pop, &fitness, 40).unwrap();
        assert_eq!(s.generation, 3);
        assert_eq!(s.best, 6.0);
        assert_eq!(s.worst, 2.0);
        assert_eq!(s.mean, 4.0);
        // Even count: mean of 4 and 4.
        assert_eq!(s.median, 4.0);
        // Deviations -2, 0, 0, 2: population variance 8 / 4 = 2.
        assert!((s.std_dev - 2f64.sqrt()).abs() < 1e-15);
        assert_eq!(s.mean_length, 2.0);
        assert_eq!(s.diversity, 3);
        assert_eq!(s.evaluations, 40);
        assert_eq!(best_index(&fitness), 3);
        assert_eq!(s.non_finite, 0);
        assert_eq!(s.wall_seconds, 0.0);
    }

    #[test]
    fn odd_median_is_the_middle_value() {
        let pop = vec![vec![0u32]; 3];
        let s = GenerationStats::compute(0, &pop, &[10.0, 1.0, 2.0], 3).unwrap();
        assert_eq!(s.median, 2.0, "not the mean of 1 and 2");
    }

    #[test]
    fn even_median_averages_middle_pair() {
        let pop = vec![vec![0u32]; 4];
        let s = GenerationStats::compute(0, &pop, &[7.0, 1.0, 3.0, 2.0], 4).unwrap();
        assert_eq!(s.median, 2.5);
        assert_eq!(s.mean, 3.25);
        // Deviations 3.75, -2.25, -0.25, -1.25: squares sum 20.75, / 4 = 5.1875.
        assert!((s.std_dev - 5.1875f64.sqrt()).abs() < 1e-14);
        assert_eq!(best_index(&[7.0, 1.0, 3.0, 2.0]), 0);
        assert_eq!(s.diversity, 1);
    }

    #[test]
    fn non_finite_excluded() {
        let pop = vec![vec![1u32], vec![2], vec![3], vec![4]];
        let s = GenerationStats::compute(0, &pop, &[f64::NAN, 1.0, f64::INFINITY, 3.0], 4).unwrap();
        assert_eq!((s.best, s.worst, s.mean, s.median), (3.0, 1.0, 2.0, 2.0));
        assert_eq!(s.std_dev, 1.0);
        assert_eq!(s.non_finite, 2);
        assert_eq!(best_index(&[f64::NAN, 1.0, f64::INFINITY, 3.0]), 3);
    }

    #[test]
    fn no_finite_values_and_extremes() {
        let pop = vec![vec![1u32], vec![2]];
        let s = GenerationStats::compute(0, &pop, &[f64::NAN, f64::NEG_INFINITY], 2).unwrap();
        assert!(s.best.is_nan() && s.mean.is_nan() && s.std_dev.is_nan());
        assert_eq!(s.non_finite, 2);
        assert_eq!(best_index(&[f64::NAN, f64::NEG_INFINITY]), 0);

        let s = GenerationStats::compute(0, &pop, &[f64::MAX, -f64::MAX], 2).unwrap();
        assert_eq!(s.mean, 0.0);
        assert_eq!(s.median, 0.0);
        assert!(s.std_dev.is_finite() && s.std_dev > 1e307);

        let empty: Vec<Vec<u32>> = Vec::new();
        let s = GenerationStats::compute(0, &empty, &[], 0).unwrap();
        assert_eq!((s.mean_length, s.diversity), (0.0, 0));
    }

    #[test]
    fn length_mismatch_is_an_error() {
        let pop = vec![vec![1u32]];
        assert_eq!(
            GenerationStats::compute(0, &pop, &[1.0, 2.0], 0),
            Err(GaError::FitnessLengthMismatch {
                individuals: 1,
                fitness: 2
            })
        );
    }
}
