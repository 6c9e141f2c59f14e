//! Isochrone GeoJSON (lines and bands) opened by GDAL: `ogrinfo` must report the feature count,
//! the geometry type and the raster's EPSG code (the files are in map coordinates with a legacy
//! `crs` member), and GDAL's re-emission of the file (`ogr2ogr`) must hold as many vertices as
//! ours. GDAL 3.6 (Debian 12) has no `ogrinfo -json`, so the summary is read as text.

mod gdal_support;

use std::path::Path;
use std::process::Command;

use gdal_support::{gdal_or_skip, ogrinfo_summary, run, summary_field};
use lstar_io::isochrones::{isochrones, Isochrones};
use lstar_terrain::{Crs, GeoTransform, Raster};
use serde_json::Value;

const W: usize = 50;
const H: usize = 40;

/// A UTM raster (EPSG:32611, 30 m cells) and a cone of cost around (20, 18).
fn scene() -> (Raster<f32>, Vec<f64>) {
    let gt = GeoTransform {
        origin_x: 500_000.0,
        origin_y: 4_000_000.0,
        pixel_x: 30.0,
        pixel_y: -30.0,
    };
    let dem = Raster::new(W, H, vec![0f32; W * H])
        .unwrap()
        .with_geotransform(gt)
        .unwrap()
        .with_crs(Crs::epsg(32611, false));
    #[allow(clippy::cast_precision_loss)]
    let cost = (0..W * H)
        .map(|i| ((i % W) as f64 - 20.0).hypot((i / W) as f64 - 18.0) * 30.0)
        .collect();
    (dem, cost)
}

/// The number of positions in a GeoJSON geometry.
fn vertices(geometry: &Value) -> usize {
    fn count(v: &Value) -> usize {
        match v.as_array() {
            Some(a) if a.first().is_some_and(Value::is_number) => 1,
            Some(a) => a.iter().map(count).sum(),
            None => 0,
        }
    }
    count(&geometry["coordinates"])
}

fn total_vertices(collection: &Value) -> usize {
    collection["features"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| vertices(&f["geometry"]))
        .sum()
}

fn check(file: &Path, ours: &Value, geometry: &str) {
    let summary = ogrinfo_summary(file);
    let features = ours["features"].as_array().unwrap().len();
    assert_eq!(
        summary_field(&summary, "Feature Count:"),
        features.to_string()
    );
    assert_eq!(summary_field(&summary, "Geometry:"), geometry);
    let wkt = summary.split("Layer SRS WKT:").nth(1).unwrap_or("");
    assert!(wkt.contains("WGS 84 / UTM zone 11N"), "{summary}");
    assert!(wkt.contains("ID[\"EPSG\",32611]"), "{summary}");
    let again = run(Command::new("ogr2ogr")
        .args(["-f", "GeoJSON", "/vsistdout/"])
        .arg(file));
    let gdal: Value = serde_json::from_slice(&again.stdout).unwrap();
    assert_eq!(
        total_vertices(&gdal),
        total_vertices(ours),
        "{}",
        file.display()
    );
    println!(
        "{}: {features} features, {geometry}, {} vertices, EPSG 32611",
        file.display(),
        total_vertices(ours)
    );
}

#[test]
fn gdal_opens_isochrone_lines_and_bands() {
    if !gdal_or_skip() {
        return;
    }
    let (dem, cost) = scene();
    let dir = tempfile::tempdir().unwrap();
    let levels = [150.0, 300.0, 450.0];
    for (kind, name, geometry) in [
        (Isochrones::Lines, "lines.geojson", "Multi Line String"),
        (Isochrones::Bands, "bands.geojson", "Multi Polygon"),
    ] {
        let value = isochrones(&dem, &cost, &levels, kind).unwrap();
        let file = dir.path().join(name);
        std::fs::write(&file, serde_json::to_string(&value).unwrap()).unwrap();
        check(&file, &value, geometry);
    }
}
