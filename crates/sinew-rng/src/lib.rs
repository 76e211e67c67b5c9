//! The one seeded, portable random number generator of sinew.
//!
//! Every random choice sinew makes (random programs, selection, crossover
//! points, mutations) is drawn from a [`SinewRng`], which is always passed in
//! explicitly: there is no global or thread-local generator anywhere.
//!
//! The generator is ChaCha8 from `rand_chacha` (pinned in `Cargo.lock`). Its
//! output is defined by the ChaCha algorithm, not by the platform, so one seed
//! gives one stream of numbers on every machine. The derived samplers in this
//! crate ([`SinewRng::below`], [`SinewRng::unit`], [`SinewRng::chance`]) are
//! written here rather than borrowed from `rand`'s distributions so that their
//! exact algorithms are part of sinew and cannot change under a dependency
//! upgrade.
//!
//! The full state can be saved with [`SinewRng::state`] and restored with
//! [`SinewRng::from_state`]; checkpoints use this to resume a run bit for bit.
#![warn(missing_docs)]

use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};

/// A seeded, portable, checkpointable random number generator (ChaCha8).
#[derive(Clone, Debug)]
pub struct SinewRng {
    inner: ChaCha8Rng,
}

/// The complete, serializable state of a [`SinewRng`].
///
/// Restoring it with [`SinewRng::from_state`] continues the exact same stream.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RngState {
    /// The 256-bit ChaCha key, as 32 bytes.
    pub seed: [u8; 32],
    /// The ChaCha stream number (always 0 for generators made by `seed_from_u64`).
    pub stream: u64,
    /// Position in the stream, counted in 32-bit words.
    pub word_pos: u128,
}

impl SinewRng {
    /// A generator seeded from a 64-bit seed. The same seed always gives the same stream.
    #[must_use]
    pub fn from_seed(seed: u64) -> Self {
        Self {
            inner: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    /// An independent generator for sub-stream `stream` of the same seed.
    ///
    /// Useful to give each of several independent consumers its own stream
    /// without their draws depending on each other's order.
    #[must_use]
    pub fn from_seed_and_stream(seed: u64, stream: u64) -> Self {
        let mut inner = ChaCha8Rng::seed_from_u64(seed);
        inner.set_stream(stream);
        Self { inner }
    }

    /// Restores a generator from a saved [`RngState`].
    #[must_use]
    pub fn from_state(state: &RngState) -> Self {
        let mut inner = ChaCha8Rng::from_seed(state.seed);
        inner.set_stream(state.stream);
        inner.set_word_pos(state.word_pos);
        Self { inner }
    }

    /// The complete state, for checkpoints.
    #[must_use]
    pub fn state(&self) -> RngState {
        RngState {
            seed: self.inner.get_seed(),
            stream: self.inner.get_stream(),
            word_pos: self.inner.get_word_pos(),
        }
    }

    /// The next raw 64-bit value.
    pub fn next_u64(&mut self) -> u64 {
        self.inner.next_u64()
    }

    /// A uniform integer in `0..n`, without modulo bias (Lemire's method with rejection).
    ///
    /// Returns 0 when `n` is 0 or 1.
    pub fn below(&mut self, n: u64) -> u64 {
        if n <= 1 {
            return 0;
        }
        // Lemire, "Fast Random Integer Generation in an Interval" (2019).
        let threshold = n.wrapping_neg() % n;
        loop {
            let wide = u128::from(self.next_u64()) * u128::from(n);
            // Truncation to the low 64 bits is the point of the method.
            #[allow(clippy::cast_possible_truncation)]
            let low = wide as u64;
            if low >= threshold {
                return (wide >> 64) as u64;
            }
        }
    }

    /// A uniform `usize` in `0..n` (see [`SinewRng::below`]).
    pub fn index(&mut self, n: usize) -> usize {
        // usize fits in u64 on every supported platform, and the result is < n.
        self.below(n as u64) as usize
    }

    /// A uniform integer in the inclusive range `lo..=hi` (returns `lo` if `hi < lo`).
    pub fn range_inclusive(&mut self, lo: u64, hi: u64) -> u64 {
        if hi <= lo {
            return lo;
        }
        let span = hi - lo;
        if span == u64::MAX {
            return self.next_u64();
        }
        lo + self.below(span + 1)
    }

    /// A uniform `f64` in `[0, 1)` with 53 random bits.
    pub fn unit(&mut self) -> f64 {
        // 2^-53: the top 53 bits of a u64 scaled into [0, 1).
        const SCALE: f64 = 1.0 / (1u64 << 53) as f64;
        (self.next_u64() >> 11) as f64 * SCALE
    }

    /// `true` with probability `p` (clamped to `0..=1`); `p = 0` never, `p = 1` always.
    pub fn chance(&mut self, p: f64) -> bool {
        if p >= 1.0 {
            return true;
        }
        if p.is_nan() || p <= 0.0 {
            return false;
        }
        self.unit() < p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_stream() {
        let mut a = SinewRng::from_seed(42);
        let mut b = SinewRng::from_seed(42);
        for _ in 0..100 {
            assert_eq!(a.next_u64(), b.next_u64());
        }
        let mut c = SinewRng::from_seed(43);
        assert_ne!(a.next_u64(), c.next_u64());
    }

    #[test]
    fn pinned_first_values() {
        // Pins the algorithm: if a dependency upgrade changes the stream, this fails.
        let mut r = SinewRng::from_seed(1);
        assert_eq!(r.next_u64(), 7_424_550_030_962_593_201);
    }

    #[test]
    fn state_round_trip_continues_stream() {
        let mut a = SinewRng::from_seed_and_stream(7, 3);
        for _ in 0..17 {
            a.next_u64();
        }
        let json = serde_json::to_string(&a.state()).expect("serializes");
        let state: RngState = serde_json::from_str(&json).expect("deserializes");
        let mut b = SinewRng::from_state(&state);
        for _ in 0..50 {
            assert_eq!(a.next_u64(), b.next_u64());
        }
    }

    #[test]
    fn below_stays_in_range_and_covers_it() {
        let mut r = SinewRng::from_seed(9);
        let mut seen = [0u32; 7];
        for _ in 0..7000 {
            let v = r.below(7);
            assert!(v < 7);
            seen[v as usize] += 1;
        }
        // Each bucket expects 1000; 6 sigma is about 190.
        for count in seen {
            assert!((800..1200).contains(&count), "bucket count {count}");
        }
        assert_eq!(r.below(0), 0);
        assert_eq!(r.below(1), 0);
    }

    #[test]
    fn unit_and_chance_bounds() {
        let mut r = SinewRng::from_seed(5);
        for _ in 0..1000 {
            let u = r.unit();
            assert!((0.0..1.0).contains(&u));
        }
        assert!(!r.chance(0.0));
        assert!(r.chance(1.0));
        assert!(!r.chance(f64::NAN));
        let hits = (0..10_000).filter(|_| r.chance(0.25)).count();
        assert!((2300..2700).contains(&hits), "hits {hits}");
    }

    #[test]
    fn range_inclusive_edges() {
        let mut r = SinewRng::from_seed(11);
        for _ in 0..200 {
            let v = r.range_inclusive(3, 5);
            assert!((3..=5).contains(&v));
        }
        assert_eq!(r.range_inclusive(4, 4), 4);
        assert_eq!(r.range_inclusive(9, 2), 9);
    }
}
