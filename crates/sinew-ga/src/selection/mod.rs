//! Parent selection strategies: roulette wheel, tournament and rank.

mod rank;
mod roulette_wheel;
mod tournament;

pub use rank::RankSelection;
pub use roulette_wheel::RouletteWheelSelection;
pub use tournament::TournamentSelection;

use sinew_rng::SinewRng;

use crate::fitness::pow2_normaliser;

/// A parent selection strategy.
///
/// Higher fitness is better; non-finite fitness is the worst possible (see
/// the crate documentation).
pub trait Selection {
    /// Draws `count` parent indices into `fitness` (each `< fitness.len()`),
    /// with replacement. Returns an empty vector when `fitness` is empty.
    fn select(&self, fitness: &[f64], count: usize, rng: &mut SinewRng) -> Vec<usize>;
}

/// A fitness-proportional wheel over non-negative weights.
///
/// Each spin is one [`SinewRng::unit`] draw `u`; the chosen index is the first
/// whose cumulative weight exceeds `u * total`, so zero-weight entries are
/// never chosen. If no weight is positive, each spin is one
/// [`SinewRng::index`] draw, uniform over the entries with finite fitness (or
/// over all entries if none is finite).
pub(crate) struct Wheel {
    cumulative: Vec<f64>,
    total: f64,
    last_positive: usize,
    fallback: Vec<usize>,
}

impl Wheel {
    pub(crate) fn new(weights: &[f64], fitness: &[f64]) -> Self {
        let clean = |w: f64| if w.is_finite() && w > 0.0 { w } else { 0.0 };
        let largest = weights.iter().map(|&w| clean(w)).fold(0.0, f64::max);
        // Exact power-of-two rescaling keeps the running sum far from overflow.
        let p = pow2_normaliser(largest);
        let mut cumulative = Vec::with_capacity(weights.len());
        let mut total = 0.0;
        let mut last_positive = 0;
        for (i, &w) in weights.iter().enumerate() {
            let w = clean(w) * p;
            if w > 0.0 {
                last_positive = i;
            }
            total += w;
            cumulative.push(total);
        }
        let fallback = if total > 0.0 && total.is_finite() {
            Vec::new()
        } else {
            let finite: Vec<usize> = (0..fitness.len())
                .filter(|&i| fitness[i].is_finite())
                .collect();
            if finite.is_empty() {
                (0..weights.len()).collect()
            } else {
                finite
            }
        };
        Self {
            cumulative,
            total,
            last_positive,
            fallback,
        }
    }

    pub(crate) fn spin(&self, rng: &mut SinewRng) -> usize {
        if !self.fallback.is_empty() {
            return self.fallback[rng.index(self.fallback.len())];
        }
        let target = rng.unit() * self.total;
        let i = self.cumulative.partition_point(|&c| c <= target);
        // `unit() * total` can round up to `total`; the last positive entry owns that edge.
        i.min(self.last_positive)
    }
}

#[cfg(test)]
pub(crate) mod test_support {
    use super::Selection;
    use sinew_rng::SinewRng;

    /// Frequencies of each index over `draws` selections.
    pub(crate) fn frequencies(
        selection: &dyn Selection,
        fitness: &[f64],
        draws: usize,
        seed: u64,
    ) -> Vec<f64> {
        let mut rng = SinewRng::from_seed(seed);
        let picks = selection.select(fitness, draws, &mut rng);
        assert_eq!(picks.len(), draws);
        let mut counts = vec![0usize; fitness.len()];
        for i in picks {
            counts[i] += 1;
        }
        #[allow(clippy::cast_precision_loss)]
        counts.iter().map(|&c| c as f64 / draws as f64).collect()
    }

    /// Asserts every frequency is within `tolerance` of its expectation.
    pub(crate) fn assert_frequencies(actual: &[f64], expected: &[f64], tolerance: f64) {
        for (i, (a, e)) in actual.iter().zip(expected).enumerate() {
            assert!(
                (a - e).abs() <= tolerance,
                "index {i}: {a} vs {e} (all: {actual:?})"
            );
        }
    }
}
