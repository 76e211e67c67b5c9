//! The destructive mutator: remove the gene at a random point.

use sinew_rng::SinewRng;

use super::Mutator;
use crate::bounds::LengthBounds;
use crate::genome::Genome;
use crate::sampler::GeneSampler;

/// The paper's destructive mutator: removes the gene at a random position.
///
/// Draws the position uniformly in `0..len`. Skipped without drawing when the
/// genome has `bounds.min()` genes or fewer (or is empty).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RemoveMutation;

impl<G: Genome> Mutator<G> for RemoveMutation {
    fn mutate<S>(
        &self,
        genome: &mut G,
        bounds: LengthBounds,
        _sampler: &S,
        rng: &mut SinewRng,
    ) -> bool
    where
        S: GeneSampler<G::Gene> + ?Sized,
    {
        let len = genome.len();
        if len == 0 || len <= bounds.min() {
            return false;
        }
        let at = rng.index(len);
        genome.genes_mut().remove(at);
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
    fn removes_gene_at_drawn_point() {
        let bounds = LengthBounds::new(1, 10).unwrap();
        for seed in 0..30 {
            let mut rng = SinewRng::from_seed(seed);
            let mut probe = rng.clone();
            let at = probe.index(5);
            let mut g = vec![10u32, 11, 12, 13, 14];
            assert!(RemoveMutation.mutate(&mut g, bounds, &gene, &mut rng));
            let mut expected = vec![10u32, 11, 12, 13, 14];
            expected.remove(at);
            assert_eq!(g, expected, "seed {seed}");
            assert_eq!(rng.state(), probe.state());
        }
    }

    #[test]
    fn never_below_min() {
        let bounds = LengthBounds::new(2, 10).unwrap();
        let mut rng = SinewRng::from_seed(3);
        let mut g = vec![1u32, 2, 3, 4, 5];
        for _ in 0..20 {
            RemoveMutation.mutate(&mut g, bounds, &gene, &mut rng);
            assert!(g.len() >= 2);
        }
        assert_eq!(g.len(), 2);
        let before = rng.state();
        assert!(!RemoveMutation.mutate(&mut g, bounds, &gene, &mut rng));
        assert_eq!(rng.state(), before);
    }

    #[test]
    fn min_zero_can_empty_but_not_underflow() {
        let bounds = LengthBounds::new(0, 10).unwrap();
        let mut rng = SinewRng::from_seed(3);
        let mut g = vec![1u32];
        assert!(RemoveMutation.mutate(&mut g, bounds, &gene, &mut rng));
        assert!(g.is_empty());
        assert!(!RemoveMutation.mutate(&mut g, bounds, &gene, &mut rng));
    }
}
