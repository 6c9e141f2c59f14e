//! Rust errors as Python exceptions: bad parameters and bad content are `ValueError`, what the
//! operating system refused is `OSError` (`FileNotFoundError` for a missing file).

use std::fmt::Display;

use lstar_io::{IoError, IoErrorKind};
use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyRuntimeError, PyValueError};
use pyo3::PyErr;

/// `ValueError("{what}: {error}")`, the CLI's wording with the keyword in place of the flag.
pub fn value(what: &str, error: impl Display) -> PyErr {
    PyValueError::new_err(format!("{what}: {error}"))
}

/// A reader's error: the message names the file.
pub fn io(error: &IoError) -> PyErr {
    match error.kind() {
        IoErrorKind::Io { source } if source.kind() == std::io::ErrorKind::NotFound => {
            PyFileNotFoundError::new_err(error.to_string())
        }
        IoErrorKind::Io { .. } => PyOSError::new_err(error.to_string()),
        _ => PyValueError::new_err(error.to_string()),
    }
}

/// An error of the facade: files as [`io`], everything else `ValueError`. Cell errors carry
/// their own words; others are prefixed with `what`.
pub fn library(what: &str, error: &lstar::Error) -> PyErr {
    match error {
        lstar::Error::Io(e) => io(e),
        lstar::Error::Cell { .. } if !what.starts_with("pairs") => {
            PyValueError::new_err(error.to_string())
        }
        _ => value(what, error),
    }
}

/// A panic caught on a worker thread, raised as `RuntimeError` instead of aborting Python.
pub fn panic(payload: &(dyn std::any::Any + Send)) -> PyErr {
    let message = payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_owned());
    PyRuntimeError::new_err(format!("lstar: internal error (a Rust panic): {message}"))
}
