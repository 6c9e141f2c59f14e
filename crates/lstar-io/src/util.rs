//! Small shared helpers.

use std::path::Path;

use crate::IoError;

/// Reads a whole file, naming it in the error.
pub(crate) fn read_file(path: &Path) -> Result<Vec<u8>, IoError> {
    std::fs::read(path).map_err(|e| IoError::io(path, e))
}

/// Bytes a file may have beyond `bytes_per_cell` per budgeted cell: headers, metadata, tags.
const FILE_SLACK: u64 = 64 << 20;

/// Reads a whole raster file, refusing one larger than `max_cells·bytes_per_cell + 64 MiB`
/// (a generous bound on any `format` file within the cell budget) before reading it, and
/// reading at most that much from a pipe or device whose size is unknown.
pub(crate) fn read_file_within(
    path: &Path,
    max_cells: u64,
    bytes_per_cell: u64,
    format: &'static str,
) -> Result<Vec<u8>, IoError> {
    use std::io::Read;
    let limit = max_cells
        .saturating_mul(bytes_per_cell)
        .saturating_add(FILE_SLACK);
    let too_large = |bytes: u64| {
        IoError::new(
            path,
            crate::IoErrorKind::FileTooLarge {
                bytes,
                limit,
                max_cells,
                format,
            },
        )
    };
    let file = std::fs::File::open(path).map_err(|e| IoError::io(path, e))?;
    let len = file.metadata().map_err(|e| IoError::io(path, e))?.len();
    if len > limit {
        return Err(too_large(len));
    }
    let mut bytes = Vec::with_capacity(usize::try_from(len).unwrap_or(0));
    lstar_core::mem::prefault(&bytes); // read whole, as its size says
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| IoError::io(path, e))?;
    if bytes.len() as u64 > limit {
        return Err(too_large(bytes.len() as u64));
    }
    Ok(bytes)
}

/// Writes a whole file atomically (a temporary file beside it, then renamed over it), naming it
/// in the error; nothing is left behind on failure.
pub(crate) fn write_file(path: &Path, bytes: &[u8]) -> Result<(), IoError> {
    let tmp = temp_path(path);
    let result = std::fs::write(&tmp, bytes).and_then(|()| std::fs::rename(&tmp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(|e| IoError::io(path, e))
}

/// A hidden file beside `path`, unique to this process.
pub(crate) fn temp_path(path: &Path) -> std::path::PathBuf {
    let name = path
        .file_name()
        .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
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
