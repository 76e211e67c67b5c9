//! Fitness-proportional (roulette wheel) selection, the paper's method.

use sinew_rng::SinewRng;

use super::{Selection, Wheel};
use crate::scaling::{FitnessScaling, LinearScaling};

/// Fitness-proportional selection: index `i` is drawn with probability
/// `w_i / sum(w)`, where `w` are the weights from the fitness scaling `S`
/// (default [`LinearScaling`], so negative and tiny fitness values work).
///
/// One [`SinewRng::unit`] draw per pick. Non-finite fitness has weight 0 and
/// is never drawn, unless no weight is positive at all, in which case the
/// picks are uniform over the finite entries (or over all entries if none is
/// finite), one [`SinewRng::index`] draw per pick.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RouletteWheelSelection<S = LinearScaling> {
    /// The fitness scaling that turns fitness into weights.
    pub scaling: S,
}

impl<S: FitnessScaling> RouletteWheelSelection<S> {
    /// Roulette-wheel selection over weights from `scaling`.
    #[must_use]
    pub fn new(scaling: S) -> Self {
        Self { scaling }
    }
}

impl<S: FitnessScaling> Selection for RouletteWheelSelection<S> {
    fn select(&self, fitness: &[f64], count: usize, rng: &mut SinewRng) -> Vec<usize> {
        if fitness.is_empty() {
            return Vec::new();
        }
        let weights = self.scaling.weights(fitness);
        let wheel = Wheel::new(&weights, fitness);
        (0..count).map(|_| wheel.spin(rng)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::{assert_frequencies, frequencies};
    use super::*;
    use crate::scaling::NoScaling;

    // 100 000 draws: the standard deviation of a frequency is at most
    // sqrt(0.25 / 100 000) = 0.0016, so a tolerance of 0.01 is over 6 sigma.
    const DRAWS: usize = 100_000;
    const TOLERANCE: f64 = 0.01;

    #[test]
    fn unscaled_frequency_is_fitness_over_sum() {
        let f = [1.0, 2.0, 3.0, 4.0];
        let freq = frequencies(&RouletteWheelSelection::new(NoScaling), &f, DRAWS, 1);
        assert_frequencies(&freq, &[0.1, 0.2, 0.3, 0.4], TOLERANCE);
    }

    #[test]
    fn linear_scaled_frequency_follows_scaled_weights() {
        // Weights 2, 7/3, 8/3, 3 (sum 10).
        let f = [1.0, 2.0, 3.0, 4.0];
        let freq = frequencies(
            &RouletteWheelSelection::<LinearScaling>::default(),
            &f,
            DRAWS,
            2,
        );
        assert_frequencies(&freq, &[0.2, 0.7 / 3.0, 0.8 / 3.0, 0.3], TOLERANCE);
    }

    #[test]
    fn all_negative_fitness_is_selectable() {
        // Scaled weights 1.2, 1.4, 1.6, 1.8 (sum 6).
        let f = [-4.0, -3.0, -2.0, -1.0];
        let freq = frequencies(
            &RouletteWheelSelection::<LinearScaling>::default(),
            &f,
            DRAWS,
            3,
        );
        assert_frequencies(&freq, &[0.2, 1.4 / 6.0, 1.6 / 6.0, 0.3], TOLERANCE);
    }

    #[test]
    fn all_equal_fitness_is_uniform() {
        let f = [5.0; 4];
        let freq = frequencies(
            &RouletteWheelSelection::<LinearScaling>::default(),
            &f,
            DRAWS,
            4,
        );
        assert_frequencies(&freq, &[0.25; 4], TOLERANCE);
    }

    #[test]
    fn non_finite_is_never_selected() {
        let f = [1.0, f64::NAN, 3.0, f64::NEG_INFINITY, f64::INFINITY];
        let freq = frequencies(&RouletteWheelSelection::new(NoScaling), &f, DRAWS, 5);
        assert_frequencies(&freq, &[0.25, 0.0, 0.75, 0.0, 0.0], TOLERANCE);
        assert_eq!(freq[1] + freq[3] + freq[4], 0.0);
    }

    #[test]
    fn zero_weights_fall_back_to_uniform_over_finite() {
        let f = [0.0, -2.0, f64::NAN];
        let freq = frequencies(&RouletteWheelSelection::new(NoScaling), &f, DRAWS, 6);
        assert_frequencies(&freq, &[0.5, 0.5, 0.0], TOLERANCE);
        let all_bad = [f64::NAN; 2];
        let freq = frequencies(
            &RouletteWheelSelection::<LinearScaling>::default(),
            &all_bad,
            DRAWS,
            6,
        );
        assert_frequencies(&freq, &[0.5, 0.5], TOLERANCE);
    }

    #[test]
    fn one_unit_draw_per_pick() {
        let f = [1.0, 2.0, 3.0];
        let mut rng = SinewRng::from_seed(8);
        let mut probe = rng.clone();
        let picks = RouletteWheelSelection::new(NoScaling).select(&f, 10, &mut rng);
        for pick in picks {
            let u = probe.unit() * 6.0;
            let expected = if u < 1.0 {
                0
            } else if u < 3.0 {
                1
            } else {
                2
            };
            assert_eq!(pick, expected);
        }
        assert_eq!(rng.state(), probe.state());
        assert!(
            RouletteWheelSelection::<LinearScaling>::default()
                .select(&[], 3, &mut rng)
                .is_empty()
        );
    }
}
