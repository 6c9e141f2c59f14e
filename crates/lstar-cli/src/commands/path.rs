//! `lstar path`: the least-cost path between a cell and its source, walking the backlinks of
//! `lstar cost` (GRASS r.path), in travel order (from the source, or to it for backlinks of
//! `cost --toward`, which their GDAL metadata says), written as the GeoJSON `plan` writes.

use std::path::Path;

use anyhow::{bail, Context, Result};
use lstar_io::export::{to_geojson, GeoJsonOptions, SearchLabel};
use lstar_io::ReadOptions;
use lstar_terrain::functions::CostVisitor;
use lstar_terrain::{walk_backlinks, MoveCost, PathMetrics, Raster, BACKLINK_NONE};
use serde_json::json;

use crate::cli::{Cli, PathArgs};
use crate::commands::cost::cell_of_point;
use crate::commands::cost::{apply_flags, flag_inputs, space_with};
use crate::commands::plan::load;
use crate::config::{parse_pair, ModelConfig};
use crate::exit::Exit;
use crate::output::write_atomic;
use lstar_io::gdal_metadata::{travel_name, TRAVEL_KEY};

/// Checks that `links` is a backlink raster of `lstar cost` aligned with `dem`, and returns its
/// codes.
///
/// # Errors
/// A size or georeferencing that differs from the DEM, or a value that is not a backlink code.
pub fn backlink_codes(links: &Raster<f32>, dem: &Raster<f32>, name: &str) -> Result<Vec<u8>> {
    if (links.width(), links.height()) != (dem.width(), dem.height()) {
        bail!(
            "{name} is {} x {} cells but the DEM is {} x {}: not the backlinks of this DEM",
            links.width(),
            links.height(),
            dem.width(),
            dem.height()
        );
    }
    if links.geotransform != dem.geotransform {
        bail!(
            "{name}: its georeferencing {:?} differs from the DEM's {:?}: not the backlinks of this DEM",
            links.geotransform.to_gdal(),
            dem.geotransform.to_gdal()
        );
    }
    let mut sources = 0usize;
    let mut codes = Vec::with_capacity(links.len());
    for (i, &v) in links.data().iter().enumerate() {
        // The reader turns the band's nodata (255, "not reached", in ours) into NaN.
        let v = if v.is_nan() {
            f32::from(BACKLINK_NONE)
        } else {
            v
        };
        let code = match v {
            v if (0.0..=16.0).contains(&v) || v.to_bits() == f32::from(BACKLINK_NONE).to_bits() => {
                if v.fract() != 0.0 {
                    let (c, r) = links.cell_of(i);
                    bail!("{name}: value {v} at ({c}, {r}) is not a backlink code: not a backlink raster of lstar cost");
                }
                #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
                let c = v as u8;
                c
            }
            _ => {
                let (c, r) = links.cell_of(i);
                bail!(
                    "{name}: value {v} at ({c}, {r}) is not a backlink code (0 source, 1-16 a \
                     move, 255 not reached): not a backlink raster of lstar cost"
                );
            }
        };
        sources += usize::from(code == 0);
        codes.push(code);
    }
    if sources == 0 {
        bail!("{name}: no source cell (code 0): not a backlink raster of lstar cost");
    }
    Ok(codes)
}

/// Runs `lstar path`.
///
/// # Errors
/// Bad flags, unreadable or mismatched rasters, a cell not reached.
pub fn run(args: &PathArgs, cli: &Cli) -> Result<Exit> {
    if let Some(file) = &args.geojson {
        let mut inputs = vec![
            ("the DEM", args.dem.as_path()),
            ("the backlinks", args.backlinks.as_path()),
        ];
        inputs.extend(flag_inputs(&args.common));
        crate::output::check_outputs(&inputs, &[("--geojson", file)])?;
    }
    let mut model = ModelConfig::from_args(&args.common.model, cli.max_cells)?;
    let dem = load(&args.dem, &model, cli.quiet)?;
    apply_flags(&args.common, &dem, &mut model, cli.quiet)?;
    let read = ReadOptions {
        max_cells: cli.max_cells,
        ..ReadOptions::default()
    };
    let name = args.backlinks.display().to_string();
    let links = lstar_io::read_raster(&args.backlinks, &read)?;
    let codes = backlink_codes(&links, &dem, &name)?;
    drop(links);
    let toward = travels_toward(&args.backlinks, &name)?;
    let (c, r) = from_cell(args, &dem)?;
    let mut cells = walk_backlinks(&codes, dem.width(), dem.height(), c, r)
        .map_err(|e| anyhow::anyhow!("{name}: {e}"))?;
    if toward {
        // The links of `cost --toward` lead on to the source: travel order is the walk's own.
        cells.reverse();
    }
    if cells.len() == 1 && codes[r * dem.width() + c] != 0 {
        bail!("{name}: cell ({c}, {r}) was not reached");
    }
    let function = args.common.cost.resolve(&model.model)?;
    let unit = function.unit().symbol();
    let metrics = function
        .with_cost(Measure {
            dem: &dem,
            model: &model,
            cells: &cells,
        })
        .with_context(|| {
            format!(
                "{name}: the backlinks do not follow accepted moves of this cost model (were \
                 they made with other model flags?)"
            )
        })?;
    if let Some(file) = &args.geojson {
        write_geojson(file, &metrics, &dem, unit)?;
    }
    print_path(&metrics, &cells, (c, r), (toward, args.common.json));
    Ok(Exit::Ok)
}

