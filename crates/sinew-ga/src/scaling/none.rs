//! No scaling: the raw fitness is the weight.

use super::FitnessScaling;

/// Uses the raw fitness as the roulette weight, as the paper's plain
/// fitness-proportional selection does.
///
/// Only positive fitness can be selected: negative, zero and non-finite
/// fitness get weight 0. If every weight is 0 the roulette wheel falls back to
/// a uniform choice (see [`RouletteWheelSelection`](crate::RouletteWheelSelection)).
/// Use [`LinearScaling`](crate::LinearScaling) when fitness can be negative.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct NoScaling;

impl FitnessScaling for NoScaling {
    fn weights(&self, fitness: &[f64]) -> Vec<f64> {
        fitness
            .iter()
            .map(|&f| if f.is_finite() && f > 0.0 { f } else { 0.0 })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clamps_non_positive_and_non_finite() {
        let w = NoScaling.weights(&[3.0, -1.0, 0.0, f64::NAN, f64::INFINITY, 0.5]);
        assert_eq!(w, vec![3.0, 0.0, 0.0, 0.0, 0.0, 0.5]);
    }
}
