//! GeoJSON and CSV paths: RFC 7946 shape (type first, WGS 84, no `crs`), the native form with
//! the legacy `crs` member, compact output, and round trips through the readers.

use std::path::{Path, PathBuf};

use lstar_io::export::{parse_csv_path, parse_geojson_path, to_csv, to_geojson};
use lstar_io::wgs84::ToWgs84;
use lstar_io::{
    read_csv_path, read_geojson_path, read_raster, write_csv_path, write_geojson_path, Crs,
    GeoJsonCrs, GeoJsonOptions, IoError, IoErrorKind, ReadOptions, SearchLabel,
};
use lstar_terrain::{CostModel, Neighbourhood, PathMetrics, PathStep, Raster, TerrainSpace};
use proptest::prelude::*;
use serde_json::Value;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

const LABEL: SearchLabel<'static> = SearchLabel {
    algorithm: "lstar",
    expansions: 17,
};

/// A path on tiny.asc (EPSG:32611, 30 m cells), measured by the terrain crate.
fn sample() -> (Raster<f32>, PathMetrics) {
    let dem = read_raster(&fixture("tiny.asc"), &ReadOptions::default()).unwrap();
    let space = TerrainSpace::new(&dem, Neighbourhood::Eight, CostModel::slope_rule()).unwrap();
    let cells = [(0, 0), (1, 1), (2, 1), (3, 1), (4, 2), (5, 3), (5, 4)];
    let nodes: Vec<u32> = cells.iter().map(|&(c, r)| (r * 6 + c) as u32).collect();
    let metrics = PathMetrics::compute(&space, &nodes).unwrap();
    (dem, metrics)
}

const NATIVE: GeoJsonOptions = GeoJsonOptions {
    crs: GeoJsonCrs::Native,
    pretty: false,
    cost_unit: None,
};

