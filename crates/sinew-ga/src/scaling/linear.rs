//! GALib-style linear fitness scaling, extended to negative fitness.

use super::{FitnessScaling, finite_summary};
use crate::error::GaConfigError;
use crate::fitness::pow2_normaliser;

/// Linear fitness scaling after GALib's `GALinearScaling` (Goldberg 1989).
///
/// Weights are `a * f + b`, with `a` and `b` chosen so the mean fitness keeps
/// its weight (`mean`) and the best gets `multiplier` times the mean. If that
/// would make the worst weight negative, GALib's fallback is used instead:
/// the worst maps to 0 and the mean still maps to the mean.
///
/// With `min`, `max`, `avg` over the finite fitness values and `c` the
/// multiplier, GALib's `prescale` is:
///
/// - if `min > (c * avg - max) / (c - 1)`: `delta = max - avg`,
///   `a = (c - 1) * avg / delta`, `b = avg * (max - c * avg) / delta`;
/// - otherwise: `delta = avg - min`, `a = avg / delta`, `b = -min * avg / delta`.
///
/// Differences from GALib, so that any finite fitness works:
///
/// - GALib refuses negative scores. Here, when `min < 0`, every value is first
///   shifted by `-min` (so the minimum becomes 0) and then scaled as above.
/// - Values are first multiplied by an exact power of two bringing the largest
///   magnitude into `[1, 2)`, so huge values cannot overflow and tiny values
///   are not lost; ratios are unchanged.
/// - If all finite values are equal, every finite value gets weight 1.
/// - Non-finite fitness gets weight 0, and weights are clamped at 0.
/// - If rounding ever yields a non-finite `a` or `b`, the weight falls back to
///   `f - min` (the "worst maps to 0" line with unit slope).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearScaling {
    multiplier: f64,
}

impl Default for LinearScaling {
    /// Multiplier 1.2, GALib's `gaDefLinearScalingMultiplier`.
    fn default() -> Self {
        Self { multiplier: 1.2 }
    }
}

impl LinearScaling {
    /// Linear scaling where the best individual's weight is `multiplier` times
    /// the mean weight (when possible); `multiplier` must be finite and `> 1`,
    /// default 1.2.
    ///
    /// # Errors
    ///
    /// [`GaConfigError::OutOfRange`] naming `linear_scaling_multiplier`.
    pub fn new(multiplier: f64) -> Result<Self, GaConfigError> {
        if !(multiplier.is_finite() && multiplier > 1.0) {
            return Err(GaConfigError::out_of_range(
                "linear_scaling_multiplier",
                "finite and > 1",
                multiplier,
            ));
        }
        Ok(Self { multiplier })
    }

    /// The multiplier `c`: the best weight over the mean weight, `> 1`.
    #[must_use]
    pub fn multiplier(&self) -> f64 {
        self.multiplier
    }

    /// GALib's `prescale`: the slope and intercept for non-negative `min`.
    fn prescale(&self, min: f64, max: f64, avg: f64) -> (f64, f64) {
        let c = self.multiplier;
        if min > (c * avg - max) / (c - 1.0) {
            let delta = max - avg;
            ((c - 1.0) * avg / delta, avg * (max - c * avg) / delta)
        } else {
            let delta = avg - min;
            (avg / delta, -min * avg / delta)
        }
    }
}

