//! The GeoTIFF writer against GDAL: for a projected, a geographic (also PixelIsPoint) and an
//! ungeoreferenced input, rasters of f64, f32, u8 and u32 aligned with it are written, and
//! `gdalinfo -stats -json` must report the same size, transform, CRS, nodata, block layout and
//! statistics, and `gdal_translate` the same value in every cell; our reader must read them back.

mod gdal_support;

use std::path::{Path, PathBuf};
use std::process::Command;

use gdal_support::{band_f64, gdal_or_skip, gdalinfo, raster_epsg, run};
use lstar_io::geotiff_write::{write_geotiff, Chunking, GeoTiffOptions, Predictor, Sample, TILE};
use lstar_io::{read_raster, Raster, ReadOptions};
use serde_json::Value;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

/// The inputs: name, file, EPSG code GDAL must report.
fn inputs(tmp: &Path) -> Vec<(&'static str, PathBuf, Option<u64>)> {
    let geo = tmp.join("geographic.tif");
    let a_ullr = [
        "-a_srs",
        "EPSG:4326",
        "-a_ullr",
        "7.0",
        "46.5",
        "7.006",
        "46.495",
    ];
    run(Command::new("gdal_translate")
        .arg("-q")
        .args(a_ullr)
        .arg(fixture("tiny.asc"))
        .arg(&geo));
    let point = tmp.join("geographic_point.tif");
    run(Command::new("gdal_translate")
        .args(["-q", "-mo", "AREA_OR_POINT=Point"])
        .args(a_ullr)
        .arg(fixture("tiny.asc"))
        .arg(&point));
    let mut v = vec![
        ("projected", fixture("tiny_f32_deflate.tif"), Some(32611)),
        ("geographic", geo, Some(4326)),
        ("pixel-is-point", point, Some(4326)),
        ("ungeoreferenced", fixture("tiny.map"), None),
    ];
    if let Some(data) = gdal_support::external::data_root() {
        v.push(("lidar", data.join("dem/lidar_dem_1m.tif"), Some(26915)));
    }
    v
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// Checks one written file against GDAL and our reader; `want` holds the cell values (NaN =
/// nodata).
fn check<T: Sample>(
    file: &Path,
    raster: &Raster<T>,
    want: &[f64],
    nodata: f64,
    epsg: Option<u64>,
    tmp: &Path,
) {
    let name = file.display();
    let info = gdalinfo(file, true);
    let size: Vec<u64> = serde_json::from_value(info["size"].clone()).unwrap();
    assert_eq!(
        size,
        [raster.width() as u64, raster.height() as u64],
        "{name}"
    );
    let gt: Vec<f64> = serde_json::from_value(info["geoTransform"].clone()).unwrap();
    let mine = raster.geotransform.to_gdal();
    assert!(
        gt.iter().zip(mine).all(|(&a, b)| close(a, b)),
        "{name}: GDAL {gt:?} vs {mine:?}"
    );
    assert_eq!(raster_epsg(&info), epsg, "{name}: EPSG");
    if epsg.is_none() {
        let wkt = info
            .pointer("/coordinateSystem/wkt")
            .and_then(Value::as_str);
        assert!(wkt.is_none_or(str::is_empty), "{name}: CRS {wkt:?}");
    }
    let band = &info["bands"][0];
    assert_eq!(band["noDataValue"].as_f64(), Some(nodata), "{name}");
    assert_eq!(
        info.pointer("/metadata/IMAGE_STRUCTURE/COMPRESSION")
            .and_then(Value::as_str),
        Some("DEFLATE"),
        "{name}"
    );
    let valid: Vec<f64> = want.iter().copied().filter(|v| !v.is_nan()).collect();
    let min = valid.iter().copied().fold(f64::INFINITY, f64::min);
    let max = valid.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mean = valid.iter().sum::<f64>() / valid.len() as f64;
    // GDAL prints statistics rounded (to about 6 digits); the cells are compared exactly below.
    let near = |a: f64, b: f64| (a - b).abs() <= 1e-3 * b.abs().max(1.0);
    assert!(
        near(band["minimum"].as_f64().unwrap(), min),
        "{name}: min {} vs {min}",
        band["minimum"]
    );
    assert!(
        near(band["maximum"].as_f64().unwrap(), max),
        "{name}: max {} vs {max}",
        band["maximum"]
    );
    let gdal_mean = band["mean"].as_f64().unwrap();
    assert!(near(gdal_mean, mean), "{name}: mean {gdal_mean} vs {mean}");
    let cells = band_f64(file, tmp);
    for (i, (&g, &w)) in cells.iter().zip(want).enumerate() {
        let ok = if w.is_nan() { g == nodata } else { g == w };
        assert!(ok, "{name}: cell {i}: GDAL {g}, wrote {w}");
    }
    let back = read_raster(file, &ReadOptions::default()).unwrap();
    assert_eq!(back.geotransform, raster.geotransform, "{name}");
    assert_eq!(back.crs.epsg.map(u64::from), epsg, "{name}");
    assert_eq!(back.nodata, Some(nodata), "{name}");
    for (i, (&b, &w)) in back.data().iter().zip(want).enumerate() {
        #[allow(clippy::cast_possible_truncation)]
        let ok = if w.is_nan() {
            b.is_nan()
        } else {
            b == w as f32
        };
        assert!(ok, "{name}: cell {i}: read back {b}, wrote {w}");
    }
}

/// `f` applied to every cell, keeping georeferencing.
fn derived<T: Copy>(dem: &Raster<f32>, f: impl Fn(usize, f32) -> T) -> Raster<T> {
    let data = dem
        .data()
        .iter()
        .enumerate()
        .map(|(i, &z)| f(i, z))
        .collect();
    let mut r = Raster::new(dem.width(), dem.height(), data)
        .unwrap()
        .with_geotransform(dem.geotransform)
        .unwrap()
        .with_crs(dem.crs.clone());
    r.nodata = None;
    r
}

#[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
fn write_all_types(label: &str, input: &Path, epsg: Option<u64>, tmp: &Path) {
    let dem = read_raster(input, &ReadOptions::default()).unwrap();
    let like = GeoTiffOptions::like(input).unwrap();
    let out = |ty: &str| tmp.join(format!("{label}_{ty}.tif"));
    let opts = |nodata: f64| GeoTiffOptions {
        nodata: Some(nodata),
        ..like.clone()
    };

    let cost = derived(&dem, |i, z| {
        if z.is_nan() {
            f64::NAN
        } else {
            f64::from(z) * 1.5 + i as f64 / 7.0
        }
    });
    write_geotiff(&out("f64"), &cost, &opts(-1.0)).unwrap();
    check(&out("f64"), &cost, cost.data(), -1.0, epsg, tmp);
    // The raster type is copied as read.
    let area_or_point = |f: &Path| {
        gdalinfo(f, false)
            .pointer("/metadata//AREA_OR_POINT")
            .cloned()
    };
    let want = if input.extension().is_some_and(|e| e == "tif") {
        area_or_point(input)
    } else {
        // No CRS, so no GeoKeys at all.
        None
    };
    assert_eq!(area_or_point(&out("f64")), want, "{label}");

    let heights = derived(&dem, |_, z| z);
    write_geotiff(&out("f32"), &heights, &opts(f64::from(-9999.0f32))).unwrap();
    let want: Vec<f64> = heights.data().iter().map(|&z| f64::from(z)).collect();
    check(&out("f32"), &heights, &want, -9999.0, epsg, tmp);

    let links = derived(&dem, |i, z| if z.is_nan() { 255u8 } else { (i % 9) as u8 });
    write_geotiff(&out("u8"), &links, &opts(255.0)).unwrap();
    let want: Vec<f64> = links
        .data()
        .iter()
        .map(|&v| if v == 255 { f64::NAN } else { f64::from(v) })
        .collect();
    check(&out("u8"), &links, &want, 255.0, epsg, tmp);

    let alloc = derived(
        &dem,
        |i, z| if z.is_nan() { 0u32 } else { 1 + i as u32 * 97 },
    );
    write_geotiff(&out("u32"), &alloc, &opts(0.0)).unwrap();
    let want: Vec<f64> = alloc
        .data()
        .iter()
        .map(|&v| if v == 0 { f64::NAN } else { f64::from(v) })
        .collect();
    check(&out("u32"), &alloc, &want, 0.0, epsg, tmp);
}

#[test]
fn gdal_reads_what_we_write() {
    if !gdal_or_skip() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    for (label, input, epsg) in inputs(dir.path()) {
        write_all_types(label, &input, epsg, dir.path());
        println!("{label}: f64, f32, u8 and u32 match GDAL");
    }
}

#[test]
fn large_rasters_are_tiled_and_gdal_reads_them() {
    if !gdal_or_skip() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let src = read_raster(&fixture("tiny_f32_deflate.tif"), &ReadOptions::default()).unwrap();
    // 1030 × 1100 cells: past the tiling threshold, with partial tiles on both edges.
    let (w, h) = (1030, 1100);
    let data: Vec<f32> = (0..w * h)
        .map(|i| {
            if i % 101 == 0 {
                f32::NAN
            } else {
                (i % 5000) as f32 * 0.25
            }
        })
        .collect();
    let raster = Raster::new(w, h, data)
        .unwrap()
        .with_geotransform(src.geotransform)
        .unwrap()
        .with_crs(src.crs.clone());
    let file = dir.path().join("large.tif");
    let options = GeoTiffOptions {
        nodata: Some(-9999.0),
        ..GeoTiffOptions::like(&fixture("tiny_f32_deflate.tif")).unwrap()
    };
    write_geotiff(&file, &raster, &options).unwrap();
    let info = gdalinfo(&file, false);
    assert_eq!(info["bands"][0]["block"], serde_json::json!([TILE, TILE]));
    let want: Vec<f64> = raster.data().iter().map(|&v| f64::from(v)).collect();
    check(&file, &raster, &want, -9999.0, Some(32611), dir.path());

    // Strips on request, and explicit small tiles.
    for (chunking, block) in [
        (Chunking::Strips, serde_json::json!([w, 15])),
        (Chunking::Tiles(64), serde_json::json!([64, 64])),
    ] {
        let options = GeoTiffOptions {
            chunking,
            ..options.clone()
        };
        write_geotiff(&file, &raster, &options).unwrap();
        assert_eq!(gdalinfo(&file, false)["bands"][0]["block"], block);
        check(&file, &raster, &want, -9999.0, Some(32611), dir.path());
    }
}

#[test]
fn writes_are_atomic() {
    let dir = tempfile::tempdir().unwrap();
    let raster = Raster::new(2, 2, vec![1.0f32, 2.0, 3.0, 4.0]).unwrap();
    let file = dir.path().join("keep.tif");
    write_geotiff(&file, &raster, &GeoTiffOptions::default()).unwrap();
    let before = std::fs::read(&file).unwrap();
    // A refused option leaves the existing file as it was, and no temporary file.
    let bad = GeoTiffOptions {
        chunking: Chunking::Tiles(20),
        ..GeoTiffOptions::default()
    };
    let err = write_geotiff(&file, &raster, &bad).unwrap_err();
    assert!(err.to_string().contains("keep.tif"), "{err}");
    assert!(err.to_string().contains("multiple of 16"), "{err}");
    assert_eq!(std::fs::read(&file).unwrap(), before);
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["keep.tif"]);
    // A missing directory: an error naming the file, nothing written.
    let missing = dir.path().join("no/such/dir/out.tif");
    let err = write_geotiff(&missing, &raster, &GeoTiffOptions::default()).unwrap_err();
    assert!(err.to_string().contains("out.tif"), "{err}");
    assert!(!missing.exists());
}

