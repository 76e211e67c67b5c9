//! A portable 64-bit hash of bit patterns (FNV-1a), for state hashes that are equal across machines.

/// FNV-1a over little-endian bytes: simple, fast enough for once-per-run use, and fully specified.
#[derive(Clone, Copy, Debug)]
pub struct StateHasher {
    state: u64,
}

const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
const PRIME: u64 = 0x0000_0100_0000_01b3;

impl Default for StateHasher {
    fn default() -> Self {
        Self { state: OFFSET }
    }
}

impl StateHasher {
    /// A hasher at the FNV-1a offset basis.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Feeds a `u64` as 8 little-endian bytes.
    pub fn write_u64(&mut self, v: u64) {
        self.write_bytes(&v.to_le_bytes());
    }

    /// Feeds raw bytes (used to fingerprint creature files).
    pub fn write_bytes(&mut self, bytes: &[u8]) {
        for &byte in bytes {
            self.state ^= u64::from(byte);
            self.state = self.state.wrapping_mul(PRIME);
        }
    }

    /// Feeds the exact bit pattern of an `f64`.
    pub fn write_f64(&mut self, v: f64) {
        self.write_u64(v.to_bits());
    }

    /// The hash so far.
    #[must_use]
    pub fn finish(&self) -> u64 {
        self.state
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_vector() {
        // FNV-1a 64 of eight zero bytes, computed by an independent implementation
        // (which also reproduces the published vector FNV-1a("a") = 0xaf63dc4c8601ec8c).
        let mut h = StateHasher::new();
        h.write_u64(0);
        assert_eq!(h.finish(), 0xa8c7_f832_281a_39c5);
        let mut a = StateHasher::new();
        a.write_bytes(b"a");
        assert_eq!(a.finish(), 0xaf63_dc4c_8601_ec8c);
        let mut a = StateHasher::new();
        a.write_f64(0.0);
        let mut b = StateHasher::new();
        b.write_f64(-0.0);
        assert_ne!(
            a.finish(),
            b.finish(),
            "bit patterns, not values, are hashed"
        );
    }
}
