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
use crate::error::{GaConfigError, check_rate};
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

/// What a mutation rate is a probability *per*: each child, or each op-code of a child.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MutationScope {
    /// Each mutator fires at most once per child, with its rate (sinew's default).
    #[default]
    Child,
    /// Each mutator gets one chance per op-code of the child (GALib's
    /// per-gene rate): a child of `n` op-codes is hit `Binomial(n, rate)`
    /// times by it, each time at a random point.
    Opcode,
}

/// The probabilities of the four mutators, each in `0..=1`, per child or per op-code ([`MutationScope`]).
///
/// The paper advises that mutation "rarely exceed 10%"; see
/// `docs/evolution.md`, "What a mutation rate means", for what the defaults
/// mean and how they were chosen.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MutationRates {
    /// What each rate is a probability per. Default [`MutationScope::Child`].
    pub per: MutationScope,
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
            per: MutationScope::Child,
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
    /// replace, swap. Per child, each draws `rng.chance(rate)` once, then (if
    /// it fires) the mutator's own draws; per op-code, each draws
    /// `rng.chance(rate)` once for every op-code the child has when that
    /// mutator's turn comes. Returns how many mutations applied.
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
        applied += self.chances(self.insert, &InsertMutation, genome, bounds, sampler, rng);
        applied += self.chances(self.remove, &RemoveMutation, genome, bounds, sampler, rng);
        applied += self.chances(self.replace, &ReplaceMutation, genome, bounds, sampler, rng);
        applied += self.chances(self.swap, &SwapMutation, genome, bounds, sampler, rng);
        applied
    }

    /// One mutator's chances on one child: once per child, or once per op-code.
    fn chances<G, S, M>(
        &self,
        rate: f64,
        mutator: &M,
        genome: &mut G,
        bounds: LengthBounds,
        sampler: &S,
        rng: &mut SinewRng,
    ) -> u32
    where
        G: Genome,
        S: GeneSampler<G::Gene> + ?Sized,
        M: Mutator<G>,
    {
        let tries = match self.per {
            MutationScope::Child => 1,
            MutationScope::Opcode => genome.len(),
        };
        let mut applied = 0;
        for _ in 0..tries {
            if rng.chance(rate) && mutator.mutate(genome, bounds, sampler, rng) {
                applied += 1;
            }
        }
        applied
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
            per: MutationScope::Child,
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
            per: MutationScope::Child,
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
            per: MutationScope::Child,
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

    #[test]
    fn per_opcode_rates_give_each_opcode_a_chance() {
        // A replace rate of 1 per op-code replaces as many times as there are op-codes;
        // per child it replaces once.
        let per_opcode = MutationRates {
            per: MutationScope::Opcode,
            insert: 0.0,
            remove: 0.0,
            replace: 1.0,
            swap: 0.0,
        };
        let per_child = MutationRates {
            per: MutationScope::Child,
            ..per_opcode
        };
        let bounds = LengthBounds::default();
        let mut rng = SinewRng::from_seed(3);
        let mut g: Vec<u32> = (0..40).collect();
        assert_eq!(per_opcode.apply(&mut g, bounds, &gene, &mut rng), 40);
        assert_eq!(per_child.apply(&mut g, bounds, &gene, &mut rng), 1);
        // A small per-op-code rate hits a long child about rate × length times.
        let rare = MutationRates {
            replace: 0.01,
            ..per_opcode
        };
        let mut total = 0;
        for _ in 0..1000 {
            let mut g: Vec<u32> = (0..50).collect();
            total += rare.apply(&mut g, bounds, &gene, &mut rng);
        }
        assert!(
            (400..600).contains(&total),
            "expected about 500, got {total}"
        );
    }
}
