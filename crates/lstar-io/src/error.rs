//! The one error type of every reader and writer.

use std::path::{Path, PathBuf};

use lstar_terrain::TerrainError;
use thiserror::Error;

/// The placeholder path used by the `parse`/`from_bytes` entry points, which have no file.
/// The file-level readers replace it with the real path (see [`IoError::with_path`]).
pub const NO_PATH: &str = "<bytes>";

/// Why a file could not be read or written.
///
/// Every variant names the file; parse errors also name where in the file (`at`: a line, a header
/// field, a TIFF tag, a byte offset) and what was expected there.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum IoError {
    /// The operating system refused to open, read or write the file.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        #[source]
        source: std::io::Error,
    },
    /// The content does not follow the format. Fix the file, or check that the extension (or
    /// [`crate::ReadOptions::format`]) names the right format.
    #[error("{}: {at}: expected {expected}, found {found}", path.display())]
    Malformed {
        /// The file.
        path: PathBuf,
        /// Where: `line 3`, `header field ncols`, `tag 33550 (ModelPixelScale)`, …
        at: String,
        /// What the reader expected there.
        expected: String,
        /// What it found (shortened).
        found: String,
    },
    /// The file ends before the data its header announces.
    #[error("{}: truncated: {at} needs at least {expected} {unit} but only {actual} are present", path.display())]
    Truncated {
        /// The file.
        path: PathBuf,
        /// Which part of the file.
        at: String,
        /// Bytes (or values) needed.
        expected: u64,
        /// Bytes (or values) present.
        actual: u64,
        /// What is counted: `bytes`, or `values` for a text format.
        unit: &'static str,
    },
    /// The header claims more cells than the cell budget allows. Nothing was allocated. Raise [`crate::ReadOptions::max_cells`] if the file is genuine.
    #[error("{}: {width} x {height} cells exceeds {limit}", path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Claimed columns.
        width: u64,
        /// Claimed rows.
        height: u64,
        /// Which limit (the cell budget).
        limit: String,
    },
    /// The file is larger than any file of its format within the cell budget can be, so it was
    /// refused before being read (this also bounds what a device or pipe can make a reader
    /// load). Raise [`crate::ReadOptions::max_cells`] if the file is genuine.
    #[error("{}: {bytes} bytes is more than a {format} file within the cell budget of {max_cells} cells can take (at most {limit} bytes): raise the cell budget if the file is genuine", path.display())]
    FileTooLarge {
        /// The file.
        path: PathBuf,
        /// Its size in bytes (or the bytes read before giving up, for a pipe or device).
        bytes: u64,
        /// The largest size accepted.
        limit: u64,
        /// The cell budget the limit was derived from.
        max_cells: u64,
        /// The format's name.
        format: &'static str,
    },
    /// A valid file using a feature this reader does not support.
    #[error("{}: unsupported {feature}: {hint}", path.display())]
    Unsupported {
        /// The file.
        path: PathBuf,
        /// The feature (`Fortran-order array`, `3-band image`, …).
        feature: String,
        /// What to do instead.
        hint: String,
    },
    /// The extension does not name a known format; pass [`crate::ReadOptions::format`].
    #[error("{}: cannot tell the format from the extension (known: {}); set the format explicitly", path.display(), crate::known_extensions())]
    UnknownFormat {
        /// The file.
        path: PathBuf,
    },
    /// No map file was found for a scenario.
    #[error("{}: no map named {map_name} found; searched {}", scen.display(), searched.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", "))]
    MapNotFound {
        /// The scenario file.
        scen: PathBuf,
        /// The map file name looked for.
        map_name: String,
        /// Every path tried.
        searched: Vec<PathBuf>,
    },
    /// The TIFF decoder failed.
    #[error("{}: TIFF: {source}", path.display())]
    Tiff {
        /// The file.
        path: PathBuf,
        /// The decoder's error.
        #[source]
        source: tiff::TiffError,
    },
    /// The PNG decoder or encoder failed.
    #[error("{}: PNG: {message}", path.display())]
    Png {
        /// The file.
        path: PathBuf,
        /// The codec's message.
        message: String,
    },
    /// The JSON is not valid, or not the GeoJSON this crate writes.
    #[error("{}: JSON: {source}", path.display())]
    Json {
        /// The file.
        path: PathBuf,
        /// The parser's error.
        #[source]
        source: serde_json::Error,
    },
    /// The values read do not make a valid raster (zero size, bad cell size, rotation, …).
    #[error("{}: {source}", path.display())]
    Raster {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: TerrainError,
    },
    /// An argument given to a writer does not fit the raster (path cell outside it, mask of the
    /// wrong length, …).
    #[error("{}: {what}", path.display())]
    InvalidInput {
        /// The file being written (or [`NO_PATH`]).
        path: PathBuf,
        /// What is wrong.
        what: String,
    },
}

