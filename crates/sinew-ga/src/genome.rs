//! The genome abstraction: a variable-length sequence of genes.

/// A chromosome the genetic algorithm can breed: a variable-length sequence of genes.
///
/// The algorithm only needs to read the genes, edit them in place, and build a
/// genome from a gene vector. `Ord` is required so that diversity can be
/// counted deterministically (distinct genomes are collected in a
/// `BTreeSet`, never a hash set). `Send + Sync` lets callers evaluate a
/// population in parallel.
///
/// [`Vec<T>`] implements it for every `T: Clone + Send + Sync + Ord`; the
/// op-code genome of sinew is [`OpcodeGenome`] (`Vec<u32>`).
pub trait Genome: Clone + Send + Sync + Ord {
    /// One gene (for sinew, one op-code).
    type Gene: Clone + Send + Sync;

    /// The genes in program order.
    fn genes(&self) -> &[Self::Gene];

    /// The genes, for in-place editing by crossover repair and mutators.
    fn genes_mut(&mut self) -> &mut Vec<Self::Gene>;

    /// Builds a genome from its genes (in program order).
    #[must_use]
    fn from_genes(genes: Vec<Self::Gene>) -> Self;

    /// Number of genes (0 or more).
    fn len(&self) -> usize {
        self.genes().len()
    }

    /// `true` when the genome has no genes.
    fn is_empty(&self) -> bool {
        self.genes().is_empty()
    }
}

/// The op-code genome of sinew: one `u32` op-code per gene.
///
/// Codes below the creature's number of valid op-codes are commands; every
/// larger code is a "nothing" op-code (see [`OpcodeSampler`](crate::OpcodeSampler)).
pub type OpcodeGenome = Vec<u32>;

impl<T: Clone + Send + Sync + Ord> Genome for Vec<T> {
    type Gene = T;

    fn genes(&self) -> &[T] {
        self
    }

    fn genes_mut(&mut self) -> &mut Vec<T> {
        self
    }

    fn from_genes(genes: Vec<T>) -> Self {
        genes
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vec_genome_round_trips() {
        let mut g: OpcodeGenome = Genome::from_genes(vec![3, 1, 4]);
        assert_eq!(Genome::len(&g), 3);
        assert!(!Genome::is_empty(&g));
        g.genes_mut().push(1);
        assert_eq!(g.genes(), &[3, 1, 4, 1]);
        let empty: OpcodeGenome = Genome::from_genes(Vec::new());
        assert!(Genome::is_empty(&empty));
    }
}
