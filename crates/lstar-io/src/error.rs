//! The one error type of every reader and writer.

use std::path::{Path, PathBuf};

use lstar_terrain::TerrainError;
use thiserror::Error;

/// The placeholder path used by the `parse`/`from_bytes` entry points, which have no file.
/// The file-level readers replace it with the real path (see [`IoError::with_path`]).
pub const NO_PATH: &str = "<bytes>";

/// Why a file could not be read or written: which file ([`IoError::path`]) and what went wrong
/// ([`IoError::kind`], an enum to match on). The message is `"{path}: {kind}"`.
///
/// ```
/// use lstar_io::{read_raster, IoErrorKind, ReadOptions};
///
/// let err = read_raster("no/such/dem.asc".as_ref(), &ReadOptions::default()).unwrap_err();
/// assert!(err.path().ends_with("dem.asc"));
/// assert!(matches!(
///     err.kind(),
///     IoErrorKind::Io { source } if source.kind() == std::io::ErrorKind::NotFound
/// ));
/// assert!(err.to_string().starts_with("no/such/dem.asc: "));
/// ```
#[derive(Debug)]
#[non_exhaustive]
pub struct IoError {
    /// The file (for a scenario whose map is missing, the scenario file; [`NO_PATH`] for bytes
    /// parsed without a file).
    pub path: PathBuf,
    /// What went wrong.
    pub kind: IoErrorKind,
}

impl std::fmt::Display for IoError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.path.display(), self.kind)
    }
}

// The kind's own source (the OS or codec error), so a chain of causes does not repeat the kind.
impl std::error::Error for IoError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        std::error::Error::source(&self.kind)
    }
}

/// What went wrong with a file: the part of an [`IoError`] a program matches on.
///
/// Parse errors name where in the file (`at`: a line, a header field, a TIFF tag, a byte offset)
/// and what was expected there.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum IoErrorKind {
    /// The operating system refused to open, read or write the file.
    #[error("{source}")]
    Io {
        /// The OS error.
        #[source]
        source: std::io::Error,
    },
    /// The content does not follow the format. Fix the file, or check that the extension (or
    /// [`crate::ReadOptions::format`]) names the right format.
    #[error("{at}: expected {expected}, found {found}")]
    Malformed {
        /// Where: `line 3`, `header field ncols`, `tag 33550 (ModelPixelScale)`, …
        at: String,
        /// What the reader expected there.
        expected: String,
        /// What it found (shortened).
        found: String,
    },
    /// The file ends before the data its header announces.
    #[error("truncated: {at} needs at least {expected} {unit} but only {actual} are present")]
    Truncated {
        /// Which part of the file.
        at: String,
        /// Bytes (or values) needed.
        expected: u64,
        /// Bytes (or values) present.
        actual: u64,
        /// What is counted: `bytes`, or `values` for a text format.
        unit: &'static str,
    },
    /// The header claims more cells than the cell budget allows. Nothing was allocated. Raise
    /// [`crate::ReadOptions::max_cells`] if the file is genuine.
    #[error("{width} x {height} cells exceeds {limit}")]
    TooLarge {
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
    #[error("{bytes} bytes is more than a {format} file within the cell budget of {max_cells} cells can take (at most {limit} bytes): raise the cell budget if the file is genuine")]
    FileTooLarge {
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
    #[error("unsupported {feature}: {hint}")]
    Unsupported {
        /// The feature (`Fortran-order array`, `3-band image`, …).
        feature: String,
        /// What to do instead.
        hint: String,
    },
    /// The extension does not name a known format; pass [`crate::ReadOptions::format`].
    #[error(
        "cannot tell the format from the extension (known: {}); set the format explicitly",
        crate::known_extensions()
    )]
    UnknownFormat,
    /// No map file was found for a scenario (the error's path is the scenario file).
    #[error("no map named {map_name} found; searched {}", searched.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", "))]
    MapNotFound {
        /// The map file name looked for.
        map_name: String,
        /// Every path tried.
        searched: Vec<PathBuf>,
    },
    /// The TIFF decoder failed.
    #[error("TIFF: {source}")]
    Tiff {
        /// The decoder's error.
        #[source]
        source: tiff::TiffError,
    },
    /// The PNG decoder or encoder failed.
    #[error("PNG: {message}")]
    Png {
        /// The codec's message.
        message: String,
    },
    /// The JSON is not valid, or not the GeoJSON this crate writes.
    #[error("JSON: {source}")]
    Json {
        /// The parser's error.
        #[source]
        source: serde_json::Error,
    },
    /// The values read do not make a valid raster (zero size, bad cell size, rotation, …).
    #[error("{source}")]
    Raster {
        /// Why.
        #[source]
        source: TerrainError,
    },
    /// An argument given to a writer does not fit the raster (path cell outside it, mask of the
    /// wrong length, …).
    #[error("{what}")]
    InvalidInput {
        /// What is wrong.
        what: String,
    },
}