#[test]
fn rfc7946_feature_in_wgs84_with_type_first() {
    let (dem, m) = sample();
    let text = to_geojson(&m, &dem.crs, &LABEL, &GeoJsonOptions::default()).unwrap();
    assert!(text.starts_with(r#"{"type":"Feature""#), "{text}");
    assert!(!text.contains('\n'), "compact by default");
    let v: Value = serde_json::from_str(&text).unwrap();
    assert!(v.get("crs").is_none());
    assert_eq!(v["geometry"]["type"], "LineString");
    let coords = v["geometry"]["coordinates"].as_array().unwrap();
    assert_eq!(coords.len(), 7);
    // UTM 11N near its central meridian (-117°), 4000 km north of the equator: about 36.1°N.
    let to = ToWgs84::new(&dem.crs).unwrap().unwrap();
    for (c, s) in coords.iter().zip(&m.steps) {
        let (lon, lat) = to.lon_lat(s.x, s.y).unwrap();
        assert_eq!(c[0].as_f64(), Some(lon));
        assert_eq!(c[1].as_f64(), Some(lat));
        assert_eq!(c[2].as_f64(), Some(s.z));
        assert!(
            (-117.0..-116.99).contains(&lon) && (36.1..36.2).contains(&lat),
            "{lon} {lat}"
        );
    }
    let p = &v["properties"];
    assert_eq!(p["cost"].as_f64(), Some(m.cost));
    assert_eq!(p["algorithm"], "lstar");
    assert_eq!(p["expansions"], 17);
    assert_eq!(p["crs_label"], "EPSG:32611");
    let pretty = GeoJsonOptions {
        pretty: true,
        ..GeoJsonOptions::default()
    };
    assert!(to_geojson(&m, &dem.crs, &LABEL, &pretty)
        .unwrap()
        .contains('\n'));
}

#[test]
fn native_feature_collection_with_legacy_crs() {
    let (dem, m) = sample();
    let text = to_geojson(&m, &dem.crs, &LABEL, &NATIVE).unwrap();
    assert!(text.starts_with(r#"{"type":"FeatureCollection""#), "{text}");
    let v: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(
        v["crs"]["properties"]["name"],
        "urn:ogc:def:crs:EPSG::32611"
    );
    let first = &v["features"][0]["geometry"]["coordinates"][0];
    assert_eq!(
        (first[0].as_f64(), first[1].as_f64()),
        (Some(m.steps[0].x), Some(m.steps[0].y))
    );
    // Without an EPSG code there is no crs member at all.
    let text = to_geojson(&m, &Crs::default(), &LABEL, &NATIVE).unwrap();
    assert!(!text.contains("\"crs\""), "{text}");
}

#[test]
fn unknown_crs_keeps_map_coordinates_and_wkt_only_is_refused() {
    let (_, m) = sample();
    let text = to_geojson(&m, &Crs::default(), &LABEL, &GeoJsonOptions::default()).unwrap();
    let (back, epsg) = parse_geojson_path(text.as_bytes()).unwrap();
    assert_eq!(epsg, None);
    assert_eq!(
        (back.steps[3].x, back.steps[3].y),
        (m.steps[3].x, m.steps[3].y)
    );
    let wkt_only = Crs {
        wkt: Some("LOCAL_CS[\"site grid\"]".into()),
        ..Crs::default()
    };
    let e = to_geojson(&m, &wkt_only, &LABEL, &GeoJsonOptions::default()).unwrap_err();
    assert!(matches!(e.kind(), IoErrorKind::Unsupported { .. }), "{e}");
    assert!(e.to_string().contains("EPSG"), "{e}");
    // The native form needs no conversion.
    assert!(to_geojson(&m, &wkt_only, &LABEL, &NATIVE).is_ok());
}

#[test]
fn geojson_files_round_trip() {
    let (dem, m) = sample();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("path.geojson");
    write_geojson_path(&file, &m, &dem.crs, &LABEL, &NATIVE).unwrap();
    let (back, epsg) = read_geojson_path(&file).unwrap();
    assert_eq!(epsg, Some(32611));
    assert_eq!(
        back.cells,
        m.steps.iter().map(|s| (s.col, s.row)).collect::<Vec<_>>()
    );
    for (b, s) in back.steps.iter().zip(&m.steps) {
        assert_eq!(
            (b.x, b.y, b.z, b.slope, b.cumulative_cost),
            (s.x, s.y, s.z, s.slope, s.cost)
        );
    }
    let p = &back.properties;
    assert_eq!((p.cost, p.ascent, p.descent), (m.cost, m.ascent, m.descent));
    assert_eq!((p.algorithm.as_str(), p.expansions), ("lstar", 17));
    // Errors name the member.
    let e = parse_geojson_path(
        br#"{"type":"Feature","geometry":{"type":"Point","coordinates":[0,0]}}"#,
    )
    .unwrap_err();
    assert!(e.to_string().contains("geometry.type"), "{e}");
    assert!(matches!(
        parse_geojson_path(b"{nope"),
        Err(IoError {
            kind: IoErrorKind::Json { .. },
            ..
        })
    ));
}

#[test]
fn csv_round_trip() {
    let (_, m) = sample();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("path.csv");
    write_csv_path(&file, &m).unwrap();
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(text.starts_with("col,row,x,y,z,slope,cumulative_cost\n"));
    assert_eq!(text.lines().count(), 8);
    let back = read_csv_path(&file).unwrap();
    for (b, s) in back.iter().zip(&m.steps) {
        assert_eq!((b.col, b.row, b.x, b.y, b.z), (s.col, s.row, s.x, s.y, s.z));
        assert_eq!((b.slope, b.cumulative_cost), (s.slope, s.cost));
    }
    let e = parse_csv_path(b"col,row,x,y,z,slope,cumulative_cost\n1,2,3\n").unwrap_err();
    assert!(e.to_string().contains("line 2"), "{e}");
}

fn metrics_of(steps: &[(usize, usize, f64, f64, f64, f64, f64)]) -> PathMetrics {
    PathMetrics {
        planar_length: 2.0,
        surface_length: 3.0,
        ascent: 4.0,
        descent: 5.0,
        max_slope: 0.5,
        cost: 1.5,
        steps: steps
            .iter()
            .map(|&(col, row, x, y, z, slope, cost)| PathStep {
                node: 0,
                col,
                row,
                x,
                y,
                z,
                ds: 1.0,
                dh: 0.0,
                slope,
                distance: 0.0,
                cost,
            })
            .collect(),
    }
}

proptest! {
    #[test]
    fn csv_and_native_geojson_round_trip_any_finite_path(
        steps in prop::collection::vec(
            (0usize..10_000, 0usize..10_000, -1e7f64..1e7, -1e7f64..1e7, -500f64..9000.0, -5f64..5.0, 0f64..1e9),
            1..40,
        )
    ) {
        let m = metrics_of(&steps);
        let csv = parse_csv_path(to_csv(&m).as_bytes()).unwrap();
        let text = to_geojson(&m, &Crs::epsg(2056, false), &LABEL, &NATIVE).unwrap();
        let (back, epsg) = parse_geojson_path(text.as_bytes()).unwrap();
        prop_assert_eq!(epsg, Some(2056));
        prop_assert_eq!(back.properties.cost, 1.5);
        for ((c, g), s) in csv.iter().zip(&back.steps).zip(&m.steps) {
            prop_assert_eq!((c.col, c.row, c.x, c.y, c.z, c.slope, c.cumulative_cost), (s.col, s.row, s.x, s.y, s.z, s.slope, s.cost));
            prop_assert_eq!((g.x, g.y, g.z, g.slope, g.cumulative_cost), (s.x, s.y, s.z, s.slope, s.cost));
        }
    }
}
