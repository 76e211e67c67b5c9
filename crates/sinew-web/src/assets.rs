//! The pages and static files, embedded in the binary, and the headers every response carries.
//!
//! Files are served only from the table [`ASSETS`], looked up by exact name: no request path
//! is ever turned into a file system path, so nothing outside the table can be read.

use axum::extract::rejection::PathRejection;
use axum::extract::{Path, Request, State};
use axum::http::{HeaderMap, HeaderValue, StatusCode, header};
use axum::middleware::Next;
use axum::response::{Html, IntoResponse, Response};
use axum::routing::get;
use axum::{Json, Router};
use serde::Serialize;

use crate::config::is_loopback_host_header;
use crate::error::ApiError;
use crate::path::parse_run_id;
use crate::respond::no_store;
use crate::state::AppState;

/// One embedded file.
struct Asset {
    /// The name under `/static/`.
    name: &'static str,
    /// Its `Content-Type`.
    content_type: &'static str,
    /// Its bytes.
    body: &'static [u8],
}

/// Every file served under `/static/`.
const ASSETS: &[Asset] = &[
    Asset {
        name: "app.css",
        content_type: "text/css; charset=utf-8",
        body: include_bytes!("../assets/app.css"),
    },
    Asset {
        name: "common.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_bytes!("../assets/common.js"),
    },
    Asset {
        name: "chart.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_bytes!("../assets/chart.js"),
    },
    Asset {
        name: "scene.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_bytes!("../assets/scene.js"),
    },
    Asset {
        name: "runs.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_bytes!("../assets/runs.js"),
    },
    Asset {
        name: "stats.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_bytes!("../assets/stats.js"),
    },
    Asset {
        name: "run.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_bytes!("../assets/run.js"),
    },
    Asset {
        name: "creature.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_bytes!("../assets/creature.js"),
    },
    Asset {
        name: "evolve.css",
        content_type: "text/css; charset=utf-8",
        body: include_bytes!("../assets/evolve.css"),
    },
    Asset {
        name: "editor.css",
        content_type: "text/css; charset=utf-8",
        body: include_bytes!("../assets/editor.css"),
    },
    Asset {
        name: "editor.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_bytes!("../assets/editor.js"),
    },
    Asset {
        name: "editor-canvas.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_bytes!("../assets/editor-canvas.js"),
    },
    Asset {
        name: "editor-model.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_bytes!("../assets/editor-model.js"),
    },
    Asset {
        name: "editor-panels.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_bytes!("../assets/editor-panels.js"),
    },
    Asset {
        name: "evolve.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_bytes!("../assets/evolve.js"),
    },
    Asset {
        name: "run-control.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_bytes!("../assets/run-control.js"),
    },
    Asset {
        name: "favicon.svg",
        content_type: "image/svg+xml",
        body: include_bytes!("../assets/favicon.svg"),
    },
];

/// The runs page.
const INDEX_HTML: &str = include_str!("../assets/index.html");
/// The run page: chart, settings, replay viewer.
const RUN_HTML: &str = include_str!("../assets/run.html");
/// The creature page.
const CREATURE_HTML: &str = include_str!("../assets/creature.html");
/// The creature editor.
const EDITOR_HTML: &str = include_str!("../assets/editor.html");
/// The evolve page: a form for a new run, and the server's queue of runs.
const EVOLVE_HTML: &str = include_str!("../assets/evolve.html");

/// The Content-Security-Policy of every page: only this server's own scripts, styles and
/// images run, nothing is framed, and no data goes anywhere else.
const CSP: &str = "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' data: blob:; \
                   connect-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'";

/// The page and static-file routes.
pub(crate) fn routes() -> Router<AppState> {
    Router::new()
        .route("/", get(index))
        .route("/runs/{id}", get(run_page))
        .route("/runs/{id}/creature", get(creature_page))
        .route("/editor", get(editor_page))
        .route("/evolve", get(evolve_page))
        .route("/static/{name}", get(static_file))
}

async fn index() -> Response {
    page(StatusCode::OK, INDEX_HTML)
}

async fn editor_page() -> Response {
    page(StatusCode::OK, EDITOR_HTML)
}

async fn evolve_page() -> Response {
    page(StatusCode::OK, EVOLVE_HTML)
}

async fn run_page(
    State(state): State<AppState>,
    id: Result<Path<String>, PathRejection>,
) -> Response {
    checked_page(&state, id, RUN_HTML).await
}

async fn creature_page(
    State(state): State<AppState>,
    id: Result<Path<String>, PathRejection>,
) -> Response {
    checked_page(&state, id, CREATURE_HTML).await
}

/// Serves `html` if the path names a run in the store, else an error page (400 or 404).
async fn checked_page(
    state: &AppState,
    id: Result<Path<String>, PathRejection>,
    html: &'static str,
) -> Response {
    let run_id = match id.map_err(|e| ApiError::bad_request(e.body_text())) {
        Ok(Path(text)) => parse_run_id(&text),
        Err(e) => Err(e),
    };
    let found = match run_id {
        Ok(run_id) => state.with_store(move |s| Ok(s.run(run_id)?)).await,
        Err(e) => Err(e),
    };
    match found {
        Ok(_) => page(StatusCode::OK, html),
        Err(e) => error_page(&e),
    }
}