impl IoError {
    /// An error about `path`.
    #[must_use]
    pub fn new(path: impl Into<PathBuf>, kind: IoErrorKind) -> Self {
        Self {
            path: path.into(),
            kind,
        }
    }

    /// The file the error is about.
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// What went wrong.
    #[must_use]
    pub fn kind(&self) -> &IoErrorKind {
        &self.kind
    }

    /// The same error, naming `new_path` instead of the file it named.
    #[must_use]
    pub fn with_path(mut self, new_path: &Path) -> Self {
        new_path.clone_into(&mut self.path);
        self
    }

    /// An error of a `parse`/`from_bytes` entry point, which has no file yet.
    pub(crate) fn bytes(kind: IoErrorKind) -> Self {
        Self::new(NO_PATH, kind)
    }

    pub(crate) fn malformed(
        at: impl Into<String>,
        expected: impl Into<String>,
        found: impl AsRef<str>,
    ) -> Self {
        Self::bytes(IoErrorKind::Malformed {
            at: at.into(),
            expected: expected.into(),
            found: shorten(found.as_ref()),
        })
    }

    pub(crate) fn truncated(at: impl Into<String>, expected: u64, actual: u64) -> Self {
        Self::bytes(IoErrorKind::Truncated {
            at: at.into(),
            expected,
            actual,
            unit: "bytes",
        })
    }

    pub(crate) fn unsupported(feature: impl Into<String>, hint: impl Into<String>) -> Self {
        Self::bytes(IoErrorKind::Unsupported {
            feature: feature.into(),
            hint: hint.into(),
        })
    }

    pub(crate) fn raster(source: TerrainError) -> Self {
        Self::bytes(IoErrorKind::Raster { source })
    }

    pub(crate) fn io(path: &Path, source: std::io::Error) -> Self {
        Self::new(path, IoErrorKind::Io { source })
    }

    pub(crate) fn invalid(what: impl Into<String>) -> Self {
        Self::bytes(IoErrorKind::InvalidInput { what: what.into() })
    }

    pub(crate) fn tiff(source: tiff::TiffError) -> Self {
        Self::bytes(IoErrorKind::Tiff { source })
    }

    pub(crate) fn json(source: serde_json::Error) -> Self {
        Self::bytes(IoErrorKind::Json { source })
    }

    pub(crate) fn png(message: impl std::fmt::Display) -> Self {
        Self::bytes(IoErrorKind::Png {
            message: message.to_string(),
        })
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
    let too_large = |limit: String| {
        IoError::bytes(IoErrorKind::TooLarge {
            width,
            height,
            limit,
        })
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
        return Err(IoError::truncated(
            format!("the data of {width} x {height} cells"),
            u64::try_from(min_bytes).unwrap_or(u64::MAX),
            available,
        ));
    }
    if width == 0 || height == 0 {
        return Err(IoError::raster(TerrainError::Empty {
            width: usize::try_from(width).unwrap_or(usize::MAX),
            height: usize::try_from(height).unwrap_or(usize::MAX),
        }));
    }
    usize::try_from(cells).map_err(|_| too_large("the address space".to_owned()))
}
