//! The swapping mutator: swap the genes at two random points.

use sinew_rng::SinewRng;

use super::Mutator;
use crate::bounds::LengthBounds;
use crate::genome::Genome;
use crate::sampler::GeneSampler;

/// The paper's swapping mutator: swaps the genes at two distinct random positions.
///
/// Draws `i` uniformly in `0..len`, then `k` uniformly in `0..len - 1`, and
/// uses `j = k` if `k < i`, else `j = k + 1`, so `i != j` and every unordered
/// pair is equally likely. Length and the multiset of genes are unchanged.
/// Skipped without drawing when the genome has fewer than 2 genes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SwapMutation;

impl<G: Genome> Mutator<G> for SwapMutation {
    fn mutate<S>(
        &self,
        genome: &mut G,
        _bounds: LengthBounds,
        _sampler: &S,
        rng: &mut SinewRng,
    ) -> bool
    where
        S: GeneSampler<G::Gene> + ?Sized,
    {
        let len = genome.len();
        if len < 2 {
            return false;
        }
        let i = rng.index(len);
        let k = rng.index(len - 1);
        let j = if k < i { k } else { k + 1 };
        genome.genes_mut().swap(i, j);
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gene(rng: &mut SinewRng) -> u32 {
        rng.below(10) as u32
    }

    #[test]
    fn swaps_the_drawn_positions_and_keeps_the_multiset() {
        let start = vec![5u32, 1, 4, 1, 9, 2];
        for seed in 0..30 {
            let mut rng = SinewRng::from_seed(seed);
            let mut probe = rng.clone();
            let i = probe.index(6);
            let k = probe.index(5);
            let j = if k < i { k } else { k + 1 };
            let mut g = start.clone();
            assert!(SwapMutation.mutate(&mut g, LengthBounds::default(), &gene, &mut rng));
            let mut expected = start.clone();
            expected.swap(i, j);
            assert_ne!(i, j);
            assert_eq!(g, expected, "seed {seed}");
            let mut sorted = g.clone();
            sorted.sort_unstable();
            let mut sorted_start = start.clone();
            sorted_start.sort_unstable();
            assert_eq!(sorted, sorted_start, "multiset preserved");
        }
    }

    #[test]
    fn two_genes_always_exchange() {
        let mut rng = SinewRng::from_seed(9);
        let mut g = vec![1u32, 2];
        assert!(SwapMutation.mutate(&mut g, LengthBounds::default(), &gene, &mut rng));
        assert_eq!(g, vec![2, 1]);
    }

    #[test]
    fn short_is_skipped() {
        let mut rng = SinewRng::from_seed(9);
        let before = rng.state();
        let mut g = vec![1u32];
        assert!(!SwapMutation.mutate(&mut g, LengthBounds::default(), &gene, &mut rng));
        assert_eq!(g, vec![1]);
        assert_eq!(rng.state(), before);
    }
}
