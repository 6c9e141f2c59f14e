//! Errors of raster construction and cost-model parameters.

use thiserror::Error;

/// Why a raster, a cost model or a terrain space could not be built. Each variant names the field.
#[derive(Clone, Debug, Error, PartialEq)]
#[non_exhaustive]
pub enum TerrainError {
    /// A raster needs at least one row and one column.
    #[error("raster is empty ({width} x {height} cells)")]
    Empty {
        /// Columns.
        width: usize,
        /// Rows.
        height: usize,
    },
    /// More cells than `u32` node ids can address.
    #[error("raster of {width} x {height} cells exceeds the 2^32 - 1 cell limit")]
    TooManyCells {
        /// Columns.
        width: usize,
        /// Rows.
        height: usize,
    },
    /// The data does not hold `width * height` cells.
    #[error("raster data holds {actual} cells, expected {expected}")]
    SizeMismatch {
        /// `width * height`.
        expected: usize,
        /// Cells given.
        actual: usize,
    },
    /// A rotated geotransform is not supported; warp the raster north-up first
    /// (e.g. `gdalwarp`).
    #[error("rotated geotransform (rotation terms {row_rotation}, {col_rotation}) is not supported; warp the raster north-up first")]
    RotatedGeoTransform {
        /// GDAL coefficient 2.
        row_rotation: f64,
        /// GDAL coefficient 4.
        col_rotation: f64,
    },
    /// A cell size or origin is zero, negative where it must be positive, or not finite.
    #[error("{field} = {} is not a valid cell size or origin", lstar_core::Readable(*.value))]
    InvalidCellSize {
        /// Which field.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A cost-model parameter is out of range.
    #[error("{field} = {} is invalid: expected {expected}", lstar_core::Readable(*.value))]
    InvalidParameter {
        /// Which parameter.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What is accepted.
        expected: &'static str,
    },
    /// A cell of an input raster holds a value out of range.
    #[error("{what}: cell ({col}, {row}) is {value}: expected {expected}")]
    BadCell {
        /// Which raster.
        what: &'static str,
        /// The cell's column.
        col: usize,
        /// The cell's row.
        row: usize,
        /// Its value.
        value: f64,
        /// What is accepted.
        expected: &'static str,
    },
    /// Parameters that are valid alone make heights or move costs overflow on this raster.
    #[error("{what} overflows on this raster: {field} = {value:e}; use {field} <= {max:.3e}")]
    Overflow {
        /// What overflows.
        what: &'static str,
        /// The parameter to lower.
        field: &'static str,
        /// Its value.
        value: f64,
        /// The largest value that keeps heights and costs finite on this raster.
        max: f64,
    },
    /// Two rasters that must align do not.
    #[error("{what} is {got_w} x {got_h} cells but the elevation raster is {want_w} x {want_h}")]
    Misaligned {
        /// Which raster.
        what: &'static str,
        /// Its columns.
        got_w: usize,
        /// Its rows.
        got_h: usize,
        /// Expected columns.
        want_w: usize,
        /// Expected rows.
        want_h: usize,
    },
    /// A path given to [`PathMetrics::compute`](crate::PathMetrics::compute) has a node out of
    /// range, or two consecutive nodes that are not an accepted move.
    #[error("path step {index} ({from} -> {to}) is not an accepted move of this terrain")]
    InvalidPath {
        /// Index of the offending node in the path.
        index: usize,
        /// The node before it.
        from: u32,
        /// The node itself.
        to: u32,
    },
}
