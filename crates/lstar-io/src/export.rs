//! Path exports: GeoJSON and CSV, with readers back (for round trips and for tools).
//!
//! The writers take the [`PathMetrics`] of a found path (cells, heights, per-step slope and
//! cumulative cost, totals) and the raster's [`Crs`]:
//!
//! - **GeoJSON** ([`to_geojson`], through the `geojson` crate): by default RFC 7946, a Feature
//!   whose LineString is in WGS 84 longitude/latitude (`[lon, lat, z]`), converted from the
//!   raster's EPSG code with `proj4rs`; no `crs` member. A raster with no CRS at all (Moving AI
//!   maps, `.npy`, PNG) keeps its map coordinates, which GIS tools will take for degrees.
//!   [`GeoJsonCrs::Native`] writes the raster's own map coordinates instead, as a
//!   FeatureCollection with the legacy GeoJSON 2008 `crs` member
//!   (`urn:ogc:def:crs:EPSG::<code>`): **not RFC 7946**, but GDAL and QGIS read the CRS from it.
//!   Compact unless [`GeoJsonOptions::pretty`].
//! - **CSV** ([`to_csv`]): one row per step in map coordinates.
//!
//! Files are written atomically (a temporary file renamed over the target).

use std::fmt::Write as _;
use std::path::Path;

use geojson::{Feature, FeatureCollection, Geometry, JsonObject};
use lstar_terrain::{Crs, PathMetrics};
use serde_json::{json, Value};

use crate::util::{read_file, write_file};
use crate::wgs84::ToWgs84;
use crate::IoError;

/// One step (cell) of a path read back from a file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepRecord {
    /// Column.
    pub col: usize,
    /// Row.
    pub row: usize,
    /// x of the cell centre (longitude in RFC 7946 GeoJSON, map x otherwise).
    pub x: f64,
    /// y of the cell centre (latitude in RFC 7946 GeoJSON, map y otherwise).
    pub y: f64,
    /// Height (NaN if unknown).
    pub z: f64,
    /// Slope (dh/ds) of the move into this cell; 0 for the start.
    pub slope: f64,
    /// Cost from the start to this cell.
    pub cumulative_cost: f64,
}

/// Summary of a path read back from a GeoJSON file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PathProperties {
    /// Total cost under the cost model.
    pub cost: f64,
    /// Planar length.
    pub planar_length: f64,
    /// 3-D surface length.
    pub surface_length: f64,
    /// Total climb.
    pub ascent: f64,
    /// Total descent (positive).
    pub descent: f64,
    /// Steepest slope along the path (absolute dh/ds).
    pub max_slope: f64,
    /// Which search found it (`lstar`, `astar`, `dijkstra`, …).
    pub algorithm: String,
    /// Nodes expanded.
    pub expansions: u64,
}

/// A path read back from a GeoJSON file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PathExport {
    /// The cells (col, row), start first.
    pub cells: Vec<(usize, usize)>,
    /// One record per cell, same order.
    pub steps: Vec<StepRecord>,
    /// The summary.
    pub properties: PathProperties,
}

/// What a path file says besides its metrics: which search found it and how hard it worked.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SearchLabel<'a> {
    /// The algorithm's name (`lstar`, `astar`, …).
    pub algorithm: &'a str,
    /// Nodes expanded.
    pub expansions: u64,
}

/// The coordinates of a GeoJSON path.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum GeoJsonCrs {
    /// RFC 7946: WGS 84 longitude/latitude, no `crs` member.
    #[default]
    Wgs84,
    /// The raster's map coordinates with a legacy `crs` member (GeoJSON 2008). Not RFC 7946.
    Native,
}

/// How to write GeoJSON.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct GeoJsonOptions {
    /// Which coordinates.
    pub crs: GeoJsonCrs,
    /// Indented output (default compact).
    pub pretty: bool,
    /// The unit of the costs (`s`, `kJ`, `cost`, …), written as the `cost_unit` property when
    /// given.
    pub cost_unit: Option<&'static str>,
}

