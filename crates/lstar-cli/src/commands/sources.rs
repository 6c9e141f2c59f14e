//! Source files of `lstar cost --sources`: CSV of cells or map points, GeoJSON points, or a
//! raster of source cells.
//!
//! CSV: one source per line, the first two comma-separated fields. An optional header names
//! them `col,row` (cells, the default) or `x,y` (map coordinates); blank lines and lines
//! starting with `#` are skipped. GeoJSON (`.geojson`, `.json`): every Point and MultiPoint of
//! a FeatureCollection, Feature or bare geometry, in the DEM's map coordinates. A raster (any
//! format the DEM may have, by its extension) on the DEM's grid: every cell whose value is
//! neither 0 nor nodata, in row-major order, with its value (GRASS r.cost's `start_raster`).

use std::path::Path;

use anyhow::{bail, Context, Result};
use lstar_terrain::source_raster::marked_cells;
use lstar_terrain::{GeoTransform, Raster};
use serde_json::Value;

use crate::commands::cost::{cell_of_point, Source};

/// Reads the sources of `file`, each labelled with its line or feature.
///
/// # Errors
/// An unreadable file, or the first bad line or feature, named with what was expected.
pub fn read_sources(file: &Path, raster: &Raster<f32>) -> Result<Vec<Source>> {
    if lstar_io::Format::from_path(file).is_some() {
        return raster_sources(file, raster);
    }
    let text = std::fs::read_to_string(file)
        .with_context(|| format!("cannot read --sources {}", file.display()))?;
    // Spreadsheets often save CSV with a byte-order mark; it is not part of the first field.
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let ext = file
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let sources = if matches!(ext.as_deref(), Some("geojson" | "json")) {
        geojson_sources(file, text, raster)?
    } else {
        csv_sources(file, text, raster)?
    };
    if sources.is_empty() {
        bail!("--sources {}: the file holds no source", file.display());
    }
    Ok(sources)
}

/// The cells of a raster of sources on the DEM's grid whose value is neither 0 nor nodata.
///
/// # Errors
/// An unreadable raster, one of another size or georeferencing, or one without a source cell.
fn raster_sources(file: &Path, dem: &Raster<f32>) -> Result<Vec<Source>> {
    let name = file.display();
    let cells = lstar_io::read_raster(file, &lstar_io::ReadOptions::default())
        .with_context(|| format!("--sources {name}"))?;
    if (cells.width(), cells.height()) != (dem.width(), dem.height()) {
        bail!(
            "--sources {name}: {} x {} cells, but the DEM has {} x {}: a raster of sources must \
             be on the DEM's grid",
            cells.width(),
            cells.height(),
            dem.width(),
            dem.height()
        );
    }
    let unreferenced = GeoTransform::default();
    if cells.geotransform != dem.geotransform && cells.geotransform != unreferenced {
        bail!(
            "--sources {name}: its georeferencing {:?} differs from the DEM's {:?}: a raster of \
             sources must be on the DEM's grid",
            cells.geotransform.to_gdal(),
            dem.geotransform.to_gdal()
        );
    }
    let marked = marked_cells(cells.data().iter().map(|&v| f64::from(v)), cells.width());
    let sources: Vec<Source> = marked
        .into_iter()
        .map(|m| Source {
            #[allow(clippy::cast_possible_wrap)]
            cell: (m.cell.0 as i64, m.cell.1 as i64),
            origin: String::new(),
            value: Some(m.value),
        })
        .collect();
    if sources.is_empty() {
        bail!("--sources {name}: no cell holds a source (a value other than 0 and nodata)");
    }
    Ok(sources)
}

fn csv_sources(file: &Path, text: &str, raster: &Raster<f32>) -> Result<Vec<Source>> {
    let mut map_points = false;
    let mut out = Vec::new();
    let mut first = true;
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let origin = format!("{} line {}", file.display(), i + 1);
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if first {
            first = false;
            let header: Vec<String> = fields.iter().map(|f| f.to_ascii_lowercase()).collect();
            match header.get(..2) {
                Some([a, b]) if a == "col" && b == "row" => continue,
                Some([a, b]) if a == "x" && b == "y" => {
                    map_points = true;
                    continue;
                }
                _ => {}
            }
        }
        let [a, b, ..] = fields[..] else {
            bail!("{origin}: expected two comma-separated values, got {line:?}");
        };
        let cell = if map_points {
            let (Ok(x), Ok(y)) = (a.parse::<f64>(), b.parse::<f64>()) else {
                bail!("{origin}: expected two numbers x,y, got {line:?}");
            };
            cell_of_point(raster, &origin, x, y)?
        } else {
            let (Ok(c), Ok(r)) = (a.parse::<i64>(), b.parse::<i64>()) else {
                bail!(
                    "{origin}: expected two integers col,row (or an x,y header for map \
                     coordinates), got {line:?}"
                );
            };
            (c, r)
        };
        out.push(Source {
            cell,
            origin,
            value: None,
        });
    }
    Ok(out)
}

fn geojson_sources(file: &Path, text: &str, raster: &Raster<f32>) -> Result<Vec<Source>> {
    let value: Value = serde_json::from_str(text)
        .with_context(|| format!("--sources {}: not valid JSON", file.display()))?;
    let features: Vec<&Value> = match value["type"].as_str() {
        Some("FeatureCollection") => value["features"]
            .as_array()
            .with_context(|| format!("--sources {}: features is not an array", file.display()))?
            .iter()
            .collect(),
        _ => vec![&value],
    };
    let mut out = Vec::new();
    for (i, feature) in features.iter().enumerate() {
        let origin = format!("{} feature {}", file.display(), i + 1);
        let geometry = if feature["type"] == "Feature" {
            &feature["geometry"]
        } else {
            feature
        };
        let points: Vec<&Value> = match geometry["type"].as_str() {
            Some("Point") => vec![&geometry["coordinates"]],
            Some("MultiPoint") => geometry["coordinates"]
                .as_array()
                .map(|a| a.iter().collect())
                .unwrap_or_default(),
            other => bail!(
                "{origin}: expected a Point or MultiPoint geometry, got {}",
                other.unwrap_or("none")
            ),
        };
        for p in points {
            let (Some(x), Some(y)) = (p[0].as_f64(), p[1].as_f64()) else {
                bail!("{origin}: expected coordinates [x, y], got {p}");
            };
            out.push(Source {
                cell: cell_of_point(raster, &origin, x, y)?,
                origin: origin.clone(),
                value: None,
            });
        }
    }
    Ok(out)
}
