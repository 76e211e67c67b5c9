//! Errors: [`WebError`] for starting and running the server, [`ApiError`] for one request.

use std::net::SocketAddr;

use axum::Json;
use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use serde::Serialize;
use sinew_store::StoreError;
use thiserror::Error;

/// Why the server could not start or stopped with an error.
#[derive(Debug, Error)]
pub enum WebError {
    /// `--host` is not an IP address or `localhost`.
    #[error(
        "`{host}` is not an address to listen on: give an IP address such as `127.0.0.1` \
         (this machine only, the default), `::1`, or `0.0.0.0` (every network interface), \
         or `localhost`"
    )]
    BadHost {
        /// The text that was given.
        host: String,
    },

    /// The store file exists but cannot be shown (not a store, too new, needs an upgrade, unreadable).
    #[error("{0}")]
    Store(#[source] StoreError),

    /// The address could not be bound (port in use, no permission, address not on this machine).
    #[error(
        "could not listen on {addr}: {source}; if another program (perhaps another `sinew serve`) \
         uses port {port}, pass --port to choose another, or --port 0 to let the system pick a free one",
        port = addr.port()
    )]
    Bind {
        /// The address asked for.
        addr: SocketAddr,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },

    /// The asynchronous runtime could not be started.
    #[error("could not start the web server's runtime: {0}")]
    Runtime(#[source] std::io::Error),

    /// The server stopped on an I/O error while serving.
    #[error("the web server stopped: {0}")]
    Serve(#[source] std::io::Error),
}

/// The error answer to one request: an HTTP status and a JSON body `{"error": "..."}`.
///
/// Every failure of a request becomes one of these, never a panic: 400 for malformed ids or
/// query parameters, 404 for unknown runs, generations and paths, 500 for a damaged store or a
/// stored creature or program this build cannot read, 503 while the store is busy or unusable.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ApiError {
    /// The HTTP status.
    pub status: StatusCode,
    /// What went wrong and how to fix it, in one sentence for people.
    pub message: String,
    /// Every problem of a creature that was refused (422), as the check endpoint lists them;
    /// sent as `problems` beside `error`. Empty otherwise.
    pub problems: Vec<serde_json::Value>,
}

#[derive(Serialize)]
struct ErrorBody<'a> {
    error: &'a str,
    #[serde(skip_serializing_if = "<[_]>::is_empty")]
    problems: &'a [serde_json::Value],
}

impl ApiError {
    /// An error answer with this status.
    pub fn with_status(status: StatusCode, message: impl Into<String>) -> Self {
        Self {
            status,
            message: message.into(),
            problems: Vec::new(),
        }
    }

    /// A 400 Bad Request.
    pub fn bad_request(message: impl Into<String>) -> Self {
        Self::with_status(StatusCode::BAD_REQUEST, message)
    }

    /// A 403 Forbidden (a read-only server, a cross-origin write, a file outside the folder).
    pub fn forbidden(message: impl Into<String>) -> Self {
        Self::with_status(StatusCode::FORBIDDEN, message)
    }

    /// A 404 Not Found.
    pub fn not_found(message: impl Into<String>) -> Self {
        Self::with_status(StatusCode::NOT_FOUND, message)
    }

    /// A 500 Internal Server Error.
    pub fn internal(message: impl Into<String>) -> Self {
        Self::with_status(StatusCode::INTERNAL_SERVER_ERROR, message)
    }

    /// A 503 Service Unavailable (the store is busy or cannot be read right now).
    pub fn unavailable(message: impl Into<String>) -> Self {
        Self::with_status(StatusCode::SERVICE_UNAVAILABLE, message)
    }
}

impl From<StoreError> for ApiError {
    fn from(e: StoreError) -> Self {
        let message = e.to_string();
        match e {
            StoreError::UnknownRun { .. }
            | StoreError::UnknownGeneration { .. }
            | StoreError::NotFound { .. }
            | StoreError::Uninitialized { .. } => Self::not_found(message),
            StoreError::Corrupt { .. } | StoreError::InvalidRecord { .. } => {
                Self::internal(message)
            }
            _ => Self::unavailable(message),
        }
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let mut response = (
            self.status,
            Json(ErrorBody {
                error: &self.message,
                problems: &self.problems,
            }),
        )
            .into_response();
        crate::respond::no_store(&mut response);
        response
    }
}
