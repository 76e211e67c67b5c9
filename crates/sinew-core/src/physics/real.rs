//! The numbers the physics kernels are written for: one `f64` (the scalar
//! step) or one `f64` per vector lane ([`LaneF64`], the lane step), behind
//! one trait, [`Real`], so each kernel (`kernels.rs`) is written once.
//!
//! # Why a trait, and what it costs
//! Where the scalar code branches, a kernel computes both outcomes and keeps
//! one with [`Real::select`]: for `f64` that is an `if`, for the lanes a
//! bitwise blend that keeps the chosen value's exact bits (`-0.0` and NaN
//! payloads too). Both choose the same value, so both give the same bits
//! (the scalar/lane agreement tests and the pinned hashes check it). The
//! scalar step computes a few values it then drops (a spring's direction
//! when it is too short to have one): a handful of flops per element, inside
//! the bench's noise (`BENCHMARKS.md`).
//!
//! The lane type is a plain `[f64; LANE_WIDTH]` with element-wise operators
//! that the compiler turns into SSE2, AVX2 or NEON instructions, with the
//! same results everywhere.

use core::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// How many simulations [`Simulation::step_together`](crate::Simulation::step_together)
/// steps as one vector: the lanes of [`LaneBuffers`](crate::LaneBuffers), and the
/// programs an [`Evaluator`](crate::Evaluator) plays side by side. 8.
pub const LANE_WIDTH: usize = 8;

/// A number a physics kernel computes with: `f64`, or [`LaneF64`] (one
/// `f64` per lane, each lane doing the scalar arithmetic).
pub(super) trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The result of a comparison: `bool`, or one truth value per lane.
    type Mask: Copy
        + BitAnd<Output = Self::Mask>
        + BitOr<Output = Self::Mask>
        + Not<Output = Self::Mask>;

    /// `v` (in every lane).
    fn splat(v: f64) -> Self;
    /// The IEEE-754 square root (correctly rounded, like `f64::sqrt`).
    fn sqrt(self) -> Self;
    /// `self < o`; false when either is NaN.
    fn lt(self, o: Self) -> Self::Mask;
    /// `self <= o`; false when either is NaN.
    fn le(self, o: Self) -> Self::Mask;
    /// `self > o`; false when either is NaN.
    fn gt(self, o: Self) -> Self::Mask;
    /// `self >= o`; false when either is NaN.
    fn ge(self, o: Self) -> Self::Mask;
    /// `if_true` where `mask` holds, `if_false` elsewhere, bit for bit.
    fn select(mask: Self::Mask, if_true: Self, if_false: Self) -> Self;
}

impl Real for f64 {
    type Mask = bool;

    #[inline(always)]
    fn splat(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn lt(self, o: Self) -> bool {
        self < o
    }
    #[inline(always)]
    fn le(self, o: Self) -> bool {
        self <= o
    }
    #[inline(always)]
    fn gt(self, o: Self) -> bool {
        self > o
    }
    #[inline(always)]
    fn ge(self, o: Self) -> bool {
        self >= o
    }
    #[inline(always)]
    fn select(mask: bool, if_true: Self, if_false: Self) -> Self {
        if mask { if_true } else { if_false }
    }
}

/// One `f64` per lane, operated on element-wise.
///
/// Aligned to 32 bytes so its loads and stores are aligned for 256-bit (and 128-bit) vectors.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(32))]
pub(super) struct LaneF64(pub(super) [f64; LANE_WIDTH]);

/// A per-lane mask: each element all ones (true) or all zeros (false).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct LaneMask(pub(super) [u64; LANE_WIDTH]);

/// All ones for `true`, all zeros for `false`.
#[inline(always)]
pub(super) fn lane_mask(b: bool) -> u64 {
    0u64.wrapping_sub(u64::from(b))
}

impl LaneF64 {
    pub(super) const ZERO: Self = Self([0.0; LANE_WIDTH]);

    /// Per-lane absolute value (the sign bit cleared, like `f64::abs`).
    #[inline(always)]
    pub(super) fn abs(self) -> Self {
        Self(core::array::from_fn(|i| self.0[i].abs()))
    }

