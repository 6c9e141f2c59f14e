//! Georeferenced rasters: a grid of cells with an origin, a pixel size and a CRS tag.

use std::fmt;
use std::sync::Arc;

use crate::error::TerrainError;

/// Metres per degree of latitude at geodetic latitude `lat_deg` on the WGS 84 ellipsoid.
///
/// The usual series (e.g. the NGA / USGS tables):
/// `111132.92 − 559.82·cos 2φ + 1.175·cos 4φ − 0.0023·cos 6φ`. Accurate to about a centimetre
/// per degree.
///
/// ```
/// let m = lstar_terrain::metres_per_degree_lat(45.0);
/// assert!((m - 111_131.75).abs() < 0.1);
/// ```
#[must_use]
pub fn metres_per_degree_lat(lat_deg: f64) -> f64 {
    let p = lat_deg.to_radians();
    111_132.92 - 559.82 * (2.0 * p).cos() + 1.175 * (4.0 * p).cos() - 0.0023 * (6.0 * p).cos()
}

/// Metres per degree of longitude at geodetic latitude `lat_deg` on the WGS 84 ellipsoid.
///
/// The usual series: `111412.84·cos φ − 93.5·cos 3φ + 0.118·cos 5φ`. Zero at the poles.
///
/// ```
/// let m = lstar_terrain::metres_per_degree_lon(45.0);
/// assert!((m - 78_846.8).abs() < 0.1);
/// ```
#[must_use]
pub fn metres_per_degree_lon(lat_deg: f64) -> f64 {
    let p = lat_deg.to_radians();
    111_412.84 * p.cos() - 93.5 * (3.0 * p).cos() + 0.118 * (5.0 * p).cos()
}

/// An affine, north-up geotransform: map coordinates of the top-left corner of cell (0, 0) and
/// the size of a pixel in map units.
///
/// `pixel_y` is negative for the usual north-up raster (row 0 is north). Rotated transforms are
/// refused by [`GeoTransform::from_gdal`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GeoTransform {
    /// X of the top-left corner of cell (0, 0).
    pub origin_x: f64,
    /// Y of the top-left corner of cell (0, 0).
    pub origin_y: f64,
    /// Width of a pixel in map units (> 0).
    pub pixel_x: f64,
    /// Height of a pixel in map units; negative when row 0 is north.
    pub pixel_y: f64,
}

impl Default for GeoTransform {
    /// The identity-like transform of an ungeoreferenced raster: 1 unit per cell, origin (0, 0),
    /// y growing downwards with the row (so map y = −row).
    fn default() -> Self {
        Self::unit(1.0)
    }
}

impl GeoTransform {
    /// A transform for an ungeoreferenced raster with square cells of `cell_size`.
    #[must_use]
    pub fn unit(cell_size: f64) -> Self {
        Self {
            origin_x: 0.0,
            origin_y: 0.0,
            pixel_x: cell_size,
            pixel_y: -cell_size,
        }
    }

    /// From GDAL's six coefficients `[x0, dx, rx, y0, ry, dy]`.
    ///
    /// # Errors
    /// [`TerrainError::RotatedGeoTransform`] if `rx` or `ry` is non-zero,
    /// [`TerrainError::InvalidCellSize`] if a pixel size is zero or not finite.
    pub fn from_gdal(c: [f64; 6]) -> Result<Self, TerrainError> {
        if c[2] != 0.0 || c[4] != 0.0 {
            return Err(TerrainError::RotatedGeoTransform {
                row_rotation: c[2],
                col_rotation: c[4],
            });
        }
        let gt = Self {
            origin_x: c[0],
            origin_y: c[3],
            pixel_x: c[1],
            pixel_y: c[5],
        };
        gt.validate()?;
        Ok(gt)
    }

    /// GDAL's six coefficients.
    #[must_use]
    pub fn to_gdal(&self) -> [f64; 6] {
        [
            self.origin_x,
            self.pixel_x,
            0.0,
            self.origin_y,
            0.0,
            self.pixel_y,
        ]
    }

    /// Checks that the pixel sizes are finite and non-zero and the origin finite.
    ///
    /// # Errors
    /// [`TerrainError::InvalidCellSize`] naming the bad field.
    pub fn validate(&self) -> Result<(), TerrainError> {
        for (field, value) in [("pixel_x", self.pixel_x), ("pixel_y", self.pixel_y)] {
            if !value.is_finite() || value == 0.0 {
                return Err(TerrainError::InvalidCellSize { field, value });
            }
        }
        for (field, value) in [("origin_x", self.origin_x), ("origin_y", self.origin_y)] {
            if !value.is_finite() {
                return Err(TerrainError::InvalidCellSize { field, value });
            }
        }
        Ok(())
    }

