//! Crossover operators: combine two parents into two children.

mod aligned;
mod one_point;

pub use aligned::AlignedCrossover;
pub use one_point::OnePointCrossover;

use serde::{Deserialize, Serialize};
use sinew_rng::SinewRng;

use crate::genome::Genome;

/// Which crossover breeds a crossed pair; serialized as `"one-point"` or `"aligned"`.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum CrossoverKind {
    /// [`OnePointCrossover`]: each parent cut at its own point (the paper's; the default).
    #[default]
    OnePoint,
    /// [`AlignedCrossover`]: both parents cut at the same index, so the tails keep their timing.
    Aligned,
}

impl CrossoverKind {
    /// The configuration name: `"one-point"` or `"aligned"`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::OnePoint => "one-point",
            Self::Aligned => "aligned",
        }
    }

    /// Crosses `a` and `b` with this operator.
    pub fn crossover<G: Genome>(self, a: &G, b: &G, rng: &mut SinewRng) -> (G, G) {
        match self {
            Self::OnePoint => OnePointCrossover.crossover(a, b, rng),
            Self::Aligned => AlignedCrossover.crossover(a, b, rng),
        }
    }
}

impl core::str::FromStr for CrossoverKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "one-point" => Ok(Self::OnePoint),
            "aligned" => Ok(Self::Aligned),
            other => Err(format!(
                "unknown crossover `{other}`: use `one-point` or `aligned`"
            )),
        }
    }
}

/// A crossover operator: two parents in, two children out.
///
/// Length bounds are not the operator's concern; the driver repairs the
/// children with [`LengthBounds::repair`](crate::LengthBounds::repair).
pub trait Crossover<G: Genome> {
    /// Combines `a` and `b` into two children, drawing from `rng`.
    fn crossover(&self, a: &G, b: &G, rng: &mut SinewRng) -> (G, G);
}
