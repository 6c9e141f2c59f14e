//! Path exports: GeoJSON and CSV, with readers back (for round trips and for tools).
//!
//! The writers take plain data ([`PathExport`]), so they need no cost model: the caller fills
//! the per-step slope and cumulative cost as its model computed them.

use std::fmt::Write as _;
use std::path::Path;

use lstar_terrain::{Crs, Raster};
use serde_json::{json, Map, Value};

use crate::error::NO_PATH;
use crate::util::{read_file, write_file};
use crate::IoError;

/// One step (cell) of a path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepRecord {
    /// Column.
    pub col: usize,
    /// Row.
    pub row: usize,
    /// Map x of the cell centre.
    pub x: f64,
    /// Map y of the cell centre.
    pub y: f64,
    /// Height (NaN if unknown).
    pub z: f64,
    /// Slope (dh/ds) of the move into this cell; 0 for the start.
    pub slope: f64,
    /// Cost from the start to this cell.
    pub cumulative_cost: f64,
}

/// Summary of a path.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PathProperties {
    /// Total cost under the cost model.
    pub cost: f64,
    /// Planar length (map units, metres for geographic rasters converted by the caller).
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
    /// The unit of `cost` (`s`, `kJ`, `cost`, …); empty when unknown, and then not written.
    pub cost_unit: String,
}

/// A path ready to export.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PathExport {
    /// The cells (col, row), start first.
    pub cells: Vec<(usize, usize)>,
    /// One record per cell, same order.
    pub steps: Vec<StepRecord>,
    /// The summary.
    pub properties: PathProperties,
}

impl PathExport {
    /// Builds the step records from a raster: map coordinates of cell centres, heights, the
    /// slope of each move (dh / planar distance in map units — degrees are converted to metres
    /// by latitude for geographic rasters) and the given cumulative costs; fills `ascent`,
    /// `descent`, `max_slope`, `planar_length` and `surface_length` of `properties` from them.
    ///
    /// # Errors
    /// [`IoError::InvalidInput`] if a cell is outside the raster or `cumulative_costs` has a
    /// different length from `cells`.
    pub fn from_raster(
        raster: &Raster<f32>,
        cells: &[(usize, usize)],
        cumulative_costs: &[f64],
        mut properties: PathProperties,
    ) -> Result<Self, IoError> {
        if cumulative_costs.len() != cells.len() {
            return Err(IoError::invalid(format!(
                "{} cumulative costs for {} cells",
                cumulative_costs.len(),
                cells.len()
            )));
        }
        let mut steps = Vec::with_capacity(cells.len());
        let (mut planar, mut surface, mut up, mut down, mut max_slope) =
            (0.0, 0.0, 0.0, 0.0, 0.0f64);
        for (i, (&(col, row), &cost)) in cells.iter().zip(cumulative_costs).enumerate() {
            let z = f64::from(*raster.get(col, row).ok_or_else(|| {
                IoError::invalid(format!(
                    "path cell ({col}, {row}) is outside the {} x {} raster",
                    raster.width(),
                    raster.height()
                ))
            })?);
            let (x, y) = raster.cell_to_map(col, row);
            let mut slope = 0.0;
            if let Some(prev) = i.checked_sub(1).and_then(|p| steps.get(p)) {
                let prev: &StepRecord = prev;
                let ds = planar_distance(&raster.crs, (prev.x, prev.y), (x, y));
                let dh = z - prev.z;
                if ds > 0.0 && dh.is_finite() {
                    slope = dh / ds;
                    max_slope = max_slope.max(slope.abs());
                    if dh > 0.0 {
                        up += dh;
                    } else {
                        down -= dh;
                    }
                    surface += ds.hypot(dh);
                } else {
                    surface += ds;
                }
                planar += ds;
            }
            steps.push(StepRecord {
                col,
                row,
                x,
                y,
                z,
                slope,
                cumulative_cost: cost,
            });
        }
        properties.planar_length = planar;
        properties.surface_length = surface;
        properties.ascent = up;
        properties.descent = down;
        properties.max_slope = max_slope;
        Ok(Self {
            cells: cells.to_vec(),
            steps,
            properties,
        })
    }
}

