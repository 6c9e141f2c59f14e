//! Isochrones: contour lines or bands of an accumulated-cost surface at given levels, in the
//! raster's map coordinates, as a GeoJSON FeatureCollection (marching squares from the
//! [`contour`] crate, with linear interpolation between cell centres).
//!
//! # Example
//! ```
//! use lstar_io::isochrones::{isochrones, Isochrones};
//! use lstar_io::{GeoTransform, Raster};
//!
//! // A cost growing eastwards, 1 per cell.
//! let dem = Raster::new(6, 3, vec![0.0f32; 18]).unwrap();
//! let cost: Vec<f64> = (0..18).map(|i| f64::from(i % 6)).collect();
//! let lines = isochrones(&dem, &cost, &[2.5], Isochrones::Lines).unwrap();
//! let features = lines["features"].as_array().unwrap();
//! assert_eq!(features[0]["properties"]["level"], 2.5);
//! assert_eq!(features[0]["geometry"]["type"], "MultiLineString");
//! ```

use geo_types::{LineString, MultiLineString, MultiPolygon};
use lstar_terrain::{Crs, Raster};
use serde_json::{json, Map, Value};

use crate::error::IoError;

/// Which geometry to write.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Isochrones {
    /// One MultiLineString per level: where the cost equals the level.
    #[default]
    Lines,
    /// One MultiPolygon per level: the cells between the previous level (exclusive; 0 for the
    /// first) and this one (inclusive).
    Bands,
}

/// Checks that levels are finite, `> 0` and strictly increasing; names the offending one.
///
/// # Errors
/// [`IoErrorKind::InvalidInput`](crate::IoErrorKind::InvalidInput) naming the level by its 1-based
/// position.
pub fn check_levels(levels: &[f64]) -> Result<(), IoError> {
    if levels.is_empty() {
        return Err(IoError::invalid("no isochrone level given"));
    }
    for (i, &l) in levels.iter().enumerate() {
        if !(l.is_finite() && l > 0.0) {
            return Err(IoError::invalid(format!(
                "isochrone level {} = {l} is not a finite number > 0",
                i + 1
            )));
        }
        if i > 0 && l <= levels[i - 1] {
            return Err(IoError::invalid(format!(
                "isochrone levels must increase, but level {} = {l} follows {}",
                i + 1,
                levels[i - 1]
            )));
        }
    }
    Ok(())
}

/// The field the contour crate traces for isochrones of `cost` up to level `top`. Contours
/// enclose values at or above a threshold, so this is −cost; cells not reached get a finite value
/// below every level, which keeps the interpolation finite.
pub(crate) fn contour_field(cost: &[f64], top: f64) -> Vec<f64> {
    let floor = -(2.0 * top + 1.0);
    cost.iter()
        .map(|&c| {
            if c.is_finite() {
                (-c).max(floor)
            } else {
                floor
            }
        })
        .collect()
}

