//! The constructive mutator: insert a random gene at a random point.

use sinew_rng::SinewRng;

use super::Mutator;
use crate::bounds::LengthBounds;
use crate::genome::Genome;
use crate::sampler::GeneSampler;

/// The paper's constructive mutator: inserts one random gene at a random point.
///
/// Draws the position uniformly in `0..=len` (so the gene can also go first or
/// last), then the gene from the sampler. Skipped without drawing when the
/// genome already has `bounds.max()` genes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct InsertMutation;

impl<G: Genome> Mutator<G> for InsertMutation {
    fn mutate<S>(
        &self,
        genome: &mut G,
        bounds: LengthBounds,
        sampler: &S,
        rng: &mut SinewRng,
    ) -> bool
    where
        S: GeneSampler<G::Gene> + ?Sized,
    {
        let len = genome.len();
        if len >= bounds.max() {
            return false;
        }
        let at = rng.index(len + 1);
        let gene = sampler.sample(rng);
        genome.genes_mut().insert(at, gene);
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
    fn inserts_drawn_gene_at_drawn_point() {
        let bounds = LengthBounds::new(1, 10).unwrap();
        for seed in 0..30 {
            let mut rng = SinewRng::from_seed(seed);
            let mut probe = rng.clone();
            let at = probe.index(5);
            let new = gene(&mut probe);
            let mut g = vec![1u32, 2, 3, 4];
            assert!(InsertMutation.mutate(&mut g, bounds, &gene, &mut rng));
            let mut expected = vec![1u32, 2, 3, 4];
            expected.insert(at, new);
            assert_eq!(g, expected, "seed {seed}");
            assert_eq!(rng.state(), probe.state());
        }
    }

    #[test]
    fn skipped_at_max_length() {
        let bounds = LengthBounds::new(1, 4).unwrap();
        let mut rng = SinewRng::from_seed(1);
        let before = rng.state();
        let mut g = vec![1u32, 2, 3, 4];
        assert!(!InsertMutation.mutate(&mut g, bounds, &gene, &mut rng));
        assert_eq!(g, vec![1, 2, 3, 4]);
        assert_eq!(rng.state(), before);
    }

    #[test]
    fn never_exceeds_max_over_many_inserts() {
        let bounds = LengthBounds::new(0, 6).unwrap();
        let mut rng = SinewRng::from_seed(4);
        let mut g: Vec<u32> = Vec::new();
        for _ in 0..50 {
            InsertMutation.mutate(&mut g, bounds, &gene, &mut rng);
            assert!(g.len() <= 6);
        }
        assert_eq!(g.len(), 6);
    }
}