fn num(v: f64) -> Value {
    serde_json::Number::from_f64(v).map_or(Value::Null, Value::Number)
}

fn properties(
    metrics: &PathMetrics,
    crs: &Crs,
    label: &SearchLabel<'_>,
    cost_unit: Option<&str>,
) -> JsonObject {
    let steps = &metrics.steps;
    let mut p = JsonObject::new();
    p.insert("cost".into(), num(metrics.cost));
    if let Some(unit) = cost_unit {
        p.insert("cost_unit".into(), Value::from(unit));
    }
    p.insert("planar_length".into(), num(metrics.planar_length));
    p.insert("surface_length".into(), num(metrics.surface_length));
    p.insert("ascent".into(), num(metrics.ascent));
    p.insert("descent".into(), num(metrics.descent));
    p.insert("max_slope".into(), num(metrics.max_slope));
    p.insert("algorithm".into(), Value::from(label.algorithm));
    p.insert("expansions".into(), json!(label.expansions));
    p.insert("steps".into(), json!(steps.len()));
    let cells = steps.iter().map(|s| json!([s.col, s.row])).collect();
    p.insert("cells".into(), Value::Array(cells));
    p.insert(
        "slope".into(),
        Value::Array(steps.iter().map(|s| num(s.slope)).collect()),
    );
    p.insert(
        "cumulative_cost".into(),
        Value::Array(steps.iter().map(|s| num(s.cost)).collect()),
    );
    if !crs.is_unknown() {
        p.insert("crs_label".into(), Value::String(crs.label()));
    }
    p
}

/// The LineString's positions: `[x, y, z]` when every height is finite, else `[x, y]`.
fn positions(metrics: &PathMetrics, convert: Option<&ToWgs84>) -> Result<Vec<Vec<f64>>, IoError> {
    let with_z = metrics.steps.iter().all(|s| s.z.is_finite());
    metrics
        .steps
        .iter()
        .map(|s| {
            let (x, y) = match convert {
                Some(c) => c.lon_lat(s.x, s.y)?,
                None => (s.x, s.y),
            };
            Ok(if with_z { vec![x, y, s.z] } else { vec![x, y] })
        })
        .collect()
}

/// The path as GeoJSON text (see the [module docs](self) for the two coordinate choices).
/// Properties: the totals of [`PathMetrics`], `algorithm` and `expansions` from `label`, the
/// source CRS as `crs_label`, `cost_unit` when [`GeoJsonOptions::cost_unit`] is set, and per-step arrays `cells` (`[col, row]`), `slope` and
/// `cumulative_cost` (NaN written as `null`).
///
/// # Errors
/// For RFC 7946 output, [`IoErrorKind::Unsupported`](crate::IoErrorKind::Unsupported) when the CRS
/// has no EPSG code `proj4rs` knows, and
/// [`IoErrorKind::InvalidInput`](crate::IoErrorKind::InvalidInput) for a point the projection
/// cannot invert.
pub fn to_geojson(
    metrics: &PathMetrics,
    crs: &Crs,
    label: &SearchLabel<'_>,
    options: &GeoJsonOptions,
) -> Result<String, IoError> {
    let convert = match options.crs {
        GeoJsonCrs::Wgs84 => ToWgs84::new(crs)?,
        GeoJsonCrs::Native => None,
    };
    let coords = positions(metrics, convert.as_ref())?;
    let feature = Feature {
        bbox: None,
        geometry: Some(Geometry::new_line_string(coords)),
        id: None,
        properties: Some(properties(metrics, crs, label, options.cost_unit)),
        foreign_members: None,
    };
    let out = match options.crs {
        GeoJsonCrs::Wgs84 => text(&feature, options.pretty),
        GeoJsonCrs::Native => {
            let crs_member = crs.epsg.map(|code| {
                JsonObject::from_iter([(
                    "crs".to_owned(),
                    json!({"type": "name", "properties": {"name": format!("urn:ogc:def:crs:EPSG::{code}")}}),
                )])
            });
            let collection = FeatureCollection {
                bbox: None,
                features: vec![feature],
                foreign_members: crs_member,
            };
            text(&collection, options.pretty)
        }
    };
    out.map_err(IoError::json)
}

