//! The errors of rendering: bad options (the caller's input) and encoder failures.

use thiserror::Error;

use crate::limits::{MAX_FPS, MAX_FRAMES, MAX_POSES, MAX_SECONDS, MAX_SIDE, MIN_SIDE};

/// Everything that can go wrong making a picture.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum RenderError {
    /// The picture size is out of range.
    #[error(
        "picture size {width}x{height} is out of range: width and height must each be \
         {MIN_SIDE} to {MAX_SIDE} pixels (for example 640x360)"
    )]
    InvalidSize {
        /// Requested width, pixels.
        width: u32,
        /// Requested height, pixels.
        height: u32,
    },
    /// The frame rate is out of range.
    #[error(
        "frame rate {fps} fps is out of range: it must be 1 to {MAX_FPS} (GIF frame delays are \
         whole hundredths of a second; for example 30)"
    )]
    InvalidFps {
        /// Requested frames per second.
        fps: u32,
    },
    /// The duration is not a number in range.
    #[error(
        "duration {seconds} s is out of range: it must be greater than 0 and at most {MAX_SECONDS} s"
    )]
    InvalidSeconds {
        /// Requested simulated time, s.
        seconds: f64,
    },
    /// The strobe pose count is out of range.
    #[error(
        "strobe pose count {poses} is out of range: it must be 1 to {MAX_POSES} (for example 10)"
    )]
    InvalidPoses {
        /// Requested number of poses.
        poses: u32,
    },
    /// The options would need too many frames.
    #[error(
        "{frames} frames is too many: at most {MAX_FRAMES} frames are sampled; \
         lower the frame rate or the duration"
    )]
    TooManyFrames {
        /// Frames the options would sample.
        frames: u64,
    },
    /// The GIF or PNG encoder failed (this is not the caller's fault).
    #[error("the encoder failed writing {format}: {message}")]
    Encode {
        /// `GIF` or `PNG`.
        format: &'static str,
        /// The encoder's message.
        message: String,
    },
}

impl RenderError {
    /// `true` when the caller's options are at fault (bad input), `false` for encoder failures.
    #[must_use]
    pub fn is_invalid_input(&self) -> bool {
        !matches!(self, Self::Encode { .. })
    }
}
