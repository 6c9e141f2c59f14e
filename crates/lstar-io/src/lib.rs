//! IO (placeholder).
#![deny(missing_docs)]
