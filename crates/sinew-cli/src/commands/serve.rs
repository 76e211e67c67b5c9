//! `sinew serve`: the local web app (crate sinew-web) on 127.0.0.1 unless told otherwise.

use std::path::Path;

use sinew_web::{ServeConfig, WebError};

use crate::error::{CliError, CliResult};

/// Serves the runs of `store` at `host:port` until Ctrl-C.
pub fn run(store: &Path, host: &str, port: u16) -> CliResult {
    let host = sinew_web::parse_host(host).map_err(web_error)?;
    let config = ServeConfig {
        store: store.to_owned(),
        host,
        port,
    };
    sinew_web::serve(config).map_err(web_error)
}

/// Bad input (host, store file) exits 2; a port that cannot be bound or a server failure exits 1.
fn web_error(e: WebError) -> CliError {
    match e {
        WebError::BadHost { .. } | WebError::Store(_) => CliError::input(e.to_string(), None),
        other => CliError::failure(other.to_string()),
    }
}
