//! Gene samplers: where random genes come from.

use sinew_rng::SinewRng;

use crate::error::{GaConfigError, check_rate};
use crate::genome::Genome;

/// A source of random genes, used for the initial population, the constructive
/// and replacing mutators, and padding short children.
///
/// Any `Fn(&mut SinewRng) -> T` closure is a sampler.
pub trait GeneSampler<T> {
    /// Draws one random gene from `rng`.
    fn sample(&self, rng: &mut SinewRng) -> T;

    /// The one gene that stands for every gene that plays the same as
    /// `gene` (for op-codes: every "nothing" op-code is one), so that
    /// [`GenerationStats::diversity`](crate::GenerationStats::diversity)
    /// counts programs that play differently. Default: `gene` itself.
    fn canonical(&self, gene: T) -> T {
        gene
    }
}

/// `genome` with every gene replaced by its [`GeneSampler::canonical`] one:
/// equal for two genomes exactly when they play the same. What the
/// generation's diversity counts, and what a timing-safe mutant must differ
/// from its parent in.
pub(crate) fn canonical_genome<G, S>(genome: &G, sampler: &S) -> G
where
    G: Genome,
    S: GeneSampler<G::Gene> + ?Sized,
{
    G::from_genes(
        genome
            .genes()
            .iter()
            .map(|g| sampler.canonical(g.clone()))
            .collect(),
    )
}

impl<T, F: Fn(&mut SinewRng) -> T> GeneSampler<T> for F {
    fn sample(&self, rng: &mut SinewRng) -> T {
        self(rng)
    }
}

/// 2^32: the exclusive upper bound of every `u32` op-code.
const U32_SPAN: u64 = 1 << 32;

/// The paper's random op-code rule, with a configurable share of "nothing" op-codes.
///
/// A creature with `valid` op-codes (`3 * springs + 2 * claws` in the paper)
/// reads every code `>= valid` as "nothing". Drawing uniformly from
/// `[0, ceil(valid / (1 - nothing_ratio)))` makes about `nothing_ratio` of the
/// random genes "nothing" op-codes. The paper recommends one third, giving the
/// range `[0, ceil(1.5 * valid))`.
///
/// The paper's pseudo-code prints `MakeRandomOpCode()` as
/// `return 1.5 * (3*NS + 2*NC)`, which would always return the same number:
/// the word "random" was lost in typesetting, and the function is meant to
/// return a uniformly random integer below that bound. This type implements
/// that reading.
///
/// When `valid` is 0 the range is `[0, 1)`: every gene is 0, a "nothing"
/// op-code. The bound is capped at 2^32 so every code fits in a `u32`.
///
/// # Creatures with senses
///
/// A creature with senses numbers its conditional op-codes after its
/// actuators' (`valid - conditionals..valid`). Drawn uniformly, they are
/// often half of the valid op-codes or more (the test hexapod: 48 of 84),
/// and each one makes the op-code after it play only when its sense holds,
/// so random programs do little and the GA starts far below a blind
/// creature's. [`OpcodeSampler::with_conditional_ratio`] draws them with a
/// set share instead (`docs/senses.md` summarises its measurement): a "nothing" op-code with
/// probability `nothing_ratio`, else a conditional one with probability
/// `conditional_ratio`, else an actuator's, each uniform in its range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OpcodeSampler {
    valid: u32,
    nothing_ratio: f64,
    bound: u64,
    /// The conditional op-codes at the end of the valid range and their
    /// share of the valid op-codes drawn; `None`: drawn uniformly with the rest.
    conditionals: Option<(u32, f64)>,
}

impl OpcodeSampler {
    /// A sampler for `valid` valid op-codes (any `u32`) with a target share
    /// `nothing_ratio` of "nothing" op-codes, in `[0, 1)`; the paper uses 1/3.
    ///
    /// # Errors
    ///
    /// [`GaConfigError::OutOfRange`] naming `nothing_ratio` when it is NaN or
    /// outside `[0, 1)`.
    pub fn new(valid: u32, nothing_ratio: f64) -> Result<Self, GaConfigError> {
        if !(0.0..1.0).contains(&nothing_ratio) {
            return Err(GaConfigError::out_of_range(
                "nothing_ratio",
                "in [0, 1)",
                nothing_ratio,
            ));
        }
        Ok(Self {
            valid,
            nothing_ratio,
            bound: opcode_bound(valid, nothing_ratio),
            conditionals: None,
        })
    }