/// Planar distance between two map points; metres by latitude for geographic coordinates.
fn planar_distance(crs: &Crs, a: (f64, f64), b: (f64, f64)) -> f64 {
    if crs.geographic {
        let lat = f64::midpoint(a.1, b.1).to_radians();
        let dx = (b.0 - a.0) * 111_320.0 * lat.cos();
        let dy = (b.1 - a.1) * 110_574.0;
        dx.hypot(dy)
    } else {
        (b.0 - a.0).hypot(b.1 - a.1)
    }
}

fn num(v: f64) -> Value {
    serde_json::Number::from_f64(v).map_or(Value::Null, Value::Number)
}

/// The path as a GeoJSON Feature (a LineString through the cell centres in the raster's map
/// coordinates, `[x, y, z]` when every height is finite), with a `crs` member
/// (`urn:ogc:def:crs:EPSG::<code>`) when the EPSG code is known. Properties: the
/// [`PathProperties`] fields, plus per-step arrays `cells` (`[col, row]`), `slope` and
/// `cumulative_cost` (NaN written as `null`).
#[must_use]
pub fn to_geojson(path: &PathExport, crs: &Crs) -> Value {
    let with_z = path.steps.iter().all(|s| s.z.is_finite());
    let coords: Vec<Value> = path
        .steps
        .iter()
        .map(|s| {
            if with_z {
                json!([num(s.x), num(s.y), num(s.z)])
            } else {
                json!([num(s.x), num(s.y)])
            }
        })
        .collect();
    let p = &path.properties;
    let mut props = Map::new();
    props.insert("cost".into(), num(p.cost));
    if !p.cost_unit.is_empty() {
        props.insert("cost_unit".into(), Value::String(p.cost_unit.clone()));
    }
    props.insert("planar_length".into(), num(p.planar_length));
    props.insert("surface_length".into(), num(p.surface_length));
    props.insert("ascent".into(), num(p.ascent));
    props.insert("descent".into(), num(p.descent));
    props.insert("max_slope".into(), num(p.max_slope));
    props.insert("algorithm".into(), Value::String(p.algorithm.clone()));
    props.insert("expansions".into(), json!(p.expansions));
    props.insert("steps".into(), json!(path.steps.len()));
    props.insert(
        "cells".into(),
        Value::Array(path.cells.iter().map(|&(c, r)| json!([c, r])).collect()),
    );
    props.insert(
        "slope".into(),
        Value::Array(path.steps.iter().map(|s| num(s.slope)).collect()),
    );
    props.insert(
        "cumulative_cost".into(),
        Value::Array(path.steps.iter().map(|s| num(s.cumulative_cost)).collect()),
    );
    if !crs.is_unknown() {
        props.insert("crs_label".into(), Value::String(crs.label()));
    }
    let mut feature = Map::new();
    feature.insert("type".into(), json!("Feature"));
    if let Some(code) = crs.epsg {
        feature.insert(
            "crs".into(),
            json!({"type": "name", "properties": {"name": format!("urn:ogc:def:crs:EPSG::{code}")}}),
        );
    }
    feature.insert(
        "geometry".into(),
        json!({"type": "LineString", "coordinates": coords}),
    );
    feature.insert("properties".into(), Value::Object(props));
    Value::Object(feature)
}

