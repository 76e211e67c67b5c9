//! Fitness scaling: turn raw fitness (any finite `f64`) into roulette-wheel weights.

mod linear;
mod none;

pub use linear::LinearScaling;
pub use none::NoScaling;

/// Maps raw fitness values to non-negative selection weights for the roulette wheel.
///
/// Implementations must return one finite weight `>= 0` per input, and weight
/// 0 for every non-finite fitness. Weights are only compared with each other,
/// so any positive common factor is irrelevant.
pub trait FitnessScaling {
    /// The selection weights of `fitness`, one per value.
    fn weights(&self, fitness: &[f64]) -> Vec<f64>;
}

/// The finite values of `fitness`: (min, max, mean), or `None` if there are none.
/// The mean is computed as a sum of `x / n` so it cannot overflow.
pub(crate) fn finite_summary(values: &[f64]) -> Option<(f64, f64, f64)> {
    let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    if finite.is_empty() {
        return None;
    }
    // Counts of a slice fit an f64 mantissa for any realistic population.
    #[allow(clippy::cast_precision_loss)]
    let n = finite.len() as f64;
    let mut min = f64::INFINITY;
    let mut max = f64::NEG_INFINITY;
    let mut mean = 0.0;
    for &v in &finite {
        min = min.min(v);
        max = max.max(v);
        mean += v / n;
    }
    Some((min, max, mean.clamp(min, max)))
}
