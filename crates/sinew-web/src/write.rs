//! What every POST must pass before it changes or computes anything: a JSON body of bounded
//! size, sent by a page of this server itself, to a server started with `--allow-edit` when it
//! writes.
//!
//! Cross-site requests are the danger for a server on loopback: any web page the person opens
//! can make their browser send a POST to `127.0.0.1`. Three checks stop that, each enough on its
//! own for today's browsers: the `Host` must be this server's loopback name (the guard in
//! `assets.rs`, against DNS rebinding); an `Origin` (browsers send one with every POST) must be
//! this server's own; and the body must be `application/json`, which a cross-site page cannot
//! send without the browser asking first (a CORS preflight this server never answers).

use axum::extract::{FromRequest, Request};
use axum::http::{HeaderMap, Method, StatusCode, header};
use serde::de::DeserializeOwned;

use crate::error::ApiError;
use crate::state::AppState;

/// Largest request body, bytes: 1 MiB (a creature file is a few kilobytes).
pub const MAX_BODY_BYTES: usize = 1 << 20;

/// A JSON request body; a missing content type, a body that is too large, malformed or of the
/// wrong shape becomes a JSON error (415, 413, 400, 422) saying which.
pub(crate) struct JsonBody<T>(pub T);

impl<T, S> FromRequest<S> for JsonBody<T>
where
    T: DeserializeOwned,
    S: Send + Sync,
{
    type Rejection = ApiError;

    async fn from_request(request: Request, state: &S) -> Result<Self, Self::Rejection> {
        match axum::Json::<T>::from_request(request, state).await {
            Ok(axum::Json(value)) => Ok(Self(value)),
            Err(rejection) => {
                let status = rejection.status();
                let message = match status {
                    StatusCode::UNSUPPORTED_MEDIA_TYPE => {
                        "the request body must be JSON, sent with `Content-Type: application/json`"
                            .to_owned()
                    }
                    StatusCode::PAYLOAD_TOO_LARGE => format!(
                        "the request body is larger than the {MAX_BODY_BYTES} bytes one request may send"
                    ),
                    _ => format!(
                        "the request body is not what this endpoint takes: {}",
                        rejection.body_text()
                    ),
                };
                Err(ApiError::with_status(status, message))
            }
        }
    }
}

/// Refuses a POST that a page of another site sent: its `Origin` must be this server's own
/// (`http://` and the request's `Host`), and a browser's `Sec-Fetch-Site` must not say
/// cross-site. Requests without those headers (curl, scripts) are not from a web page.
pub(crate) fn check_origin(method: &Method, headers: &HeaderMap) -> Result<(), ApiError> {
    if method != Method::POST {
        return Ok(());
    }
    let host = headers
        .get(header::HOST)
        .and_then(|v| v.to_str().ok())
        .unwrap_or("");
    if let Some(origin) = headers.get(header::ORIGIN) {
        let origin = origin.to_str().unwrap_or("");
        let own = format!("http://{host}");
        if host.is_empty() || !origin.eq_ignore_ascii_case(&own) {
            return Err(ApiError::forbidden(format!(
                "a request from the page `{origin}` may not change anything on this server: \
                 only its own pages ({own}) may send POST requests"
            )));
        }
    }
    if let Some(site) = headers.get("sec-fetch-site").and_then(|v| v.to_str().ok()) {
        if !matches!(site, "same-origin" | "none") {
            return Err(ApiError::forbidden(format!(
                "the browser says this request comes from another site (`Sec-Fetch-Site: {site}`); \
                 only this server's own pages may send POST requests"
            )));
        }
    }
    Ok(())
}

/// Refuses a state-changing request on a server started without `--allow-edit`.
pub(crate) fn require_edit(state: &AppState) -> Result<(), ApiError> {
    if state.allow_edit() {
        Ok(())
    } else {
        Err(ApiError::forbidden(
            "this server is read-only: start it with `sinew serve --allow-edit` (and \
             `--creatures DIR` to save creature files) to save creatures and start evolutions",
        ))
    }
}

#[cfg(test)]
mod tests {
    use axum::http::HeaderValue;

    use super::*;

    fn headers(pairs: &[(&'static str, &'static str)]) -> HeaderMap {
        let mut h = HeaderMap::new();
        for (k, v) in pairs {
            h.insert(*k, HeaderValue::from_static(v));
        }
        h
    }

    #[test]
    fn only_own_pages_may_post() {
        let post = Method::POST;
        let own = headers(&[
            ("host", "127.0.0.1:7878"),
            ("origin", "http://127.0.0.1:7878"),
        ]);
        assert!(check_origin(&post, &own).is_ok());
        let script = headers(&[("host", "127.0.0.1:7878")]);
        assert!(check_origin(&post, &script).is_ok());
        for bad in [
            headers(&[
                ("host", "127.0.0.1:7878"),
                ("origin", "http://evil.example"),
            ]),
            headers(&[("host", "127.0.0.1:7878"), ("origin", "null")]),
            headers(&[
                ("host", "127.0.0.1:7878"),
                ("origin", "http://127.0.0.1:7879"),
            ]),
            headers(&[("host", "127.0.0.1:7878"), ("sec-fetch-site", "cross-site")]),
        ] {
            let e = check_origin(&post, &bad).expect_err("refused");
            assert_eq!(e.status, StatusCode::FORBIDDEN);
        }
        let get = headers(&[
            ("host", "127.0.0.1:7878"),
            ("origin", "http://evil.example"),
        ]);
        assert!(
            check_origin(&Method::GET, &get).is_ok(),
            "reads are not checked here"
        );
    }
}
