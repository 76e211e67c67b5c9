//! What a request's path names: a run, by its id.

use sinew_store::RunId;

use crate::error::ApiError;

/// Parses a run id from a path segment; 400 if it is not a positive whole number.
pub(crate) fn parse_run_id(text: &str) -> Result<RunId, ApiError> {
    text.parse::<RunId>()
        .map_err(|e| ApiError::bad_request(e.to_string()))
}
