//! The crash-safe SQLite run store of sinew: runs, their histories, and their checkpoints.
//!
//! A store is one SQLite file (by default [`DEFAULT_STORE_PATH`], or `--store PATH`) marked with
//! sinew's [`APPLICATION_ID`] and a schema version ([`SCHEMA_VERSION`], in `user_version`).
//! [`Store::open`] creates it if missing, migrates an older schema forward, and refuses (without
//! touching them) files that are not sinew stores and stores written by a newer sinew.
//!
//! A run records its settings, creature file text and hash, seed, sinew version and status; then,
//! for every generation, its statistics and best program, written in one transaction together
//! with the run's single checkpoint (population and RNG state, as opaque bytes). The file is in
//! WAL mode, so a crash loses at most the generation in flight, and readers
//! ([`Store::open_read_only`], e.g. a web server polling [`Store::latest_change`]) can read
//! while another process writes.
//!
//! The store knows nothing of programs or physics: settings and programs are JSON text and
//! checkpoints are bytes, all chosen by the caller.
#![warn(missing_docs)]

mod error;
mod schema;
mod store;
mod types;

pub use error::StoreError;
pub use schema::{APPLICATION_ID, SCHEMA_VERSION};
pub use store::{BUSY_TIMEOUT, DEFAULT_STORE_PATH, HISTORY_CSV_HEADER, Store};
pub use types::{
    Checkpoint, Distribution, GenerationRecord, GenerationStats, NewRun, ParseRunIdError,
    ParseRunStatusError, RunDetail, RunId, RunStatus, RunSummary,
};
