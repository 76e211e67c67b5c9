//! What breeding does with a child that came out identical to a parent.
//!
//! An uncrossed pair is copied, and a crossover cut at both ends hands a
//! parent over whole; if no mutator then fires, the child is its parent
//! again. Evaluating it spends an evaluation on a program whose fitness is
//! already known (the simulation is deterministic). With the default
//! mutation rates (77 % of children untouched) that is about 8 % of the
//! children at the paper's crossover rate of 0.9, 23 % at 0.7 and 38 % at
//! 0.5, which is why a lower crossover rate measured worse until clones were
//! mutated (`docs/evolution.md`, "Choosing the GA's defaults").

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};
use sinew_rng::SinewRng;

use crate::bounds::LengthBounds;
use crate::error::GaConfigError;
use crate::genome::Genome;
use crate::mutation::MutationRates;
use crate::sampler::GeneSampler;

/// What [`next_generation`](crate::next_generation) does with a child that
/// is identical to one of the two parents it was bred from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ClonePolicy {
    /// Keep it as it is: the paper's GA, and every run stored before this
    /// setting existed.
    #[default]
    Keep,
    /// Mutate it again until it differs from both parents, with the four
    /// mutators at [`CLONE_RATE_FACTOR`] times their rates (see
    /// [`mutate_clone`]). sinew's default.
    Mutate,
}

impl ClonePolicy {
    /// The policy's name in config files and on the command line: `"keep"` or `"mutate"`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Keep => "keep",
            Self::Mutate => "mutate",
        }
    }
}

impl fmt::Display for ClonePolicy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for ClonePolicy {
    type Err = GaConfigError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "keep" => Ok(Self::Keep),
            "mutate" => Ok(Self::Mutate),
            other => Err(GaConfigError::UnknownClonePolicy {
                name: other.to_owned(),
            }),
        }
    }
}

/// How much more likely each mutator is on a clone than on other children:
/// 5, so the default rates (0.05, 0.05, 0.1, 0.05) become 0.25, 0.25, 0.5
/// and 0.25, and a clone's first round changes it four times in five, with
/// about 1.6 mutations when it does. Measured: one mutation per clone, drawn
/// in proportion to the rates, gained nothing over keeping clones, because a
/// single op-code's change mostly scores like its parent; see
/// `docs/evolution.md`, "Choosing the GA's defaults".
pub const CLONE_RATE_FACTOR: f64 = 5.0;

/// The most rounds [`mutate_clone`] spends on one child: 16. A child still
/// identical after that (a genome of one repeated gene, say, where a swap
/// changes nothing) is kept.
pub const MAX_CLONE_ROUNDS: usize = 16;