async fn static_file(name: Result<Path<String>, PathRejection>) -> Response {
    let Ok(Path(name)) = name else {
        return not_found_json();
    };
    match ASSETS.iter().find(|a| a.name == name) {
        Some(asset) => {
            let mut response = (
                [(
                    header::CONTENT_TYPE,
                    HeaderValue::from_static(asset.content_type),
                )],
                asset.body,
            )
                .into_response();
            response
                .headers_mut()
                .insert(header::CACHE_CONTROL, HeaderValue::from_static("no-cache"));
            response
        }
        None => not_found_json(),
    }
}

fn not_found_json() -> Response {
    ApiError::not_found("no such file").into_response()
}

/// Anything no route matches: 404, as a small page for browsers and as JSON otherwise.
pub(crate) async fn fallback(headers: HeaderMap) -> Response {
    let e = ApiError::not_found(
        "nothing here: the pages are `/`, `/runs/ID`, `/runs/ID/creature`, `/editor` and \
         `/evolve`, \
         and the API is under `/api/` (see docs/web.md)",
    );
    if wants_html(&headers) {
        error_page(&e)
    } else {
        e.into_response()
    }
}

/// A method other than GET or HEAD: 405, with a JSON error.
pub(crate) async fn method_not_allowed() -> Response {
    let mut response = ApiError::with_status(
        StatusCode::METHOD_NOT_ALLOWED,
        "this method is not allowed here: pages and reads are GET, and the editor's and \
         evolutions' requests are POST with a JSON body (see docs/web.md)",
    )
    .into_response();
    response
        .headers_mut()
        .insert(header::ALLOW, HeaderValue::from_static("GET, HEAD, POST"));
    response
}

fn wants_html(headers: &HeaderMap) -> bool {
    headers
        .get(header::ACCEPT)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|v| v.contains("text/html"))
}

fn page(status: StatusCode, html: &'static str) -> Response {
    let mut response = (status, Html(html)).into_response();
    response
        .headers_mut()
        .insert(header::CACHE_CONTROL, HeaderValue::from_static("no-cache"));
    response
}

/// A self-contained error page (no scripts) naming the problem.
fn error_page(e: &ApiError) -> Response {
    let title = match e.status {
        StatusCode::NOT_FOUND => "Not found",
        StatusCode::BAD_REQUEST => "Bad request",
        _ => "Something went wrong",
    };
    let body = format!(
        "<!doctype html><html lang=\"en\"><head><meta charset=\"utf-8\">\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\
         <title>{title} · sinew</title><link rel=\"icon\" href=\"/static/favicon.svg\">\
         <link rel=\"stylesheet\" href=\"/static/app.css\"></head><body>\
         <header class=\"topbar\"><a class=\"brand\" href=\"/\">sinew</a></header>\
         <main class=\"page narrow\"><section class=\"card\"><h1>{title}</h1>\
         <p class=\"error-text\">{message}</p><p><a href=\"/\">← all runs</a></p></section></main>\
         </body></html>",
        message = escape_html(&e.message),
    );
    let mut response = (e.status, Html(body)).into_response();
    no_store(&mut response);
    response
}

/// Escapes text for HTML element content and attribute values.
fn escape_html(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
}

#[derive(Serialize)]
struct HostError {
    error: String,
}

/// Refuses requests naming a non-loopback host when the server is loopback-only (DNS
/// rebinding), and adds the security headers to every response.
pub(crate) async fn guard(State(state): State<AppState>, request: Request, next: Next) -> Response {
    if state.loopback_only() {
        let host = request
            .headers()
            .get(header::HOST)
            .map(|v| v.to_str().unwrap_or(""));
        if let Some(host) = host.filter(|h| !is_loopback_host_header(h)) {
            let mut response = (
                StatusCode::FORBIDDEN,
                Json(HostError {
                    error: format!(
                        "this sinew server only answers requests to localhost, 127.0.0.1 or [::1], \
                         not to `{host}`; start it with --host to listen on another address"
                    ),
                }),
            )
                .into_response();
            add_security_headers(&mut response);
            return response;
        }
    }
    if let Err(e) = crate::write::check_origin(request.method(), request.headers()) {
        let mut response = e.into_response();
        add_security_headers(&mut response);
        return response;
    }
    let mut response = next.run(request).await;
    add_security_headers(&mut response);
    response
}

fn add_security_headers(response: &mut Response) {
    let headers = response.headers_mut();
    headers.insert(
        header::X_CONTENT_TYPE_OPTIONS,
        HeaderValue::from_static("nosniff"),
    );
    headers.insert(
        header::REFERRER_POLICY,
        HeaderValue::from_static("no-referrer"),
    );
    headers.insert(header::X_FRAME_OPTIONS, HeaderValue::from_static("DENY"));
    headers.insert(
        header::CONTENT_SECURITY_POLICY,
        HeaderValue::from_static(CSP),
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_asset_is_named_once_and_nonempty() {
        for (i, a) in ASSETS.iter().enumerate() {
            assert!(!a.body.is_empty(), "{}", a.name);
            assert!(
                ASSETS[i + 1..].iter().all(|b| b.name != a.name),
                "{}",
                a.name
            );
            assert!(
                !a.name.contains('/') && !a.name.contains(".."),
                "{}",
                a.name
            );
        }
    }

    #[test]
    fn html_is_escaped() {
        assert_eq!(
            escape_html("<a href=\"x\">'&'</a>"),
            "&lt;a href=&quot;x&quot;&gt;&#39;&amp;&#39;&lt;/a&gt;"
        );
    }
}
