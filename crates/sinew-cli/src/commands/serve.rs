//! `sinew serve`: the local web app (crate sinew-web) on 127.0.0.1 unless told otherwise.

use std::path::Path;

use sinew_web::{ServeConfig, WebError};

use crate::error::{CliError, CliResult};

/// Serves the runs of `store` at `host:port` until Ctrl-C; with `allow_edit`, the browser may
/// save creatures into `creatures` and evolve into `store`.
pub fn run(
    store: &Path,
    host: &str,
    port: u16,
    allow_edit: bool,
    creatures: Option<&Path>,
) -> CliResult {
    let host = sinew_web::parse_host(host).map_err(web_error)?;
    if let Some(dir) = creatures {
        if allow_edit && !dir.exists() {
            std::fs::create_dir_all(dir).map_err(|e| {
                CliError::input(
                    format!(
                        "cannot create the creatures folder `{}`: {e}",
                        dir.display()
                    ),
                    Some("give --creatures a folder you may write to".to_owned()),
                )
            })?;
        }
        if !dir.is_dir() {
            return Err(CliError::input(
                format!("--creatures `{}` is not a folder", dir.display()),
                Some(
                    "give an existing folder of creature files, or add --allow-edit to create it"
                        .to_owned(),
                ),
            ));
        }
    }
    let config = ServeConfig {
        store: store.to_owned(),
        host,
        port,
        allow_edit,
        creatures: creatures.map(Path::to_owned),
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
