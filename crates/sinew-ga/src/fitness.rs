//! Fitness ordering shared by elitism, tournaments, ranking and statistics.

use std::cmp::Ordering;

/// Compares two fitness values, higher is better; `Greater` means `a` is better.
///
/// Finite values compare numerically (`-0.0 == 0.0`). Every non-finite value
/// (NaN, `-inf`, `+inf`) is worse than every finite value, and all non-finite
/// values are equal to each other.
#[must_use]
pub fn compare_fitness(a: f64, b: f64) -> Ordering {
    match (a.is_finite(), b.is_finite()) {
        (true, true) => {
            if a < b {
                Ordering::Less
            } else if a > b {
                Ordering::Greater
            } else {
                Ordering::Equal
            }
        }
        (true, false) => Ordering::Greater,
        (false, true) => Ordering::Less,
        (false, false) => Ordering::Equal,
    }
}

/// Indices of `fitness` from best to worst under [`compare_fitness`];
/// ties keep the lower index first (a stable sort), non-finite values come last.
#[must_use]
pub fn rank_order(fitness: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..fitness.len()).collect();
    order.sort_by(|&i, &j| compare_fitness(fitness[j], fitness[i]));
    order
}

/// A power of two `p` such that `magnitude * p` lies in `[1, 2)` (for normal
/// magnitudes), clamped to `2^-1000..=2^1000`.
///
/// Multiplying by a power of two is exact, so rescaling by it changes no
/// ratios while keeping sums of many values far from overflow and tiny values
/// far from underflow.
pub(crate) fn pow2_normaliser(magnitude: f64) -> f64 {
    const MANTISSA_BITS: u32 = 52;
    const EXPONENT_MASK: u64 = 0x7ff;
    const BIAS: i64 = 1023;
    if !magnitude.is_finite() || magnitude <= 0.0 {
        return 1.0;
    }
    // The biased exponent is 11 bits, so it fits an i64 losslessly.
    let biased = i64::try_from((magnitude.to_bits() >> MANTISSA_BITS) & EXPONENT_MASK).unwrap_or(0);
    let exponent = (biased - BIAS).clamp(-1000, 1000);
    let target = u64::try_from(BIAS - exponent).unwrap_or(1023);
    f64::from_bits(target << MANTISSA_BITS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn non_finite_is_worst() {
        assert_eq!(compare_fitness(1.0, f64::NAN), Ordering::Greater);
        assert_eq!(compare_fitness(-1e300, f64::INFINITY), Ordering::Greater);
        assert_eq!(compare_fitness(f64::NEG_INFINITY, -5.0), Ordering::Less);
        assert_eq!(compare_fitness(f64::NAN, f64::INFINITY), Ordering::Equal);
        assert_eq!(compare_fitness(-0.0, 0.0), Ordering::Equal);
        assert_eq!(compare_fitness(2.0, 3.0), Ordering::Less);
    }

    #[test]
    fn rank_order_best_first_stable() {
        let f = [1.0, f64::NAN, 5.0, 1.0, -3.0, f64::INFINITY, 5.0];
        assert_eq!(rank_order(&f), vec![2, 6, 0, 3, 4, 1, 5]);
        assert!(rank_order(&[]).is_empty());
    }

    #[test]
    fn normaliser_is_a_power_of_two_into_one_two() {
        for m in [1.0, 3.0, 4.0, 1e-300, 1e300, 0.75] {
            let p = pow2_normaliser(m);
            assert_eq!(p.to_bits() & ((1u64 << 52) - 1), 0, "power of two");
            let scaled = m * p;
            assert!((1.0..2.0).contains(&scaled), "{m} -> {scaled}");
        }
        // Clamped: huge magnitudes land well below overflow, not in [1, 2).
        let huge = f64::MAX * pow2_normaliser(f64::MAX);
        assert!((1.0..=2f64.powi(24)).contains(&huge), "{huge}");
        assert_eq!(pow2_normaliser(0.0), 1.0);
        assert_eq!(pow2_normaliser(f64::NAN), 1.0);
        let tiny = pow2_normaliser(5e-324);
        assert!(tiny.is_finite() && tiny > 0.0);
    }
}