    /// This sampler, drawing the last `conditionals` valid op-codes (a
    /// creature's conditional ones) with probability `conditional_ratio`, in
    /// `[0, 1]`, whenever it does not draw a "nothing" op-code (see the type's
    /// documentation). With `conditionals` 0 nothing changes: a blind
    /// creature's op-codes are drawn by the paper's rule, one draw each.
    ///
    /// # Errors
    ///
    /// [`GaConfigError::OutOfRange`] naming `conditional_ratio` when it is
    /// NaN or outside `[0, 1]`, or naming `conditionals` when it is more than
    /// the valid op-codes.
    pub fn with_conditional_ratio(
        self,
        conditionals: u32,
        conditional_ratio: f64,
    ) -> Result<Self, GaConfigError> {
        check_rate("conditional_ratio", conditional_ratio)?;
        if conditionals > self.valid {
            return Err(GaConfigError::out_of_range(
                "conditionals",
                "at most the valid op-codes",
                conditionals,
            ));
        }
        Ok(Self {
            conditionals: (conditionals > 0).then_some((conditionals, conditional_ratio)),
            ..self
        })
    }

    /// The number of valid (non-"nothing") op-codes, `0..=u32::MAX`.
    #[must_use]
    pub fn valid(&self) -> u32 {
        self.valid
    }

    /// The target share of "nothing" op-codes, in `[0, 1)`.
    #[must_use]
    pub fn nothing_ratio(&self) -> f64 {
        self.nothing_ratio
    }

    /// The exclusive upper bound of the drawn codes, `ceil(valid / (1 - nothing_ratio))`,
    /// at least `max(valid, 1)` and at most 2^32.
    #[must_use]
    pub fn bound(&self) -> u64 {
        self.bound
    }

    /// `true` when `gene` is a "nothing" op-code (`gene >= valid`).
    #[must_use]
    pub fn is_nothing(&self, gene: u32) -> bool {
        gene >= self.valid
    }
}

impl GeneSampler<u32> for OpcodeSampler {
    /// One [`SinewRng::below`] draw; with a conditional ratio, one
    /// [`SinewRng::chance`] for "nothing", one for a conditional op-code
    /// (unless "nothing" was drawn, or the creature has no actuators), then
    /// one `below` in the chosen range.
    fn sample(&self, rng: &mut SinewRng) -> u32 {
        let Some((conditionals, ratio)) = self.conditionals else {
            // The bound is at most 2^32, so the draw is below 2^32.
            return u32::try_from(rng.below(self.bound)).unwrap_or(u32::MAX);
        };
        let nothing = self.bound - u64::from(self.valid);
        if nothing > 0 && rng.chance(self.nothing_ratio) {
            return u32::try_from(u64::from(self.valid) + rng.below(nothing)).unwrap_or(u32::MAX);
        }
        let actuators = self.valid - conditionals;
        if actuators == 0 || rng.chance(ratio) {
            // Below `conditionals`, so the sum is below `valid`.
            actuators + u32::try_from(rng.below(u64::from(conditionals))).unwrap_or(0)
        } else {
            u32::try_from(rng.below(u64::from(actuators))).unwrap_or(0)
        }
    }

    /// Every "nothing" op-code (`>= valid`) is `valid`.
    fn canonical(&self, gene: u32) -> u32 {
        gene.min(self.valid)
    }
}