/// Serialises straight to text, which keeps `type` first (a `serde_json::Value` would sort the
/// keys, and GDAL does not recognise a file whose first key is not `type`).
fn text<T: serde::Serialize>(value: &T, pretty: bool) -> serde_json::Result<String> {
    if pretty {
        serde_json::to_string_pretty(value)
    } else {
        serde_json::to_string(value)
    }
}

/// Writes [`to_geojson`] to a file, atomically.
///
/// # Errors
/// As [`to_geojson`], or [`IoErrorKind::Io`](crate::IoErrorKind::Io) if the file cannot be written;
/// each naming `file`.
pub fn write_geojson_path(
    file: &Path,
    metrics: &PathMetrics,
    crs: &Crs,
    label: &SearchLabel<'_>,
    options: &GeoJsonOptions,
) -> Result<(), IoError> {
    let mut text = to_geojson(metrics, crs, label, options).map_err(|e| e.with_path(file))?;
    text.push('\n');
    write_file(file, text.as_bytes())
}

fn bad(at: &str, expected: &str, found: &Value) -> IoError {
    IoError::malformed(at, expected, found.to_string())
}

fn as_f64(v: &Value, at: &str) -> Result<f64, IoError> {
    match v {
        Value::Null => Ok(f64::NAN),
        Value::Number(n) => n.as_f64().ok_or_else(|| bad(at, "a number", v)),
        _ => Err(bad(at, "a number", v)),
    }
}

fn as_usize(v: &Value, at: &str) -> Result<usize, IoError> {
    v.as_u64()
        .and_then(|n| usize::try_from(n).ok())
        .ok_or_else(|| bad(at, "a non-negative integer", v))
}

/// Parses GeoJSON written by [`write_geojson_path`] (a Feature, or a FeatureCollection whose
/// first feature is the path), returning the path and the EPSG code of its `crs` member.
///
/// Without the `cells` property, cells are left empty; without `slope`/`cumulative_cost`, those
/// steps fields are NaN.
///
/// # Errors
/// [`IoErrorKind::Json`](crate::IoErrorKind::Json) for invalid JSON,
/// [`IoErrorKind::Malformed`](crate::IoErrorKind::Malformed) naming the member that is missing or
/// of the wrong type.
pub fn parse_geojson_path(text: &[u8]) -> Result<(PathExport, Option<u32>), IoError> {
    let root: Value = serde_json::from_slice(text).map_err(IoError::json)?;
    let feature = path_feature(&root)?;
    let epsg = feature
        .get("crs")
        .or_else(|| root.get("crs"))
        .and_then(|c| c.pointer("/properties/name"))
        .and_then(Value::as_str)
        .and_then(|name| name.rsplit(':').next())
        .and_then(|code| code.parse().ok());
    let coords = line_coordinates(feature)?;
    let props = feature
        .get("properties")
        .and_then(Value::as_object)
        .cloned()
        .unwrap_or_default();
    let properties = path_properties(&props)?;
    let columns = StepColumns {
        cells: per_position(&props, "cells", coords.len())?,
        slopes: per_position(&props, "slope", coords.len())?,
        costs: per_position(&props, "cumulative_cost", coords.len())?,
    };
    let mut cells = Vec::new();
    let mut steps = Vec::with_capacity(coords.len());
    for (i, pos) in coords.iter().enumerate() {
        steps.push(step(i, pos, &columns, &mut cells)?);
    }
    Ok((
        PathExport {
            cells,
            steps,
            properties,
        },
        epsg,
    ))
}