impl FitnessScaling for LinearScaling {
    fn weights(&self, fitness: &[f64]) -> Vec<f64> {
        let Some((min, max, _)) = finite_summary(fitness) else {
            return vec![0.0; fitness.len()];
        };
        if min == max {
            return fitness
                .iter()
                .map(|f| if f.is_finite() { 1.0 } else { 0.0 })
                .collect();
        }
        let p = pow2_normaliser(min.abs().max(max.abs()));
        let shift = if min < 0.0 { -min * p } else { 0.0 };
        let shifted: Vec<f64> = fitness
            .iter()
            .map(|&f| if f.is_finite() { f * p + shift } else { f })
            .collect();
        let Some((min, max, avg)) = finite_summary(&shifted) else {
            return vec![0.0; fitness.len()];
        };
        let (a, b) = self.prescale(min, max, avg);
        let usable = a.is_finite() && b.is_finite() && a > 0.0;
        shifted
            .iter()
            .map(|&y| {
                if !y.is_finite() {
                    return 0.0;
                }
                let w = if usable { a * y + b } else { y - min };
                if w.is_finite() && w > 0.0 { w } else { 0.0 }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn normalised(w: &[f64]) -> Vec<f64> {
        let total: f64 = w.iter().sum();
        w.iter().map(|x| x / total).collect()
    }

    fn assert_close(actual: &[f64], expected: &[f64]) {
        assert_eq!(actual.len(), expected.len());
        for (a, e) in actual.iter().zip(expected) {
            assert!((a - e).abs() < 1e-12, "{actual:?} vs {expected:?}");
        }
    }

    #[test]
    fn positive_fitness_scales_max_to_c_times_mean() {
        // avg 2.5, c*avg 3: a = 0.2 * 2.5 / 1.5 = 1/3, b = 2.5 * (4 - 3) / 1.5 = 5/3.
        let w = LinearScaling::default().weights(&[1.0, 2.0, 3.0, 4.0]);
        // The power-of-two normaliser here is 1/4; compare proportions.
        assert_close(
            &normalised(&w),
            &normalised(&[2.0, 7.0 / 3.0, 8.0 / 3.0, 3.0]),
        );
        let mean: f64 = w.iter().sum::<f64>() / 4.0;
        let best = w[3];
        assert!((best / mean - 1.2).abs() < 1e-12);
    }

    #[test]
    fn prescale_is_galibs_line_on_both_sides_of_its_threshold() {
        let close = |(a, b): (f64, f64), (ea, eb): (f64, f64)| {
            assert!(
                (a - ea).abs() < 1e-12 && (b - eb).abs() < 1e-12,
                "({a}, {b}) vs ({ea}, {eb})"
            );
        };
        let c = LinearScaling::default();
        // min 1 > (1.2 * 2.5 - 4) / 0.2 = -5: the best gets c times the mean;
        // delta = 4 - 2.5, a = 0.2 * 2.5 / 1.5, b = 2.5 * (4 - 3) / 1.5.
        close(c.prescale(1.0, 4.0, 2.5), (1.0 / 3.0, 5.0 / 3.0));
        // min 2 <= (1.2 * 9.2 - 10) / 0.2 = 5.2: the minimum goes to 0 instead;
        // delta = 9.2 - 2, a = 9.2 / 7.2, b = -2 * 9.2 / 7.2.
        close(c.prescale(2.0, 10.0, 9.2), (9.2 / 7.2, -2.0 * 9.2 / 7.2));
        // Just above and just below that threshold with c = 2: (2 * 3 - 5) / 1 = 1.
        let two = LinearScaling::new(2.0).expect("valid");
        close(
            two.prescale(1.5, 5.0, 3.0),
            (3.0 / 2.0, 3.0 * (5.0 - 6.0) / 2.0),
        );
        close(two.prescale(0.5, 5.0, 3.0), (3.0 / 2.5, -0.5 * 3.0 / 2.5));
    }

    #[test]
    fn low_minimum_maps_to_zero() {
        // avg 9.2 and c*avg 11.04 > max 10, so scaled min would be negative:
        // GALib's fallback maps the minimum to 0 and keeps the mean.
        let mut f = vec![10.0; 9];
        f.insert(0, 2.0);
        let w = LinearScaling::default().weights(&f);
        assert_eq!(w[0], 0.0);
        let delta = 9.2 - 2.0;
        let expected_top = (10.0 - 2.0) * 9.2 / delta;
        assert_close(
            &normalised(&w),
            &normalised(&{
                let mut e = vec![expected_top; 9];
                e.insert(0, 0.0);
                e
            }),
        );
    }

    #[test]
    fn all_negative_fitness_is_shifted_then_scaled() {
        // Shifted to [0, 1, 2, 3]: avg 1.5, a = 0.2, b = 1.2 -> 1.2, 1.4, 1.6, 1.8.
        let w = LinearScaling::default().weights(&[-4.0, -3.0, -2.0, -1.0]);
        assert!(w.iter().all(|&x| x > 0.0));
        assert_close(&normalised(&w), &[0.2, 1.4 / 6.0, 1.6 / 6.0, 0.3]);
    }

    #[test]
    fn all_equal_fitness_gives_equal_weights() {
        assert_eq!(LinearScaling::default().weights(&[-7.0; 5]), vec![1.0; 5]);
        assert_eq!(LinearScaling::default().weights(&[0.0; 3]), vec![1.0; 3]);
    }

    #[test]
    fn tiny_and_huge_fitness_work() {
        let tiny = LinearScaling::default().weights(&[1e-300, 2e-300, 3e-300, 4e-300]);
        assert_close(
            &normalised(&tiny),
            &normalised(&[2.0, 7.0 / 3.0, 8.0 / 3.0, 3.0]),
        );
        let huge = LinearScaling::default().weights(&[-f64::MAX, f64::MAX, 0.0]);
        assert!(huge.iter().all(|w| w.is_finite()));
        assert!(huge[1] > huge[2] && huge[2] >= huge[0]);
    }

    #[test]
    fn non_finite_gets_zero() {
        let w = LinearScaling::default().weights(&[
            1.0,
            f64::NAN,
            4.0,
            f64::NEG_INFINITY,
            f64::INFINITY,
        ]);
        assert_eq!(w[1], 0.0);
        assert_eq!(w[3], 0.0);
        assert_eq!(w[4], 0.0);
        assert!(w[2] > w[0] && w[0] > 0.0);
        assert_eq!(
            LinearScaling::default().weights(&[f64::NAN; 2]),
            vec![0.0; 2]
        );
    }

    #[test]
    fn rejects_bad_multiplier() {
        for bad in [1.0, 0.5, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                LinearScaling::new(bad),
                Err(GaConfigError::OutOfRange {
                    field: "linear_scaling_multiplier",
                    ..
                })
            ));
        }
        assert_eq!(LinearScaling::new(2.0).unwrap().multiplier(), 2.0);
    }
}
