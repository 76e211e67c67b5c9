//! Genome length bounds, so programs can neither vanish nor bloat.

use sinew_rng::SinewRng;

use crate::error::GaConfigError;
use crate::genome::Genome;
use crate::sampler::GeneSampler;

/// Inclusive genome length bounds `min..=max`, in genes.
///
/// Mutators respect them (an insert at `max` or a removal at `min` is
/// skipped), and [`LengthBounds::repair`] brings crossover children back
/// inside: too-long children are truncated (their tail genes dropped),
/// too-short children are padded with random genes appended at the end.
/// Padding is chosen over redrawing the cut points because redrawing would
/// bias the crossover distribution and has no bounded number of draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LengthBounds {
    min: usize,
    max: usize,
}

impl Default for LengthBounds {
    /// `1..=256`, the [`GaConfig`](crate::GaConfig) defaults.
    fn default() -> Self {
        Self { min: 1, max: 256 }
    }
}

impl LengthBounds {
    /// Bounds `min..=max` in genes; `min = 0` allows empty genomes.
    ///
    /// # Errors
    ///
    /// [`GaConfigError::LengthBoundsInverted`] when `min > max`.
    pub fn new(min: usize, max: usize) -> Result<Self, GaConfigError> {
        if min > max {
            return Err(GaConfigError::LengthBoundsInverted {
                min_length: min,
                max_length: max,
            });
        }
        Ok(Self { min, max })
    }

    /// The shortest allowed genome, in genes.
    #[must_use]
    pub fn min(&self) -> usize {
        self.min
    }

    /// The longest allowed genome, in genes.
    #[must_use]
    pub fn max(&self) -> usize {
        self.max
    }

    /// `true` when a genome of `len` genes is within the bounds.
    #[must_use]
    pub fn contains(&self, len: usize) -> bool {
        (self.min..=self.max).contains(&len)
    }

    /// Truncates `genome` to `max` genes, or pads it to `min` genes with genes
    /// from `sampler` appended at the end (one sample per added gene).
    ///
    /// Returns `true` if the genome was changed.
    pub fn repair<G, S>(&self, genome: &mut G, sampler: &S, rng: &mut SinewRng) -> bool
    where
        G: Genome,
        S: GeneSampler<G::Gene> + ?Sized,
    {
        let genes = genome.genes_mut();
        if genes.len() > self.max {
            genes.truncate(self.max);
            return true;
        }
        let short = genes.len() < self.min;
        while genes.len() < self.min {
            genes.push(sampler.sample(rng));
        }
        short
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn counter(rng: &mut SinewRng) -> u32 {
        100 + rng.below(10) as u32
    }

    #[test]
    fn rejects_inverted() {
        assert_eq!(
            LengthBounds::new(5, 4),
            Err(GaConfigError::LengthBoundsInverted {
                min_length: 5,
                max_length: 4
            })
        );
        assert!(LengthBounds::new(0, 0).is_ok());
    }

    #[test]
    fn truncates_long_and_pads_short() {
        let b = LengthBounds::new(3, 5).unwrap();
        let mut rng = SinewRng::from_seed(1);
        let mut long = vec![1u32, 2, 3, 4, 5, 6, 7];
        assert!(b.repair(&mut long, &counter, &mut rng));
        assert_eq!(long, vec![1, 2, 3, 4, 5]);

        let mut short = vec![9u32];
        let mut expected_rng = rng.clone();
        assert!(b.repair(&mut short, &counter, &mut rng));
        let pad1 = counter(&mut expected_rng);
        let pad2 = counter(&mut expected_rng);
        assert_eq!(short, vec![9, pad1, pad2]);

        let mut fine = vec![1u32, 2, 3, 4];
        let before = rng.clone();
        assert!(!b.repair(&mut fine, &counter, &mut rng));
        assert_eq!(fine, vec![1, 2, 3, 4]);
        assert_eq!(rng.state(), before.state(), "no draws when in bounds");
        assert!(b.contains(4) && !b.contains(2) && !b.contains(6));
    }

    #[test]
    fn lengths_on_a_bound_are_not_repaired() {
        let b = LengthBounds::new(3, 5).unwrap();
        let mut rng = SinewRng::from_seed(1);
        for genes in [vec![1u32, 2, 3], vec![1u32, 2, 3, 4, 5]] {
            let mut g = genes.clone();
            assert!(
                !b.repair(&mut g, &counter, &mut rng),
                "{genes:?} is in bounds"
            );
            assert_eq!(g, genes);
        }
    }
}
