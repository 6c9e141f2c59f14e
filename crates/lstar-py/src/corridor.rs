//! `lstar._lstar.Corridor`: per cell, how much more the best route from A to B through it
//! costs than the optimum, the cells within a percentage of it, and GeoTIFF output.

use std::path::PathBuf;

use lstar_io::gdal_metadata;
use numpy::PyArray2;
use pyo3::prelude::*;

use crate::errors;
use crate::surface::Aligned;

/// A corridor aligned with its DEM.
#[pyclass(module = "lstar._lstar", frozen)]
pub struct Corridor {
    pub(crate) computed: lstar_terrain::Corridor,
    pub(crate) aligned: Aligned,
}

#[pymethods]
impl Corridor {
    /// The extra cost of the best route through each cell, float64 `(rows, cols)`: 0 on
    /// least-cost routes, inf where no route from A to B passes.
    #[getter]
    fn excess<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.aligned.array(py, self.computed.excess.clone())
    }

    /// The least cost from A to B.
    #[getter]
    fn optimum(&self) -> f64 {
        self.computed.optimum
    }

    /// The unit of the costs.
    #[getter]
    fn unit(&self) -> &'static str {
        self.aligned.unit
    }

    /// The cells whose best route costs at most `percent` % more than the optimum, bool
    /// `(rows, cols)`, as `lstar corridor --within` masks them.
    fn within<'py>(&self, py: Python<'py>, percent: f64) -> PyResult<Bound<'py, PyArray2<bool>>> {
        if !(percent.is_finite() && percent > 0.0) {
            return Err(errors::value(
                "percent",
                format!("{percent}: expected a percentage > 0"),
            ));
        }
        self.aligned.array(py, self.computed.within(percent))
    }

    /// Writes the excess (float64, inf as nodata -1) as a GeoTIFF with the DEM's
    /// georeferencing and the metadata items `LSTAR_PRODUCT=corridor` and `LSTAR_COST_UNIT`,
    /// as `lstar corridor` writes it, atomically.
    fn to_geotiff(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        let metadata = vec![
            ("LSTAR_PRODUCT".to_owned(), "corridor".to_owned()),
            (
                gdal_metadata::UNIT_KEY.to_owned(),
                self.aligned.unit.to_owned(),
            ),
        ];
        self.aligned
            .write(py, &path, &self.computed.excess, metadata)
    }
}