    /// Map coordinates of the centre of cell (`col`, `row`).
    #[must_use]
    pub fn cell_center(&self, col: f64, row: f64) -> (f64, f64) {
        (
            self.origin_x + (col + 0.5) * self.pixel_x,
            self.origin_y + (row + 0.5) * self.pixel_y,
        )
    }

    /// Fractional (col, row) of a map point; the cell containing it is the floor of each.
    #[must_use]
    pub fn map_to_cell(&self, x: f64, y: f64) -> (f64, f64) {
        (
            (x - self.origin_x) / self.pixel_x,
            (y - self.origin_y) / self.pixel_y,
        )
    }
}

/// The coordinate reference system of a raster, as far as the source file tells it.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Crs {
    /// The EPSG code, when known.
    pub epsg: Option<u32>,
    /// The WKT definition, when known (from a `.prj`, for example).
    pub wkt: Option<String>,
    /// Whether map units are degrees of longitude and latitude.
    pub geographic: bool,
}

impl Crs {
    /// A CRS known by EPSG code; `geographic` tells whether its units are degrees.
    #[must_use]
    pub fn epsg(code: u32, geographic: bool) -> Self {
        Self {
            epsg: Some(code),
            wkt: None,
            geographic,
        }
    }

    /// WGS 84 longitude/latitude (EPSG:4326).
    #[must_use]
    pub fn wgs84() -> Self {
        Self::epsg(4326, true)
    }

    /// Whether nothing is known about the CRS.
    #[must_use]
    pub fn is_unknown(&self) -> bool {
        self.epsg.is_none() && self.wkt.is_none()
    }

    /// A short label: `EPSG:2056`, the first words of the WKT, or `unknown`.
    #[must_use]
    pub fn label(&self) -> String {
        match (&self.epsg, &self.wkt) {
            (Some(code), _) => format!("EPSG:{code}"),
            (None, Some(wkt)) => wkt.chars().take(60).collect(),
            (None, None) => "unknown".to_owned(),
        }
    }
}

/// A grid of `width × height` cells in row-major order, row 0 north, with georeferencing.
///
/// Elevation rasters are `Raster<f32>`; a non-finite value (NaN) marks a nodata cell, which the
/// terrain treats as an obstacle. `nodata` keeps the value the source file used for it.
///
/// # Example
/// ```
/// use lstar_terrain::{GeoTransform, Raster};
///
/// let raster = Raster::new(3, 2, vec![1.0f32, 2.0, 3.0, 4.0, 5.0, 6.0]).unwrap()
///     .with_geotransform(GeoTransform { origin_x: 100.0, origin_y: 50.0, pixel_x: 10.0, pixel_y: -10.0 })
///     .unwrap();
/// assert_eq!(raster.get(2, 1), Some(&6.0));
/// assert_eq!(raster.cell_to_map(0, 0), (105.0, 45.0));
/// assert_eq!(raster.map_to_cell(126.0, 31.0), Some((2, 1)));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Raster<T> {
    width: usize,
    height: usize,
    data: Cells<T>,
    /// Georeferencing.
    pub geotransform: GeoTransform,
    /// Coordinate reference system.
    pub crs: Crs,
    /// The value the source used for nodata, if any.
    pub nodata: Option<f64>,
}

impl<T> Raster<T> {
    /// A raster of `width × height` cells from row-major `data`, ungeoreferenced (1 unit cells).
    ///
    /// # Errors
    /// [`TerrainError::SizeMismatch`] if `data.len() != width * height`,
    /// [`TerrainError::Empty`] if either dimension is zero,
    /// [`TerrainError::TooManyCells`] if the cell count does not fit `u32` node ids.
    pub fn new(width: usize, height: usize, data: Vec<T>) -> Result<Self, TerrainError> {
        Self::with_cells(width, height, Cells::Owned(data))
    }

    fn with_cells(width: usize, height: usize, data: Cells<T>) -> Result<Self, TerrainError> {
        if width == 0 || height == 0 {
            return Err(TerrainError::Empty { width, height });
        }
        let cells = width
            .checked_mul(height)
            .filter(|&c| c < u32::MAX as usize)
            .ok_or(TerrainError::TooManyCells { width, height })?;
        if data.len() != cells {
            return Err(TerrainError::SizeMismatch {
                expected: cells,
                actual: data.len(),
            });
        }
        Ok(Self {
            width,
            height,
            data,
            geotransform: GeoTransform::default(),
            crs: Crs::default(),
            nodata: None,
        })
    }

