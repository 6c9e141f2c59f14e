//! Routes GDAL opens: a least-cost path on a projected GeoTIFF, a geographic GeoTIFF, an `.asc`
//! with `.prj` and a Moving AI map is written as GeoJSON (RFC 7946, and the native form), and
//! `ogrinfo` must report one feature, a line string with one vertex per path cell, and the CRS:
//! WGS 84 for RFC 7946 output, the raster's EPSG code for the native form. The WGS 84 vertices
//! must equal GDAL's own conversion (`gdaltransform`) of the map coordinates.
//!
//! Every GeoJSON product joins this test.

mod gdal_support;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use gdal_support::{gdal_or_skip, ogrinfo_summary, run};
use lstar_core::LStar;
use lstar_io::{
    read_raster, write_geojson_path, GeoJsonCrs, GeoJsonOptions, ReadOptions, SearchLabel,
};
use lstar_terrain::{CostModel, Neighbourhood, PathMetrics, Raster, TerrainSpace};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

/// The DEMs of `$LSTAR_DATA` this test needs; `None` (skip) on a developer machine without it,
/// a failure on CI.
fn data() -> Option<PathBuf> {
    let dem = gdal_support::external::lstar_data("dem/lidar_dem_1m.tif")?;
    Some(dem.parent()?.parent()?.to_path_buf())
}

/// One case: label, raster file, start and goal cells, the EPSG code of the raster's CRS.
struct Case {
    label: &'static str,
    file: PathBuf,
    from: (usize, usize),
    to: (usize, usize),
    epsg: Option<u32>,
}

fn cases(data: &Path, tmp: &Path) -> Vec<Case> {
    let geographic = tmp.join("srtm_crop.tif");
    run(Command::new("gdal_translate")
        .args(["-q", "-srcwin", "300", "300", "120", "100"])
        .arg(data.join("dem/N44W072.hgt"))
        .arg(&geographic));
    vec![
        Case {
            label: "projected GeoTIFF",
            file: data.join("dem/lidar_dem_1m.tif"),
            from: (50, 60),
            to: (350, 300),
            epsg: Some(26915),
        },
        Case {
            label: "geographic GeoTIFF",
            file: geographic,
            from: (5, 5),
            to: (110, 90),
            epsg: Some(4326),
        },
        Case {
            label: "ASCII grid with .prj",
            file: fixture("tiny.asc"),
            from: (0, 0),
            to: (5, 4),
            epsg: Some(32611),
        },
        Case {
            label: "Moving AI map",
            file: fixture("tiny.map"),
            from: (0, 0),
            to: (4, 3),
            epsg: None,
        },
    ]
}

fn route(dem: &Raster<f32>, from: (usize, usize), to: (usize, usize)) -> PathMetrics {
    let space = TerrainSpace::new(dem, Neighbourhood::Eight, CostModel::slope_rule()).unwrap();
    let node = |(c, r): (usize, usize)| u32::try_from(r * dem.width() + c).unwrap();
    let found = LStar::default()
        .search(&space, node(from), node(to))
        .unwrap();
    let nodes = &found.path().expect("a path").nodes;
    PathMetrics::compute(&space, nodes).unwrap()
}

/// What `ogrinfo` says about a one-layer vector file.
struct OgrInfo {
    features: usize,
    geometry: String,
    epsg: Option<u32>,
    /// The vertices of the first line string, as GDAL prints them.
    vertices: Vec<Vec<f64>>,
}

fn ogrinfo(file: &Path) -> OgrInfo {
    let summary = ogrinfo_summary(file);
    let field = |key: &str| {
        summary
            .lines()
            .find_map(|l| l.strip_prefix(key))
            .unwrap_or_else(|| panic!("{}: no {key} in\n{summary}", file.display()))
            .trim()
            .to_owned()
    };
    // The layer CRS's own ID is the last one of its WKT.
    let wkt = summary.split("Layer SRS WKT:").nth(1).unwrap_or("");
    let wkt = wkt
        .split("Data axis to CRS axis mapping")
        .next()
        .unwrap_or("");
    let epsg = wkt
        .rsplit("ID[\"EPSG\",")
        .next()
        .filter(|_| wkt.contains("ID[\"EPSG\","))
        .and_then(|s| s.split(']').next())
        .and_then(|s| s.trim().parse().ok());
    let full =
        String::from_utf8(run(Command::new("ogrinfo").args(["-ro", "-al"]).arg(file)).stdout)
            .unwrap();
    let line = full
        .lines()
        .map(str::trim)
        .find(|l| l.starts_with("LINESTRING"))
        .unwrap_or_else(|| panic!("{}: no LINESTRING in\n{full}", file.display()));
    let inner = &line[line.find('(').unwrap() + 1..line.rfind(')').unwrap()];
    let vertices = inner
        .split(',')
        .map(|v| v.split_whitespace().map(|n| n.parse().unwrap()).collect())
        .collect();
    OgrInfo {
        features: field("Feature Count:").parse().unwrap(),
        geometry: field("Geometry:"),
        epsg,
        vertices,
    }
}