/// The path's Feature: the root, or the first feature of a FeatureCollection.
fn path_feature(root: &Value) -> Result<&Value, IoError> {
    match root.get("type").and_then(Value::as_str) {
        Some("Feature") => Ok(root),
        Some("FeatureCollection") => root
            .get("features")
            .and_then(|f| f.get(0))
            .ok_or_else(|| bad("features", "at least one feature", root)),
        _ => Err(bad(
            "type",
            "\"Feature\" or \"FeatureCollection\"",
            root.get("type").unwrap_or(&Value::Null),
        )),
    }
}

/// The positions of the feature's LineString geometry.
fn line_coordinates(feature: &Value) -> Result<&Vec<Value>, IoError> {
    let geometry = feature
        .get("geometry")
        .ok_or_else(|| bad("geometry", "a LineString geometry", &Value::Null))?;
    if geometry.get("type").and_then(Value::as_str) != Some("LineString") {
        return Err(bad(
            "geometry.type",
            "\"LineString\"",
            geometry.get("type").unwrap_or(&Value::Null),
        ));
    }
    geometry
        .get("coordinates")
        .and_then(Value::as_array)
        .ok_or_else(|| bad("geometry.coordinates", "an array of positions", geometry))
}

/// The path's summary properties (NaN, empty or 0 where a member is missing).
fn path_properties(props: &JsonObject) -> Result<PathProperties, IoError> {
    let get_f = |key: &str| -> Result<f64, IoError> {
        props.get(key).map_or(Ok(f64::NAN), |v| as_f64(v, key))
    };
    Ok(PathProperties {
        cost: get_f("cost")?,
        planar_length: get_f("planar_length")?,
        surface_length: get_f("surface_length")?,
        ascent: get_f("ascent")?,
        descent: get_f("descent")?,
        max_slope: get_f("max_slope")?,
        algorithm: props
            .get("algorithm")
            .and_then(Value::as_str)
            .unwrap_or_default()
            .to_owned(),
        expansions: props.get("expansions").and_then(Value::as_u64).unwrap_or(0),
    })
}

/// The property `key`, which must hold one entry per position, if present.
fn per_position<'a>(
    props: &'a JsonObject,
    key: &str,
    positions: usize,
) -> Result<Option<&'a Vec<Value>>, IoError> {
    let Some(v) = props.get(key) else {
        return Ok(None);
    };
    let a = v.as_array().ok_or_else(|| bad(key, "an array", v))?;
    if a.len() != positions {
        return Err(IoError::malformed(
            format!("properties.{key}"),
            format!("{positions} entries, one per position"),
            format!("{}", a.len()),
        ));
    }
    Ok(Some(a))
}

/// The per-position properties of a path (each one entry per position, or absent).
struct StepColumns<'a> {
    cells: Option<&'a Vec<Value>>,
    slopes: Option<&'a Vec<Value>>,
    costs: Option<&'a Vec<Value>>,
}

/// Step `i` from its position and the per-position properties; pushes its cell onto `cells`
/// when the file has them.
fn step(
    i: usize,
    pos: &Value,
    columns: &StepColumns<'_>,
    cells: &mut Vec<(usize, usize)>,
) -> Result<StepRecord, IoError> {
    let at = format!("geometry.coordinates[{i}]");
    let p = pos
        .as_array()
        .filter(|p| p.len() >= 2)
        .ok_or_else(|| bad(&at, "a position [x, y] or [x, y, z]", pos))?;
    let x = as_f64(&p[0], &at)?;
    let y = as_f64(&p[1], &at)?;
    let z = p.get(2).map_or(Ok(f64::NAN), |v| as_f64(v, &at))?;
    let (col, row) = match columns.cells {
        Some(c) => {
            let at = format!("properties.cells[{i}]");
            let pair = c[i]
                .as_array()
                .filter(|p| p.len() == 2)
                .ok_or_else(|| bad(&at, "[col, row]", &c[i]))?;
            let cr = (as_usize(&pair[0], &at)?, as_usize(&pair[1], &at)?);
            cells.push(cr);
            cr
        }
        None => (0, 0),
    };
    let slope = columns
        .slopes
        .map_or(Ok(f64::NAN), |s| as_f64(&s[i], "properties.slope"))?;
    let cumulative_cost = columns.costs.map_or(Ok(f64::NAN), |s| {
        as_f64(&s[i], "properties.cumulative_cost")
    })?;
    Ok(StepRecord {
        col,
        row,
        x,
        y,
        z,
        slope,
        cumulative_cost,
    })
}

