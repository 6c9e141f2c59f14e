//! GeoJSON/CSV round trips (the PNG/SVG renderers are tested in `render.rs`).

use std::path::{Path, PathBuf};

use lstar_io::export::{parse_csv_path, parse_geojson_path, to_csv, to_geojson};
use lstar_io::{
    read_csv_path, read_geojson_path, read_raster, write_csv_path, write_geojson_path, Crs,
    IoError, PathExport, PathProperties, Raster, ReadOptions, StepRecord,
};
use proptest::prelude::*;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

fn sample_path() -> (Raster<f32>, PathExport) {
    let raster = read_raster(&fixture("tiny.asc"), &ReadOptions::default()).unwrap();
    let cells = vec![(0, 0), (1, 1), (2, 1), (3, 2), (4, 3), (5, 4)];
    let costs = [0.0, 45.2, 76.0, 120.5, 170.25, 230.0];
    let props = PathProperties {
        cost: 230.0,
        algorithm: "lstar".into(),
        expansions: 17,
        ..Default::default()
    };
    let export = PathExport::from_raster(&raster, &cells, &costs, props).unwrap();
    (raster, export)
}

#[test]
fn from_raster_fills_steps_and_summary() {
    let (raster, p) = sample_path();
    assert_eq!(p.steps.len(), 6);
    assert_eq!((p.steps[0].x, p.steps[0].y), raster.cell_to_map(0, 0));
    assert_eq!(p.steps[1].z, 111.5);
    assert!(p.properties.ascent > 0.0 && p.properties.descent == 0.0);
    assert!((p.properties.planar_length - (4.0 * 30.0 * 2f64.sqrt() + 30.0)).abs() < 1e-9);
    assert!(p.properties.surface_length > p.properties.planar_length);
    assert!(
        PathExport::from_raster(&raster, &[(9, 9)], &[0.0], PathProperties::default()).is_err()
    );
}

#[test]
fn geojson_round_trip_with_crs() {
    let (raster, p) = sample_path();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("path.geojson");
    write_geojson_path(&file, &p, &raster.crs).unwrap();
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(text.contains("urn:ogc:def:crs:EPSG::32611"), "{text}");
    assert!(text.contains("\"LineString\""));
    let (back, epsg) = read_geojson_path(&file).unwrap();
    assert_eq!(back, p);
    assert_eq!(epsg, Some(32611));
    // No CRS member when the EPSG code is unknown.
    let v = to_geojson(&p, &Crs::default());
    assert!(v.get("crs").is_none());
    // Errors name the member.
    let e = parse_geojson_path(
        br#"{"type":"Feature","geometry":{"type":"Point","coordinates":[0,0]}}"#,
    )
    .unwrap_err();
    assert!(e.to_string().contains("geometry.type"), "{e}");
    assert!(matches!(
        parse_geojson_path(b"{nope"),
        Err(IoError::Json { .. })
    ));
}

#[test]
fn csv_round_trip() {
    let (_, p) = sample_path();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("path.csv");
    write_csv_path(&file, &p.steps).unwrap();
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(text.starts_with("col,row,x,y,z,slope,cumulative_cost\n"));
    assert_eq!(text.lines().count(), 7);
    assert_eq!(read_csv_path(&file).unwrap(), p.steps);
    let e = parse_csv_path(b"col,row,x,y,z,slope,cumulative_cost\n1,2,3\n").unwrap_err();
    assert!(e.to_string().contains("line 2"), "{e}");
}

proptest! {
    #[test]
    fn csv_and_geojson_round_trip_any_finite_path(
        steps in prop::collection::vec(
            (0usize..10_000, 0usize..10_000, -1e7f64..1e7, -1e7f64..1e7, -500f64..9000.0, -5f64..5.0, 0f64..1e9),
            1..40,
        )
    ) {
        let steps: Vec<StepRecord> = steps
            .into_iter()
            .map(|(col, row, x, y, z, slope, cumulative_cost)| StepRecord { col, row, x, y, z, slope, cumulative_cost })
            .collect();
        prop_assert_eq!(parse_csv_path(to_csv(&steps).as_bytes()).unwrap(), steps.clone());
        let p = PathExport {
            cells: steps.iter().map(|s| (s.col, s.row)).collect(),
            steps,
            properties: PathProperties { cost: 1.5, planar_length: 2.0, surface_length: 3.0, ascent: 4.0, descent: 5.0, max_slope: 0.5, algorithm: "astar".into(), expansions: 99, cost_unit: "s".into() },
        };
        let text = serde_json::to_vec(&to_geojson(&p, &Crs::epsg(2056, false))).unwrap();
        let (back, epsg) = parse_geojson_path(&text).unwrap();
        prop_assert_eq!(back, p);
        prop_assert_eq!(epsg, Some(2056));
    }
}
