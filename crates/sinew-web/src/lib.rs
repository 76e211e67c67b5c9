//! The local sinew web app behind `sinew serve`: the runs of a store, live fitness charts,
//! replays of any generation's best program, and creatures drawn with their parts named.
//!
//! - [`serve`]: run the app until Ctrl-C, on a runtime of its own (what `sinew serve` calls);
//!   [`Server`] to bind, announce and run it step by step (e.g. on port 0 in tests).
//! - [`router`]: the whole app as an [`axum::Router`], to drive without a socket.
//! - The run page's statistics (percentile bands, a histogram per generation, program length,
//!   the motion measures of each generation's best) come from sinew-evolve's statistics, the
//!   ones `sinew plot` draws.
//! - The JSON API is documented in `docs/web.md`; replays are computed by sinew-core's
//!   deterministic [`Playback`](sinew_core::Playback) ([`replay()`]), so the browser draws
//!   exactly the states `sinew run` computes.
//!
//! Safety: the server listens on `127.0.0.1` unless told otherwise, opens the store
//! read-only, serves files only from a table embedded in the binary, and, on loopback,
//! answers only requests addressed to a loopback host name. Bad ids and query parameters
//! get 400 and unknown ones 404, always with a JSON body `{"error": "..."}`.
//!
//! ```
//! // The whole app for a store (which need not exist yet), ready for `axum::serve`.
//! let app: axum::Router = sinew_web::router(sinew_web::AppState::new("sinew.db"));
//! # let _ = app;
//! ```
#![warn(missing_docs)]

mod api;
mod assets;
mod config;
mod creature;
mod document;
mod editor;
mod error;
mod evolve;
mod jobs;
mod path;
mod replay;
mod respond;
mod run_stats_api;
mod server;
mod state;
mod write;

use axum::Router;

pub use config::{DEFAULT_HOST, DEFAULT_PORT, ServeConfig, parse_host};
pub use editor::{DEFAULT_DROP_SECONDS, MAX_DROP_SECONDS};
pub use error::{ApiError, WebError};
pub use replay::{
    DEFAULT_FPS, Frame, FrameClaw, FrameMuscle, MAX_FPS, MAX_SECONDS, MAX_STEPS, Replay,
    ReplayLimitError, ReplaySummary, replay,
};
pub use server::{Server, serve};
pub use state::AppState;
pub use write::MAX_BODY_BYTES;

/// The whole app: pages, static files and the JSON API, reading the store `state` names.
pub fn router(state: AppState) -> Router {
    Router::new()
        .merge(assets::routes())
        .merge(api::routes())
        .merge(run_stats_api::routes())
        .merge(editor::routes())
        .merge(evolve::routes())
        .layer(axum::extract::DefaultBodyLimit::max(MAX_BODY_BYTES))
        .fallback(assets::fallback)
        .method_not_allowed_fallback(assets::method_not_allowed)
        .layer(axum::middleware::from_fn_with_state(
            state.clone(),
            assets::guard,
        ))
        .with_state(state)
}
