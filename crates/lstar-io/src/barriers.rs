//! Barriers from GeoJSON: polygons and lines, in the DEM's map coordinates, rasterised onto
//! its grid as blocked cells.
//!
//! Polygons and lines block every cell they touch (GDAL's `ALL_TOUCHED=TRUE` rule, which
//! `geo-rasterize` follows; a shape edge lying exactly on a cell border touches the cell
//! beyond it too), and lines then block the cells that make each line 4-connected, so that no
//! diagonal or knight move can slip between two of its cells whatever the corner rule. Points
//! are ignored; a file with no polygon or line is refused.

use std::path::Path;

use geo_rasterize::BinaryBuilder;
use geo_types::{Coord, LineString, Polygon};
use geojson::{GeoJson, Geometry, GeometryValue as Value, Position};
use lstar_terrain::{GeoTransform, Raster};

use crate::error::IoError;

/// The shapes of a barrier file, in pixel coordinates (column, row; cell (0, 0) spans
/// `[0, 1)²`).
#[derive(Default)]
struct Shapes {
    polygons: Vec<Polygon<f64>>,
    lines: Vec<LineString<f64>>,
}

/// Reads a GeoJSON file (a `FeatureCollection`, `Feature` or bare geometry) and rasterises its
/// polygons and lines onto a `width` × `height` grid placed by `gt`.
///
/// # Errors
/// [`IoErrorKind::Io`](crate::IoErrorKind::Io) for an unreadable file,
/// [`IoErrorKind::Malformed`](crate::IoErrorKind::Malformed) when it is not GeoJSON or holds no
/// polygon or line, [`IoErrorKind::InvalidInput`](crate::IoErrorKind::InvalidInput) when
/// rasterising fails.
pub fn read_barriers(
    path: &Path,
    width: usize,
    height: usize,
    gt: GeoTransform,
) -> Result<Raster<bool>, IoError> {
    let text = std::fs::read_to_string(path).map_err(|source| IoError::io(path, source))?;
    rasterize_barriers(&text, width, height, gt).map_err(|e| e.with_path(path))
}

/// [`read_barriers`] on GeoJSON text (errors name [`crate::NO_PATH`]).
///
/// ```
/// use lstar_io::barriers::rasterize_barriers;
/// use lstar_io::GeoTransform;
///
/// // A line from the top-left corner to the bottom-right one of a 4 × 4 grid of 1 m cells.
/// let text = r#"{"type": "LineString", "coordinates": [[0.1, -0.1], [3.9, -3.9]]}"#;
/// let mask = rasterize_barriers(text, 4, 4, GeoTransform::unit(1.0)).unwrap();
/// assert!(mask.data()[0] && mask.data()[15]);
/// // 4-connected: every diagonal step has a blocked side cell.
/// assert!(mask.data()[1] || mask.data()[4]);
/// ```
///
/// # Errors
/// As [`read_barriers`].
pub fn rasterize_barriers(
    text: &str,
    width: usize,
    height: usize,
    gt: GeoTransform,
) -> Result<Raster<bool>, IoError> {
    let malformed = |expected: &str, found: String| {
        IoError::bytes(crate::IoErrorKind::Malformed {
            at: "GeoJSON".into(),
            expected: expected.into(),
            found,
        })
    };
    let json: GeoJson = text
        .parse()
        .map_err(|e: geojson::Error| malformed("a GeoJSON object", e.to_string()))?;
    let mut shapes = Shapes::default();
    match &json {
        GeoJson::FeatureCollection(fc) => {
            for g in fc.features.iter().filter_map(|f| f.geometry.as_ref()) {
                collect(g, gt, &mut shapes);
            }
        }
        GeoJson::Feature(f) => {
            if let Some(g) = &f.geometry {
                collect(g, gt, &mut shapes);
            }
        }
        GeoJson::Geometry(g) => collect(g, gt, &mut shapes),
    }
    if shapes.polygons.is_empty() && shapes.lines.is_empty() {
        return Err(malformed(
            "at least one Polygon, MultiPolygon, LineString or MultiLineString",
            "none".into(),
        ));
    }
    let invalid = |e: geo_rasterize::RasterizeError| {
        IoError::invalid(format!("rasterising the barriers: {e}"))
    };
    let grid = || {
        BinaryBuilder::new()
            .width(width)
            .height(height)
            .build()
            .map_err(invalid)
    };
    let mut polys = grid()?;
    for p in &shapes.polygons {
        polys.rasterize(p).map_err(invalid)?;
    }
    let mut lines = grid()?;
    for l in &shapes.lines {
        lines.rasterize(l).map_err(invalid)?;
    }
    // ndarray's (row, column) order, row-major: the same order as a raster's cells.
    let mut line_cells: Vec<bool> = lines.finish().iter().copied().collect();
    close_diagonals(&mut line_cells, width, height);
    let blocked = polys
        .finish()
        .iter()
        .zip(&line_cells)
        .map(|(&p, &l)| p || l)
        .collect();
    Raster::new(width, height, blocked).map_err(|e| IoError::invalid(e.to_string()))
}

/// Adds the polygons and lines of one geometry, in pixel coordinates.
fn collect(g: &Geometry, gt: GeoTransform, out: &mut Shapes) {
    let line = |ring: &[Position]| -> LineString<f64> {
        ring.iter()
            .filter(|p| p.len() >= 2)
            .map(|p| {
                let (x, y) = gt.map_to_cell(p[0], p[1]);
                Coord { x, y }
            })
            .collect()
    };
    let polygon = |rings: &[Vec<Position>]| -> Option<Polygon<f64>> {
        let (outer, inner) = rings.split_first()?;
        Some(Polygon::new(
            line(outer),
            inner.iter().map(|r| line(r)).collect(),
        ))
    };
    match &g.value {
        Value::Polygon { coordinates: rings } => out.polygons.extend(polygon(rings)),
        Value::MultiPolygon { coordinates: polys } => {
            out.polygons.extend(polys.iter().filter_map(|p| polygon(p)));
        }
        Value::LineString {
            coordinates: points,
        } => out.lines.push(line(points)),
        Value::MultiLineString { coordinates: lines } => {
            out.lines.extend(lines.iter().map(|l| line(l)));
        }
        Value::GeometryCollection { geometries: gs } => {
            for g in gs {
                collect(g, gt, out);
            }
        }
        Value::Point { .. } | Value::MultiPoint { .. } => {}
    }
}

/// Makes a line mask 4-connected: wherever two blocked cells touch only by a corner, blocks
/// one of the two cells beside that corner (the lower one, then the right one for the other
/// diagonal), so that no move can pass between them.
fn close_diagonals(cells: &mut [bool], width: usize, height: usize) {
    for r in 0..height.saturating_sub(1) {
        for c in 0..width.saturating_sub(1) {
            let at = |cc: usize, rr: usize| rr * width + cc;
            let (tl, tr) = (cells[at(c, r)], cells[at(c + 1, r)]);
            let (bl, br) = (cells[at(c, r + 1)], cells[at(c + 1, r + 1)]);
            if tl && br && !tr && !bl {
                cells[at(c, r + 1)] = true;
            } else if tr && bl && !tl && !br {
                cells[at(c + 1, r + 1)] = true;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::close_diagonals;

    #[test]
    fn corner_contacts_are_closed() {
        // Two diagonal pairs: (0,0)–(1,1) and (3,0)–(2,1).
        let mut cells = vec![
            true, false, false, true, //
            false, true, true, false, //
        ];
        close_diagonals(&mut cells, 4, 2);
        assert_eq!(
            cells,
            vec![true, false, false, true, true, true, true, true]
        );
    }
}
