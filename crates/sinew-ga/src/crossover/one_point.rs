//! One-point crossover with an independent cut point in each parent (paper figure 5).

use sinew_rng::SinewRng;

use super::Crossover;
use crate::genome::Genome;

/// The paper's one-point crossover for variable-length chromosomes.
///
/// Each parent is cut at its own random point: `i` uniform in `0..=len(a)`,
/// then `j` uniform in `0..=len(b)` (two [`SinewRng::index`] draws, in that
/// order). The children swap tails: `a[..i] + b[j..]` and `b[..j] + a[i..]`,
/// so together they hold exactly the parents' genes
/// (`len(c1) + len(c2) == len(a) + len(b)`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OnePointCrossover;

impl<G: Genome> Crossover<G> for OnePointCrossover {
    fn crossover(&self, a: &G, b: &G, rng: &mut SinewRng) -> (G, G) {
        let (a, b) = (a.genes(), b.genes());
        let i = rng.index(a.len() + 1);
        let j = rng.index(b.len() + 1);
        let (a_head, a_tail) = a.split_at(i);
        let (b_head, b_tail) = b.split_at(j);
        let first = a_head.iter().chain(b_tail).cloned().collect();
        let second = b_head.iter().chain(a_tail).cloned().collect();
        (G::from_genes(first), G::from_genes(second))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn children_swap_tails_at_the_drawn_points() {
        let a: Vec<u32> = (0..10).collect();
        let b: Vec<u32> = (100..106).collect();
        for seed in 0..50 {
            let mut rng = SinewRng::from_seed(seed);
            let mut expected = rng.clone();
            let i = expected.index(a.len() + 1);
            let j = expected.index(b.len() + 1);
            let (c1, c2) = OnePointCrossover.crossover(&a, &b, &mut rng);
            let mut e1 = a[..i].to_vec();
            e1.extend_from_slice(&b[j..]);
            let mut e2 = b[..j].to_vec();
            e2.extend_from_slice(&a[i..]);
            assert_eq!(c1, e1, "seed {seed}");
            assert_eq!(c2, e2, "seed {seed}");
            assert_eq!(c1.len() + c2.len(), a.len() + b.len());
            assert_eq!(rng.state(), expected.state(), "exactly two draws");
        }
    }

    #[test]
    fn cut_points_cover_both_ends() {
        let a = vec![1u32, 2, 3];
        let b = vec![4u32, 5];
        let mut rng = SinewRng::from_seed(11);
        let mut seen_empty = false;
        let mut seen_full = false;
        for _ in 0..500 {
            let (c1, _) = OnePointCrossover.crossover(&a, &b, &mut rng);
            seen_empty |= c1.is_empty();
            seen_full |= c1.len() == 5;
        }
        assert!(seen_empty && seen_full, "cuts at 0 and at len both occur");
    }

    #[test]
    fn empty_parents_are_fine() {
        let a: Vec<u32> = Vec::new();
        let b = vec![9u32];
        let mut rng = SinewRng::from_seed(1);
        let (c1, c2) = OnePointCrossover.crossover(&a, &b, &mut rng);
        assert_eq!(c1.len() + c2.len(), 1);
    }
}