impl IoError {
    /// The file the error is about.
    #[must_use]
    pub fn path(&self) -> &Path {
        match self {
            Self::Io { path, .. }
            | Self::Malformed { path, .. }
            | Self::Truncated { path, .. }
            | Self::TooLarge { path, .. }
            | Self::FileTooLarge { path, .. }
            | Self::Unsupported { path, .. }
            | Self::UnknownFormat { path }
            | Self::Tiff { path, .. }
            | Self::Png { path, .. }
            | Self::Json { path, .. }
            | Self::Raster { path, .. }
            | Self::InvalidInput { path, .. } => path,
            Self::MapNotFound { scen, .. } => scen,
        }
    }

    /// The same error, naming `new_path` instead of the file it named.
    #[must_use]
    pub fn with_path(mut self, new_path: &Path) -> Self {
        match &mut self {
            Self::Io { path, .. }
            | Self::Malformed { path, .. }
            | Self::Truncated { path, .. }
            | Self::TooLarge { path, .. }
            | Self::FileTooLarge { path, .. }
            | Self::Unsupported { path, .. }
            | Self::UnknownFormat { path }
            | Self::Tiff { path, .. }
            | Self::Png { path, .. }
            | Self::Json { path, .. }
            | Self::Raster { path, .. }
            | Self::InvalidInput { path, .. } => *path = new_path.to_path_buf(),
            Self::MapNotFound { scen, .. } => *scen = new_path.to_path_buf(),
        }
        self
    }

    pub(crate) fn malformed(
        at: impl Into<String>,
        expected: impl Into<String>,
        found: impl AsRef<str>,
    ) -> Self {
        Self::Malformed {
            path: PathBuf::from(NO_PATH),
            at: at.into(),
            expected: expected.into(),
            found: shorten(found.as_ref()),
        }
    }

    pub(crate) fn truncated(at: impl Into<String>, expected: u64, actual: u64) -> Self {
        Self::Truncated {
            path: PathBuf::from(NO_PATH),
            at: at.into(),
            expected,
            actual,
            unit: "bytes",
        }
    }

    pub(crate) fn unsupported(feature: impl Into<String>, hint: impl Into<String>) -> Self {
        Self::Unsupported {
            path: PathBuf::from(NO_PATH),
            feature: feature.into(),
            hint: hint.into(),
        }
    }

    pub(crate) fn raster(source: TerrainError) -> Self {
        Self::Raster {
            path: PathBuf::from(NO_PATH),
            source,
        }
    }

    pub(crate) fn io(path: &Path, source: std::io::Error) -> Self {
        Self::Io {
            path: path.to_path_buf(),
            source,
        }
    }

    pub(crate) fn invalid(what: impl Into<String>) -> Self {
        Self::InvalidInput {
            path: PathBuf::from(NO_PATH),
            what: what.into(),
        }
    }
}

/// At most 40 characters of untrusted text, for messages.
pub(crate) fn shorten(s: &str) -> String {
    let mut out: String = s.chars().take(40).collect();
    if s.chars().nth(40).is_some() {
        out.push('…');
    }
    if out.is_empty() {
        "nothing".to_owned()
    } else {
        format!("{out:?}")
    }
}

/// Checks a claimed `width × height` against the cell budget and against what `available`
/// bytes can hold at `min_bytes_per_cell` (a lower bound on the bytes each cell takes in the
/// file, which may be fractional for compressed data: pass numerator/denominator).
pub(crate) fn check_cells(
    width: u64,
    height: u64,
    max_cells: u64,
    available: u64,
    bytes_num: u64,
    bytes_den: u64,
) -> Result<usize, IoError> {
    let too_large = |limit: String| IoError::TooLarge {
        path: PathBuf::from(NO_PATH),
        width,
        height,
        limit,
    };
    let cells = width
        .checked_mul(height)
        .ok_or_else(|| too_large("the range of a 64-bit cell count".to_owned()))?;
    if cells > max_cells {
        return Err(too_large(format!("the cell budget of {max_cells} cells")));
    }
    let needed = u128::from(cells) * u128::from(bytes_num);
    let have = u128::from(available) * u128::from(bytes_den.max(1));
    if needed > have {
        let min_bytes = needed / u128::from(bytes_den.max(1));
        return Err(IoError::Truncated {
            path: PathBuf::from(NO_PATH),
            at: format!("the data of {width} x {height} cells"),
            expected: u64::try_from(min_bytes).unwrap_or(u64::MAX),
            actual: available,
            unit: "bytes",
        });
    }
    if width == 0 || height == 0 {
        return Err(IoError::raster(TerrainError::Empty {
            width: usize::try_from(width).unwrap_or(usize::MAX),
            height: usize::try_from(height).unwrap_or(usize::MAX),
        }));
    }
    usize::try_from(cells).map_err(|_| too_large("the address space".to_owned()))
}
