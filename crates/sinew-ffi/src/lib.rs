//! libsinew: a C ABI that plays a sinew creature and its program live
//! inside a game's own loop, deterministically (`include/sinew.h`).
//!
//! A game loads a creature (TOML) and a program (JSON or op-codes), makes
//! a player, and calls [`sinew_player_tick`] once per frame with the
//! frame's duration. The player runs the paper's fixed-frequency loop
//! (fixed physics steps and op-code ticks from an accumulator, as
//! `sinew_core::GameTick`), so the motion is the same bits at any frame
//! rate: after the same total time, the same steps have run. Positions and
//! bone transforms are copied into caller buffers.
//!
//! Errors come back as a [`SinewStatus`] code, and the message (what, where,
//! how to fix) from [`sinew_last_error`]. Nothing panics across the
//! boundary: every entry point catches panics and reports
//! [`SinewStatus::Panic`]; null pointers are detected and reported.
//!
//! The unsafe code (raw pointers from C) is confined to `api.rs`.

mod api;
mod error;

pub use api::*;
pub use error::SinewStatus;
