//! Tournament selection: the best of a few uniformly drawn contestants.

use sinew_rng::SinewRng;

use super::Selection;
use crate::error::GaConfigError;
use crate::fitness::compare_fitness;

/// Tournament selection: each pick draws `size` contestants uniformly with
/// replacement (`size` [`SinewRng::index`] draws) and keeps the best under
/// [`compare_fitness`](crate::compare_fitness); on a tie the contestant drawn
/// first wins. Non-finite fitness loses to every finite one.
///
/// Size 1 is uniform random selection; larger sizes raise the selection
/// pressure. Default size 2.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TournamentSelection {
    size: usize,
}

impl Default for TournamentSelection {
    fn default() -> Self {
        Self { size: 2 }
    }
}

impl TournamentSelection {
    /// Tournaments of `size` contestants, `size >= 1` (default 2).
    ///
    /// # Errors
    ///
    /// [`GaConfigError::OutOfRange`] naming `tournament_size` when `size` is 0.
    pub fn new(size: usize) -> Result<Self, GaConfigError> {
        if size == 0 {
            return Err(GaConfigError::out_of_range("tournament_size", ">= 1", size));
        }
        Ok(Self { size })
    }

    /// The number of contestants per tournament, `>= 1`.
    #[must_use]
    pub fn size(&self) -> usize {
        self.size
    }
}

impl Selection for TournamentSelection {
    fn select(&self, fitness: &[f64], count: usize, rng: &mut SinewRng) -> Vec<usize> {
        let n = fitness.len();
        if n == 0 {
            return Vec::new();
        }
        (0..count)
            .map(|_| {
                let mut winner = rng.index(n);
                for _ in 1..self.size {
                    let challenger = rng.index(n);
                    if compare_fitness(fitness[challenger], fitness[winner]).is_gt() {
                        winner = challenger;
                    }
                }
                winner
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::{assert_frequencies, frequencies};
    use super::*;

    #[test]
    fn size_two_matches_order_statistics() {
        // With 4 distinct fitness values, the r-th worst (r = 1..=4) wins a
        // 2-tournament with probability (2r - 1) / 16.
        let f = [10.0, -5.0, 3.0, 7.0];
        let freq = frequencies(&TournamentSelection::default(), &f, 100_000, 1);
        assert_frequencies(
            &freq,
            &[7.0 / 16.0, 1.0 / 16.0, 3.0 / 16.0, 5.0 / 16.0],
            0.01,
        );
        assert!(freq[0] > freq[3] && freq[3] > freq[2] && freq[2] > freq[1]);
    }

    #[test]
    fn bigger_tournaments_favour_the_best_more() {
        let f = [1.0, 2.0, 3.0, 4.0, 5.0];
        let two = frequencies(&TournamentSelection::new(2).unwrap(), &f, 50_000, 2);
        let five = frequencies(&TournamentSelection::new(5).unwrap(), &f, 50_000, 2);
        assert!(five[4] > two[4] + 0.2, "{two:?} {five:?}");
        // P(best in 5 draws) = 1 - (4/5)^5 = 0.67232.
        assert!((five[4] - 0.67232).abs() < 0.01);
    }

    #[test]
    fn size_one_is_uniform() {
        let f = [1.0, 100.0, -3.0, 0.0];
        let freq = frequencies(&TournamentSelection::new(1).unwrap(), &f, 100_000, 3);
        assert_frequencies(&freq, &[0.25; 4], 0.01);
    }

    #[test]
    fn non_finite_loses_and_draws_are_counted() {
        let f = [f64::NAN, 1.0];
        let mut rng = SinewRng::from_seed(4);
        let mut probe = rng.clone();
        let picks = TournamentSelection::default().select(&f, 50, &mut rng);
        for pick in picks {
            let (a, b) = (probe.index(2), probe.index(2));
            let expected = if a == 0 && b == 0 { 0 } else { 1 };
            assert_eq!(pick, expected);
        }
        assert_eq!(rng.state(), probe.state());
    }

    #[test]
    fn rejects_size_zero() {
        assert!(matches!(
            TournamentSelection::new(0),
            Err(GaConfigError::OutOfRange {
                field: "tournament_size",
                ..
            })
        ));
        assert_eq!(TournamentSelection::new(3).unwrap().size(), 3);
    }
}