/// Mutates `child` until it differs from both `a` and `b`, at most
/// [`MAX_CLONE_ROUNDS`] rounds; returns how many mutations applied.
///
/// Each round, while `child` equals `a` or `b`, applies
/// [`MutationRates::apply`] with every rate of `rates` multiplied by
/// [`CLONE_RATE_FACTOR`] (at most 1) and the same scope, drawing as it does.
/// With every rate 0, or a child that already differs, nothing is drawn.
pub fn mutate_clone<G, S>(
    child: &mut G,
    a: &G,
    b: &G,
    rates: &MutationRates,
    bounds: LengthBounds,
    sampler: &S,
    rng: &mut SinewRng,
) -> u32
where
    G: Genome,
    S: GeneSampler<G::Gene> + ?Sized,
{
    let boost = |rate: f64| (rate * CLONE_RATE_FACTOR).min(1.0);
    let boosted = MutationRates {
        per: rates.per,
        insert: boost(rates.insert),
        remove: boost(rates.remove),
        replace: boost(rates.replace),
        swap: boost(rates.swap),
    };
    if boosted.insert + boosted.remove + boosted.replace + boosted.swap <= 0.0 {
        return 0;
    }
    let mut applied = 0;
    for _ in 0..MAX_CLONE_ROUNDS {
        if child != a && child != b {
            break;
        }
        applied += boosted.apply(child, bounds, sampler, rng);
    }
    applied
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mutation::MutationScope;

    fn gene(rng: &mut SinewRng) -> u32 {
        rng.below(10) as u32
    }

    fn rates(insert: f64, remove: f64, replace: f64, swap: f64) -> MutationRates {
        MutationRates {
            per: MutationScope::Child,
            insert,
            remove,
            replace,
            swap,
        }
    }

    #[test]
    fn policies_read_and_print_their_names() {
        for policy in [ClonePolicy::Keep, ClonePolicy::Mutate] {
            assert_eq!(policy.name().parse::<ClonePolicy>(), Ok(policy));
            assert_eq!(policy.to_string(), policy.name());
        }
        let err = "Mutate".parse::<ClonePolicy>().unwrap_err();
        assert_eq!(
            err.to_string(),
            "unknown `clones` \"Mutate\": expected one of \"mutate\", \"keep\""
        );
    }

    #[test]
    fn a_clone_is_mutated_until_it_differs_from_both_parents() {
        let a: Vec<u32> = vec![1, 2, 3, 4, 5];
        let b: Vec<u32> = vec![6, 7, 8];
        for seed in 0..200 {
            let mut rng = SinewRng::from_seed(seed);
            let mut child = a.clone();
            let applied = mutate_clone(
                &mut child,
                &a,
                &b,
                &MutationRates::default(),
                LengthBounds::new(1, 8).unwrap(),
                &gene,
                &mut rng,
            );
            assert!(applied >= 1, "seed {seed}");
            assert_ne!(child, a, "seed {seed}");
            assert_ne!(child, b, "seed {seed}");
        }
    }

    #[test]
    fn a_child_that_differs_is_left_alone_and_draws_nothing() {
        let a: Vec<u32> = vec![1, 2, 3];
        let b: Vec<u32> = vec![4, 5, 6];
        let mut child: Vec<u32> = vec![1, 2, 6];
        let mut rng = SinewRng::from_seed(3);
        let before = rng.state();
        let rates = MutationRates::default();
        let bounds = LengthBounds::default();
        assert_eq!(
            mutate_clone(&mut child, &a, &b, &rates, bounds, &gene, &mut rng),
            0
        );
        assert_eq!(child, vec![1, 2, 6]);
        assert_eq!(rng.state(), before);
    }

    #[test]
    fn a_clone_gets_the_rates_times_the_factor() {
        // Remove at 0.2, times 5, is certain: the first round removes the
        // gene at the first index drawn, with no draw for the chance (a
        // chance of 1 draws nothing), and the clone is done.
        let a: Vec<u32> = (0..10).collect();
        let rates = rates(0.0, 0.2, 0.0, 0.0);
        for seed in 0..50 {
            let mut rng = SinewRng::from_seed(seed);
            let mut probe = rng.clone();
            let at = probe.index(10);
            let mut child = a.clone();
            let bounds = LengthBounds::default();
            let applied = mutate_clone(&mut child, &a, &a, &rates, bounds, &gene, &mut rng);
            let mut expected = a.clone();
            expected.remove(at);
            assert_eq!((applied, &child), (1, &expected), "seed {seed}");
            assert_eq!(rng.state(), probe.state(), "seed {seed}");
        }
    }

    #[test]
    fn zero_rates_keep_the_clone_without_drawing() {
        let a: Vec<u32> = vec![1, 2, 3];
        let mut child = a.clone();
        let mut rng = SinewRng::from_seed(7);
        let before = rng.state();
        let rates = rates(0.0, 0.0, 0.0, 0.0);
        let bounds = LengthBounds::default();
        assert_eq!(
            mutate_clone(&mut child, &a, &a, &rates, bounds, &gene, &mut rng),
            0
        );
        assert_eq!(child, a);
        assert_eq!(rng.state(), before);
    }

    #[test]
    fn a_genome_no_mutation_can_change_gives_up_after_the_limit() {
        // One repeated gene, swap only: a swap never changes it.
        let a: Vec<u32> = vec![4, 4, 4];
        let mut child = a.clone();
        let mut rng = SinewRng::from_seed(9);
        let rates = rates(0.0, 0.0, 0.0, 0.2);
        let bounds = LengthBounds::default();
        let applied = mutate_clone(&mut child, &a, &a, &rates, bounds, &gene, &mut rng);
        // Swap at 0.2, times 5, is certain: one swap a round, none changes it.
        assert_eq!(applied as usize, MAX_CLONE_ROUNDS);
        assert_eq!(child, a);
    }
}