    /// A raster filled with `value`.
    ///
    /// # Errors
    /// As [`Raster::new`].
    pub fn filled(width: usize, height: usize, value: T) -> Result<Self, TerrainError>
    where
        T: Clone,
    {
        let cells = width
            .checked_mul(height)
            .filter(|&c| c < u32::MAX as usize)
            .ok_or(TerrainError::TooManyCells { width, height })?;
        Self::new(width, height, vec![value; cells])
    }

    /// Sets the geotransform.
    ///
    /// # Errors
    /// As [`GeoTransform::validate`].
    pub fn with_geotransform(mut self, geotransform: GeoTransform) -> Result<Self, TerrainError> {
        geotransform.validate()?;
        self.geotransform = geotransform;
        Ok(self)
    }

    /// Sets the CRS.
    #[must_use]
    pub fn with_crs(mut self, crs: Crs) -> Self {
        self.crs = crs;
        self
    }

    /// Number of columns.
    #[must_use]
    pub fn width(&self) -> usize {
        self.width
    }

    /// Number of rows.
    #[must_use]
    pub fn height(&self) -> usize {
        self.height
    }

    /// Number of cells.
    #[must_use]
    pub fn len(&self) -> usize {
        self.data.len()
    }

    /// Always false: a raster has at least one cell.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// The cells, row-major, row 0 north.
    #[must_use]
    pub fn data(&self) -> &[T] {
        self.data.as_slice()
    }

    /// The cells, mutable. A raster over [shared cells](Raster::from_shared) copies them first.
    pub fn data_mut(&mut self) -> &mut [T]
    where
        T: Clone,
    {
        self.data.to_mut()
    }

    /// Consumes the raster, returning its cells (a copy for [shared cells](Raster::from_shared)).
    #[must_use]
    pub fn into_data(self) -> Vec<T>
    where
        T: Clone,
    {
        match self.data {
            Cells::Owned(v) => v,
            Cells::Shared(s) => (*s).as_ref().to_vec(),
        }
    }

    /// The cell at (`col`, `row`), if inside.
    #[must_use]
    pub fn get(&self, col: usize, row: usize) -> Option<&T> {
        (col < self.width && row < self.height).then(|| &self.data()[row * self.width + col])
    }

    /// The dense index of (`col`, `row`), if inside: `row * width + col`.
    #[must_use]
    pub fn index(&self, col: usize, row: usize) -> Option<usize> {
        (col < self.width && row < self.height).then_some(row * self.width + col)
    }

    /// The (`col`, `row`) of a dense index.
    #[must_use]
    pub fn cell_of(&self, index: usize) -> (usize, usize) {
        (index % self.width, index / self.width)
    }

    /// Map coordinates of the centre of a cell.
    #[must_use]
    pub fn cell_to_map(&self, col: usize, row: usize) -> (f64, f64) {
        #[allow(clippy::cast_precision_loss)]
        self.geotransform.cell_center(col as f64, row as f64)
    }

    /// The cell containing a map point, if inside the raster.
    #[must_use]
    pub fn map_to_cell(&self, x: f64, y: f64) -> Option<(usize, usize)> {
        let (c, r) = self.geotransform.map_to_cell(x, y);
        #[allow(clippy::cast_precision_loss)]
        let inside = c >= 0.0 && r >= 0.0 && c < self.width as f64 && r < self.height as f64;
        // Inside the raster, so both are non-negative and below usize::MAX.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        inside.then_some((c as usize, r as usize))
    }

    /// Map y (latitude, for a geographic raster) of the centre of row `row`. Fractional rows are
    /// allowed: `row + 0.5` is the edge between two rows.
    #[must_use]
    pub fn row_center_y(&self, row: f64) -> f64 {
        self.geotransform.origin_y + (row + 0.5) * self.geotransform.pixel_y
    }

