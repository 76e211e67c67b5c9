//! The paper's four mutators and their per-child probabilities.

mod insert;
mod remove;
mod replace;
mod swap;

pub use insert::InsertMutation;
pub use remove::RemoveMutation;
pub use replace::ReplaceMutation;
pub use swap::SwapMutation;

use serde::{Deserialize, Serialize};
use sinew_rng::SinewRng;

use crate::bounds::LengthBounds;
use crate::error::GaConfigError;
use crate::genome::Genome;
use crate::sampler::GeneSampler;

/// One mutation operator, applied unconditionally (the probability is drawn by the caller).
pub trait Mutator<G: Genome> {
    /// Mutates `genome` in place within `bounds`, drawing positions from `rng`
    /// and new genes from `sampler`. Returns `true` if the operator applied
    /// (`false` when it was skipped, e.g. an insert at the maximum length;
    /// a skipped operator draws nothing).
    fn mutate<S>(
        &self,
        genome: &mut G,
        bounds: LengthBounds,
        sampler: &S,
        rng: &mut SinewRng,
    ) -> bool
    where
        S: GeneSampler<G::Gene> + ?Sized;
}

/// Per-child probabilities of the four mutators, each in `0..=1`.
///
/// The paper advises that mutation "rarely exceed 10%"; the defaults follow.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MutationRates {
    /// Probability of the constructive mutator (insert one random gene), `0..=1`, default 0.05.
    pub insert: f64,
    /// Probability of the destructive mutator (remove one gene), `0..=1`, default 0.05.
    pub remove: f64,
    /// Probability of the replacing mutator (replace one gene by a random one), `0..=1`, default 0.1.
    pub replace: f64,
    /// Probability of the swapping mutator (swap two genes), `0..=1`, default 0.05.
    pub swap: f64,
}

impl Default for MutationRates {
    fn default() -> Self {
        Self {
            insert: 0.05,
            remove: 0.05,
            replace: 0.1,
            swap: 0.05,
        }
    }
}

impl MutationRates {
    /// Checks every rate is a number in `0..=1`.
    ///
    /// # Errors
    ///
    /// [`GaConfigError::OutOfRange`] naming `mutation.insert`, `mutation.remove`,
    /// `mutation.replace` or `mutation.swap`.
    pub fn validate(&self) -> Result<(), GaConfigError> {
        for (field, rate) in [
            ("mutation.insert", self.insert),
            ("mutation.remove", self.remove),
            ("mutation.replace", self.replace),
            ("mutation.swap", self.swap),
        ] {
            check_rate(field, rate)?;
        }
        Ok(())
    }

    /// Applies the mutators to one child in the fixed order insert, remove,
    /// replace, swap. Each draws `rng.chance(rate)`, then (if it fires) the
    /// mutator's own draws. Returns how many mutators applied (`0..=4`).
    pub fn apply<G, S>(
        &self,
        genome: &mut G,
        bounds: LengthBounds,
        sampler: &S,
        rng: &mut SinewRng,
    ) -> u32
    where
        G: Genome,
        S: GeneSampler<G::Gene> + ?Sized,
    {
        let mut applied = 0;
        if rng.chance(self.insert) && InsertMutation.mutate(genome, bounds, sampler, rng) {
            applied += 1;
        }
        if rng.chance(self.remove) && RemoveMutation.mutate(genome, bounds, sampler, rng) {
            applied += 1;
        }
        if rng.chance(self.replace) && ReplaceMutation.mutate(genome, bounds, sampler, rng) {
            applied += 1;
        }
        if rng.chance(self.swap) && SwapMutation.mutate(genome, bounds, sampler, rng) {
            applied += 1;
        }
        applied
    }
}

/// A probability must be a number in `0..=1`.
pub(crate) fn check_rate(field: &'static str, rate: f64) -> Result<(), GaConfigError> {
    if (0.0..=1.0).contains(&rate) {
        Ok(())
    } else {
        Err(GaConfigError::out_of_range(field, "in 0..=1", rate))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gene(rng: &mut SinewRng) -> u32 {
        1000 + rng.below(1000) as u32
    }

    #[test]
    fn certain_rates_apply_in_order() {
        let rates = MutationRates {
            insert: 1.0,
            remove: 1.0,
            replace: 1.0,
            swap: 1.0,
        };
        let bounds = LengthBounds::new(1, 100).unwrap();
        let start: Vec<u32> = (0..8).collect();
        let mut rng = SinewRng::from_seed(21);
        let mut expected = start.clone();
        let mut probe = rng.clone();
        // chance(1.0) draws nothing, so the mutators' own draws follow each other.
        assert!(InsertMutation.mutate(&mut expected, bounds, &gene, &mut probe));
        assert!(RemoveMutation.mutate(&mut expected, bounds, &gene, &mut probe));
        assert!(ReplaceMutation.mutate(&mut expected, bounds, &gene, &mut probe));
        assert!(SwapMutation.mutate(&mut expected, bounds, &gene, &mut probe));
        let mut g = start;
        assert_eq!(rates.apply(&mut g, bounds, &gene, &mut rng), 4);
        assert_eq!(g, expected);
        assert_eq!(rng.state(), probe.state());
    }

    #[test]
    fn zero_rates_change_nothing_and_draw_nothing() {
        let rates = MutationRates {
            insert: 0.0,
            remove: 0.0,
            replace: 0.0,
            swap: 0.0,
        };
        let mut rng = SinewRng::from_seed(2);
        let before = rng.state();
        let mut g = vec![1u32, 2, 3];
        assert_eq!(
            rates.apply(&mut g, LengthBounds::default(), &gene, &mut rng),
            0
        );
        assert_eq!(g, vec![1, 2, 3]);
        assert_eq!(rng.state(), before);
    }

    #[test]
    fn rates_fire_at_their_frequency() {
        let rates = MutationRates {
            insert: 0.0,
            remove: 0.0,
            replace: 0.1,
            swap: 0.0,
        };
        let mut rng = SinewRng::from_seed(5);
        let fired = (0..10_000)
            .filter(|_| {
                let mut g = vec![7u32; 4];
                rates.apply(&mut g, LengthBounds::default(), &gene, &mut rng) == 1
            })
            .count();
        // Expect 1000; 6 sigma is 180.
        assert!((820..1180).contains(&fired), "{fired}");
    }

    #[test]
    fn validate_names_the_rate() {
        let mut rates = MutationRates::default();
        assert!(rates.validate().is_ok());
        rates.swap = 1.5;
        assert!(matches!(
            rates.validate(),
            Err(GaConfigError::OutOfRange {
                field: "mutation.swap",
                ..
            })
        ));
        rates.swap = 0.0;
        rates.insert = f64::NAN;
        assert!(matches!(
            rates.validate(),
            Err(GaConfigError::OutOfRange {
                field: "mutation.insert",
                ..
            })
        ));
    }
}
