//! Times the GeoTIFF writer on a float64 cost surface with each predictor and zlib level:
//! seconds (median of 3) and file size, for the surface and for it narrowed to float32.
//!
//! `cargo run --release -p lstar-io --example write_speed -- COST.tif [LEVEL,…]`
//!
//! `COST.tif` is a float64 GeoTIFF such as `lstar cost` writes; levels default to 1,3,6.
//! `RAYON_NUM_THREADS=1` compresses on one core.

use std::path::Path;
use std::time::Instant;

use lstar_io::geotiff_write::{write_geotiff, GeoTiffOptions, Predictor, Sample};
use lstar_io::Raster;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(input) = args.first() else {
        eprintln!("usage: write_speed COST.tif [LEVEL,…]");
        std::process::exit(2);
    };
    let levels: Vec<u32> = args.get(1).map_or(vec![1, 3, 6], |l| {
        l.split(',')
            .map(|v| v.parse().expect("a level 0-9"))
            .collect()
    });
    let cost = read_f64(Path::new(input));
    #[allow(clippy::cast_possible_truncation)]
    let narrow: Vec<f32> = cost.data().iter().map(|&v| v as f32).collect();
    let narrow = Raster::new(cost.width(), cost.height(), narrow).expect("same size");
    let dir = tempfile::tempdir().expect("a temporary directory");
    for predictor in [Predictor::None, Predictor::Auto] {
        for &level in &levels {
            let options = GeoTiffOptions {
                nodata: Some(-1.0),
                predictor,
                level,
                ..GeoTiffOptions::default()
            };
            let (t64, s64) = time(&dir.path().join("c64.tif"), &cost, &options);
            let (t32, s32) = time(&dir.path().join("c32.tif"), &narrow, &options);
            println!(
                "predictor {predictor:?}, level {level}: f64 {t64:.3} s {:.1} MB | f32 {t32:.3} s {:.1} MB",
                s64 / 1e6,
                s32 / 1e6
            );
        }
    }
}

/// Median seconds of 3 writes and the file size in bytes.
fn time<T: Sample>(path: &Path, raster: &Raster<T>, options: &GeoTiffOptions) -> (f64, f64) {
    let mut runs: Vec<f64> = (0..3)
        .map(|_| {
            let t = Instant::now();
            write_geotiff(path, raster, options).expect("write");
            t.elapsed().as_secs_f64()
        })
        .collect();
    runs.sort_by(f64::total_cmp);
    #[allow(clippy::cast_precision_loss)]
    let size = std::fs::metadata(path).expect("written").len() as f64;
    (runs[1], size)
}

/// A one-band float64 GeoTIFF, decoded by the `tiff` crate (our reader gives float32).
fn read_f64(path: &Path) -> Raster<f64> {
    let file = std::fs::File::open(path).expect("COST.tif opens");
    let mut dec = tiff::decoder::Decoder::new(std::io::BufReader::new(file)).expect("a TIFF");
    let (w, h) = dec.dimensions().expect("dimensions");
    let tiff::decoder::DecodingResult::F64(data) = dec.read_image().expect("decoded") else {
        panic!("{}: not float64", path.display());
    };
    Raster::new(w as usize, h as usize, data).expect("one value per cell")
}
