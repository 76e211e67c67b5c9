//! Reading structured choices out of fuzzer bytes: a cursor that yields zeros once the input is
//! used up, so every input (even an empty one) describes some creature.

/// A cursor over the fuzzer's bytes.
pub(crate) struct Bytes<'a> {
    data: &'a [u8],
}

impl<'a> Bytes<'a> {
    pub(crate) fn new(data: &'a [u8]) -> Self {
        Self { data }
    }

    /// The next byte, 0 once the input is used up.
    pub(crate) fn byte(&mut self) -> u8 {
        match self.data.split_first() {
            Some((&b, rest)) => {
                self.data = rest;
                b
            }
            None => 0,
        }
    }

    /// A whole number in `0..n` (`n >= 1`).
    pub(crate) fn below(&mut self, n: usize) -> usize {
        let wide = u16::from(self.byte()) << 8 | u16::from(self.byte());
        usize::from(wide) % n.max(1)
    }

    /// A number in `[lo, hi]`, evenly spaced in 256 steps.
    pub(crate) fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * f64::from(self.byte()) / 255.0
    }

    /// `10^e` for `e` in `[lo, hi]`: a value over orders of magnitude.
    pub(crate) fn magnitude(&mut self, lo: f64, hi: f64) -> f64 {
        10f64.powf(self.range(lo, hi))
    }
}
