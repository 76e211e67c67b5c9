//! The replacing mutator: replace the gene at a random point by a random gene.

use sinew_rng::SinewRng;

use super::Mutator;
use crate::bounds::LengthBounds;
use crate::genome::Genome;
use crate::sampler::GeneSampler;

/// The paper's replacing mutator: replaces the gene at a random position by a
/// random gene (which may happen to equal the old one).
///
/// Draws the position uniformly in `0..len`, then the gene from the sampler.
/// Length is unchanged. Skipped without drawing on an empty genome.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ReplaceMutation;

impl<G: Genome> Mutator<G> for ReplaceMutation {
    fn mutate<S>(
        &self,
        genome: &mut G,
        _bounds: LengthBounds,
        sampler: &S,
        rng: &mut SinewRng,
    ) -> bool
    where
        S: GeneSampler<G::Gene> + ?Sized,
    {
        let len = genome.len();
        if len == 0 {
            return false;
        }
        let at = rng.index(len);
        let gene = sampler.sample(rng);
        genome.genes_mut()[at] = gene;
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gene(rng: &mut SinewRng) -> u32 {
        1000 + rng.below(1000) as u32
    }

    #[test]
    fn replaces_drawn_position_with_drawn_gene() {
        let bounds = LengthBounds::default();
        for seed in 0..30 {
            let mut rng = SinewRng::from_seed(seed);
            let mut probe = rng.clone();
            let at = probe.index(6);
            let new = gene(&mut probe);
            let mut g = vec![0u32, 1, 2, 3, 4, 5];
            assert!(ReplaceMutation.mutate(&mut g, bounds, &gene, &mut rng));
            assert_eq!(g.len(), 6, "length preserved");
            let mut expected = vec![0u32, 1, 2, 3, 4, 5];
            expected[at] = new;
            assert_eq!(g, expected, "seed {seed}");
            assert_eq!(rng.state(), probe.state());
        }
    }

    #[test]
    fn empty_is_skipped() {
        let mut rng = SinewRng::from_seed(1);
        let before = rng.state();
        let mut g: Vec<u32> = Vec::new();
        assert!(!ReplaceMutation.mutate(&mut g, LengthBounds::default(), &gene, &mut rng));
        assert_eq!(rng.state(), before);
    }
}
