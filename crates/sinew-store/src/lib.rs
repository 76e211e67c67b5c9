//! Run store (work in progress).
#![warn(missing_docs)]