/// GDAL's conversion of map points to WGS 84 longitude/latitude.
fn gdaltransform(epsg: u32, points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    use std::io::Write as _;
    let mut child = Command::new("gdaltransform")
        .args(["-s_srs", &format!("EPSG:{epsg}"), "-t_srs", "OGC:CRS84"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut input = String::new();
    for (x, y) in points {
        input.push_str(&format!("{x:.10} {y:.10}\n"));
    }
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|n| n.parse().unwrap()).collect();
            (v[0], v[1])
        })
        .collect()
}

fn check_case(case: &Case, tmp: &Path) {
    let dem = read_raster(&case.file, &ReadOptions::default()).unwrap();
    assert_eq!(dem.crs.epsg, case.epsg, "{}", case.label);
    let m = route(&dem, case.from, case.to);
    let n = m.steps.len();
    let label = SearchLabel {
        algorithm: "lstar",
        expansions: 0,
    };
    let with_z = m.steps.iter().all(|s| s.z.is_finite());
    let geometry = if with_z {
        "3D Line String"
    } else {
        "Line String"
    };
    for crs in [GeoJsonCrs::Wgs84, GeoJsonCrs::Native] {
        let file = tmp.join(format!("{}_{crs:?}.geojson", case.label.replace(' ', "_")));
        let options = GeoJsonOptions {
            crs,
            ..GeoJsonOptions::default()
        };
        write_geojson_path(&file, &m, &dem.crs, &label, &options).unwrap();
        let info = ogrinfo(&file);
        let what = format!("{} {crs:?}", case.label);
        assert_eq!(info.features, 1, "{what}");
        assert_eq!(info.geometry, geometry, "{what}");
        assert_eq!(info.vertices.len(), n, "{what}");
        // GeoJSON without a crs member is WGS 84 to GDAL (EPSG:4979, its 3-D form, with
        // heights), whatever the coordinates.
        let rfc = if with_z { 4979 } else { 4326 };
        let want_epsg = match crs {
            GeoJsonCrs::Wgs84 => Some(rfc),
            _ => case.epsg.or(Some(rfc)),
        };
        assert_eq!(info.epsg, want_epsg, "{what}");
        match (crs, case.epsg) {
            (GeoJsonCrs::Wgs84, Some(epsg)) => {
                let points: Vec<(f64, f64)> = m.steps.iter().map(|s| (s.x, s.y)).collect();
                let want = gdaltransform(epsg, &points);
                for (v, w) in info.vertices.iter().zip(&want) {
                    assert!(
                        (v[0] - w.0).abs() < 1e-7 && (v[1] - w.1).abs() < 1e-7,
                        "{what}: vertex {v:?}, GDAL converts to {w:?}"
                    );
                }
            }
            _ => {
                for (v, s) in info.vertices.iter().zip(&m.steps) {
                    assert!(
                        (v[0] - s.x).abs() < 1e-6 && (v[1] - s.y).abs() < 1e-6,
                        "{what}: vertex {v:?} vs map ({}, {})",
                        s.x,
                        s.y
                    );
                }
            }
        }
        println!("{what}: 1 feature, {geometry}, {n} vertices, EPSG {want_epsg:?}");
    }
}

#[test]
fn gdal_opens_every_route() {
    if !gdal_or_skip() {
        return;
    }
    let Some(data) = data() else { return };
    let dir = tempfile::tempdir().unwrap();
    for case in cases(&data, dir.path()) {
        check_case(&case, dir.path());
    }
}
