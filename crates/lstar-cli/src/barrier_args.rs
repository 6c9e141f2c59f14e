//! `--barrier-mask F.tif`: cells to block, from a raster aligned with the DEM. A clap `Args`
//! struct that `plan`, `info` and later commands flatten.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::Args;
use lstar_io::ReadOptions;
use lstar_terrain::{Raster, TerrainOptions};

/// The barrier flags.
#[derive(Clone, Debug, Default, Args)]
pub struct BarrierArgs {
    /// Block the cells where this raster (same grid as the DEM) is non-zero; zero, NaN and
    /// nodata cells stay free. Any format the DEM may have.
    #[arg(long, value_name = "F.tif")]
    pub barrier_mask: Option<PathBuf>,
    /// Block the cells under the polygons and lines of this GeoJSON file (in the DEM's map
    /// coordinates); lines are closed so that no diagonal move slips through them.
    #[arg(long, value_name = "F.geojson")]
    pub barriers: Option<PathBuf>,
}

impl BarrierArgs {
    /// Whether any barrier flag is given.
    #[must_use]
    pub fn any(&self) -> bool {
        self.barrier_mask.is_some() || self.barriers.is_some()
    }

    /// Adds the barrier cells to `options.obstacles`, and returns how many cells it blocks
    /// that were free of other obstacles (0 without a mask).
    ///
    /// # Errors
    /// An unreadable mask, or one whose size is not the DEM's (naming the file and both sizes);
    /// a barrier file that is not GeoJSON or holds no polygon or line.
    pub fn apply(
        &self,
        dem: &Raster<f32>,
        read: &ReadOptions,
        options: &mut TerrainOptions,
    ) -> Result<u64> {
        let mut added = self.apply_mask(dem, read, options)?;
        if let Some(path) = &self.barriers {
            let shapes = lstar_io::barriers::read_barriers(
                path,
                dem.width(),
                dem.height(),
                dem.geotransform,
            )
            .with_context(|| format!("--barriers {}", path.display()))?;
            let blocked = shapes
                .data()
                .iter()
                .map(|&b| if b { 1.0 } else { 0.0 })
                .collect();
            added += block(
                dem,
                &Raster::new(dem.width(), dem.height(), blocked)?,
                options,
            )?;
        }
        Ok(added)
    }

    fn apply_mask(
        &self,
        dem: &Raster<f32>,
        read: &ReadOptions,
        options: &mut TerrainOptions,
    ) -> Result<u64> {
        let Some(path) = &self.barrier_mask else {
            return Ok(0);
        };
        // The mask's own extension decides its format, whatever --format says of the DEM.
        let read = ReadOptions {
            format: None,
            ..read.clone()
        };
        let mask = lstar_io::read_raster(path, &read)
            .with_context(|| format!("--barrier-mask {}", path.display()))?;
        if (mask.width(), mask.height()) != (dem.width(), dem.height()) {
            bail!(
                "--barrier-mask {}: {} x {} cells, but the DEM has {} x {}; give a mask on the \
                 DEM's grid",
                path.display(),
                mask.width(),
                mask.height(),
                dem.width(),
                dem.height()
            );
        }
        block(dem, &mask, options)
    }
}

/// Blocks the cells where `mask` is non-zero and not NaN; returns how many finite cells of the
/// DEM that blocks that were free of other obstacles.
fn block(dem: &Raster<f32>, mask: &Raster<f32>, options: &mut TerrainOptions) -> Result<u64> {
    let mut blocked = match options.obstacles.take() {
        Some(m) => m.data().to_vec(),
        None => vec![false; dem.len()],
    };
    let mut added = 0;
    for ((b, &m), &z) in blocked.iter_mut().zip(mask.data()).zip(dem.data()) {
        if m != 0.0 && !m.is_nan() && !*b {
            *b = true;
            added += u64::from(z.is_finite());
        }
    }
    let obstacles = Raster::new(dem.width(), dem.height(), blocked)?;
    options.obstacles = Some(obstacles);
    Ok(added)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_nonzero_cells_and_refuses_other_sizes() {
        let dir = std::env::temp_dir().join(format!("lstar-barrier-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mask = dir.join("mask.asc");
        std::fs::write(
            &mask,
            "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\nNODATA_value -9999\n\
             0 1 0\n-9999 2 0\n",
        )
        .unwrap();
        let dem = Raster::new(3, 2, vec![0.0f32; 6]).unwrap();
        let args = BarrierArgs {
            barrier_mask: Some(mask.clone()),
            barriers: None,
        };
        let mut options = TerrainOptions::default();
        let added = args
            .apply(&dem, &ReadOptions::default(), &mut options)
            .unwrap();
        assert_eq!(added, 2);
        let blocked = options.obstacles.unwrap();
        assert_eq!(blocked.data(), &[false, true, false, false, true, false]);
        let small = Raster::new(2, 2, vec![0.0f32; 4]).unwrap();
        let e = args
            .apply(
                &small,
                &ReadOptions::default(),
                &mut TerrainOptions::default(),
            )
            .unwrap_err()
            .to_string();
        assert!(e.contains("mask.asc") && e.contains("3 x 2"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
