//! Binding, announcing and running the server, and stopping it on Ctrl-C or SIGTERM.

use std::future::Future;
use std::net::SocketAddr;

use sinew_store::{Store, StoreError};
use tokio::net::TcpListener;

use crate::config::ServeConfig;
use crate::error::WebError;
use crate::router;
use crate::state::AppState;

/// How long a stopping server waits for a run evolving in it to finish its generation: 120 s.
const SHUTDOWN_WAIT: std::time::Duration = std::time::Duration::from_secs(120);

/// A server bound to its address, ready to [`run`](Server::run).
#[derive(Debug)]
pub struct Server {
    listener: TcpListener,
    addr: SocketAddr,
    config: ServeConfig,
    store_note: Option<String>,
}

impl Server {
    /// Checks the store and binds `config.host:config.port` (port 0: a free port).
    ///
    /// A store path with no file (or an empty file) is accepted: the app shows an empty list
    /// with a hint until a run is recorded there, and [`banner`](Self::banner) says so.
    ///
    /// # Errors
    /// [`WebError::Store`] when the file exists but is not a readable sinew store of this
    /// version; [`WebError::Bind`] when the address cannot be bound.
    pub async fn bind(config: ServeConfig) -> Result<Server, WebError> {
        let path = config.store.clone();
        let store_note =
            match tokio::task::spawn_blocking(move || Store::open_read_only(&path)).await {
                Ok(Ok(_)) => None,
                Ok(Err(StoreError::NotFound { .. })) => Some(format!(
                    "the run store `{}` does not exist yet: runs appear as soon as \
                 `sinew evolve CREATURE.toml --store {}` starts one",
                    config.store.display(),
                    config.store.display()
                )),
                Ok(Err(StoreError::Uninitialized { .. })) => Some(format!(
                    "the run store `{}` has no runs yet: they appear as soon as one starts",
                    config.store.display()
                )),
                Ok(Err(e)) => return Err(WebError::Store(e)),
                Err(e) => return Err(WebError::Runtime(std::io::Error::other(e))),
            };
        let requested = config.addr();
        let listener = TcpListener::bind(requested)
            .await
            .map_err(|source| WebError::Bind {
                addr: requested,
                source,
            })?;
        let addr = listener.local_addr().map_err(|source| WebError::Bind {
            addr: requested,
            source,
        })?;
        Ok(Server {
            listener,
            addr,
            config,
            store_note,
        })
    }

    /// The address actually bound (with the real port when 0 was asked for).
    #[must_use]
    pub fn local_addr(&self) -> SocketAddr {
        self.addr
    }

    /// The URL of the runs page, e.g. `http://127.0.0.1:7878`.
    #[must_use]
    pub fn url(&self) -> String {
        format!("http://{}", self.addr)
    }

    /// What to tell the person at start, one line each: where it serves and whether that is
    /// local only; a warning when it is not; a note when the store does not exist yet.
    #[must_use]
    pub fn banner(&self) -> Vec<String> {
        banner(&self.config, self.addr, self.store_note.as_deref())
    }

    /// Serves until Ctrl-C (SIGINT) or SIGTERM, then finishes the requests in flight.
    ///
    /// # Errors
    /// [`WebError::Serve`] on an I/O error of the listener.
    pub async fn run(self) -> Result<(), WebError> {
        self.run_until(shutdown_signal()).await
    }

    /// Serves until `shutdown` completes, then finishes the requests in flight.
    ///
    /// # Errors
    /// [`WebError::Serve`] on an I/O error of the listener.
    pub async fn run_until(
        self,
        shutdown: impl Future<Output = ()> + Send + 'static,
    ) -> Result<(), WebError> {
        let state = if self.config.is_local() {
            AppState::new(self.config.store.clone())
        } else {
            AppState::any_host(self.config.store.clone())
        };
        let state = if self.config.allow_edit {
            state.allowing_edits(self.config.creatures.clone())
        } else {
            state.with_creatures(self.config.creatures.clone())
        };
        let jobs = state.jobs().clone();
        let served = axum::serve(self.listener, router(state))
            .with_graceful_shutdown(shutdown)
            .await
            .map_err(WebError::Serve);
        // A run evolving here finishes its generation and is marked interrupted, so nothing
        // is lost and it can be resumed.
        let stopped = tokio::task::spawn_blocking(move || jobs.shutdown(SHUTDOWN_WAIT))
            .await
            .unwrap_or_default();
        for run in stopped {
            eprintln!(
                "stopped run {run} after its current generation; continue it with \
                 `sinew evolve --resume {run} --store {}` or Resume in the browser",
                self.config.store.display()
            );
        }
        served
    }
}