#[test]
fn round_trip_through_our_reader() {
    let dir = tempfile::tempdir().unwrap();
    let src = read_raster(&fixture("tiny_f32_deflate.tif"), &ReadOptions::default()).unwrap();
    for deflate in [true, false] {
        let file = dir.path().join(format!("rt_{deflate}.tif"));
        let options = GeoTiffOptions {
            deflate,
            ..GeoTiffOptions::like(&fixture("tiny_f32_deflate.tif")).unwrap()
        };
        write_geotiff(&file, &src, &options).unwrap();
        let back = read_raster(&file, &ReadOptions::default()).unwrap();
        assert_eq!(back.geotransform, src.geotransform);
        assert_eq!(back.crs.epsg, src.crs.epsg);
        assert_eq!(back.nodata, src.nodata);
        let same = back
            .data()
            .iter()
            .zip(src.data())
            .all(|(a, b)| a == b || (a.is_nan() && b.is_nan()));
        assert!(same, "deflate {deflate}");
    }
}

/// A raster of `T` over the large test grid (1030 × 1100: tiled, partial tiles on both edges).
fn large<T: Copy>(f: impl Fn(usize) -> T) -> Raster<T> {
    let src = read_raster(&fixture("tiny_f32_deflate.tif"), &ReadOptions::default()).unwrap();
    let (w, h) = (1030, 1100);
    Raster::new(w, h, (0..w * h).map(f).collect())
        .unwrap()
        .with_geotransform(src.geotransform)
        .unwrap()
        .with_crs(src.crs.clone())
}

