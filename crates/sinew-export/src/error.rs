//! Why an export failed.

/// Why an animation could not be recorded or written.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// An option is out of range.
    #[error("{0}")]
    Options(String),
    /// `--cycle` needs a program that loops.
    #[error(
        "--cycle needs a looped program (a walk or a climb), but this program plays once; export it without --cycle"
    )]
    NotLooped,
    /// The playback is too short to find a steady cycle.
    #[error(
        "no cycle found: the steady state (the second half of the {played} s played) must hold at least one program period of the looped program, about {needed} s in all; give more --seconds"
    )]
    NoCycle {
        /// Seconds needed, at least.
        needed: f64,
        /// Seconds played.
        played: f64,
    },
    /// `--cycle` found only a body standing still: the looped program has
    /// stopped moving the body, so its steady "cycle" is no walk cycle.
    #[error(
        "the cycle stands still: its centre of mass moves {moved:.4} m in its {period:.3} s, less than 1 % of the body's size ({size:.3} m) per second; the body stands still from t = {still_from:.3} s of the {played:.3} s played"
    )]
    StandsStill {
        /// When the body stopped, s from the start of the playback: the
        /// earliest time after which its centre of mass stays within 5 % of
        /// the body's size (plus the cycle's own sway) of where it ends.
        still_from: f64,
        /// How far the centre of mass moves over the cycle, m.
        moved: f64,
        /// The cycle's length, s.
        period: f64,
        /// The body's size, m (the larger side of its rest pose's bounding box).
        size: f64,
        /// Seconds played.
        played: f64,
    },
    /// The animation could not be encoded.
    #[error("could not encode the animation: {0}")]
    Encode(String),
}
