//! GeoJSON barriers: lines close every diagonal slip, polygons block the cells they cover, and
//! bad files are refused naming the file.

use std::borrow::Cow;

use lstar_io::barriers::{rasterize_barriers, read_barriers};
use lstar_io::{GeoTransform, IoError, IoErrorKind};
use lstar_terrain::{
    reachable, Corners, CostModel, Neighbourhood, Raster, TerrainOptions, TerrainSpace,
};

/// 10 m cells; the top-left corner at (0, 0), rows going south.
fn gt() -> GeoTransform {
    GeoTransform::unit(10.0)
}

/// Whether the cell at (`c1`, `r1`) is reachable from (`c0`, `r0`) on a flat `w` × `h` map.
fn connected(
    mask: &Raster<bool>,
    nb: Neighbourhood,
    corners: Corners,
    from: (usize, usize),
    to: (usize, usize),
) -> bool {
    let (w, h) = (mask.width(), mask.height());
    let dem = Raster::filled(w, h, 0.0f32)
        .unwrap()
        .with_geotransform(gt())
        .unwrap();
    let options = TerrainOptions {
        corners,
        obstacles: Some(mask.clone()),
        ..TerrainOptions::default()
    };
    let space =
        TerrainSpace::with_options(Cow::Borrowed(&dem), nb, CostModel::slope_rule(), &options)
            .unwrap();
    let start = (from.1 * w + from.0) as u32;
    reachable(&space, start)[to.1 * w + to.0]
}

#[test]
fn a_line_through_cell_corners_leaves_no_slip() {
    // Exactly along the cell corners of the main diagonal.
    let text = r#"{"type": "LineString", "coordinates": [[0.0, -120.0], [120.0, 0.0]]}"#;
    let mask = rasterize_barriers(text, 12, 12, gt()).unwrap();
    for (nb, corners) in [
        (Neighbourhood::Eight, Corners::Ignore),
        (Neighbourhood::Sixteen, Corners::AllowCutting),
    ] {
        assert!(
            !connected(&mask, nb, corners, (0, 0), (11, 11)),
            "{nb:?} {corners:?} slipped through"
        );
    }
}

#[test]
fn a_diagonal_line_across_the_map_leaves_no_slip() {
    // From the top edge near the right to the left edge near the bottom: a shallow diagonal
    // that cuts the 12 × 12 map in two.
    let text = r#"{"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {}, "geometry":
            {"type": "LineString", "coordinates": [[119.0, 1.0], [1.0, -107.0], [1.0, -119.0]]}}]}"#;
    let mask = rasterize_barriers(text, 12, 12, gt()).unwrap();
    let (w, h) = (12, 12);
    // 4-connected: no two blocked cells meet only by a corner.
    for r in 0..h - 1 {
        for c in 0..w - 1 {
            let at = |cc: usize, rr: usize| mask.data()[rr * w + cc];
            assert!(
                !at(c, r) || !at(c + 1, r + 1) || at(c + 1, r) || at(c, r + 1),
                "slip at ({c}, {r})"
            );
            assert!(
                !at(c + 1, r) || !at(c, r + 1) || at(c, r) || at(c + 1, r + 1),
                "slip at ({c}, {r})"
            );
        }
    }
    for (nb, corners) in [
        (Neighbourhood::Eight, Corners::Ignore),
        (Neighbourhood::Eight, Corners::AllowCutting),
        (Neighbourhood::Sixteen, Corners::AllowCutting),
        (Neighbourhood::Four, Corners::NoCutting),
    ] {
        assert!(
            !connected(&mask, nb, corners, (0, 0), (11, 11)),
            "{nb:?} {corners:?} slipped through"
        );
        assert!(
            connected(&mask, nb, corners, (11, 11), (10, 11)),
            "{nb:?}: same side"
        );
    }
}

#[test]
fn a_polygon_blocks_the_cells_it_covers() {
    // Touches columns 2..=4 and rows 1..=2 (x 21..49, y -11..-29): GDAL's ALL_TOUCHED rule.
    let text = r#"{"type": "Feature", "properties": null, "geometry": {"type": "Polygon",
        "coordinates": [[[21.0, -11.0], [49.0, -11.0], [49.0, -29.0], [21.0, -29.0], [21.0, -11.0]]]}}"#;
    let mask = rasterize_barriers(text, 6, 4, gt()).unwrap();
    let blocked: Vec<(usize, usize)> = (0..24)
        .filter(|&i| mask.data()[i])
        .map(|i| (i % 6, i / 6))
        .collect();
    assert_eq!(
        blocked,
        vec![(2, 1), (3, 1), (4, 1), (2, 2), (3, 2), (4, 2)]
    );
}

#[test]
fn bad_files_are_refused_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let not_json = dir.path().join("notes.geojson");
    std::fs::write(&not_json, "this is not JSON").unwrap();
    let points = dir.path().join("points.geojson");
    std::fs::write(&points, r#"{"type": "Point", "coordinates": [1.0, 2.0]}"#).unwrap();
    let wrong = dir.path().join("wrong.geojson");
    std::fs::write(&wrong, r#"{"type": "Polygon", "coordinates": 3}"#).unwrap();
    for (file, needle) in [
        (&not_json, "GeoJSON"),
        (&points, "Polygon"),
        (&wrong, "GeoJSON"),
    ] {
        let e = read_barriers(file, 4, 4, gt()).unwrap_err();
        assert!(matches!(e.kind(), IoErrorKind::Malformed { .. }), "{e}");
        let text = e.to_string();
        assert!(
            text.contains(file.file_name().unwrap().to_str().unwrap()) && text.contains(needle),
            "{text}"
        );
    }
    let missing = dir.path().join("missing.geojson");
    assert!(matches!(
        read_barriers(&missing, 4, 4, gt()),
        Err(IoError {
            kind: IoErrorKind::Io { .. },
            ..
        })
    ));
}