/// What `gdalinfo` reports as the file's predictor (absent for none).
fn gdal_predictor(file: &Path) -> Option<String> {
    gdalinfo(file, false)
        .pointer("/metadata/IMAGE_STRUCTURE/PREDICTOR")
        .and_then(Value::as_str)
        .map(str::to_owned)
}

#[test]
#[allow(clippy::cast_precision_loss, clippy::cast_possible_truncation)]
fn every_predictor_and_level_reads_back_in_gdal() {
    if !gdal_or_skip() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let like = GeoTiffOptions::like(&fixture("tiny_f32_deflate.tif")).unwrap();
    // A smooth surface (what the predictor is for), with nodata holes.
    let value = |i: usize| {
        let (c, r) = ((i % 1030) as f64, (i / 1030) as f64);
        ((c * 0.37).hypot(r * 0.21) * 3.1 + (c / 40.0).sin() * 7.0) * 1.000_000_1
    };
    let cost = large(|i| if i % 97 == 0 { f64::NAN } else { value(i) });
    let heights = large(|i| value(i) as f32);
    let codes = large(|i| ((i / 7) % 17) as u8);
    let numbers = large(|i| (i / 5000) as u32 + 1);
    for (predictor, tag) in [
        (Predictor::None, None),
        (Predictor::FloatingPoint, Some("3")),
        (Predictor::Horizontal, Some("2")),
        (Predictor::Auto, Some("3")),
    ] {
        for level in [0, 1, 9] {
            let options = GeoTiffOptions {
                nodata: Some(-1.0),
                predictor,
                level,
                ..like.clone()
            };
            let label = format!("{predictor:?} level {level}");
            // A file per case: gdalinfo -stats caches statistics beside each file.
            let file = |ty: &str| dir.path().join(format!("{predictor:?}_{level}_{ty}.tif"));
            if predictor != Predictor::Horizontal {
                write_geotiff(&file("f64"), &cost, &options).unwrap();
                assert_eq!(gdal_predictor(&file("f64")).as_deref(), tag, "{label}");
                check(
                    &file("f64"),
                    &cost,
                    cost.data(),
                    -1.0,
                    Some(32611),
                    dir.path(),
                );
                write_geotiff(&file("f32"), &heights, &options).unwrap();
                let want: Vec<f64> = heights.data().iter().map(|&z| f64::from(z)).collect();
                check(&file("f32"), &heights, &want, -1.0, Some(32611), dir.path());
            }
            if predictor != Predictor::FloatingPoint {
                write_geotiff(&file("u8"), &codes, &options).unwrap();
                let want = if predictor == Predictor::Auto {
                    None
                } else {
                    tag
                };
                assert_eq!(gdal_predictor(&file("u8")).as_deref(), want, "{label}");
                let want: Vec<f64> = codes.data().iter().map(|&v| f64::from(v)).collect();
                check(&file("u8"), &codes, &want, -1.0, Some(32611), dir.path());
                write_geotiff(&file("u32"), &numbers, &options).unwrap();
                let want: Vec<f64> = numbers.data().iter().map(|&v| f64::from(v)).collect();
                check(&file("u32"), &numbers, &want, -1.0, Some(32611), dir.path());
            }
            println!("{label}: GDAL reads every sample type");
        }
    }
}

