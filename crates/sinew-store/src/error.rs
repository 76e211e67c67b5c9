//! The errors of the run store: each says what went wrong, in which file, and how to fix it.

use std::path::PathBuf;

use thiserror::Error;

use crate::types::RunId;

/// Everything that can go wrong opening, reading or writing a run store.
#[derive(Debug, Error)]
pub enum StoreError {
    /// The file exists but is not a sinew run store; it was left untouched.
    #[error(
        "`{path}` is not a sinew run store ({reason}); it was left untouched; \
         pass --store to choose another file"
    )]
    NotAStore {
        /// The file.
        path: PathBuf,
        /// Why it is not a store.
        reason: String,
    },

    /// The store was written by a newer sinew (its schema version is newer); it was left untouched.
    #[error(
        "run store `{path}` has schema version {found}, but this sinew supports versions up to \
         {supported}: it was written by a newer sinew and was left untouched; upgrade sinew, \
         or pass --store to choose another file"
    )]
    TooNew {
        /// The file.
        path: PathBuf,
        /// The schema version found in the file.
        found: u32,
        /// The newest schema version this build understands.
        supported: u32,
    },

    /// A read-only open found a store with an older schema, which only a read-write open upgrades.
    #[error(
        "run store `{path}` has schema version {found} and must be upgraded to version \
         {supported} before it can be read; open it once with a sinew command that writes \
         (such as `sinew evolve --store {path}`) to upgrade it"
    )]
    NeedsUpgrade {
        /// The file.
        path: PathBuf,
        /// The schema version found in the file.
        found: u32,
        /// The schema version this build needs.
        supported: u32,
    },

    /// A read-only open found no store file.
    #[error(
        "run store `{path}` does not exist; start a run with `sinew evolve` to create it, \
         or pass --store to choose another file"
    )]
    NotFound {
        /// The file that was looked for.
        path: PathBuf,
    },

    /// A read-only open found a file with no sinew schema yet (empty, or being created right now).
    #[error(
        "run store `{path}` is empty: no sinew run has been recorded in it yet; start one with \
         `sinew evolve --store {path}`"
    )]
    Uninitialized {
        /// The file.
        path: PathBuf,
    },

    /// A write was asked of a store opened with [`Store::open_read_only`](crate::Store::open_read_only).
    #[error(
        "run store `{path}` was opened read-only and cannot be changed; open it with `Store::open` to write"
    )]
    ReadOnly {
        /// The file.
        path: PathBuf,
    },

    /// The run id is not in the store.
    #[error(
        "run store `{path}` has no run {run_id}; run `sinew runs list` to see the runs it holds"
    )]
    UnknownRun {
        /// The file.
        path: PathBuf,
        /// The id that was asked for.
        run_id: RunId,
    },

    /// The run has no such generation recorded.
    #[error(
        "run {run_id} in `{path}` has no generation {generation}; {}; \
         run `sinew runs show --run {run_id}` to see its history",
        describe_range(*.available)
    )]
    UnknownGeneration {
        /// The file.
        path: PathBuf,
        /// The run.
        run_id: RunId,
        /// The generation that was asked for.
        generation: u32,
        /// The first and last recorded generation, or `None` if none is recorded yet.
        available: Option<(u32, u32)>,
    },

    /// A generation record or checkpoint was refused before anything was written.
    #[error("cannot record generation {generation} of run {run_id} in `{path}`: {reason}")]
    InvalidRecord {
        /// The file.
        path: PathBuf,
        /// The run.
        run_id: RunId,
        /// The generation of the record.
        generation: u32,
        /// What is wrong and how to fix it.
        reason: String,
    },

    /// A value read from the store is not what sinew writes (the file was edited or damaged).
    #[error(
        "run store `{path}` is damaged: {what}; restore it from a backup, \
         or pass --store to start a new store"
    )]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// What was wrong.
        what: String,
    },

    /// SQLite would not put the store in WAL mode, which sharing it between processes needs.
    #[error(
        "could not switch run store `{path}` to WAL journal mode (SQLite kept mode `{mode}`); \
         keep the store on a local file system, or pass --store to choose another file"
    )]
    WalUnavailable {
        /// The file.
        path: PathBuf,
        /// The journal mode SQLite reported instead.
        mode: String,
    },

    /// The file could not be inspected (permissions, a directory, an I/O error).
    #[error(
        "could not read run store `{path}`: {source}; check the path and its permissions, \
         or pass --store to choose another file"
    )]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },

    /// SQLite reported an error.
    #[error(
        "could not {action} run store `{path}`: {source}; if another sinew holds it for long, \
         wait for it and retry; otherwise check the file's permissions and free disk space, \
         or pass --store to choose another file"
    )]
    Sqlite {
        /// The file.
        path: PathBuf,
        /// What was being done, as a verb phrase (`open`, `read`, `write to`).
        action: &'static str,
        /// The underlying error.
        source: rusqlite::Error,
    },
}

impl StoreError {
    /// `true` for SQLite's "database is busy" or "locked": another connection held the
    /// lock longer than the wait allowed, and trying again may succeed.
    pub(crate) fn is_busy(&self) -> bool {
        matches!(
            self,
            StoreError::Sqlite {
                source: rusqlite::Error::SqliteFailure(e, _),
                ..
            } if matches!(
                e.code,
                rusqlite::ErrorCode::DatabaseBusy | rusqlite::ErrorCode::DatabaseLocked
            )
        )
    }
}

/// Describes the range of recorded generations for [`StoreError::UnknownGeneration`].
fn describe_range(available: Option<(u32, u32)>) -> String {
    match available {
        Some((first, last)) if first == last => format!("only generation {first} is recorded"),
        Some((first, last)) => format!("generations {first} to {last} are recorded"),
        None => "no generation is recorded yet".to_owned(),
    }
}
