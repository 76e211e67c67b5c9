//! What to render: picture size, frame rate, duration and strobe poses (their defaults and
//! limits are in `limits.rs`).

use crate::error::RenderError;
use crate::limits::{
    DEFAULT_FPS, DEFAULT_HEIGHT, DEFAULT_POSES, DEFAULT_SECONDS, DEFAULT_WIDTH, MAX_FPS, MAX_POSES,
    MAX_SECONDS, MAX_SIDE, MIN_SIDE,
};

/// Options of a rendering. Build with [`RenderOptions::default`] and the builder methods:
///
/// ```
/// use sinew_render::RenderOptions;
/// let options = RenderOptions::default().size(800, 450).fps(25).seconds(3.0);
/// assert_eq!((options.width, options.height, options.fps), (800, 450, 25));
/// assert!(options.validate().is_ok());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderOptions {
    /// Picture width, pixels, `16..=4096`. Default 640.
    pub width: u32,
    /// Picture height, pixels, `16..=4096`. Default 360.
    pub height: u32,
    /// Frames per second of simulated time, `1..=50`. Default 30. A frame is sampled every
    /// `max(1, round(physics_hz / fps))` physics steps (see [`crate::Scene`]).
    pub fps: u32,
    /// Simulated time to play, s, `(0, 3600]`. Default 5.
    pub seconds: f64,
    /// Poses drawn in a PNG or SVG strobe, `1..=100`. Default 10. Ignored by GIFs.
    pub poses: u32,
}

impl Default for RenderOptions {
    fn default() -> Self {
        Self {
            width: DEFAULT_WIDTH,
            height: DEFAULT_HEIGHT,
            fps: DEFAULT_FPS,
            seconds: DEFAULT_SECONDS,
            poses: DEFAULT_POSES,
        }
    }
}

impl RenderOptions {
    /// The defaults: 640 × 360 pixels, 30 fps, 5 s, 10 strobe poses.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Sets the picture size, pixels.
    #[must_use]
    pub fn size(mut self, width: u32, height: u32) -> Self {
        self.width = width;
        self.height = height;
        self
    }

    /// Sets the frame rate, frames per second.
    #[must_use]
    pub fn fps(mut self, fps: u32) -> Self {
        self.fps = fps;
        self
    }

    /// Sets the simulated time, s.
    #[must_use]
    pub fn seconds(mut self, seconds: f64) -> Self {
        self.seconds = seconds;
        self
    }

    /// Sets the number of strobe poses.
    #[must_use]
    pub fn poses(mut self, poses: u32) -> Self {
        self.poses = poses;
        self
    }

    /// Checks every option against its range.
    ///
    /// # Errors
    /// The first option out of range: [`RenderError::InvalidSize`], [`RenderError::InvalidFps`],
    /// [`RenderError::InvalidSeconds`] or [`RenderError::InvalidPoses`].
    pub fn validate(&self) -> Result<(), RenderError> {
        check_size(self.width, self.height)?;
        check_fps(self.fps)?;
        check_seconds(self.seconds)?;
        if !(1..=MAX_POSES).contains(&self.poses) {
            return Err(RenderError::InvalidPoses { poses: self.poses });
        }
        Ok(())
    }
}

/// Checks a picture size.
///
/// # Errors
/// [`RenderError::InvalidSize`] if a side is outside `16..=4096`.
pub fn check_size(width: u32, height: u32) -> Result<(), RenderError> {
    let ok = |s: u32| (MIN_SIDE..=MAX_SIDE).contains(&s);
    if ok(width) && ok(height) {
        Ok(())
    } else {
        Err(RenderError::InvalidSize { width, height })
    }
}

pub(crate) fn check_fps(fps: u32) -> Result<(), RenderError> {
    if (1..=MAX_FPS).contains(&fps) {
        Ok(())
    } else {
        Err(RenderError::InvalidFps { fps })
    }
}

pub(crate) fn check_seconds(seconds: f64) -> Result<(), RenderError> {
    if seconds.is_finite() && seconds > 0.0 && seconds <= MAX_SECONDS {
        Ok(())
    } else {
        Err(RenderError::InvalidSeconds { seconds })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_documented() {
        let o = RenderOptions::default();
        assert_eq!(
            (o.width, o.height, o.fps, o.seconds, o.poses),
            (640, 360, 30, 5.0, 10)
        );
        assert!(o.validate().is_ok());
    }

    #[test]
    fn out_of_range_options_are_refused() {
        let o = RenderOptions::default();
        assert_eq!(
            o.size(0, 0).validate(),
            Err(RenderError::InvalidSize {
                width: 0,
                height: 0
            })
        );
        assert!(o.size(4097, 100).validate().is_err());
        assert_eq!(o.fps(0).validate(), Err(RenderError::InvalidFps { fps: 0 }));
        assert!(o.fps(51).validate().is_err());
        assert!(o.seconds(0.0).validate().is_err());
        assert!(o.seconds(f64::NAN).validate().is_err());
        assert!(o.seconds(-1.0).validate().is_err());
        assert!(o.poses(0).validate().is_err());
        assert!(
            o.size(16, 4096)
                .fps(50)
                .seconds(3600.0)
                .poses(100)
                .validate()
                .is_ok()
        );
    }
}
