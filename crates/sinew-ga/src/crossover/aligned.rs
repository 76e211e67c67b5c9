//! Crossover at one cut that falls at the same time in both parents: the tails keep their timing.

use sinew_rng::SinewRng;

use super::Crossover;
use crate::genome::Genome;

/// One-point crossover with the cut at the same index in both parents.
///
/// An op-code's timing is its position: op-code `k` of a program plays at
/// tick `k` of every loop. The paper's one-point crossover cuts each parent
/// at its own point, so every op-code of the tail it moves plays at another
/// time in the child than in its parent. Cut at the same index `i` in both,
/// each child's head and tail play exactly when they did in their parents;
/// only the loop's period comes from the other parent (child 1 has `b`'s
/// length, child 2 `a`'s).
///
/// The cut is `i` uniform in `0..=min(len(a), len(b))` (one
/// [`SinewRng::index`] draw). The children are `a[..i] + b[i..]` and
/// `b[..i] + a[i..]`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct AlignedCrossover;

impl<G: Genome> Crossover<G> for AlignedCrossover {
    fn crossover(&self, a: &G, b: &G, rng: &mut SinewRng) -> (G, G) {
        let (a, b) = (a.genes(), b.genes());
        let i = rng.index(a.len().min(b.len()) + 1);
        let first = a[..i].iter().chain(&b[i..]).cloned().collect();
        let second = b[..i].iter().chain(&a[i..]).cloned().collect();
        (G::from_genes(first), G::from_genes(second))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_gene_keeps_its_position_and_the_lengths_swap() {
        let a: Vec<u32> = (0..10).collect();
        let b: Vec<u32> = (100..106).collect();
        let mut cuts = Vec::new();
        for seed in 0..60 {
            let mut rng = SinewRng::from_seed(seed);
            let mut expected = rng.clone();
            let i = expected.index(7);
            let (c1, c2) = AlignedCrossover.crossover(&a, &b, &mut rng);
            assert_eq!((c1.len(), c2.len()), (b.len(), a.len()), "seed {seed}");
            for (k, gene) in c1.iter().enumerate() {
                assert_eq!(*gene, if k < i { a[k] } else { b[k] }, "seed {seed} at {k}");
            }
            for (k, gene) in c2.iter().enumerate() {
                assert_eq!(*gene, if k < i { b[k] } else { a[k] }, "seed {seed} at {k}");
            }
            assert_eq!(rng.state(), expected.state(), "exactly one draw");
            cuts.push(i);
        }
        assert!(
            cuts.contains(&0) && cuts.contains(&6),
            "both ends: {cuts:?}"
        );
    }
}