/// Writes [`to_geojson`] to a file (pretty-printed).
///
/// # Errors
/// [`IoError::Io`] if the file cannot be written.
pub fn write_geojson_path(file: &Path, path: &PathExport, crs: &Crs) -> Result<(), IoError> {
    let mut text =
        serde_json::to_string_pretty(&to_geojson(path, crs)).map_err(|e| IoError::Json {
            path: file.to_path_buf(),
            source: e,
        })?;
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
/// [`IoError::Json`] for invalid JSON, [`IoError::Malformed`] naming the member that is missing
/// or of the wrong type.
#[allow(clippy::too_many_lines)]
pub fn parse_geojson_path(text: &[u8]) -> Result<(PathExport, Option<u32>), IoError> {
    let root: Value = serde_json::from_slice(text).map_err(|e| IoError::Json {
        path: NO_PATH.into(),
        source: e,
    })?;
    let feature = match root.get("type").and_then(Value::as_str) {
        Some("Feature") => &root,
        Some("FeatureCollection") => root
            .get("features")
            .and_then(|f| f.get(0))
            .ok_or_else(|| bad("features", "at least one feature", &root))?,
        _ => {
            return Err(bad(
                "type",
                "\"Feature\" or \"FeatureCollection\"",
                root.get("type").unwrap_or(&Value::Null),
            ))
        }
    };
    let epsg = feature
        .get("crs")
        .or_else(|| root.get("crs"))
        .and_then(|c| c.pointer("/properties/name"))
        .and_then(Value::as_str)
        .and_then(|name| name.rsplit(':').next())
        .and_then(|code| code.parse().ok());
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
    let coords = geometry
        .get("coordinates")
        .and_then(Value::as_array)
        .ok_or_else(|| bad("geometry.coordinates", "an array of positions", geometry))?;
    let props = feature
        .get("properties")
        .and_then(Value::as_object)
        .cloned()
        .unwrap_or_default();
    let get_f = |key: &str| -> Result<f64, IoError> {
        props.get(key).map_or(Ok(f64::NAN), |v| as_f64(v, key))
    };
    let properties = PathProperties {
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
        cost_unit: props
            .get("cost_unit")
            .and_then(Value::as_str)
            .unwrap_or_default()
            .to_owned(),
    };
    let array = |key: &str| -> Result<Option<&Vec<Value>>, IoError> {
        match props.get(key) {
            None => Ok(None),
            Some(v) => {
                let a = v.as_array().ok_or_else(|| bad(key, "an array", v))?;
                if a.len() != coords.len() {
                    return Err(IoError::malformed(
                        format!("properties.{key}"),
                        format!("{} entries, one per position", coords.len()),
                        format!("{}", a.len()),
                    ));
                }
                Ok(Some(a))
            }
        }
    };
    let cells_v = array("cells")?;
    let slopes = array("slope")?;
    let costs = array("cumulative_cost")?;
    let mut cells = Vec::new();
    let mut steps = Vec::with_capacity(coords.len());
    for (i, pos) in coords.iter().enumerate() {
        let at = format!("geometry.coordinates[{i}]");
        let p = pos
            .as_array()
            .filter(|p| p.len() >= 2)
            .ok_or_else(|| bad(&at, "a position [x, y] or [x, y, z]", pos))?;
        let x = as_f64(&p[0], &at)?;
        let y = as_f64(&p[1], &at)?;
        let z = p.get(2).map_or(Ok(f64::NAN), |v| as_f64(v, &at))?;
        let (col, row) = match cells_v {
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
        let slope = slopes.map_or(Ok(f64::NAN), |s| as_f64(&s[i], "properties.slope"))?;
        let cumulative_cost = costs.map_or(Ok(f64::NAN), |s| {
            as_f64(&s[i], "properties.cumulative_cost")
        })?;
        steps.push(StepRecord {
            col,
            row,
            x,
            y,
            z,
            slope,
            cumulative_cost,
        });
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

/// Reads a GeoJSON path file (see [`parse_geojson_path`]).
///
/// # Errors
/// [`IoError::Io`], or as [`parse_geojson_path`] naming `file`.
pub fn read_geojson_path(file: &Path) -> Result<(PathExport, Option<u32>), IoError> {
    let bytes = read_file(file)?;
    parse_geojson_path(&bytes).map_err(|e| e.with_path(file))
}

/// The CSV header line.
pub const CSV_HEADER: &str = "col,row,x,y,z,slope,cumulative_cost";

/// The steps as CSV: [`CSV_HEADER`], then one row per step. Numbers are written in Rust's
/// shortest round-trip form, so reading back gives the same values (NaN as `NaN`).
#[must_use]
pub fn to_csv(steps: &[StepRecord]) -> String {
    let mut out = String::with_capacity(64 * (steps.len() + 1));
    out.push_str(CSV_HEADER);
    out.push('\n');
    for s in steps {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{}",
            s.col, s.row, s.x, s.y, s.z, s.slope, s.cumulative_cost
        );
    }
    out
}

/// Writes [`to_csv`] to a file.
///
/// # Errors
/// [`IoError::Io`] if the file cannot be written.
pub fn write_csv_path(file: &Path, steps: &[StepRecord]) -> Result<(), IoError> {
    write_file(file, to_csv(steps).as_bytes())
}

/// Parses CSV written by [`write_csv_path`] (header required, columns in that order; CRLF ok).
///
/// # Errors
/// [`IoError::Malformed`] naming the line and column.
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
/// [`IoError::Io`], or as [`parse_csv_path`] naming `file`.
pub fn read_csv_path(file: &Path) -> Result<Vec<StepRecord>, IoError> {
    let bytes = read_file(file)?;
    parse_csv_path(&bytes).map_err(|e| e.with_path(file))
}
