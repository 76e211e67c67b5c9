//! A tiny 2D vector of `f64`, the unit of every position, velocity and force.

use core::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A 2D vector in metres (positions), m/s (velocities) or newtons (forces).
///
/// `Copy`, 16 bytes, `#[repr(C)]` so arrays of it are plain interleaved
/// `x, y` pairs in memory.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C)]
pub struct Vec2 {
    /// Horizontal component (positive to the right).
    pub x: f64,
    /// Vertical component (positive up).
    pub y: f64,
}

impl Vec2 {
    /// The zero vector.
    pub const ZERO: Self = Self { x: 0.0, y: 0.0 };

    /// A vector from its components.
    #[must_use]
    pub const fn new(x: f64, y: f64) -> Self {
        Self { x, y }
    }

    /// Dot product.
    #[must_use]
    pub fn dot(self, o: Self) -> f64 {
        self.x * o.x + self.y * o.y
    }

    /// The z component of the 3D cross product: positive when `o` is counter-clockwise of `self`.
    #[must_use]
    pub fn cross(self, o: Self) -> f64 {
        self.x * o.y - self.y * o.x
    }

    /// Squared length.
    #[must_use]
    pub fn length_squared(self) -> f64 {
        self.dot(self)
    }

    /// Length (Euclidean norm). `sqrt` is IEEE-754 correctly rounded, so it is portable.
    #[must_use]
    pub fn length(self) -> f64 {
        self.length_squared().sqrt()
    }

    /// The vector rotated a quarter turn counter-clockwise.
    #[must_use]
    pub fn perp(self) -> Self {
        Self::new(-self.y, self.x)
    }

    /// `true` when both components are finite.
    #[must_use]
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }
}

impl Add for Vec2 {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self::new(self.x + o.x, self.y + o.y)
    }
}

impl Sub for Vec2 {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Self::new(self.x - o.x, self.y - o.y)
    }
}

impl Mul<f64> for Vec2 {
    type Output = Self;
    fn mul(self, s: f64) -> Self {
        Self::new(self.x * s, self.y * s)
    }
}

impl Neg for Vec2 {
    type Output = Self;
    fn neg(self) -> Self {
        Self::new(-self.x, -self.y)
    }
}

impl AddAssign for Vec2 {
    fn add_assign(&mut self, o: Self) {
        self.x += o.x;
        self.y += o.y;
    }
}

impl SubAssign for Vec2 {
    fn sub_assign(&mut self, o: Self) {
        self.x -= o.x;
        self.y -= o.y;
    }
}

/// The signed angle from `a` to `b` in radians, in `(-π, π]`, via `libm::atan2`.
#[must_use]
pub fn signed_angle(a: Vec2, b: Vec2) -> f64 {
    libm::atan2(a.cross(b), a.dot(b))
}

/// Wraps an angle in radians into `(-π, π]`.
#[must_use]
pub fn wrap_angle(mut a: f64) -> f64 {
    use core::f64::consts::{PI, TAU};
    if a > PI || a <= -PI {
        a -= TAU * libm::floor((a + PI) / TAU);
        if a <= -PI {
            a += TAU;
        }
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::PI;

    #[test]
    fn finite_only_when_both_components_are() {
        assert!(Vec2::new(1.0, -2.0).is_finite());
        assert!(!Vec2::new(f64::NAN, 0.0).is_finite());
        assert!(!Vec2::new(0.0, f64::INFINITY).is_finite());
    }

    #[test]
    fn wrap_angle_range() {
        for k in -20..=20 {
            let a = f64::from(k) * 0.7;
            let w = wrap_angle(a);
            assert!(w > -PI - 1e-12 && w <= PI + 1e-12, "{a} -> {w}");
            let back = (w - a) / (2.0 * PI);
            assert!((back - back.round()).abs() < 1e-9);
        }
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
    }

    #[test]
    fn signed_angle_quadrants() {
        let x = Vec2::new(1.0, 0.0);
        assert!((signed_angle(x, Vec2::new(0.0, 1.0)) - PI / 2.0).abs() < 1e-15);
        assert!((signed_angle(x, Vec2::new(0.0, -1.0)) + PI / 2.0).abs() < 1e-15);
        assert!((signed_angle(x, Vec2::new(-1.0, 0.0)) - PI).abs() < 1e-15);
    }
}
