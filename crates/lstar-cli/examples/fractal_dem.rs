//! Writes a generated (not real) fractal DEM as GeoTIFF, for memory and speed measurements of
//! `lstar cost`:
//!
//! ```text
//! cargo run --release -p lstar-cli --example fractal_dem -- SIDE SEED OUT.tif
//! ```

use std::path::PathBuf;

use lstar_cli::generate::{fractal, FractalSpec};
use lstar_io::geotiff_write::{write_geotiff, GeoTiffOptions};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [side, seed, out] = &args[..] else {
        eprintln!("usage: fractal_dem SIDE SEED OUT.tif");
        std::process::exit(2);
    };
    let side: usize = side.parse().expect("SIDE: a number of cells");
    let seed: u64 = seed.parse().expect("SEED: an integer");
    let raster = fractal(&FractalSpec::square(side, seed)).expect("generated DEM");
    let options = GeoTiffOptions {
        nodata: Some(-9999.0),
        ..GeoTiffOptions::default()
    };
    write_geotiff(&PathBuf::from(out), &raster, &options).expect("write the DEM");
    println!(
        "{out}: generated {side} x {side} fractal DEM, seed {seed}, cell {} m",
        raster.geotransform.pixel_x
    );
}