/// Reads a GeoJSON path file (see [`parse_geojson_path`]).
///
/// # Errors
/// [`IoErrorKind::Io`](crate::IoErrorKind::Io), or as [`parse_geojson_path`] naming `file`.
pub fn read_geojson_path(file: &Path) -> Result<(PathExport, Option<u32>), IoError> {
    let bytes = read_file(file)?;
    parse_geojson_path(&bytes).map_err(|e| e.with_path(file))
}

/// The CSV header line.
pub const CSV_HEADER: &str = "col,row,x,y,z,slope,cumulative_cost";

/// The steps as CSV: [`CSV_HEADER`], then one row per step in map coordinates. Numbers are
/// written in Rust's shortest round-trip form, so reading back gives the same values (NaN as
/// `NaN`).
#[must_use]
pub fn to_csv(metrics: &PathMetrics) -> String {
    let mut out = String::with_capacity(64 * (metrics.steps.len() + 1));
    out.push_str(CSV_HEADER);
    out.push('\n');
    for s in &metrics.steps {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{}",
            s.col, s.row, s.x, s.y, s.z, s.slope, s.cost
        );
    }
    out
}

/// Writes [`to_csv`] to a file, atomically.
///
/// # Errors
/// [`IoErrorKind::Io`](crate::IoErrorKind::Io) if the file cannot be written.
pub fn write_csv_path(file: &Path, metrics: &PathMetrics) -> Result<(), IoError> {
    write_file(file, to_csv(metrics).as_bytes())
}

/// Parses CSV written by [`write_csv_path`] (header required, columns in that order; CRLF ok).
///
/// # Errors
/// [`IoErrorKind::Malformed`](crate::IoErrorKind::Malformed) naming the line and column.
pub fn parse_csv_path(text: &[u8]) -> Result<Vec<StepRecord>, IoError> {
    let text = String::from_utf8_lossy(text);
    let mut lines = text.lines().enumerate();
    let header = lines.next().map_or("", |(_, l)| l.trim());
    if header.trim_start_matches('\u{feff}') != CSV_HEADER {
        return Err(IoError::malformed("line 1 (header)", CSV_HEADER, header));
    }
    let mut steps = Vec::new();
    for (i, line) in lines {
        let n = i + 1;
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(',').map(str::trim).collect();
        if f.len() != 7 {
            return Err(IoError::malformed(
                format!("line {n}"),
                "7 comma-separated fields",
                line,
            ));
        }
        let int = |k: usize, name: &str| -> Result<usize, IoError> {
            f[k].parse().map_err(|_| {
                IoError::malformed(
                    format!("line {n}, column {name}"),
                    "a non-negative integer",
                    f[k],
                )
            })
        };
        let float = |k: usize, name: &str| -> Result<f64, IoError> {
            f[k].parse().map_err(|_| {
                IoError::malformed(format!("line {n}, column {name}"), "a number", f[k])
            })
        };
        steps.push(StepRecord {
            col: int(0, "col")?,
            row: int(1, "row")?,
            x: float(2, "x")?,
            y: float(3, "y")?,
            z: float(4, "z")?,
            slope: float(5, "slope")?,
            cumulative_cost: float(6, "cumulative_cost")?,
        });
    }
    Ok(steps)
}

/// Reads a CSV path file (see [`parse_csv_path`]).
///
/// # Errors
/// [`IoErrorKind::Io`](crate::IoErrorKind::Io), or as [`parse_csv_path`] naming `file`.
pub fn read_csv_path(file: &Path) -> Result<Vec<StepRecord>, IoError> {
    let bytes = read_file(file)?;
    parse_csv_path(&bytes).map_err(|e| e.with_path(file))
}
