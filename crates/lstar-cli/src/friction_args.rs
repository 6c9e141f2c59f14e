//! `--friction F.tif` and `--friction-mode`: a per-cell friction raster (land cover, say) on
//! top of the slope cost. A clap `Args` struct that `plan` and `info` flatten.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use lstar_io::ReadOptions;
use lstar_terrain::{Friction, FrictionMode, GeoTransform, Raster, TerrainOptions};

/// How friction enters the cost.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum FrictionModeArg {
    /// Cost × the mean friction of the two cells of a move (friction > 0).
    #[default]
    Multiply,
    /// GRASS r.walk's additive λ·friction·ΔS (friction ≥ 0, ΔS the planar length).
    Rwalk,
}

/// The friction flags.
#[derive(Clone, Debug, Default, Args)]
pub struct FrictionArgs {
    /// A friction raster (any format the DEM may have) on the DEM's grid, or on another grid
    /// of the same CRS (then resampled by nearest neighbour). NaN and nodata cells are
    /// obstacles.
    #[arg(long, value_name = "F.tif")]
    pub friction: Option<PathBuf>,
    /// How friction enters the cost.
    #[arg(long, value_enum, default_value_t, requires = "friction")]
    pub friction_mode: FrictionModeArg,
    /// λ of `--friction-mode rwalk` (r.walk's `lambda`).
    #[arg(long, value_name = "L", default_value_t = 1.0, requires = "friction")]
    pub friction_lambda: f64,
}

impl FrictionArgs {
    /// Sets `options.friction` from the flags, and returns the smallest and largest friction
    /// (`None` without `--friction`).
    ///
    /// # Errors
    /// An unreadable raster, one in another CRS or on an unrelated grid, a negative (or, to
    /// multiply, zero) cell, or a bad λ: each naming the file.
    pub fn apply(
        &self,
        dem: &Raster<f32>,
        read: &ReadOptions,
        quiet: bool,
        options: &mut TerrainOptions,
    ) -> Result<Option<(f64, f64)>> {
        let Some(path) = &self.friction else {
            return Ok(None);
        };
        let read = ReadOptions {
            format: None,
            ..read.clone()
        };
        let raster = lstar_io::read_raster(path, &read)
            .with_context(|| format!("--friction {}", path.display()))?;
        let raster = align(path, raster, dem, quiet)?;
        let mode = match self.friction_mode {
            FrictionModeArg::Multiply => FrictionMode::Multiply,
            FrictionModeArg::Rwalk => FrictionMode::Rwalk {
                lambda: self.friction_lambda,
            },
        };
        let friction = Friction::new(raster, mode)
            .with_context(|| format!("--friction {}", path.display()))?;
        let range = friction.range();
        options.friction = Some(friction);
        Ok(range)
    }
}

/// The friction raster on the DEM's grid: as it is when the sizes match, else resampled by
/// nearest neighbour when both are georeferenced in the same CRS (cells outside it are NaN).
fn align(path: &Path, f: Raster<f32>, dem: &Raster<f32>, quiet: bool) -> Result<Raster<f32>> {
    if (f.width(), f.height()) == (dem.width(), dem.height()) {
        return Ok(f);
    }
    let differ = match (f.crs.epsg, dem.crs.epsg) {
        (Some(a), Some(b)) => a != b,
        _ => f.crs.geographic != dem.crs.geographic,
    };
    if differ {
        bail!(
            "--friction {}: its CRS ({}) is not the DEM's ({}); reproject it onto the DEM's grid first",
            path.display(),
            f.crs.label(),
            dem.crs.label()
        );
    }
    let unreferenced = |r: &Raster<f32>| r.geotransform == GeoTransform::default();
    if unreferenced(&f) || unreferenced(dem) {
        bail!(
            "--friction {}: {} x {} cells, but the DEM has {} x {}, and without georeferencing \
             the grids cannot be matched",
            path.display(),
            f.width(),
            f.height(),
            dem.width(),
            dem.height()
        );
    }
    if !quiet {
        eprintln!(
            "lstar: warning: --friction {} is on another grid ({} x {} cells); resampled to the \
             DEM's by nearest neighbour",
            path.display(),
            f.width(),
            f.height()
        );
    }
    Ok(resample(&f, dem)?)
}

/// Nearest-neighbour resampling of `src` onto `dem`'s cell centres.
fn resample(
    src: &Raster<f32>,
    dem: &Raster<f32>,
) -> Result<Raster<f32>, lstar_terrain::TerrainError> {
    let (to, from) = (dem.geotransform, src.geotransform);
    let mut out = Vec::with_capacity(dem.len());
    for row in 0..dem.height() {
        for col in 0..dem.width() {
            #[allow(clippy::cast_precision_loss)]
            let centre = to.cell_center(col as f64, row as f64);
            let (sc, sr) = from.map_to_cell(centre.0, centre.1);
            let value = if sc >= 0.0 && sr >= 0.0 {
                #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
                src.index(sc.floor() as usize, sr.floor() as usize)
                    .map_or(f32::NAN, |i| src.data()[i])
            } else {
                f32::NAN
            };
            out.push(value);
        }
    }
    Raster::new(dem.width(), dem.height(), out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resamples_by_nearest_neighbour() {
        let dem = Raster::filled(4, 2, 0.0f32)
            .unwrap()
            .with_geotransform(GeoTransform::unit(10.0))
            .unwrap();
        // Cells twice as large, covering the DEM's first two columns pairwise.
        let f = Raster::new(2, 1, vec![1.0f32, 2.0])
            .unwrap()
            .with_geotransform(GeoTransform {
                origin_x: 0.0,
                origin_y: 0.0,
                pixel_x: 20.0,
                pixel_y: -20.0,
            })
            .unwrap();
        let r = align(Path::new("f.asc"), f, &dem, true).unwrap();
        assert_eq!(r.data(), &[1.0, 1.0, 2.0, 2.0, 1.0, 1.0, 2.0, 2.0]);
    }

    #[test]
    fn refuses_other_crs_and_unreferenced_grids() {
        let mut dem = Raster::filled(4, 2, 0.0f32)
            .unwrap()
            .with_geotransform(GeoTransform::unit(10.0))
            .unwrap();
        dem.crs = lstar_terrain::Crs::epsg(2056, false);
        let mut other = Raster::filled(2, 1, 1.0f32)
            .unwrap()
            .with_geotransform(GeoTransform::unit(20.0))
            .unwrap();
        other.crs = lstar_terrain::Crs::epsg(32632, false);
        let e = align(Path::new("utm.tif"), other, &dem, true)
            .unwrap_err()
            .to_string();
        assert!(e.contains("utm.tif") && e.contains("CRS"), "{e}");
        let bare = Raster::filled(2, 1, 1.0f32).unwrap();
        let e = align(Path::new("bare.npy"), bare, &dem, true)
            .unwrap_err()
            .to_string();
        assert!(e.contains("bare.npy") && e.contains("2 x 1"), "{e}");
    }
}
