//! Small shared helpers.

use std::path::Path;

use crate::IoError;

/// Reads a whole file, naming it in the error.
pub(crate) fn read_file(path: &Path) -> Result<Vec<u8>, IoError> {
    std::fs::read(path).map_err(|e| IoError::io(path, e))
}

/// Writes a whole file, naming it in the error.
pub(crate) fn write_file(path: &Path, bytes: &[u8]) -> Result<(), IoError> {
    std::fs::write(path, bytes).map_err(|e| IoError::io(path, e))
}

/// A finite value as itself, anything else as NaN (nodata).
#[inline]
pub(crate) fn finite_or_nan(v: f32) -> f32 {
    if v.is_finite() {
        v
    } else {
        f32::NAN
    }
}

/// `u64` to `f64` for sizes (exact below 2^53).
#[inline]
#[allow(clippy::cast_precision_loss)]
pub(crate) fn f64_of(n: usize) -> f64 {
    n as f64
}