/// `ceil(valid / (1 - ratio))`, robust to the rounding of `1 - ratio`.
///
/// `1 - 1/3` is not exact in binary, so `12 / (1 - 1/3)` evaluates to
/// `18.000000000000004`; a quotient within a relative `1e-9` of an integer is
/// taken to be that integer before rounding up.
fn opcode_bound(valid: u32, ratio: f64) -> u64 {
    if valid == 0 {
        return 1;
    }
    let exact = f64::from(valid) / (1.0 - ratio);
    let nearest = exact.round();
    let bound = if (exact - nearest).abs() <= 1e-9 * nearest.max(1.0) {
        nearest
    } else {
        exact.ceil()
    };
    // The value is finite, positive and clamped to 2^32, so the cast is exact.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let bound = bound.min(U32_SPAN as f64) as u64;
    bound.max(u64::from(valid))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_follow_the_paper() {
        let third = 1.0 / 3.0;
        // 2 springs and 3 claws: 12 valid codes, range [0, 18).
        assert_eq!(OpcodeSampler::new(12, third).unwrap().bound(), 18);
        assert_eq!(OpcodeSampler::new(7, third).unwrap().bound(), 11);
        assert_eq!(OpcodeSampler::new(1, third).unwrap().bound(), 2);
        assert_eq!(OpcodeSampler::new(12, 0.0).unwrap().bound(), 12);
        assert_eq!(OpcodeSampler::new(3, 0.5).unwrap().bound(), 6);
        assert_eq!(OpcodeSampler::new(0, third).unwrap().bound(), 1);
        assert_eq!(OpcodeSampler::new(u32::MAX, 0.5).unwrap().bound(), 1 << 32);
    }

    #[test]
    fn a_quotient_a_hair_above_an_integer_is_that_integer() {
        // 21 / (1 - 0.3) is 30.000000000000004 and 1 / (1 - 0.9) is 10.000000000000002 in
        // binary: the range is [0, 30) and [0, 10), not one wider.
        assert_eq!(OpcodeSampler::new(21, 0.3).unwrap().bound(), 30);
        assert_eq!(OpcodeSampler::new(1, 0.9).unwrap().bound(), 10);
        // The tolerance grows with the quotient: 2513 / 0.7 is 3590.0000000000005.
        assert_eq!(OpcodeSampler::new(2513, 0.3).unwrap().bound(), 3590);
        assert_eq!(OpcodeSampler::new(1000, 0.9).unwrap().bound(), 10000);
    }

    #[test]
    fn a_sampler_reports_what_it_was_made_with() {
        let s = OpcodeSampler::new(12, 0.25).unwrap();
        assert_eq!(s.valid(), 12);
        assert_eq!(s.nothing_ratio().to_bits(), 0.25f64.to_bits());
        assert_eq!(OpcodeSampler::new(3, 0.0).unwrap().valid(), 3);
    }

    #[test]
    fn rejects_bad_ratio() {
        for bad in [1.0, 1.5, -0.1, f64::NAN, f64::INFINITY] {
            let err = OpcodeSampler::new(12, bad).unwrap_err();
            assert!(
                matches!(
                    err,
                    GaConfigError::OutOfRange {
                        field: "nothing_ratio",
                        ..
                    }
                ),
                "{err}"
            );
        }
    }

    #[test]
    fn samples_cover_range_with_a_third_nothing() {
        let sampler = OpcodeSampler::new(12, 1.0 / 3.0).unwrap();
        let mut rng = SinewRng::from_seed(3);
        let mut seen = [0u32; 18];
        for _ in 0..18_000 {
            let g = sampler.sample(&mut rng);
            seen[g as usize] += 1;
        }
        assert!(seen.iter().all(|&c| (800..1200).contains(&c)), "{seen:?}");
        let nothing: u32 = seen[12..].iter().sum();
        // Expect 6000 of 18000; 6 sigma is about 380.
        assert!((5600..6400).contains(&nothing), "{nothing}");
        assert!(sampler.is_nothing(12));
        assert!(!sampler.is_nothing(11));
    }

    #[test]
    fn zero_valid_always_nothing() {
        let sampler = OpcodeSampler::new(0, 1.0 / 3.0).unwrap();
        let mut rng = SinewRng::from_seed(1);
        assert!((0..100).all(|_| sampler.sample(&mut rng) == 0));
        assert!(sampler.is_nothing(0));
    }

    #[test]
    fn sample_is_one_below_draw() {
        let sampler = OpcodeSampler::new(12, 1.0 / 3.0).unwrap();
        let mut a = SinewRng::from_seed(8);
        let mut b = a.clone();
        for _ in 0..20 {
            assert_eq!(u64::from(sampler.sample(&mut a)), b.below(18));
        }
    }

    #[test]
    fn conditional_op_codes_are_drawn_with_their_share() {
        // 36 actuator op-codes, then 48 conditional ones (the hexapod with
        // full senses): 84 valid, range [0, 126).
        let sampler = OpcodeSampler::new(84, 1.0 / 3.0)
            .unwrap()
            .with_conditional_ratio(48, 0.15)
            .unwrap();
        let mut rng = SinewRng::from_seed(5);
        let (mut actuator, mut conditional, mut nothing) = (0u32, 0u32, 0u32);
        let mut seen = [false; 126];
        for _ in 0..60_000 {
            let g = sampler.sample(&mut rng);
            seen[g as usize] = true;
            match g {
                0..36 => actuator += 1,
                36..84 => conditional += 1,
                _ => nothing += 1,
            }
        }
        assert!(seen.iter().all(|&s| s), "every code is drawn");
        // Expected: 20,000 nothing; of the other 40,000, 6,000 conditional.
        // Six standard deviations are about 700 and 430.
        assert!((19_300..20_700).contains(&nothing), "{nothing}");
        assert!((5_570..6_430).contains(&conditional), "{conditional}");
        assert_eq!(actuator + conditional + nothing, 60_000);
    }

    #[test]
    fn a_sampler_with_a_conditional_ratio_draws_in_a_stated_order() {
        let sampler = OpcodeSampler::new(84, 1.0 / 3.0)
            .unwrap()
            .with_conditional_ratio(48, 0.15)
            .unwrap();
        let mut a = SinewRng::from_seed(9);
        let mut b = a.clone();
        for _ in 0..200 {
            let expected = if b.chance(1.0 / 3.0) {
                84 + b.below(42)
            } else if b.chance(0.15) {
                36 + b.below(48)
            } else {
                b.below(36)
            };
            assert_eq!(u64::from(sampler.sample(&mut a)), expected);
        }
        // Only conditional op-codes and nothing: every valid draw is conditional.
        let senses_only = OpcodeSampler::new(4, 0.5)
            .unwrap()
            .with_conditional_ratio(4, 0.0)
            .unwrap();
        let mut rng = SinewRng::from_seed(2);
        assert!((0..100).all(|_| senses_only.sample(&mut rng) < 8));
        // No "nothing" range: no draw for it.
        let none = OpcodeSampler::new(10, 0.0)
            .unwrap()
            .with_conditional_ratio(4, 1.0)
            .unwrap();
        let mut a = SinewRng::from_seed(3);
        let mut b = a.clone();
        for _ in 0..50 {
            assert_eq!(u64::from(none.sample(&mut a)), 6 + b.below(4));
        }
    }

    #[test]
    fn a_blind_creature_keeps_the_papers_draw() {
        let plain = OpcodeSampler::new(12, 1.0 / 3.0).unwrap();
        let blind = plain.with_conditional_ratio(0, 0.15).unwrap();
        assert_eq!(plain, blind);
    }

    #[test]
    fn rejects_a_bad_conditional_ratio() {
        let s = OpcodeSampler::new(12, 1.0 / 3.0).unwrap();
        for bad in [1.5, -0.1, f64::NAN] {
            let err = s.with_conditional_ratio(4, bad).unwrap_err();
            assert!(err.to_string().contains("conditional_ratio"), "{err}");
        }
        let err = s.with_conditional_ratio(13, 0.15).unwrap_err();
        assert!(err.to_string().contains("conditionals"), "{err}");
        assert!(s.with_conditional_ratio(12, 1.0).is_ok());
    }

    #[test]
    fn closures_are_samplers() {
        let sampler = |rng: &mut SinewRng| rng.below(5) as u32 + 100;
        let mut rng = SinewRng::from_seed(2);
        let g = GeneSampler::sample(&sampler, &mut rng);
        assert!((100..105).contains(&g));
    }
}
