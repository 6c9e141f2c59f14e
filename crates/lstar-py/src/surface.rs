//! `lstar._lstar.Surface`: an accumulated-cost surface from many sources, its backlinks and
//! allocation, paths walked back from any cell, and GeoTIFF output.

use std::path::PathBuf;

use lstar_io::{gdal_metadata, write_geotiff, GeoTiffOptions};
use lstar_terrain::{CostSurface, Crs, GeoTransform, Raster};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;

use crate::errors;

/// A cost surface aligned with its DEM.
#[pyclass(module = "lstar._lstar", frozen)]
pub struct Surface {
    pub(crate) field: CostSurface,
    pub(crate) geotransform: GeoTransform,
    pub(crate) crs: Crs,
    /// The unit of the costs, as `Terrain.cost_unit` names it.
    pub(crate) unit: &'static str,
}

#[pymethods]
impl Surface {
    /// Accumulated cost, float64 `(rows, cols)`, inf where unreachable (or beyond max_cost).
    #[getter]
    fn cost<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.grid(py, self.field.cost().to_vec())
    }

    /// The move into each cell, uint8: 0 at a source, 255 unreachable, else 1 + the direction
    /// index of the neighbourhood's offset table.
    #[getter]
    fn backlinks<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<u8>>> {
        self.grid(py, self.field.backlinks())
    }

    /// The 1-based number of the source each cell is reached from, uint32 (0: unreachable).
    #[getter]
    fn allocation<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<u32>>> {
        self.grid(py, self.field.allocation())
    }

    /// Whether the costs are of travelling to the sources (`toward=True`) rather than from them.
    #[getter]
    fn toward(&self) -> bool {
        self.field.is_toward()
    }

    /// The unit of the costs: "s" for walking times, "J" for energies, "cost" otherwise.
    #[getter]
    fn unit(&self) -> &'static str {
        self.unit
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
        let cost: Vec<f64> = self
            .field
            .cost()
            .iter()
            .map(|&c| if c.is_finite() { c } else { f64::NAN })
            .collect();
        let mut raster = Raster::new(self.field.width(), self.field.height(), cost)
            .map_err(|e| errors::value("surface", e))?
            .with_geotransform(self.geotransform)
            .map_err(|e| errors::value("surface", e))?
            .with_crs(self.crs.clone());
        raster.nodata = Some(-1.0);
        let options = GeoTiffOptions {
            metadata: gdal_metadata::surface_items(self.field.is_toward(), self.unit),
            ..GeoTiffOptions::default()
        };
        py.detach(|| write_geotiff(&path, &raster, &options))
            .map_err(|e| errors::io(&e))
    }
}

impl Surface {
    fn grid<'py, T: numpy::Element>(
        &self,
        py: Python<'py>,
        cells: Vec<T>,
    ) -> PyResult<Bound<'py, PyArray2<T>>> {
        PyArray1::from_vec(py, cells).reshape([self.field.height(), self.field.width()])
    }
}
