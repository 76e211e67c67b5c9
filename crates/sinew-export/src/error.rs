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
    /// The animation could not be encoded.
    #[error("could not encode the animation: {0}")]
    Encode(String),
}
