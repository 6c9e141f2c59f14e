//! `lstar path`: the least-cost path between each given cell and its source, walking the
//! backlinks of `lstar cost` (GRASS r.path; one search, paths to any number of cells), in
//! travel order (from the source, or to it for backlinks of `cost --toward`, which their GDAL
//! metadata says), written as the GeoJSON `plan` writes.

use std::path::Path;

use anyhow::{bail, Context, Result};
use lstar_io::export::{to_geojson, GeoJsonOptions, SearchLabel};
use lstar_io::ReadOptions;
use lstar_terrain::functions::CostVisitor;
use lstar_terrain::source_raster::drop_where;
use lstar_terrain::{walk_backlinks, MoveCost, PathMetrics, Raster, BACKLINK_NONE};
use serde_json::{json, Value};

use crate::cli::{Cli, PathArgs};
use crate::commands::cost::{apply_flags, flag_inputs, gather_sources, space_with};
use crate::commands::plan::load;
use crate::config::ModelConfig;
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

/// One walked path: the cell it was asked for and its cells in travel order.
struct Walked {
    from: (usize, usize),
    cells: Vec<(usize, usize)>,
}

impl Walked {
    /// The source the path leads from, or on `--toward` backlinks, to.
    fn source(&self, toward: bool) -> (usize, usize) {
        if toward {
            self.cells[self.cells.len() - 1]
        } else {
            self.cells[0]
        }
    }
}

/// Runs `lstar path`.
///
/// # Errors
/// Bad flags, unreadable or mismatched rasters, a cell not reached.
pub fn run(args: &PathArgs, cli: &Cli) -> Result<Exit> {
    check_paths(args)?;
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
    let mut walked = Vec::new();
    let starts = start_cells(args, &dem)?;
    let starts = without_unreached_marks(starts, &codes, dem.width(), args, cli.quiet)?;
    for (from, origin, _) in starts {
        let mut cells = walk_backlinks(&codes, dem.width(), dem.height(), from.0, from.1)
            .map_err(|e| anyhow::anyhow!("{name}: {origin}: {e}"))?;
        if toward {
            // The walk lists the cells from the source; on `--toward` links travel runs to it.
            cells.reverse();
        }
        walked.push(Walked { from, cells });
    }
    let function = args.common.cost.resolve(&model.model)?;
    let unit = function.unit().symbol();
    let metrics = function
        .with_cost(Measure {
            dem: &dem,
            model: &model,
            walked: &walked,
        })
        .with_context(|| {
            format!(
                "{name}: the backlinks do not follow accepted moves of this cost model (were \
                 they made with other model flags?)"
            )
        })?;
    // A file of points gives a collection even when one path is left: its reader expects one.
    let collection = args.points.is_some() || walked.len() > 1;
    if let Some(file) = &args.geojson {
        write_geojson(file, (&walked, &metrics), &dem, (unit, toward, collection))?;
    }
    print_paths(&walked, &metrics, (toward, args.common.json, collection));
    Ok(Exit::Ok)
}

