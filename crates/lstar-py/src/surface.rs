//! `lstar._lstar.Surface`: an accumulated-cost surface from many sources, its backlinks and
//! allocation, paths walked back from any cell, and GeoTIFF output.

use std::path::{Path, PathBuf};

use lstar_io::isochrones::{self, Isochrones};
use lstar_io::{gdal_metadata, write_geotiff, GeoTiffOptions};
use lstar_terrain::source_raster::relabel;
use lstar_terrain::{CostSurface, Crs, GeoTransform, Raster};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;

use crate::errors;

/// A cost surface aligned with its DEM.
#[pyclass(module = "lstar._lstar", frozen)]
pub struct Surface {
    pub(crate) field: CostSurface,
    pub(crate) aligned: Aligned,
    /// With a raster of sources, the zone (cell value) of each source in order, or why one
    /// value is no zone; `None` for sources given as cells.
    pub(crate) zones: Option<Result<Vec<u32>, String>>,
}

#[pymethods]
impl Surface {
    /// Accumulated cost, float64 `(rows, cols)`, inf where unreachable (or beyond max_cost).
    #[getter]
    fn cost<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.aligned.array(py, self.field.cost().to_vec())
    }

    /// The move into each cell, uint8: 0 at a source, 255 unreachable, else 1 + the direction
    /// index of the neighbourhood's offset table.
    #[getter]
    fn backlinks<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<u8>>> {
        self.aligned.array(py, self.field.backlinks())
    }

    /// The 1-based number of the source each cell is reached from, uint32 (0: unreachable):
    /// the row of `sources` plus one.
    #[getter]
    fn allocation<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<u32>>> {
        self.aligned.array(py, self.field.allocation())
    }

    /// What `lstar cost --allocation` writes, uint32 (0: unreachable): with a raster of
    /// sources the value (zone) of the source each cell is reached from, else the source's
    /// 1-based number, as `allocation`.
    ///
    /// Raises `ValueError` naming `sources` if a value of the raster is not a whole number
    /// from 1 to 4294967295.
    #[getter]
    fn zones<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<u32>>> {
        let mut allocation = self.field.allocation();
        match &self.zones {
            None => {}
            Some(Ok(zones)) => relabel(&mut allocation, zones),
            Some(Err(why)) => return Err(errors::value("sources", why)),
        }
        self.aligned.array(py, allocation)
    }

    /// The sources as `(N, 2)` int64 `(col, row)` cells, numbered from 1 in this order by
    /// `allocation`: as given, or a raster's source cells off obstacles in row-major order.
    #[getter]
    fn sources<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        let width = self.aligned.width;
        #[allow(clippy::cast_possible_wrap)]
        let flat: Vec<i64> = self
            .field
            .sources()
            .iter()
            .flat_map(|&n| {
                let n = n as usize;
                [(n % width) as i64, (n / width) as i64]
            })
            .collect();
        let n = flat.len() / 2;
        PyArray1::from_vec(py, flat).reshape([n, 2])
    }

    /// Whether the costs are of travelling to the sources (`toward=True`) rather than from them.
    #[getter]
    fn toward(&self) -> bool {
        self.field.is_toward()
    }

    /// The unit of the costs: "s" for walking times, "J" for energies, "cost" otherwise.
    #[getter]
    fn unit(&self) -> &'static str {
        self.aligned.unit
    }

    /// The least-cost path between `(col, row)` and its nearest source, as `(N, 2)` int64 cells
    /// in travel order: from the source, or to it on a `toward` surface.
    fn path_from<'py>(
        &self,
        py: Python<'py>,
        cell: (usize, usize),
    ) -> PyResult<Bound<'py, PyArray2<i64>>> {
        let cells = self
            .field
            .walk(cell.0, cell.1)
            .map_err(|e| errors::value("path_from", e))?;
        let n = cells.len();
        #[allow(clippy::cast_possible_wrap)]
        let flat: Vec<i64> = cells
            .iter()
            .flat_map(|&(c, r)| [c as i64, r as i64])
            .collect();
        PyArray1::from_vec(py, flat).reshape([n, 2])
    }

    /// Writes the cost (float64, unreachable = nodata) as a GeoTIFF with the DEM's
    /// georeferencing and the metadata items `LSTAR_TRAVEL` (`from_source` or `to_source`) and
    /// `LSTAR_COST_UNIT`, as `lstar cost` writes them, atomically.
    fn to_geotiff(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        let metadata = gdal_metadata::surface_items(self.field.is_toward(), self.aligned.unit);
        self.aligned.write(py, &path, self.field.cost(), metadata)
    }

    /// The isochrones of the cost at `levels` (finite, > 0, increasing) as a GeoJSON
    /// FeatureCollection (dict) in the DEM's map coordinates: one MultiLineString per level
    /// (property `level`), or with `bands` one MultiPolygon per band (`min`, `max`); each with
    /// `cost_unit` and `travel`, as `lstar cost --isochrones` writes them.
    #[pyo3(signature = (levels, bands=false))]
    fn isochrones<'py>(
        &self,
        py: Python<'py>,
        levels: Vec<f64>,
        bands: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let kind = if bands {
            Isochrones::Bands
        } else {
            Isochrones::Lines
        };
        let grid = self
            .aligned
            .raster(vec![(); self.aligned.width * self.aligned.height])?;
        let text = py
            .detach(|| {
                let mut lines = isochrones::isochrones(&grid, self.field.cost(), &levels, kind)?;
                let travel = gdal_metadata::travel_name(self.field.is_toward());
                isochrones::label(&mut lines, self.aligned.unit, travel);
                Ok::<_, lstar_io::IoError>(lines.to_string())
            })
            .map_err(|e| match e.kind() {
                // The message without the `<bytes>` of a file that is not there.
                lstar_io::IoErrorKind::InvalidInput { what } => errors::value("levels", what),
                _ => errors::value("levels", e),
            })?;
        py.import("json")?.call_method1("loads", (text,))
    }
}