/// The start-up lines for a server on `addr` configured by `config`.
fn banner(config: &ServeConfig, addr: SocketAddr, store_note: Option<&str>) -> Vec<String> {
    let url = format!("http://{addr}");
    let mut lines = Vec::new();
    if config.is_local() {
        lines.push(format!("serving {url} (local only)"));
    } else {
        lines.push(format!("serving {url} (reachable from other machines)"));
        lines.push(format!(
            "warning: {} is not a loopback address: anyone who can reach this machine on \
             port {} can read every run in `{}`, and there is no password; \
             leave out --host to serve on 127.0.0.1 only",
            addr.ip(),
            addr.port(),
            config.store.display()
        ));
    }
    lines.push(format!("showing runs from `{}`", config.store.display()));
    if config.allow_edit {
        lines.push(format!(
            "editing allowed: the browser may start, stop and resume evolutions into `{}`{}",
            config.store.display(),
            config.creatures.as_ref().map_or_else(
                || " (no --creatures folder: creatures can only be downloaded)".to_owned(),
                |d| format!(" and save creature files into `{}`", d.display())
            )
        ));
    } else {
        lines.push(
            "read-only: start with --allow-edit to save creatures and evolve from the browser"
                .to_owned(),
        );
    }
    if let Some(note) = store_note {
        lines.push(format!("note: {note}"));
    }
    lines.push("press Ctrl-C to stop".to_owned());
    lines
}

/// Completes on Ctrl-C, or on SIGTERM on Unix. If a signal cannot be watched, that one is
/// ignored (the process can still be stopped the default way).
async fn shutdown_signal() {
    let ctrl_c = async {
        if tokio::signal::ctrl_c().await.is_err() {
            std::future::pending::<()>().await;
        }
    };
    #[cfg(unix)]
    let terminate = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut signal) => {
                signal.recv().await;
            }
            Err(_) => std::future::pending::<()>().await,
        }
    };
    #[cfg(not(unix))]
    let terminate = std::future::pending::<()>();
    tokio::select! {
        () = ctrl_c => {}
        () = terminate => {}
    }
}

/// Runs the web app until Ctrl-C or SIGTERM, on a runtime of its own (blocking).
///
/// Prints the [`Server::banner`] to stderr once listening, so the first line names the URL:
/// `serving http://127.0.0.1:7878 (local only)`.
///
/// # Errors
/// Any [`WebError`]: a bad store file, an address that cannot be bound, a runtime failure.
pub fn serve(config: ServeConfig) -> Result<(), WebError> {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .map_err(WebError::Runtime)?;
    runtime.block_on(async move {
        let server = Server::bind(config).await?;
        for line in server.banner() {
            eprintln!("{line}");
        }
        server.run().await
    })
}

#[cfg(test)]
mod tests {
    use std::net::{IpAddr, Ipv4Addr};

    use super::*;

    #[test]
    fn the_banner_says_local_only_or_warns() {
        let local = ServeConfig::default();
        let lines = banner(&local, "127.0.0.1:7878".parse().expect("addr"), None);
        assert_eq!(lines[0], "serving http://127.0.0.1:7878 (local only)");
        assert!(lines.iter().all(|l| !l.starts_with("warning")), "{lines:?}");

        let open = ServeConfig {
            host: IpAddr::V4(Ipv4Addr::UNSPECIFIED),
            ..ServeConfig::default()
        };
        let lines = banner(
            &open,
            "0.0.0.0:7878".parse().expect("addr"),
            Some("no store yet"),
        );
        assert!(!lines[0].contains("local only"), "{lines:?}");
        assert!(
            lines[1].starts_with("warning: 0.0.0.0 is not a loopback address"),
            "{lines:?}"
        );
        assert!(lines.iter().any(|l| l == "note: no store yet"), "{lines:?}");
    }
}
