//! The server's shared state: which store to read, whether it may write, and how requests
//! reach it.
//!
//! The store is opened read-only afresh for every request, on a blocking thread: a request
//! always sees every generation committed so far by any process, and a store that appears after
//! the server started is picked up. Only the evolution queue ([`Jobs`](crate::jobs)) writes to
//! it, and only on a server started with `--allow-edit`.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use sinew_store::{Store, StoreError};

use crate::error::ApiError;
use crate::jobs::Jobs;

/// What every request handler shares: the store path and the host check.
#[derive(Clone, Debug)]
pub struct AppState {
    inner: Arc<Inner>,
}

#[derive(Debug)]
struct Inner {
    store: PathBuf,
    loopback_only: bool,
    allow_edit: bool,
    creatures: Option<PathBuf>,
    jobs: Jobs,
}

/// Whether the store can be read right now, and if not, what to tell the person.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum StoreState {
    /// The store exists and holds sinew's schema.
    Ready,
    /// There is no file at the store path yet.
    Missing,
    /// The file exists but holds no schema yet (being created right now, or empty).
    Empty,
}

impl StoreState {
    pub(crate) fn as_str(self) -> &'static str {
        match self {
            Self::Ready => "ready",
            Self::Missing => "missing",
            Self::Empty => "empty",
        }
    }
}

impl AppState {
    /// State for a server showing the store at `store`, answering only requests addressed to a
    /// loopback host name (`localhost`, `127.0.0.1`, `[::1]`), as a loopback server should.
    #[must_use]
    pub fn new(store: impl Into<PathBuf>) -> Self {
        Self::build(store.into(), true, false, None)
    }

    fn build(
        store: PathBuf,
        loopback_only: bool,
        allow_edit: bool,
        creatures: Option<PathBuf>,
    ) -> Self {
        Self {
            inner: Arc::new(Inner {
                jobs: Jobs::new(store.clone()),
                store,
                loopback_only,
                allow_edit,
                creatures,
            }),
        }
    }

    /// The same state, allowed to write (`sinew serve --allow-edit`): to save creature files
    /// into `creatures` (if given) and to start, stop and resume evolutions into the store.
    #[must_use]
    pub fn allowing_edits(self, creatures: Option<PathBuf>) -> Self {
        Self::build(
            self.inner.store.clone(),
            self.inner.loopback_only,
            true,
            creatures,
        )
    }

    /// The same state with a creatures folder to open files from (and save into, if edits are
    /// allowed).
    #[must_use]
    pub fn with_creatures(self, creatures: Option<PathBuf>) -> Self {
        Self::build(
            self.inner.store.clone(),
            self.inner.loopback_only,
            self.inner.allow_edit,
            creatures,
        )
    }

    /// `true` when the server may write (started with `--allow-edit`).
    #[must_use]
    pub fn allow_edit(&self) -> bool {
        self.inner.allow_edit
    }

    /// The folder creature files are opened from and saved into (`--creatures`), if any.
    #[must_use]
    pub fn creatures_dir(&self) -> Option<&Path> {
        self.inner.creatures.as_deref()
    }

    /// The evolution queue.
    pub(crate) fn jobs(&self) -> &Jobs {
        &self.inner.jobs
    }

    /// The same, but answering requests addressed to any host name: for a server listening on
    /// a non-loopback address, which other machines reach by its name or address.
    #[must_use]
    pub fn any_host(store: impl Into<PathBuf>) -> Self {
        Self::build(store.into(), false, false, None)
    }

    /// The store file this server shows.
    #[must_use]
    pub fn store_path(&self) -> &Path {
        &self.inner.store
    }

    /// `true` when requests must name a loopback host.
    #[must_use]
    pub fn loopback_only(&self) -> bool {
        self.inner.loopback_only
    }

    /// Opens the store read-only on a blocking thread and runs `f` with it.
    ///
    /// A missing or empty store is [`ApiError::not_found`] (through `From<StoreError>`).
    pub(crate) async fn with_store<T, F>(&self, f: F) -> Result<T, ApiError>
    where
        T: Send + 'static,
        F: FnOnce(&Store) -> Result<T, ApiError> + Send + 'static,
    {
        let path = self.inner.store.clone();
        blocking(move || {
            let store = Store::open_read_only(&path)?;
            f(&store)
        })
        .await
    }

    /// Like [`with_store`](Self::with_store), but a missing or empty store is not an error: `f`
    /// gets `None` and the state says which it was.
    pub(crate) async fn with_optional_store<T, F>(&self, f: F) -> Result<(StoreState, T), ApiError>
    where
        T: Send + 'static,
        F: FnOnce(Option<&Store>) -> Result<T, ApiError> + Send + 'static,
    {
        let path = self.inner.store.clone();
        blocking(move || match Store::open_read_only(&path) {
            Ok(store) => Ok((StoreState::Ready, f(Some(&store))?)),
            Err(StoreError::NotFound { .. }) => Ok((StoreState::Missing, f(None)?)),
            Err(StoreError::Uninitialized { .. }) => Ok((StoreState::Empty, f(None)?)),
            Err(e) => Err(e.into()),
        })
        .await
    }
}

/// Runs CPU- or disk-bound work off the async threads.
pub(crate) async fn blocking<T, F>(f: F) -> Result<T, ApiError>
where
    T: Send + 'static,
    F: FnOnce() -> Result<T, ApiError> + Send + 'static,
{
    tokio::task::spawn_blocking(f).await.map_err(|e| {
        ApiError::internal(format!("the request's worker stopped unexpectedly: {e}"))
    })?
}
