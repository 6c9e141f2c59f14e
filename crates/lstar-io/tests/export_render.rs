//! GeoJSON/CSV round trips, and the PNG/SVG renderers.
//!
//! Set `LSTAR_IO_RENDER_DIR` to keep the rendered pictures for a look.

#[path = "../../../testing/external.rs"]
mod external;

use std::path::{Path, PathBuf};

use lstar_io::export::{parse_csv_path, parse_geojson_path, to_csv, to_geojson};
use lstar_io::render::{render_image, RenderInput, RenderOptions, Style};
use lstar_io::{
    read_csv_path, read_geojson_path, read_raster, render_png, render_svg, write_csv_path,
    write_geojson_path, Crs, GeoTransform, IoError, PathExport, PathProperties, Raster,
    ReadOptions, StepRecord,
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
            properties: PathProperties { cost: 1.5, planar_length: 2.0, surface_length: 3.0, ascent: 4.0, descent: 5.0, max_slope: 0.5, algorithm: "astar".into(), expansions: 99 },
        };
        let text = serde_json::to_vec(&to_geojson(&p, &Crs::epsg(2056, false))).unwrap();
        let (back, epsg) = parse_geojson_path(&text).unwrap();
        prop_assert_eq!(back, p);
        prop_assert_eq!(epsg, Some(2056));
    }
}

fn keep(name: &str, bytes: &[u8]) {
    if let Some(dir) = std::env::var_os("LSTAR_IO_RENDER_DIR") {
        std::fs::write(Path::new(&dir).join(name), bytes).unwrap();
    }
}

#[test]
fn render_small_grid_is_upscaled_and_marks_path() {
    let raster = Raster::new(4, 4, vec![0.0f32; 16]).unwrap();
    let mut data = raster.into_data();
    data[5] = f32::NAN;
    data[6] = f32::NAN;
    let raster = Raster::new(4, 4, data).unwrap();
    let path = [(0, 0), (1, 0), (2, 0), (3, 1), (3, 2), (3, 3)];
    let expanded: Vec<bool> = (0..16).map(|i| i % 3 == 0).collect();
    let input = RenderInput {
        raster: &raster,
        path: &path,
        expanded: Some(&expanded),
        unreachable: None,
    };
    let img = render_image(&input, &RenderOptions::default()).unwrap();
    assert_eq!((img.width, img.height), (512, 512));
    // The start cell centre is the green start marker; a blocked cell far from the path is dark.
    let px = |x: u32, y: u32| {
        let i = ((y * img.width + x) * 3) as usize;
        [img.rgb[i], img.rgb[i + 1], img.rgb[i + 2]]
    };
    let s = px(64, 64);
    assert!(s[1] > 150 && s[0] < 80, "start marker {s:?}");
    let b = px(150, 150);
    assert!(b.iter().all(|&c| c < 90), "blocked cell {b:?}");
    keep(
        "grid4.png",
        &render_png(&input, &RenderOptions::default()).unwrap(),
    );
    let svg = render_svg(&input, &RenderOptions::default()).unwrap();
    assert!(
        svg.contains("<polyline")
            && svg.contains("data:image/png;base64,")
            && svg.contains("expanded")
    );
    keep("grid4.svg", svg.as_bytes());
}

#[test]
fn render_terrain_downsamples_and_checks_inputs() {
    // A generated 3000 x 1000 ridge: downsampled to at most 2048 px wide.
    let (w, h) = (3000usize, 1000usize);
    let data: Vec<f32> = (0..w * h)
        .map(|i| {
            let (x, y) = ((i % w) as f32, (i / w) as f32);
            400.0 * ((x / 300.0).sin() * (y / 200.0).cos()) + 0.2 * y
        })
        .collect();
    let raster = Raster::new(w, h, data)
        .unwrap()
        .with_geotransform(GeoTransform::unit(30.0))
        .unwrap();
    let path: Vec<(usize, usize)> = (0..2900)
        .step_by(10)
        .map(|x| (x + 50, 500 + (x / 10) % 200))
        .collect();
    let unreachable: Vec<bool> = raster.data().iter().map(|&z| z > 350.0).collect();
    let input = RenderInput {
        raster: &raster,
        path: &path,
        expanded: None,
        unreachable: Some(&unreachable),
    };
    let img = render_image(
        &input,
        &RenderOptions {
            style: Style::Terrain,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(
        img.width <= 2048 && img.height <= 2048 && img.width >= 1000,
        "{} x {}",
        img.width,
        img.height
    );
    keep(
        "ridge.png",
        &render_png(&input, &RenderOptions::default()).unwrap(),
    );
    let bad = RenderInput {
        raster: &raster,
        path: &[(w, 0)],
        expanded: None,
        unreachable: None,
    };
    assert!(matches!(
        render_image(&bad, &RenderOptions::default()),
        Err(IoError::InvalidInput { .. })
    ));
    let short = [true; 3];
    let bad = RenderInput {
        raster: &raster,
        path: &[],
        expanded: Some(&short),
        unreachable: None,
    };
    assert!(matches!(
        render_image(&bad, &RenderOptions::default()),
        Err(IoError::InvalidInput { .. })
    ));
}

#[test]
fn render_real_dems_when_available() {
    for name in ["N44W072.hgt", "jacksboro_fault_dem.asc", "aletsch_200m.tif"] {
        let Some(p) = external::lstar_data(&format!("dem/{name}")) else {
            continue;
        };
        let r = read_raster(&p, &ReadOptions::default()).unwrap();
        let (w, h) = (r.width(), r.height());
        let path: Vec<(usize, usize)> = (0..w.min(h) * 3 / 4)
            .map(|i| (w / 8 + i, h / 8 + i * 2 / 3))
            .collect();
        let expanded: Vec<bool> = (0..w * h)
            .map(|i| {
                let (c, rr) = (i % w, i / w);
                c.abs_diff(w / 3) + rr.abs_diff(h / 3) < w / 5
            })
            .collect();
        let input = RenderInput {
            raster: &r,
            path: &path,
            expanded: Some(&expanded),
            unreachable: None,
        };
        let png = render_png(&input, &RenderOptions::default()).unwrap();
        keep(&format!("{name}.png"), &png);
    }
}
