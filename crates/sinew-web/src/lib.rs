//! Web app (work in progress).
#![warn(missing_docs)]