/// Where a product lies and what its costs are in: the DEM's grid, georeferencing and CRS,
/// and the unit of the costs (as `Terrain.cost_unit` names it).
pub(crate) struct Aligned {
    pub(crate) width: usize,
    pub(crate) height: usize,
    pub(crate) geotransform: GeoTransform,
    pub(crate) crs: Crs,
    pub(crate) unit: &'static str,
}

impl Aligned {
    /// The grid of `dem`, with costs in `unit`.
    pub(crate) fn of(dem: &Raster<f32>, unit: &'static str) -> Self {
        Self {
            width: dem.width(),
            height: dem.height(),
            geotransform: dem.geotransform,
            crs: dem.crs.clone(),
            unit,
        }
    }

    /// `cells` (row-major) as a `(rows, cols)` array.
    pub(crate) fn array<'py, T: numpy::Element>(
        &self,
        py: Python<'py>,
        cells: Vec<T>,
    ) -> PyResult<Bound<'py, PyArray2<T>>> {
        PyArray1::from_vec(py, cells).reshape([self.height, self.width])
    }

    /// `values` (row-major) as a raster on this grid.
    fn raster<T>(&self, values: Vec<T>) -> PyResult<Raster<T>> {
        Ok(Raster::new(self.width, self.height, values)
            .and_then(|r| r.with_geotransform(self.geotransform))
            .map_err(|e| errors::value("surface", e))?
            .with_crs(self.crs.clone()))
    }

    /// Writes `values` (a float64 band, `+∞` as nodata −1) as a GeoTIFF on this grid with
    /// `metadata`, atomically, the GIL released.
    pub(crate) fn write(
        &self,
        py: Python<'_>,
        path: &Path,
        values: &[f64],
        metadata: Vec<(String, String)>,
    ) -> PyResult<()> {
        let finite = values
            .iter()
            .map(|&c| if c.is_finite() { c } else { f64::NAN })
            .collect();
        let mut raster = self.raster(finite)?;
        raster.nodata = Some(-1.0);
        let options = GeoTiffOptions {
            metadata,
            ..GeoTiffOptions::default()
        };
        py.detach(|| write_geotiff(path, &raster, &options))
            .map_err(|e| errors::io(&e))
    }
}