/// Whether the backlinks were made by `cost --toward`, from the GeoTIFF's GDAL metadata (other
/// formats, and GeoTIFFs without the item, are taken as made from the sources).
///
/// # Errors
/// An unreadable TIFF, or a travel item that is neither value `lstar cost` writes.
fn travels_toward(path: &Path, name: &str) -> Result<bool> {
    if lstar_io::Format::from_path(path) != Some(lstar_io::Format::GeoTiff) {
        return Ok(false);
    }
    let items = lstar_io::gdal_metadata::read(path)?;
    match items.iter().find(|(k, _)| k == TRAVEL_KEY) {
        None => Ok(false),
        Some((_, v)) if v == travel_name(false) => Ok(false),
        Some((_, v)) if v == travel_name(true) => Ok(true),
        Some((_, v)) => bail!(
            "{name}: metadata {TRAVEL_KEY}={v}: expected {} or {}",
            travel_name(false),
            travel_name(true)
        ),
    }
}

/// The cell `--from` or `--from-xy` names, inside `dem`.
fn from_cell(args: &PathArgs, dem: &Raster<f32>) -> Result<(usize, usize)> {
    let (col, row) = match (&args.start.from, &args.start.from_xy) {
        (Some(text), _) => parse_pair::<i64>("--from", text)?,
        (None, Some(text)) => {
            let (x, y): (f64, f64) = parse_pair("--from-xy", text)?;
            cell_of_point(dem, &format!("--from-xy {text}"), x, y)?
        }
        (None, None) => bail!("give the cell with --from C,R or --from-xy X,Y"),
    };
    let (Ok(c), Ok(r)) = (usize::try_from(col), usize::try_from(row)) else {
        bail!(
            "--from ({col}, {row}) is outside the {} x {} raster",
            dem.width(),
            dem.height()
        );
    };
    Ok((c, r))
}

/// Writes the walked path to `file` as the GeoJSON `plan` writes.
fn write_geojson(
    file: &Path,
    metrics: &PathMetrics,
    dem: &Raster<f32>,
    unit: &'static str,
) -> Result<()> {
    let label = SearchLabel {
        algorithm: "backlinks",
        expansions: 0,
    };
    let options = GeoJsonOptions {
        cost_unit: Some(unit),
        ..GeoJsonOptions::default()
    };
    let text = to_geojson(metrics, &dem.crs, &label, &options).map_err(|e| e.with_path(file))?;
    write_atomic(file, text.as_bytes())?;
    Ok(())
}

/// Prints the path between `(c, r)` and its source (in travel order), as JSON or one line of
/// text.
fn print_path(
    metrics: &PathMetrics,
    cells: &[(usize, usize)],
    (c, r): (usize, usize),
    (toward, json): (bool, bool),
) {
    let source = if toward {
        cells[cells.len() - 1]
    } else {
        cells[0]
    };
    if json {
        crate::output::outln!(
            "{}",
            json!({
                "from": [c, r],
                "source": [source.0, source.1],
                "travel": travel_name(toward),
                "cost": metrics.cost,
                "length": metrics.planar_length,
                "surface_length": metrics.surface_length,
                "ascent": metrics.ascent,
                "descent": metrics.descent,
                "max_slope": metrics.max_slope,
                "steps": cells.len(),
                "path": cells.iter().map(|&(c, r)| [c, r]).collect::<Vec<_>>(),
            })
        );
    } else if toward {
        crate::output::outln!(
            "path of {} cells from ({c}, {r}) to source ({}, {}): cost {:.3}, length {:.1}",
            cells.len(),
            source.0,
            source.1,
            metrics.cost,
            metrics.planar_length
        );
    } else {
        crate::output::outln!(
            "path of {} cells from source ({}, {}) to ({c}, {r}): cost {:.3}, length {:.1}",
            cells.len(),
            source.0,
            source.1,
            metrics.cost,
            metrics.planar_length
        );
    }
}

/// Measures a path of cells under the chosen cost function.
struct Measure<'a> {
    dem: &'a Raster<f32>,
    model: &'a ModelConfig,
    cells: &'a [(usize, usize)],
}

impl CostVisitor<Result<PathMetrics>> for Measure<'_> {
    fn visit<C: MoveCost + 'static>(self, cost: C) -> Result<PathMetrics> {
        let space = space_with(self.dem, self.model, cost)?;
        let nodes: Vec<u32> = self
            .cells
            .iter()
            .map(|&(c, r)| space.node(c, r).context("cell inside the raster"))
            .collect::<Result<_>>()?;
        Ok(PathMetrics::compute(&space, &nodes)?)
    }
}