#[test]
fn refused_encodings_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("bad.tif");
    let floats = Raster::new(2, 2, vec![1.0f64, 2.0, 3.0, 4.0]).unwrap();
    let bytes = Raster::new(2, 2, vec![1u8, 2, 3, 4]).unwrap();
    let with = |predictor, level| GeoTiffOptions {
        predictor,
        level,
        ..GeoTiffOptions::default()
    };
    let errors = [
        write_geotiff(&file, &floats, &with(Predictor::Horizontal, 1)).unwrap_err(),
        write_geotiff(&file, &bytes, &with(Predictor::FloatingPoint, 1)).unwrap_err(),
        write_geotiff(&file, &floats, &with(Predictor::Auto, 10)).unwrap_err(),
    ];
    for (err, needle) in errors
        .iter()
        .zip(["horizontal", "floating-point", "level 10"])
    {
        let text = err.to_string();
        assert!(text.contains("bad.tif") && text.contains(needle), "{text}");
    }
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(48))]

    /// Any finite f32 values, any size, any tiling: the predictors are undone exactly.
    #[test]
    fn predictors_round_trip_through_our_reader(
        w in 1usize..70,
        h in 1usize..70,
        seed in proptest::prelude::any::<u64>(),
        tiles in proptest::bool::ANY,
        level in 0u32..10,
    ) {
        let mut state = seed | 1;
        let data: Vec<f32> = (0..w * h)
            .map(|_| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                #[allow(clippy::cast_possible_truncation)]
                let v = f32::from_bits((state >> 32) as u32);
                if v.is_finite() { v } else { 0.5 }
            })
            .collect();
        let raster = Raster::new(w, h, data).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("r.tif");
        for predictor in [Predictor::None, Predictor::FloatingPoint] {
            let options = GeoTiffOptions {
                predictor,
                level,
                chunking: if tiles { Chunking::Tiles(16) } else { Chunking::Strips },
                ..GeoTiffOptions::default()
            };
            write_geotiff(&file, &raster, &options).unwrap();
            let back = read_raster(&file, &ReadOptions::default()).unwrap();
            proptest::prop_assert_eq!(back.data(), raster.data());
        }
    }
}
