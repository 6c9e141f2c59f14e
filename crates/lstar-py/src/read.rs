//! `lstar._lstar.read`: a raster file → a numpy array and its georeferencing.

use std::path::PathBuf;

use lstar_io::{Format, ReadOptions};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::errors;

/// Reads a raster file (GeoTIFF, ESRI ASCII, SRTM .hgt, .npy, PNG heightmap, Moving AI .map)
/// chosen by its extension or by `format`.
///
/// Returns `(array, transform, epsg, wkt, geographic, nodata)`: a float32 `(rows, cols)` array
/// that owns the decoded cells (no copy is made), NaN where the file has nodata; the GDAL
/// geotransform; the CRS as far as the file tells it; and the file's nodata value.
#[pyfunction]
#[pyo3(signature = (path, *, format=None, cell_size=None, max_cells=None))]
pub fn read<'py>(
    py: Python<'py>,
    path: PathBuf,
    format: Option<&str>,
    cell_size: Option<f64>,
    max_cells: Option<u64>,
) -> PyResult<Bound<'py, PyTuple>> {
    let format = format.map(format_named).transpose()?;
    if let Some(size) = cell_size {
        if !(size.is_finite() && size > 0.0) {
            return Err(errors::value(
                &format!("cell_size {size}"),
                "expected a finite length > 0",
            ));
        }
    }
    let options = ReadOptions {
        format,
        max_cells: max_cells.unwrap_or(ReadOptions::DEFAULT_MAX_CELLS),
        cell_size,
        vertical_scale: 1.0,
    };
    let raster = py
        .detach(|| lstar_io::read_raster(&path, &options))
        .map_err(|e| errors::io(&e))?;
    let (width, height) = (raster.width(), raster.height());
    let transform = raster.geotransform.to_gdal();
    let crs = raster.crs.clone();
    let nodata = raster.nodata;
    let array = PyArray1::from_vec(py, raster.into_data()).reshape([height, width])?;
    (array, transform, crs.epsg, crs.wkt, crs.geographic, nodata).into_pyobject(py)
}

fn format_named(name: &str) -> PyResult<Format> {
    Ok(match name {
        "map" => Format::MovingAi,
        "asc" => Format::EsriAscii,
        "tif" => Format::GeoTiff,
        "hgt" => Format::Hgt,
        "npy" => Format::Npy,
        "png" => Format::Png,
        other => {
            return Err(errors::value(
                &format!("format {other:?}"),
                "expected one of: map, asc, tif, hgt, npy, png",
            ))
        }
    })
}
