//! Flags checked against the input once it is read: a flag that the input overrides is refused,
//! not silently ignored.

use std::path::Path;

use anyhow::{bail, Result};
use lstar_terrain::Raster;

/// Refuses `--cell-size` on a raster whose file carries its own georeferencing (a GeoTIFF with a
/// geotransform, an ESRI ASCII grid, an SRTM tile): the readers use the file's cell size there,
/// so the flag would be ignored.
///
/// # Errors
/// A message naming the flag, the file and its own cell size.
pub fn check_cell_size(path: &Path, requested: Option<f64>, raster: &Raster<f32>) -> Result<()> {
    let Some(size) = requested else {
        return Ok(());
    };
    let gt = raster.geotransform;
    #[allow(clippy::float_cmp)] // the reader copies the flag's value exactly when it uses it
    if gt.pixel_x.abs() != size || gt.pixel_y.abs() != size {
        bail!(
            "--cell-size {}: {} carries its own georeferencing (cells of {} x {} map units), \
             which the reader uses; --cell-size applies only to files without it (.npy, .png, \
             .map, a GeoTIFF without a geotransform): drop the flag",
            lstar_core::Readable(size),
            path.display(),
            gt.pixel_x.abs(),
            gt.pixel_y.abs()
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::check_cell_size;
    use lstar_terrain::{GeoTransform, Raster};
    use std::path::Path;

    #[test]
    fn a_cell_size_the_file_overrides_is_refused() {
        let raster = Raster::new(2, 2, vec![0.0f32; 4])
            .unwrap()
            .with_geotransform(GeoTransform::unit(30.0))
            .unwrap();
        let path = Path::new("dem.tif");
        assert!(check_cell_size(path, None, &raster).is_ok());
        assert!(check_cell_size(path, Some(30.0), &raster).is_ok());
        let err = check_cell_size(path, Some(2.0), &raster)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("--cell-size 2") && err.contains("dem.tif"),
            "{err}"
        );
    }
}