/// Refuses a `--geojson` on an input, before any work.
fn check_paths(args: &PathArgs) -> Result<()> {
    let Some(file) = &args.geojson else {
        return Ok(());
    };
    let mut inputs = vec![
        ("the DEM", args.dem.as_path()),
        ("the backlinks", args.backlinks.as_path()),
    ];
    inputs.extend(args.points.as_deref().map(|p| ("--points", p)));
    inputs.extend(flag_inputs(&args.common));
    crate::output::check_outputs(&inputs, &[("--geojson", file)])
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

/// The cells of `--from`, `--from-xy` and `--points`, in that order, inside `dem`, each with
/// where it was given.
///
/// # Errors
/// None given, a flag or line that does not hold a point, or a cell outside the raster.
fn start_cells(args: &PathArgs, dem: &Raster<f32>) -> Result<Vec<Start>> {
    let given = gather_sources(dem, &args.from, &args.from_xy, args.points.as_deref())?;
    if given.is_empty() {
        bail!("give the cells to walk from with --from C,R, --from-xy X,Y or --points FILE");
    }
    given
        .into_iter()
        .map(|source| {
            let (col, row) = source.cell;
            let origin = source.label().into_owned();
            let marked = source.value.is_some();
            match (usize::try_from(col), usize::try_from(row)) {
                (Ok(c), Ok(r)) if c < dem.width() && r < dem.height() => {
                    Ok(((c, r), origin, marked))
                }
                _ => bail!(
                    "{origin}: ({col}, {row}) is outside the {} x {} raster",
                    dem.width(),
                    dem.height()
                ),
            }
        })
        .collect()
}

/// A cell to walk from: the cell, where it was given, and whether it is a marked cell of a
/// raster of points.
type Start = ((usize, usize), String, bool);

/// Drops the marked cells of a raster of points that the backlinks did not reach (obstacles, or
/// beyond `--max-cost`), with a warning naming how many and the first: a raster of points marks
/// many cells at once, and those have no path. Cells given one by one stay errors.
///
/// # Errors
/// None of the marked cells was reached.
fn without_unreached_marks(
    mut kept: Vec<Start>,
    codes: &[u8],
    width: usize,
    args: &PathArgs,
    quiet: bool,
) -> Result<Vec<Start>> {
    let unreached = |s: &Start| s.2 && codes[s.0 .1 * width + s.0 .0] == BACKLINK_NONE;
    let before = kept.len();
    let Some((skipped, first)) = drop_where(&mut kept, |s| unreached(s).then_some(s.0)) else {
        return Ok(kept);
    };
    // Only `--points` marks cells, so it is set here.
    let file = args.points.as_deref().unwrap_or(Path::new("")).display();
    let at = format!("the first at cell ({}, {})", first.0, first.1);
    if kept.is_empty() {
        bail!("--points {file}: none of its {skipped} marked cells was reached by the backlinks, {at}");
    }
    if !quiet {
        eprintln!(
            "lstar: warning: --points {file}: {skipped} of its {before} marked cells were not \
             reached (obstacles, or beyond --max-cost) and have no path; {at}"
        );
    }
    Ok(kept)
}

/// Writes the walked paths to `file` as the GeoJSON `plan` writes, with `from`, `source` and
/// `travel` among the properties: one Feature, or a FeatureCollection if `collection`.
fn write_geojson(
    file: &Path,
    (walked, metrics): (&[Walked], &[PathMetrics]),
    dem: &Raster<f32>,
    (unit, toward, collection): (&'static str, bool, bool),
) -> Result<()> {
    let label = SearchLabel {
        algorithm: "backlinks",
        expansions: 0,
    };
    let options = GeoJsonOptions {
        cost_unit: Some(unit),
        ..GeoJsonOptions::default()
    };
    let mut features = Vec::with_capacity(walked.len());
    for (path, metrics) in walked.iter().zip(metrics) {
        let text =
            to_geojson(metrics, &dem.crs, &label, &options).map_err(|e| e.with_path(file))?;
        let mut feature: Value = serde_json::from_str(&text)?;
        if let Some(props) = feature["properties"].as_object_mut() {
            let source = path.source(toward);
            props.insert("from".into(), json!([path.from.0, path.from.1]));
            props.insert("source".into(), json!([source.0, source.1]));
            props.insert("travel".into(), json!(travel_name(toward)));
        }
        features.push(feature);
    }
    let value = match <[Value; 1]>::try_from(features) {
        Ok([one]) if !collection => one,
        Ok(one) => json!({ "type": "FeatureCollection", "features": one }),
        Err(many) => json!({ "type": "FeatureCollection", "features": many }),
    };
    write_atomic(file, serde_json::to_string(&value)?.as_bytes())?;
    Ok(())
}

/// Prints the paths (each in travel order) as JSON (one object, or `{"paths": [...]}` if
/// `collection`) or one line of text each.
fn print_paths(
    walked: &[Walked],
    metrics: &[PathMetrics],
    (toward, json, collection): (bool, bool, bool),
) {
    if json {
        let reports: Vec<Value> = walked
            .iter()
            .zip(metrics)
            .map(|(path, m)| path_report(path, m, toward))
            .collect();
        let value = match <[Value; 1]>::try_from(reports) {
            Ok([one]) if !collection => one,
            Ok(one) => json!({ "paths": one }),
            Err(many) => json!({ "paths": many }),
        };
        crate::output::outln!("{value}");
        return;
    }
    for (path, m) in walked.iter().zip(metrics) {
        let ((c, r), (sc, sr)) = (path.from, path.source(toward));
        let (n, cost, length) = (path.cells.len(), m.cost, m.planar_length);
        if toward {
            crate::output::outln!(
                "path of {n} cells from ({c}, {r}) to source ({sc}, {sr}): cost {cost:.3}, length {length:.1}"
            );
        } else {
            crate::output::outln!(
                "path of {n} cells from source ({sc}, {sr}) to ({c}, {r}): cost {cost:.3}, length {length:.1}"
            );
        }
    }
}

/// The JSON report of one path.
fn path_report(path: &Walked, metrics: &PathMetrics, toward: bool) -> Value {
    let source = path.source(toward);
    json!({
        "from": [path.from.0, path.from.1],
        "source": [source.0, source.1],
        "travel": travel_name(toward),
        "cost": metrics.cost,
        "length": metrics.planar_length,
        "surface_length": metrics.surface_length,
        "ascent": metrics.ascent,
        "descent": metrics.descent,
        "max_slope": metrics.max_slope,
        "steps": path.cells.len(),
        "path": path.cells.iter().map(|&(c, r)| [c, r]).collect::<Vec<_>>(),
    })
}

/// Measures walked paths under the chosen cost function, on one terrain.
struct Measure<'a> {
    dem: &'a Raster<f32>,
    model: &'a ModelConfig,
    walked: &'a [Walked],
}

impl CostVisitor<Result<Vec<PathMetrics>>> for Measure<'_> {
    fn visit<C: MoveCost + 'static>(self, cost: C) -> Result<Vec<PathMetrics>> {
        let space = space_with(self.dem, self.model, cost)?;
        self.walked
            .iter()
            .map(|path| {
                let nodes: Vec<u32> = path
                    .cells
                    .iter()
                    .map(|&(c, r)| space.node(c, r).context("cell inside the raster"))
                    .collect::<Result<_>>()?;
                Ok(PathMetrics::compute(&space, &nodes)?)
            })
            .collect()
    }
}
