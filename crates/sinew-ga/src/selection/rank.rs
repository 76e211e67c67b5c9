//! Linear rank selection: probability proportional to rank.

use sinew_rng::SinewRng;

use super::{Selection, Wheel};
use crate::fitness::compare_fitness;

/// Linear ranking: individuals are ranked 1 (worst) to `n` (best) under
/// [`compare_fitness`](crate::compare_fitness), and index `i` is drawn with
/// probability `rank_i / (n (n + 1) / 2)`.
///
/// Equal fitness values share the mean of their ranks, so ties are treated
/// alike. Non-finite fitness is ranked last (all non-finite values tie for the
/// lowest ranks). Only the order of fitness matters, so negative or badly
/// scaled values need no scaling. One [`SinewRng::unit`] draw per pick.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RankSelection;

impl RankSelection {
    /// The rank weights of `fitness`: 1 for the worst up to `n` for the best,
    /// ties sharing their mean rank.
    #[must_use]
    pub fn ranks(fitness: &[f64]) -> Vec<f64> {
        let mut order: Vec<usize> = (0..fitness.len()).collect();
        order.sort_by(|&i, &j| compare_fitness(fitness[i], fitness[j]));
        let mut ranks = vec![0.0; fitness.len()];
        let mut start = 0;
        while start < order.len() {
            let mut end = start + 1;
            while end < order.len()
                && compare_fitness(fitness[order[end]], fitness[order[start]]).is_eq()
            {
                end += 1;
            }
            // Positions start..end hold ranks start+1..=end; their mean is (start + 1 + end) / 2.
            #[allow(clippy::cast_precision_loss)]
            let shared = (start + 1 + end) as f64 / 2.0;
            for &i in &order[start..end] {
                ranks[i] = shared;
            }
            start = end;
        }
        ranks
    }
}

impl Selection for RankSelection {
    fn select(&self, fitness: &[f64], count: usize, rng: &mut SinewRng) -> Vec<usize> {
        if fitness.is_empty() {
            return Vec::new();
        }
        let wheel = Wheel::new(&Self::ranks(fitness), fitness);
        (0..count).map(|_| wheel.spin(rng)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::{assert_frequencies, frequencies};
    use super::*;

    #[test]
    fn ranks_with_ties_and_non_finite() {
        assert_eq!(
            RankSelection::ranks(&[10.0, -5.0, 3.0, 7.0]),
            vec![4.0, 1.0, 2.0, 3.0]
        );
        assert_eq!(
            RankSelection::ranks(&[2.0, f64::NAN, 2.0, 9.0, f64::NEG_INFINITY]),
            vec![3.5, 1.5, 3.5, 5.0, 1.5]
        );
    }

    #[test]
    fn probability_is_proportional_to_rank() {
        let f = [10.0, -5.0, 3.0, 7.0];
        let freq = frequencies(&RankSelection, &f, 100_000, 1);
        assert_frequencies(&freq, &[0.4, 0.1, 0.2, 0.3], 0.01);
    }

    #[test]
    fn only_order_matters() {
        let a = frequencies(&RankSelection, &[1.0, 2.0, 3.0], 1000, 9);
        let b = frequencies(&RankSelection, &[-1e12, 0.5, 1e300], 1000, 9);
        assert_eq!(a, b);
    }

    #[test]
    fn non_finite_is_ranked_last() {
        let f = [f64::NAN, 1.0, 2.0];
        let freq = frequencies(&RankSelection, &f, 100_000, 2);
        assert_frequencies(&freq, &[1.0 / 6.0, 2.0 / 6.0, 3.0 / 6.0], 0.01);
    }
}