    /// The metric size `(dx, dy)` in metres of the cells of row `row` (fractional rows allowed).
    ///
    /// - Projected (or unknown) CRS: `(|pixel_x|, |pixel_y|)`, the same for every row; map units
    ///   are taken to be metres.
    /// - Geographic CRS ([`Crs::geographic`]): the pixel sizes in degrees times
    ///   [`metres_per_degree_lon`] and [`metres_per_degree_lat`] at the latitude of the row
    ///   centre, [`Raster::row_center_y`].
    ///
    /// ```
    /// use lstar_terrain::{Crs, GeoTransform, Raster};
    ///
    /// // One SRTM3 tile: 3 arc-second cells, north-west corner at 45N 72W.
    /// let step = 1.0 / 1200.0;
    /// let gt = GeoTransform { origin_x: -72.0 - step / 2.0, origin_y: 45.0 + step / 2.0,
    ///                         pixel_x: step, pixel_y: -step };
    /// let dem = Raster::filled(1201, 1201, 0.0f32).unwrap()
    ///     .with_geotransform(gt).unwrap().with_crs(Crs::wgs84());
    /// let (dx, dy) = dem.metric_cell_size(600.0); // latitude 44.5
    /// assert!((dy - 92.60).abs() < 0.01 && (dx - 66.27).abs() < 0.01, "{dx} {dy}");
    /// ```
    #[must_use]
    pub fn metric_cell_size(&self, row: f64) -> (f64, f64) {
        let gt = &self.geotransform;
        if self.crs.geographic {
            let lat = self.row_center_y(row);
            (
                gt.pixel_x.abs() * metres_per_degree_lon(lat),
                gt.pixel_y.abs() * metres_per_degree_lat(lat),
            )
        } else {
            (gt.pixel_x.abs(), gt.pixel_y.abs())
        }
    }

    /// [`Raster::metric_cell_size`] for every row, north to south.
    #[must_use]
    pub fn metric_cell_sizes(&self) -> Vec<(f64, f64)> {
        #[allow(clippy::cast_precision_loss)]
        (0..self.height)
            .map(|r| self.metric_cell_size(r as f64))
            .collect()
    }

    /// Applies `f` to every cell, keeping the georeferencing.
    pub fn map<U>(&self, f: impl FnMut(&T) -> U) -> Raster<U> {
        Raster {
            width: self.width,
            height: self.height,
            data: Cells::Owned(self.data().iter().map(f).collect()),
            geotransform: self.geotransform,
            crs: self.crs.clone(),
            nodata: self.nodata,
        }
    }
}

/// A read-only buffer of cells owned elsewhere (a numpy array, a memory map), shared with
/// [`Raster::from_shared`] so that no copy is made.
pub type SharedCells<T> = Arc<dyn AsRef<[T]> + Send + Sync>;

/// Where a raster's cells live: its own vector, or a buffer it shares.
#[derive(Clone)]
enum Cells<T> {
    Owned(Vec<T>),
    Shared(SharedCells<T>),
}

impl<T> Cells<T> {
    fn as_slice(&self) -> &[T] {
        match self {
            Self::Owned(v) => v,
            Self::Shared(s) => (**s).as_ref(),
        }
    }

    fn len(&self) -> usize {
        self.as_slice().len()
    }

    fn is_empty(&self) -> bool {
        self.as_slice().is_empty()
    }

    /// Copy on write: shared cells become owned before the first change.
    fn to_mut(&mut self) -> &mut [T]
    where
        T: Clone,
    {
        if let Self::Shared(s) = self {
            *self = Self::Owned((**s).as_ref().to_vec());
        }
        match self {
            Self::Owned(v) => v,
            Self::Shared(_) => unreachable!("made owned above"),
        }
    }
}

impl<T: fmt::Debug> fmt::Debug for Cells<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.as_slice().fmt(f)
    }
}

impl<T: PartialEq> PartialEq for Cells<T> {
    fn eq(&self, other: &Self) -> bool {
        self.as_slice() == other.as_slice()
    }
}

impl<T> Raster<T> {
    /// A raster over cells it shares with their owner instead of copying them (the Python
    /// bindings pass a numpy array's buffer this way). Checked like [`Raster::new`]; changing
    /// the cells through [`Raster::data_mut`] copies them first.
    ///
    /// # Errors
    /// As [`Raster::new`].
    ///
    /// ```
    /// use std::sync::Arc;
    /// use lstar_terrain::Raster;
    ///
    /// let cells: Arc<Vec<f32>> = Arc::new(vec![1.0, 2.0, 3.0, 4.0]);
    /// let raster = Raster::from_shared(2, 2, cells.clone()).unwrap();
    /// assert_eq!(raster.data().as_ptr(), cells.as_ptr()); // no copy
    /// assert_eq!(raster.get(1, 1), Some(&4.0));
    /// ```
    pub fn from_shared(
        width: usize,
        height: usize,
        cells: SharedCells<T>,
    ) -> Result<Self, TerrainError> {
        Self::with_cells(width, height, Cells::Shared(cells))
    }
}