    /// Per-lane `self != o` (true when either is NaN, like `f64`'s `!=`).
    #[inline(always)]
    pub(super) fn ne(self, o: Self) -> LaneMask {
        let (a, b) = (self.0, o.0);
        LaneMask(core::array::from_fn(|i| lane_mask(a[i] != b[i])))
    }
}

macro_rules! lane_op {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for LaneF64 {
            type Output = Self;
            #[inline(always)]
            fn $method(self, o: Self) -> Self {
                let (a, b) = (self.0, o.0);
                Self(core::array::from_fn(|i| a[i] $op b[i]))
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl Neg for LaneF64 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        let a = self.0;
        Self(core::array::from_fn(|i| -a[i]))
    }
}

macro_rules! lane_cmp {
    ($name:ident, $op:tt) => {
        #[inline(always)]
        fn $name(self, o: Self) -> LaneMask {
            let (a, b) = (self.0, o.0);
            LaneMask(core::array::from_fn(|i| lane_mask(a[i] $op b[i])))
        }
    };
}

impl Real for LaneF64 {
    type Mask = LaneMask;

    #[inline(always)]
    fn splat(v: f64) -> Self {
        Self([v; LANE_WIDTH])
    }
    /// Per-lane square root (IEEE-754 correctly rounded, like `f64::sqrt`).
    #[inline(always)]
    fn sqrt(self) -> Self {
        Self(core::array::from_fn(|i| self.0[i].sqrt()))
    }
    lane_cmp!(lt, <);
    lane_cmp!(le, <=);
    lane_cmp!(gt, >);
    lane_cmp!(ge, >=);
    #[inline(always)]
    fn select(mask: LaneMask, if_true: Self, if_false: Self) -> Self {
        let pick = |i: usize| {
            f64::from_bits(
                (if_true.0[i].to_bits() & mask.0[i]) | (if_false.0[i].to_bits() & !mask.0[i]),
            )
        };
        Self(core::array::from_fn(pick))
    }
}

impl LaneMask {
    #[inline(always)]
    pub(super) fn from_bools(b: [bool; LANE_WIDTH]) -> Self {
        Self(core::array::from_fn(|i| lane_mask(b[i])))
    }

    #[inline(always)]
    pub(super) fn any(self) -> bool {
        self.0.iter().fold(0, |acc, m| acc | m) != 0
    }

    #[inline(always)]
    pub(super) fn lane(self, lane: usize) -> bool {
        self.0[lane] != 0
    }
}

impl BitAnd for LaneMask {
    type Output = Self;
    #[inline(always)]
    fn bitand(self, o: Self) -> Self {
        let (a, b) = (self.0, o.0);
        Self(core::array::from_fn(|i| a[i] & b[i]))
    }
}

impl BitOr for LaneMask {
    type Output = Self;
    #[inline(always)]
    fn bitor(self, o: Self) -> Self {
        let (a, b) = (self.0, o.0);
        Self(core::array::from_fn(|i| a[i] | b[i]))
    }
}

impl Not for LaneMask {
    type Output = Self;
    #[inline(always)]
    fn not(self) -> Self {
        let a = self.0;
        Self(core::array::from_fn(|i| !a[i]))
    }
}

/// Per lane, `if_true` where `mask` is set and `if_false` elsewhere, bit for bit
/// ([`Real::select`] of the lanes).
#[inline(always)]
pub(super) fn select(mask: LaneMask, if_true: LaneF64, if_false: LaneF64) -> LaneF64 {
    LaneF64::select(mask, if_true, if_false)
}

#[cfg(test)]
mod tests {
    use super::{LANE_WIDTH, LaneF64, LaneMask, Real, select};

    /// A lane vector repeating `values` across all lanes.
    fn lanes<T: Copy, const N: usize>(values: [T; N]) -> [T; LANE_WIDTH] {
        core::array::from_fn(|i| values[i % N])
    }

    #[test]
    fn select_keeps_the_exact_bits_of_the_value_it_keeps() {
        let a = LaneF64(lanes([-0.0, f64::NAN, 1.0, f64::INFINITY]));
        let b = LaneF64(lanes([0.0, 2.0, -0.0, 3.0]));
        let mask = LaneMask::from_bools(lanes([true, false, false, true]));
        let r = select(mask, a, b);
        for lane in (0..LANE_WIDTH).step_by(4) {
            assert_eq!(r.0[lane].to_bits(), (-0.0f64).to_bits());
            assert_eq!(r.0[lane + 1].to_bits(), 2.0f64.to_bits());
            assert_eq!(r.0[lane + 2].to_bits(), (-0.0f64).to_bits());
            assert_eq!(r.0[lane + 3], f64::INFINITY);
        }
    }

    #[test]
    fn comparisons_are_false_for_nan_like_scalar_ones() {
        let a = LaneF64(lanes([f64::NAN, 1.0, 2.0, f64::NAN]));
        let b = LaneF64(lanes([0.0, 1.0, 1.0, f64::NAN]));
        let mask = |m: [bool; 4]| LaneMask::from_bools(lanes(m));
        assert_eq!(a.lt(b), mask([false, false, false, false]));
        assert_eq!(a.le(b), mask([false, true, false, false]));
        assert_eq!(a.gt(b), mask([false, false, true, false]));
        assert_eq!(a.ge(b), mask([false, true, true, false]));
        assert_eq!(a.ne(b), mask([true, false, true, true]));
        assert!(!LaneMask::from_bools([false; LANE_WIDTH]).any());
        let mut last = [false; LANE_WIDTH];
        last[LANE_WIDTH - 1] = true;
        assert!(LaneMask::from_bools(last).any());
        assert!(LaneMask::from_bools(last).lane(LANE_WIDTH - 1));
        assert!(!LaneMask::from_bools(last).lane(0));
    }

    #[test]
    fn lane_arithmetic_is_the_scalar_arithmetic_in_every_lane() {
        let a = LaneF64(core::array::from_fn(|i| 0.1 * (i as f64 + 1.0)));
        let b = LaneF64(core::array::from_fn(|i| 3.7 - i as f64));
        let check = |r: LaneF64, f: &dyn Fn(f64, f64) -> f64| {
            for i in 0..LANE_WIDTH {
                assert_eq!(r.0[i].to_bits(), f(a.0[i], b.0[i]).to_bits(), "lane {i}");
            }
        };
        check(a + b, &|x, y| x + y);
        check(a - b, &|x, y| x - y);
        check(a * b, &|x, y| x * y);
        check(a / b, &|x, y| x / y);
        check(-a, &|x, _| -x);
        check(a.sqrt(), &|x, _| x.sqrt());
    }

    #[test]
    fn the_scalar_select_and_comparisons_are_the_plain_ones() {
        assert_eq!(f64::select(true, -0.0, 0.0).to_bits(), (-0.0f64).to_bits());
        assert_eq!(f64::select(false, -0.0, 1.5), 1.5);
        assert!(!f64::NAN.lt(1.0) && 1.0.le(1.0) && 2.0.gt(1.0) && 1.0.ge(1.0));
        assert_eq!(<f64 as Real>::splat(2.5), 2.5);
        assert_eq!(Real::sqrt(2.0f64).to_bits(), 2.0f64.sqrt().to_bits());
    }
}
