//! # lstar-io
//!
//! Readers and writers for the lstar path planner.
//!
//! **Readers** fill a [`lstar_terrain::Raster<f32>`] (NaN = nodata) with the georeferencing the
//! format carries:
//!
//! | format | extension | module |
//! |---|---|---|
//! | Moving AI grid | `.map` (+ `.scen` scenarios) | [`movingai`] |
//! | ESRI ASCII grid | `.asc` (+ `.prj`) | [`asc`] |
//! | GeoTIFF | `.tif`, `.tiff` | [`geotiff`] |
//! | SRTM | `.hgt` | [`hgt`] |
//! | NumPy array | `.npy` | [`npy`] |
//! | PNG heightmap | `.png` | [`pngheight`] |
//!
//! NaN and infinite heights in a file become nodata (NaN), as do cells equal to the file's
//! declared nodata value; `Raster::nodata` keeps that declared value.
//!
//! Every reader has a byte-level entry point (`parse`/`from_bytes`) that needs no file, and
//! checks a header's claimed size against the cell budget ([`ReadOptions::max_cells`]) and the
//! size of the input **before** allocating.
//!
//! **Writers** take a path's [`lstar_terrain::PathMetrics`]: GeoJSON (RFC 7946, WGS 84) and CSV
//! paths (with readers back), and PNG/SVG pictures ([`render`]). Rasters aligned with a
//! DEM (cost surfaces, backlinks, allocations) go to GeoTIFF with [`write_geotiff`].
//!
//! # Example
//! ```
//! use lstar_io::movingai::MovingAiMap;
//!
//! let map = MovingAiMap::parse(b"type octile\nheight 2\nwidth 3\nmap\n..@\nG.T\n").unwrap();
//! assert_eq!((map.width, map.height), (3, 2));
//! let raster = map.to_raster().unwrap();
//! assert!(raster.get(2, 0).unwrap().is_nan()); // '@' is blocked
//! assert_eq!(raster.get(0, 1), Some(&0.0)); // 'G' is passable
//! ```
#![forbid(unsafe_code)]
#![deny(missing_docs)]
#![warn(clippy::pedantic)]
#![allow(
    clippy::module_name_repetitions,
    clippy::many_single_char_names,
    clippy::similar_names,
    clippy::doc_markdown,
    clippy::single_match_else,
    // Nodata is matched exactly, as GDAL does.
    clippy::float_cmp,
    // Numeric casts are deliberate: f64 -> f32 heights, pixel geometry. Sizes from untrusted
    // headers are converted with `try_from` and checked arithmetic instead.
    clippy::cast_possible_truncation,
    clippy::cast_precision_loss,
    clippy::cast_sign_loss
)]

pub mod asc;
pub mod barriers;
mod error;
pub mod export;
mod format;
pub mod gdal_metadata;
pub mod geotiff;
pub mod geotiff_write;
pub mod hgt;
pub mod isochrones;
pub mod memory;
pub mod movingai;
pub mod npy;
pub mod pngheight;
pub mod render;
mod tiff_lzw;
mod tiff_raw;
mod util;
pub mod wgs84;

use std::path::Path;

pub use error::{IoError, IoErrorKind, NO_PATH};
pub use export::{
    read_csv_path, read_geojson_path, write_csv_path, write_geojson_path, GeoJsonCrs,
    GeoJsonOptions, PathExport, PathProperties, SearchLabel, StepRecord,
};
pub use format::{known_extensions, Format, FormatInfo, FORMATS};
pub use geotiff_write::{write_geotiff, GeoKeys, GeoTiffOptions};
pub use lstar_terrain::{Crs, GeoTransform, Raster};
pub use movingai::{find_scen_map, MovingAiMap, ScenEntry, Scenario};
pub use render::{
    render_png, render_svg, write_png, write_svg, PathSummary, RenderInput, RenderOptions,
};

/// How to read a raster.
#[derive(Clone, Debug, PartialEq)]
pub struct ReadOptions {
    /// The format; `None` to judge it by the extension.
    pub format: Option<Format>,
    /// Cell budget: a file claiming more cells is refused before anything is allocated.
    /// Default [`ReadOptions::DEFAULT_MAX_CELLS`] (2²⁸ ≈ 268 M cells, 1 GiB of `f32`).
    pub max_cells: u64,
    /// Cell size for formats without georeferencing (`.npy`, PNG, Moving AI). Default 1.
    pub cell_size: Option<f64>,
    /// Multiplier from stored values to heights for PNG heightmaps (and `.npy`). Default 1.
    pub vertical_scale: f64,
}

impl ReadOptions {
    /// 2²⁸ cells.
    pub const DEFAULT_MAX_CELLS: u64 = 1 << 28;

    /// The cell size to use where the file has none.
    #[must_use]
    pub fn cell_size_or_default(&self) -> f64 {
        self.cell_size.unwrap_or(1.0)
    }
}

impl Default for ReadOptions {
    fn default() -> Self {
        Self {
            format: None,
            max_cells: Self::DEFAULT_MAX_CELLS,
            cell_size: None,
            vertical_scale: 1.0,
        }
    }
}

/// Reads a raster, choosing the reader by [`ReadOptions::format`] or else by extension.
///
/// # Errors
/// [`IoErrorKind::UnknownFormat`] if no format is given and the extension is unknown; otherwise
/// whatever the chosen reader reports, naming `path`.
pub fn read_raster(path: &Path, options: &ReadOptions) -> Result<Raster<f32>, IoError> {
    let format = options
        .format
        .or_else(|| Format::from_path(path))
        .ok_or_else(|| IoError::new(path, IoErrorKind::UnknownFormat))?;
    (format.info().read)(path, options)
}