/// The isochrones of `cost` (one value per cell of `raster`, row-major; `+∞` or NaN where not
/// reached) at `levels`, as a FeatureCollection with a `crs` member when the EPSG code is
/// known. Each feature has the property `level` (lines), or `min` and `max` (bands). Only the
/// grid and CRS of `raster` are read, so any cell type serves.
///
/// # Errors
/// [`IoErrorKind::InvalidInput`](crate::IoErrorKind::InvalidInput) for bad levels or a cost raster
/// of the wrong size.
pub fn isochrones<T>(
    raster: &Raster<T>,
    cost: &[f64],
    levels: &[f64],
    kind: Isochrones,
) -> Result<Value, IoError> {
    check_levels(levels)?;
    let (w, h) = (raster.width(), raster.height());
    if cost.len() != w * h {
        return Err(IoError::invalid(format!(
            "{} cost values for a {w} x {h} raster",
            cost.len()
        )));
    }
    let values = contour_field(cost, levels[levels.len() - 1]);
    let gt = &raster.geotransform;
    let builder = contour::ContourBuilder::new(w, h, true)
        .x_origin(gt.origin_x)
        .y_origin(gt.origin_y)
        .x_step(gt.pixel_x)
        .y_step(gt.pixel_y);
    let failed = |e: contour::Error| IoError::invalid(format!("contouring failed: {e:?}"));
    let features: Vec<Value> = match kind {
        Isochrones::Lines => {
            let negated: Vec<f64> = levels.iter().map(|l| -l).collect();
            let lines = builder.lines(&values, &negated).map_err(failed)?;
            lines
                .iter()
                .zip(levels)
                .map(|(line, &level)| {
                    feature(lines_json(line.geometry()), json!({ "level": level }))
                })
                .collect()
        }
        Isochrones::Bands => {
            // Thresholds −L_n < … < −L_1 < ε: band k holds L_(k−1) < cost ≤ L_k.
            let mut thresholds: Vec<f64> = levels.iter().rev().map(|l| -l).collect();
            thresholds.push(f64::MIN_POSITIVE);
            let bands = builder.isobands(&values, &thresholds).map_err(failed)?;
            bands
                .iter()
                .map(|band| {
                    let (lo, hi) = (-band.max_v(), -band.min_v());
                    let lo = if lo < 0.0 { 0.0 } else { lo };
                    feature(
                        polygons_json(band.geometry()),
                        json!({ "min": lo, "max": hi }),
                    )
                })
                .rev()
                .collect()
        }
    };
    Ok(collection(features, &raster.crs))
}

/// Adds to every feature of an isochrone `collection` the unit of its costs (`cost_unit`)
/// and which way they run (`travel`: `from_source` or `to_source`).
///
/// ```
/// use lstar_io::isochrones::label;
/// use serde_json::json;
///
/// let mut lines = json!({"type": "FeatureCollection", "features": [{"properties": {"level": 60.0}}]});
/// label(&mut lines, "s", "to_source");
/// assert_eq!(lines["features"][0]["properties"]["cost_unit"], "s");
/// assert_eq!(lines["features"][0]["properties"]["travel"], "to_source");
/// ```
pub fn label(collection: &mut Value, unit: &str, travel: &str) {
    let features = collection
        .get_mut("features")
        .and_then(Value::as_array_mut)
        .into_iter()
        .flatten();
    for properties in features.filter_map(|f| f.get_mut("properties")?.as_object_mut()) {
        properties.insert("cost_unit".into(), Value::from(unit));
        properties.insert("travel".into(), Value::from(travel));
    }
}

fn feature(geometry: Value, properties: Value) -> Value {
    let mut f = Map::new();
    f.insert("type".into(), json!("Feature"));
    f.insert("geometry".into(), geometry);
    f.insert("properties".into(), properties);
    Value::Object(f)
}

fn collection(features: Vec<Value>, crs: &Crs) -> Value {
    let mut out = Map::new();
    out.insert("type".into(), json!("FeatureCollection"));
    if let Some(code) = crs.epsg {
        out.insert(
            "crs".into(),
            json!({"type": "name", "properties": {"name": format!("urn:ogc:def:crs:EPSG::{code}")}}),
        );
    }
    out.insert("features".into(), Value::Array(features));
    Value::Object(out)
}

fn ring_json(ring: &LineString<f64>) -> Value {
    Value::Array(ring.0.iter().map(|c| json!([c.x, c.y])).collect())
}

fn lines_json(lines: &MultiLineString<f64>) -> Value {
    json!({
        "type": "MultiLineString",
        "coordinates": lines.0.iter().map(ring_json).collect::<Vec<_>>(),
    })
}

fn polygons_json(polygons: &MultiPolygon<f64>) -> Value {
    let coords: Vec<Value> = polygons
        .0
        .iter()
        .map(|p| {
            let mut rings = vec![ring_json(p.exterior())];
            rings.extend(p.interiors().iter().map(ring_json));
            Value::Array(rings)
        })
        .collect();
    json!({ "type": "MultiPolygon", "coordinates": coords })
}
