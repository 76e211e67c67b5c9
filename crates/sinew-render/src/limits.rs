//! The defaults and limits of a rendering: what the options start at and may be, and what
//! the error messages quote.

/// Default picture width, pixels.
pub const DEFAULT_WIDTH: u32 = 640;
/// Default picture height, pixels.
pub const DEFAULT_HEIGHT: u32 = 360;
/// Default frame rate, frames per second of simulated time.
pub const DEFAULT_FPS: u32 = 30;
/// Default simulated time, s.
pub const DEFAULT_SECONDS: f64 = 5.0;
/// Default number of poses in a PNG or SVG strobe.
pub const DEFAULT_POSES: u32 = 10;
/// Smallest picture side, pixels.
pub const MIN_SIDE: u32 = 16;
/// Largest picture side, pixels.
pub const MAX_SIDE: u32 = 4096;
/// Highest frame rate: a GIF frame lasts a whole number of hundredths of a second, and browsers
/// slow down frames shorter than 2/100 s.
pub const MAX_FPS: u32 = 50;
/// Longest simulated time, s (the longest evaluation `sinew evolve` allows).
pub const MAX_SECONDS: f64 = 3600.0;
/// Most frames a [`crate::Scene`] samples.
pub const MAX_FRAMES: u64 = 20_000;
/// Most poses in a strobe.
pub const MAX_POSES: u32 = 100;
