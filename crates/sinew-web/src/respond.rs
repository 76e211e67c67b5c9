//! What every response may need, whatever made it: the header that keeps
//! a browser from caching it.

use axum::http::{HeaderValue, header};
use axum::response::Response;

/// Marks a response as never to be cached.
pub(crate) fn no_store(response: &mut Response) {
    response
        .headers_mut()
        .insert(header::CACHE_CONTROL, HeaderValue::from_static("no-store"));
}
