//! Crossover operators: combine two parents into two children.

mod one_point;

pub use one_point::OnePointCrossover;

use sinew_rng::SinewRng;

use crate::genome::Genome;

/// A crossover operator: two parents in, two children out.
///
/// Length bounds are not the operator's concern; the driver repairs the
/// children with [`LengthBounds::repair`](crate::LengthBounds::repair).
pub trait Crossover<G: Genome> {
    /// Combines `a` and `b` into two children, drawing from `rng`.
    fn crossover(&self, a: &G, b: &G, rng: &mut SinewRng) -> (G, G);
}
