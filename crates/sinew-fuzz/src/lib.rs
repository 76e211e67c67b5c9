//! The fuzz targets of sinew: for any bytes, what must hold. Each target panics (and so a
//! fuzzer reports a crash) only when a promise is broken: a reader that panics instead of
//! returning its typed error, an error with no message or a place outside the input, a value
//! that does not survive its own round trip, or a simulation that reports NaN or infinity
//! without flagging itself unstable.
//!
//! The AFL++ harness in `fuzz/` (`scripts/fuzz TARGET SECONDS`) calls these on the inputs it
//! breeds; `tests/regressions.rs` calls them on the seed corpus and on every input that once
//! broke one (`tests/regressions/TARGET/`), so a crash found once is checked forever.
#![warn(missing_docs)]

mod bytes;
mod play;
mod readers;

pub use play::{playback, playback_creature};
pub use readers::{creature, program, settings, store, terrain};

/// A fuzz target: panics when a promise is broken for these bytes.
pub type Target = fn(&[u8]);

/// Every target by name, as `scripts/fuzz` and the regression tests know them.
pub const TARGETS: &[(&str, Target)] = &[
    ("creature", creature),
    ("terrain", terrain),
    ("program", program),
    ("settings", settings),
    ("store", store),
    ("playback", playback),
];

/// The target called `name`, if there is one.
#[must_use]
pub fn target(name: &str) -> Option<Target> {
    TARGETS.iter().find(|(n, _)| *n == name).map(|(_, f)| *f)
}
