//! `lstar cost`: the accumulated-cost surface of many sources, with backlinks, allocation and
//! isochrones, as GeoTIFF and GeoJSON aligned with the DEM.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::{bail, Context, Result};
use lstar_core::{CostField, FieldOutcome, FieldQueue, NodeId, Space};
use lstar_io::gdal_metadata::{surface_items, travel_name};
use lstar_io::geotiff_write::{write_geotiff, GeoTiffOptions};
use lstar_io::isochrones::{check_levels, isochrones, label, Isochrones};
use lstar_io::render::surface::{surface_png, SurfaceInput, SurfacePoint, SOURCE};
use lstar_io::render::DEFAULT_SIZE;
use lstar_terrain::functions::CostVisitor;
use lstar_terrain::source_raster::{drop_blocked, relabel, zone_of, ZONE_EXPECTED};
use lstar_terrain::{bytes_per_cell, CostSurface, MoveCost, Raster, SurfaceError, TerrainSpace};
use serde_json::{json, Value};

use crate::barrier_args::BarrierArgs;
use crate::cli::{Cli, CostTypeArg, QueueArg, SurfaceArgs, SurfaceModelArgs};
use crate::commands::plan::load;
use crate::config::{parse_pair, ModelConfig};
use crate::exit::Exit;
use crate::friction_args::FrictionArgs;
use crate::interrupt;
use crate::output::write_atomic;
use crate::progress;

/// The nodata value of cost rasters (costs are never negative).
pub const COST_NODATA: f64 = -1.0;

/// One source and where it was given, for error messages.
#[derive(Clone, Debug, PartialEq)]
pub struct Source {
    /// Column and row (signed, so that a cell left of the raster can be reported).
    pub cell: (i64, i64),
    /// Where it came from: `--from 3,4`, `sources.csv line 5`, …; empty for a cell of a
    /// raster of sources, which may hold millions (see [`Source::label`]).
    pub origin: String,
    /// Its cell's value in a raster of sources (the zone `--allocation` writes), if it came
    /// from one.
    pub value: Option<f64>,
}

impl Source {
    /// Where the source was given, for messages: its flag or line, or its cell of the raster.
    #[must_use]
    pub fn label(&self) -> std::borrow::Cow<'_, str> {
        if self.origin.is_empty() {
            let (c, r) = self.cell;
            format!("cell ({c}, {r}) of the raster of sources").into()
        } else {
            self.origin.as_str().into()
        }
    }
}

/// Memory per source while `cost` runs: the source and its node and zone.
#[allow(clippy::cast_precision_loss)]
const BYTES_PER_SOURCE: f64 = (std::mem::size_of::<Source>() + 8) as f64;

/// A map point as the cell containing it, or an error naming `origin` and the raster's extent.
///
/// # Errors
/// The point lies outside the raster.
pub fn cell_of_point(raster: &Raster<f32>, origin: &str, x: f64, y: f64) -> Result<(i64, i64)> {
    let Some((c, r)) = raster.map_to_cell(x, y) else {
        let gt = raster.geotransform;
        #[allow(clippy::cast_precision_loss)]
        let (x1, y1) = (
            gt.origin_x + raster.width() as f64 * gt.pixel_x,
            gt.origin_y + raster.height() as f64 * gt.pixel_y,
        );
        bail!(
            "{origin}: the point ({x}, {y}) is outside the raster, which spans x {} .. {x1}, y {y1} .. {}",
            gt.origin_x,
            gt.origin_y
        );
    };
    Ok((i64::try_from(c)?, i64::try_from(r)?))
}

/// The sources of `--from`, `--from-xy` and `--sources`, in that order.
///
/// # Errors
/// A flag or file line that does not hold a point.
pub fn gather_sources(
    raster: &Raster<f32>,
    cells: &[String],
    points: &[String],
    file: Option<&Path>,
) -> Result<Vec<Source>> {
    let mut out = Vec::new();
    for text in cells {
        out.push(Source {
            cell: parse_pair("--from", text)?,
            origin: format!("--from {text}"),
            value: None,
        });
    }
    for text in points {
        let (x, y): (f64, f64) = parse_pair("--from-xy", text)?;
        let origin = format!("--from-xy {text}");
        out.push(Source {
            cell: cell_of_point(raster, &origin, x, y)?,
            origin,
            value: None,
        });
    }
    if let Some(file) = file {
        out.extend(crate::commands::sources::read_sources(file, raster)?);
    }
    Ok(out)
}

/// Node ids of checked sources; errors name the flag or line the bad source came from.
///
/// # Errors
/// No source, a source outside the raster, on an obstacle, or given twice.
pub fn source_nodes<C: MoveCost>(
    space: &TerrainSpace<'_, C>,
    sources: &[Source],
) -> Result<Vec<NodeId>> {
    let cells: Vec<(i64, i64)> = sources.iter().map(|s| s.cell).collect();
    lstar_terrain::source_nodes(space, &cells).map_err(|e| explain(&e, sources))
}

/// An error about sources, naming where each offending one was given.
pub fn explain(err: &SurfaceError, sources: &[Source]) -> anyhow::Error {
    let origin = |n: usize| sources.get(n - 1).map_or("?".into(), Source::label);
    match err {
        SurfaceError::NoSource => {
            anyhow::anyhow!("no source given: use --from C,R, --from-xy X,Y or --sources FILE")
        }
        SurfaceError::OutsideRaster { number, .. } | SurfaceError::OnObstacle { number, .. } => {
            anyhow::anyhow!("{}: {err}", origin(*number))
        }
        SurfaceError::Duplicate { first, second, .. } => {
            anyhow::anyhow!("{} and {}: {err}", origin(*first), origin(*second))
        }
        _ => anyhow::anyhow!("{err}"),
    }
}

/// A target cell, checked to be inside the raster and free.
///
/// # Errors
/// Outside the raster or an obstacle, naming `origin`.
pub fn target_node<C: MoveCost>(
    space: &TerrainSpace<'_, C>,
    origin: &str,
    (c, r): (usize, usize),
) -> Result<NodeId> {
    let Some(node) = space.node(c, r) else {
        bail!(
            "{origin}: target cell ({c}, {r}) is outside the {} x {} raster",
            space.width(),
            space.height()
        );
    };
    if !space.is_free_node(node) {
        bail!("{origin}: target cell ({c}, {r}) is an obstacle (nodata or masked)");
    }
    Ok(node)
}

/// Bytes per cell the barrier and friction flags add while the space is searched: the
/// obstacle mask (1) with a barrier flag; with `--friction`, the raster read (4) and the
/// space's own copy of its values (4).
#[must_use]
pub fn flag_bytes_per_cell(common: &SurfaceModelArgs) -> f64 {
    let barriers = if common.barriers.any() { 1.0 } else { 0.0 };
    let friction = if common.friction.friction.is_some() {
        8.0
    } else {
        0.0
    };
    barriers + friction
}

/// Applies `--barrier-mask`, `--barriers` and `--friction` to the model, as `plan` does:
/// after the DEM is read, before the space is built.
///
/// # Errors
/// An unreadable barrier or friction file, or one that does not fit the DEM's grid.
pub fn apply_flags(
    common: &SurfaceModelArgs,
    dem: &Raster<f32>,
    model: &mut ModelConfig,
    quiet: bool,
) -> Result<()> {
    common
        .barriers
        .apply(dem, &model.read, &mut model.options)?;
    common
        .friction
        .apply(dem, &model.read, quiet, &mut model.options)?;
    Ok(())
}

/// The barrier and friction files given, as inputs no output may overwrite.
#[must_use]
pub fn flag_inputs(common: &SurfaceModelArgs) -> Vec<(&'static str, &Path)> {
    model_files(&common.barriers, &common.friction)
}

/// The files of the barrier and friction flags, labelled by their flag.
#[must_use]
pub fn model_files<'a>(
    barriers: &'a BarrierArgs,
    friction: &'a FrictionArgs,
) -> Vec<(&'static str, &'a Path)> {
    let files = [
        ("--barrier-mask", &barriers.barrier_mask),
        ("--barriers", &barriers.barriers),
        ("--friction", &friction.friction),
    ];
    files
        .into_iter()
        .filter_map(|(f, p)| Some((f, p.as_deref()?)))
        .collect()
}

/// Reads `dem` within `--max-memory` at `per_cell` bytes per cell, and applies the barrier
/// and friction flags to the model: what `cost` and `corridor` do before they search.
///
/// # Errors
/// An unreadable DEM or flag file, or a raster larger than the budget, told as the memory
/// error it is (the reader refuses a header claiming too many cells before the heights are
/// allocated).
pub fn load_within_memory(
    dem: &Path,
    common: &SurfaceModelArgs,
    per_cell: f64,
    max_memory: f64,
    cli: &Cli,
) -> Result<(ModelConfig, Raster<f32>)> {
    let mut model = ModelConfig::from_args(&common.model, cli.max_cells)?;
    let fit = cells_within(per_cell, max_memory);
    let capped = fit < model.read.max_cells;
    model.read.max_cells = model.read.max_cells.min(fit);
    let raster = load(dem, &model, cli.quiet).map_err(|e| {
        if capped {
            memory_refusal(e, dem, per_cell, max_memory)
        } else {
            e
        }
    })?;
    check_memory_per_cell(raster.len(), per_cell, max_memory)
        .with_context(|| dem.display().to_string())?;
    apply_flags(common, &raster, &mut model, cli.quiet)?;
    Ok((model, raster))
}

/// How many cells fit `budget_gib` GiB at `per_cell` bytes each.
#[must_use]
pub fn cells_within(per_cell: f64, budget_gib: f64) -> u64 {
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let cells = (budget_gib * f64::from(1u32 << 30) / per_cell) as u64;
    cells
}

/// The reader's refusal of a raster larger than the cell budget `--max-memory` set, told as
/// the memory error it is.
pub fn memory_refusal(
    err: anyhow::Error,
    path: &Path,
    per_cell: f64,
    budget_gib: f64,
) -> anyhow::Error {
    let claimed =
        err.chain().find_map(
            |cause| match cause.downcast_ref::<lstar_io::IoError>()?.kind() {
                lstar_io::IoErrorKind::TooLarge { width, height, .. } => {
                    Some(width.saturating_mul(*height))
                }
                _ => None,
            },
        );
    match claimed.and_then(|cells| usize::try_from(cells).ok()) {
        Some(cells) => match check_memory_per_cell(cells, per_cell, budget_gib) {
            Err(memory) => memory.context(path.display().to_string()),
            Ok(()) => err,
        },
        None => err.context(format!(
            "the cell budget is what --max-memory {budget_gib} GiB holds at {per_cell:.2} bytes per cell"
        )),
    }
}

/// Refuses `cells` cells at `per_cell` bytes each beyond `budget_gib` GiB.
///
/// # Errors
/// The raster is too large, with the size that fits.
pub fn check_memory_per_cell(cells: usize, per_cell: f64, budget_gib: f64) -> Result<()> {
    if let Some(short) = lstar_io::memory::shortfall(cells, per_cell, budget_gib) {
        bail!(
            "the raster has {cells} cells; at {per_cell:.2} bytes per cell the cost surface needs \
             {}, more than --max-memory {budget_gib} GiB (which fits about {side} x {side} \
             cells); raise --max-memory or crop the DEM",
            short.need_text(),
            side = short.side
        );
    }
    Ok(())
}

/// Checks the flags that need no input file.
fn check_flags(args: &SurfaceArgs) -> Result<()> {
    if let Some(c) = args.max_cost {
        if !(c.is_finite() && c > 0.0) {
            bail!("--max-cost {c}: expected a finite cost > 0");
        }
    }
    match (&args.isochrones, args.levels.is_empty()) {
        (Some(_), true) => bail!("--isochrones needs --levels L1,L2,…"),
        (None, false) if args.png.is_none() => {
            bail!("--levels applies to --isochrones and --png only")
        }
        _ => {}
    }
    if !args.levels.is_empty() {
        check_levels(&args.levels).map_err(|e| match e {
            lstar_io::IoError {
                kind: lstar_io::IoErrorKind::InvalidInput { what },
                ..
            } => anyhow::anyhow!("--levels: {what}"),
            other => other.into(),
        })?;
    }
    check_paths(args)
}

/// Refuses outputs on an input or on each other, or in a missing folder, before the search.
fn check_paths(args: &SurfaceArgs) -> Result<()> {
    let optional = [
        ("--backlinks", &args.backlinks),
        ("--allocation", &args.allocation),
        ("--isochrones", &args.isochrones),
        ("--png", &args.png),
    ];
    let mut outputs = vec![("--out", args.out.as_path())];
    outputs.extend(
        optional
            .iter()
            .filter_map(|(f, p)| Some((*f, p.as_deref()?))),
    );
    let mut inputs = vec![("the DEM", args.dem.as_path())];
    inputs.extend(args.sources.as_deref().map(|p| ("--sources", p)));
    inputs.extend(flag_inputs(&args.common));
    crate::output::check_outputs(&inputs, &outputs)
}

/// Runs a field search from `sources` (towards them if `toward`) with a progress bar of
/// settled cells over the free cells.
fn settle<C: MoveCost>(
    space: &TerrainSpace<'_, C>,
    sources: &[NodeId],
    search: CostField,
    (toward, quiet): (bool, bool),
) -> Result<(CostSurface, f64)> {
    let bar = progress::bar(0, "settled", quiet);
    if !bar.is_hidden() {
        // The length is one pass over the raster: only paid for when the bar is shown.
        let free = (0..space.len())
            .filter(|&n| space.is_free_node(NodeId::try_from(n).unwrap_or(NodeId::MAX)))
            .count() as u64;
        bar.set_length(free);
    }
    let counter = Arc::new(AtomicU64::new(0));
    let done = Arc::new(AtomicBool::new(false));
    let ticker = {
        let (counter, done, bar) = (Arc::clone(&counter), Arc::clone(&done), bar.clone());
        std::thread::spawn(move || {
            while !done.load(Ordering::Relaxed) {
                bar.set_position(counter.load(Ordering::Relaxed));
                std::thread::sleep(Duration::from_millis(100));
            }
        })
    };
    let search = search.with_progress(counter).with_cancel(interrupt::flag());
    let cells: Vec<(i64, i64)> = sources
        .iter()
        .map(|&n| {
            let (c, r) = space.cell(n);
            (
                i64::try_from(c).unwrap_or(-1),
                i64::try_from(r).unwrap_or(-1),
            )
        })
        .collect();
    let t = Instant::now();
    let result = if toward {
        CostSurface::compute_toward(space, &cells, &search)
    } else {
        CostSurface::compute(space, &cells, &search)
    };
    let ms = t.elapsed().as_secs_f64() * 1e3;
    done.store(true, Ordering::Relaxed);
    let _ = ticker.join();
    bar.finish_and_clear();
    Ok((result.map_err(|e| anyhow::anyhow!("{e}"))?, ms))
}

/// A raster aligned with `dem` holding `data`.
///
/// # Errors
/// Only if `data` does not have one value per cell.
pub fn aligned<T>(dem: &Raster<f32>, data: Vec<T>) -> Result<Raster<T>> {
    Ok(Raster::new(dem.width(), dem.height(), data)?
        .with_geotransform(dem.geotransform)?
        .with_crs(dem.crs.clone()))
}

/// A file waiting to be written: every output is prepared first, so that an error or Ctrl-C
/// leaves none behind.
pub enum Pending {
    /// A GeoTIFF of `f64` cells.
    F64(PathBuf, Raster<f64>, Option<f64>),
    /// A GeoTIFF of `f32` cells.
    F32(PathBuf, Raster<f32>, Option<f64>),
    /// A GeoTIFF of `u8` cells.
    U8(PathBuf, Raster<u8>, Option<f64>),
    /// A GeoTIFF of `u32` cells.
    U32(PathBuf, Raster<u32>, Option<f64>),
    /// Bytes (GeoJSON, PNG).
    Bytes(PathBuf, Vec<u8>),
}

impl Pending {
    fn path(&self) -> &Path {
        match self {
            Self::F64(p, ..)
            | Self::F32(p, ..)
            | Self::U8(p, ..)
            | Self::U32(p, ..)
            | Self::Bytes(p, _) => p,
        }
    }

    fn write(&self, like: &Path, metadata: &[(String, String)]) -> Result<()> {
        let tif = |nodata: Option<f64>| -> Result<GeoTiffOptions> {
            Ok(GeoTiffOptions {
                nodata,
                metadata: metadata.to_vec(),
                ..GeoTiffOptions::like(like)?
            })
        };
        match self {
            Self::F64(p, r, nd) => Ok(write_geotiff(p, r, &tif(*nd)?)?),
            Self::F32(p, r, nd) => Ok(write_geotiff(p, r, &tif(*nd)?)?),
            Self::U8(p, r, nd) => Ok(write_geotiff(p, r, &tif(*nd)?)?),
            Self::U32(p, r, nd) => Ok(write_geotiff(p, r, &tif(*nd)?)?),
            Self::Bytes(p, bytes) => write_atomic(p, bytes),
        }
    }
}

/// Writes every pending output (GeoKeys copied from `like`, `metadata` in each GeoTIFF),
/// unless Ctrl-C comes first; after Ctrl-C, removes those already written. Returns whether all
/// were written.
///
/// # Errors
/// A file that cannot be written (those written before it are removed).
pub fn write_all(pending: &[Pending], like: &Path, metadata: &[(String, String)]) -> Result<bool> {
    let mut written: Vec<&Path> = Vec::new();
    for item in pending {
        if interrupt::interrupted() {
            break;
        }
        if let Err(e) = item.write(like, metadata) {
            for p in &written {
                let _ = std::fs::remove_file(p);
            }
            return Err(e);
        }
        written.push(item.path());
    }
    if interrupt::interrupted() {
        for p in &written {
            let _ = std::fs::remove_file(p);
        }
        return Ok(false);
    }
    Ok(true)
}

/// The cost raster to write: `+∞` becomes NaN (written as the nodata value).
///
/// # Errors
/// Only if `cost` does not have one value per cell of `dem`.
pub fn cost_output(
    path: &Path,
    dem: &Raster<f32>,
    mut cost: Vec<f64>,
    f32_out: bool,
) -> Result<Pending> {
    for v in &mut cost {
        if !v.is_finite() {
            *v = f64::NAN;
        }
    }
    Ok(if f32_out {
        #[allow(clippy::cast_possible_truncation)]
        let narrow: Vec<f32> = cost.iter().map(|&v| v as f32).collect();
        drop(cost);
        Pending::F32(path.to_path_buf(), aligned(dem, narrow)?, Some(COST_NODATA))
    } else {
        Pending::F64(path.to_path_buf(), aligned(dem, cost)?, Some(COST_NODATA))
    })
}

/// The summary of a run, for `--json` and the human report.
fn summary<C: MoveCost>(
    surface: &CostSurface,
    search_ms: f64,
    targets: &[NodeId],
    space: &TerrainSpace<'_, C>,
) -> Value {
    let field = surface.field();
    let max_cost = max_finite(surface.cost());
    #[allow(clippy::cast_precision_loss)]
    let rate = field.settled as f64 / (search_ms / 1e3).max(1e-9);
    let targets: Vec<Value> = targets
        .iter()
        .map(|&t| {
            let (c, r) = space.cell(t);
            let g = surface.cost()[t as usize];
            json!({"cell": [c, r], "cost": g.is_finite().then_some(g)})
        })
        .collect();
    json!({
        "outcome": match field.outcome {
            FieldOutcome::Exhausted => "exhausted",
            FieldOutcome::TargetsSettled => "targets_settled",
            FieldOutcome::Cancelled => "cancelled",
        },
        "reachable_cells": field.settled,
        "cost_unit": space.cost_function().unit().symbol(),
        "max_cost": max_cost,
        "per_source": surface.per_source(),
        "targets": targets,
        "generated": field.generated,
        "search_ms": search_ms,
        "cells_per_second": rate,
    })
}

/// The largest finite value of `costs` (never negative, no NaN), 0 if none: eight lanes, so
/// that the pass over a large surface is vectorised.
fn max_finite(costs: &[f64]) -> f64 {
    let keep = |m: f64, c: f64| {
        let c = if c < f64::INFINITY { c } else { 0.0 };
        if c > m {
            c
        } else {
            m
        }
    };
    let mut lanes = [0.0f64; 8];
    let chunks = costs.chunks_exact(8);
    let tail = chunks.remainder().iter().fold(0.0, |m, &c| keep(m, c));
    for chunk in chunks {
        for (lane, &c) in lanes.iter_mut().zip(chunk) {
            *lane = keep(*lane, c);
        }
    }
    lanes.iter().fold(tail, |m, &c| keep(m, c))
}

/// Runs `lstar cost`.
///
/// # Errors
/// Bad flags or sources, unreadable input, unwritable outputs.
pub fn run(args: &SurfaceArgs, cli: &Cli) -> Result<Exit> {
    // From here on Ctrl-C sets the flag (and exits 130) rather than killing the process.
    interrupt::flag();
    check_flags(args)?;
    let budget = crate::memory::budget_gib(args.max_memory)?;
    let keeps_sources = args.allocation.is_some() || args.common.json;
    let per_cell = bytes_per_cell(keeps_sources) + flag_bytes_per_cell(&args.common);
    let t = Instant::now();
    let (model, raster) = load_within_memory(&args.dem, &args.common, per_cell, budget, cli)?;
    let read_ms = t.elapsed().as_secs_f64() * 1e3;
    let sources = gather_sources(&raster, &args.from, &args.from_xy, args.sources.as_deref())?;
    // A raster of sources may make many: they count against the budget too.
    #[allow(clippy::cast_precision_loss)]
    let with_sources = per_cell + sources.len() as f64 * BYTES_PER_SOURCE / raster.len() as f64;
    check_memory_per_cell(raster.len(), with_sources, budget)
        .with_context(|| args.dem.display().to_string())?;
    let cost = args.common.cost.resolve(&model.model)?;
    cost.with_cost(Run {
        args,
        cli,
        raster: &raster,
        model: &model,
        sources,
        read_ms,
    })
}

/// The rest of `lstar cost`, monomorphised on the chosen cost function.
struct Run<'a> {
    args: &'a SurfaceArgs,
    cli: &'a Cli,
    raster: &'a Raster<f32>,
    model: &'a ModelConfig,
    sources: Vec<Source>,
    /// Time to read the DEM, for `--json`.
    read_ms: f64,
}

impl CostVisitor<Result<Exit>> for Run<'_> {
    fn visit<C: MoveCost + 'static>(self, cost: C) -> Result<Exit> {
        let Run {
            args,
            cli,
            raster,
            model,
            sources,
            read_ms,
        } = self;
        let t = Instant::now();
        let space = space_with(raster, model, cost)?;
        let terrain_ms = t.elapsed().as_secs_f64() * 1e3;
        let mut sources = sources;
        drop_blocked_raster_cells(&space, &mut sources, args, cli.quiet)?;
        let zones = allocation_zones(args, &sources)?;
        let allocation = args.allocation.is_some();
        let nodes = source_nodes(&space, &sources)?;
        let targets = target_nodes(args, raster, &space)?;
        // Only what an output needs is kept: with one source every reached cell is its own, and
        // the parents only make the backlinks.
        let mut search = CostField::new()
            .with_sources((allocation || args.common.json) && nodes.len() > 1)
            .with_parents(args.backlinks.is_some())
            .with_targets(&targets)
            .with_queue(match args.queue {
                QueueArg::Buckets => FieldQueue::Buckets,
                QueueArg::Heap => FieldQueue::Heap,
            });
        if let Some(c) = args.max_cost {
            search = search.with_max_cost(c).context("--max-cost")?;
        }
        let (mut surface, search_ms) = settle(&space, &nodes, search, (args.toward, cli.quiet))?;
        if surface.field().outcome == FieldOutcome::Cancelled || interrupt::interrupted() {
            eprintln!("lstar: interrupted; nothing written");
            return Ok(Exit::Interrupted);
        }
        let mut report = summary(&surface, search_ms, &targets, &space);
        let unit = space.cost_function().unit().symbol();
        let mut pending = outputs(args, raster, &mut surface, (unit, zones.as_deref()))?;
        if let Some(file) = &args.png {
            let bytes = picture(
                args,
                raster,
                &pending,
                &report,
                &source_points(&space, &nodes),
            )
            .with_context(|| file.display().to_string())?;
            pending.push(Pending::Bytes(file.clone(), bytes));
        }
        let t = Instant::now();
        if !write_all(&pending, &args.dem, &surface_items(args.toward, unit))? {
            eprintln!("lstar: interrupted; nothing written");
            return Ok(Exit::Interrupted);
        }
        report["travel"] = json!(travel_name(args.toward));
        report["read_ms"] = json!(read_ms);
        report["terrain_ms"] = json!(terrain_ms);
        report["write_ms"] = json!(t.elapsed().as_secs_f64() * 1e3);
        print_report(args, &report, nodes.len(), search_ms);
        Ok(Exit::Ok)
    }
}

/// Drops the cells of a raster of sources that are obstacles (nodata, masked or a barrier),
/// with a warning naming how many and the first (see [`drop_blocked`]). Sources given one by one
/// (flags, CSV, GeoJSON) are left for [`source_nodes`] to refuse, as their user named each.
///
/// # Errors
/// Every cell of the raster of sources is an obstacle.
fn drop_blocked_raster_cells<C: MoveCost>(
    space: &TerrainSpace<'_, C>,
    sources: &mut Vec<Source>,
    args: &SurfaceArgs,
    quiet: bool,
) -> Result<()> {
    let from_raster = |s: &Source| {
        s.value?;
        Some((
            usize::try_from(s.cell.0).ok()?,
            usize::try_from(s.cell.1).ok()?,
        ))
    };
    let of = sources.iter().filter(|s| s.value.is_some()).count();
    let Some(skipped) = drop_blocked(space, sources, of, from_raster) else {
        return Ok(());
    };
    // Only `--sources` gives cells values, so it is set here.
    let file = args.sources.as_deref().unwrap_or(Path::new("")).display();
    if skipped.all() {
        bail!("--sources {file}: {skipped}");
    }
    if !quiet {
        eprintln!("lstar: warning: --sources {file}: {skipped}");
    }
    Ok(())
}

/// The zone of each source for `--allocation` when the sources come from a raster: its cell's
/// value, as GRASS r.cost, WhiteboxTools and ArcGIS allocate (`None`: source numbers).
///
/// # Errors
/// Raster sources mixed with others, or a value that is not a whole number from 1 to
/// `u32::MAX`, naming the source.
fn allocation_zones(args: &SurfaceArgs, sources: &[Source]) -> Result<Option<Vec<u32>>> {
    if args.allocation.is_none() || sources.iter().all(|s| s.value.is_none()) {
        return Ok(None);
    }
    let zone = |s: &Source| -> Result<u32> {
        let Some(v) = s.value else {
            bail!(
                "{}: --allocation writes the values of a raster of sources, so other sources \
                 cannot join them",
                s.label()
            );
        };
        // Rasters are read as float32, whose whole numbers have gaps from 2^24 on: a zone
        // there may have been rounded to its neighbour's.
        if v >= FLOAT32_EXACT_BELOW {
            bail!(
                "{}: value {v} is {FLOAT32_EXACT_BELOW} (2^24) or more, where a raster read as \
                 float32 no longer holds every whole number, so --allocation cannot trust it as \
                 the zone: number the zones below {FLOAT32_EXACT_BELOW}",
                s.label()
            );
        }
        zone_of(v).with_context(|| {
            format!(
                "{}: value {v} is not {ZONE_EXPECTED}, so --allocation cannot write it as the \
                 zone",
                s.label()
            )
        })
    };
    sources.iter().map(zone).collect::<Result<_>>().map(Some)
}

/// Every whole number below it is a float32.
const FLOAT32_EXACT_BELOW: f64 = 16_777_216.0;

/// Prints the report as JSON, or as text with the cost of each `--to` target (or that it was
/// not reached).
fn print_report(args: &SurfaceArgs, report: &Value, sources: usize, search_ms: f64) {
    if args.common.json {
        crate::output::outln!("{report}");
        return;
    }
    crate::output::outln!(
        "{}: {} cells {} {} sources, max cost {:.3}, search {:.1} ms",
        args.dem.display(),
        report["reachable_cells"],
        if args.toward { "reach" } else { "reached from" },
        sources,
        report["max_cost"].as_f64().unwrap_or(0.0),
        search_ms
    );
    for target in report["targets"].as_array().into_iter().flatten() {
        let cell = &target["cell"];
        match target["cost"].as_f64() {
            Some(g) => crate::output::outln!(
                "  target ({}, {}): cost {}",
                cell[0],
                cell[1],
                crate::output::cost_text(g)
            ),
            None => crate::output::outln!("  target ({}, {}): not reached", cell[0], cell[1]),
        }
    }
}

/// The checked cells of `--to` and `--to-xy`.
fn target_nodes<C: MoveCost>(
    args: &SurfaceArgs,
    raster: &Raster<f32>,
    space: &TerrainSpace<'_, C>,
) -> Result<Vec<NodeId>> {
    let mut targets = Vec::new();
    for text in &args.to {
        let cell = parse_pair("--to", text)?;
        targets.push(target_node(space, &format!("--to {text}"), cell)?);
    }
    for text in &args.to_xy {
        let (x, y): (f64, f64) = parse_pair("--to-xy", text)?;
        let origin = format!("--to-xy {text}");
        let (c, r) = cell_of_point(raster, &origin, x, y)?;
        let cell = (usize::try_from(c)?, usize::try_from(r)?);
        targets.push(target_node(space, &origin, cell)?);
    }
    Ok(targets)
}

/// The PNG of the surface (the cost raster, last of `pending`) with the sources marked.
fn picture(
    args: &SurfaceArgs,
    dem: &Raster<f32>,
    pending: &[Pending],
    report: &Value,
    points: &[SurfacePoint],
) -> Result<Vec<u8>> {
    let unit = report["cost_unit"].as_str().unwrap_or("cost");
    let lines = picture_lines(report, unit, points.len());
    let cost = pending_cost(pending);
    let input = SurfaceInput {
        dem,
        cost: &cost,
        unit,
        levels: (!args.levels.is_empty()).then_some(&args.levels[..]),
        points,
        // Travel to the sources is not travel from them: the picture says which it shows.
        title: if args.toward {
            "lstar cost --toward: cost of reaching the sources"
        } else {
            "lstar cost: accumulated cost"
        },
        caption: if args.toward {
            "Cost to reach a source"
        } else {
            "Accumulated cost"
        },
        lines: &lines,
    };
    Ok(surface_png(&input, args.png_size.unwrap_or(DEFAULT_SIZE))?)
}

/// The sources as labelled markers (numbered from 1 in the order given).
fn source_points<C: MoveCost>(space: &TerrainSpace<'_, C>, nodes: &[NodeId]) -> Vec<SurfacePoint> {
    let label = nodes.len() <= 12;
    nodes
        .iter()
        .enumerate()
        .map(|(k, &n)| SurfacePoint {
            cell: space.cell(n),
            label: if label {
                format!("S{}", k + 1)
            } else {
                String::new()
            },
            colour: SOURCE,
        })
        .collect()
}

/// The title lines of the picture: unit, max cost and reachable cells.
fn picture_lines(report: &Value, unit: &str, sources: usize) -> Vec<String> {
    vec![format!(
        "unit {unit} · max cost {:.2} {unit} · {} reachable cells · {} sources",
        report["max_cost"].as_f64().unwrap_or(0.0),
        report["reachable_cells"],
        sources
    )]
}

/// The cost values of the pending cost raster (NaN where not reached).
fn pending_cost(pending: &[Pending]) -> std::borrow::Cow<'_, [f64]> {
    match pending.last() {
        Some(Pending::F64(_, r, _)) => std::borrow::Cow::Borrowed(r.data()),
        Some(Pending::F32(_, r, _)) => r.data().iter().map(|&v| f64::from(v)).collect(),
        _ => std::borrow::Cow::Borrowed(&[]),
    }
}

/// The space of `raster` under the model flags and the cost function `cost`.
///
/// # Errors
/// Invalid model parameters for this raster.
pub fn space_with<'r, C: MoveCost>(
    raster: &'r Raster<f32>,
    model: &ModelConfig,
    cost: C,
) -> Result<TerrainSpace<'r, C>> {
    Ok(TerrainSpace::with_cost(
        std::borrow::Cow::Borrowed(raster),
        model.neighbourhood,
        model.model.clone(),
        cost,
        &model.options,
    )?)
}

/// Prepares every requested output in memory, moving the search's arrays into them (the
/// backlink codes and the costs are written as the search left them, not copied).
fn outputs(
    args: &SurfaceArgs,
    dem: &Raster<f32>,
    surface: &mut CostSurface,
    (unit, zones): (&str, Option<&[u32]>),
) -> Result<Vec<Pending>> {
    let mut pending = Vec::new();
    if let Some(file) = &args.backlinks {
        let codes = surface.take_backlinks();
        // 255 (not reached) is the band's nodata, so GIS tools leave those cells blank.
        let none = f64::from(lstar_terrain::BACKLINK_NONE);
        pending.push(Pending::U8(file.clone(), aligned(dem, codes)?, Some(none)));
    }
    drop(surface.take_parents());
    if let Some(file) = &args.allocation {
        let mut allocation = surface.take_allocation();
        if let Some(zones) = zones {
            relabel(&mut allocation, zones);
        }
        pending.push(Pending::U32(
            file.clone(),
            aligned(dem, allocation)?,
            Some(0.0),
        ));
    }
    if let Some(file) = &args.isochrones {
        let kind = if args.bands {
            Isochrones::Bands
        } else {
            Isochrones::Lines
        };
        let mut value = isochrones(dem, surface.cost(), &args.levels, kind)
            .with_context(|| file.display().to_string())?;
        label(&mut value, unit, travel_name(args.toward));
        let mut text = serde_json::to_string(&value)?;
        text.push('\n');
        pending.push(Pending::Bytes(file.clone(), text.into_bytes()));
    }
    let cost = std::mem::take(surface.cost_mut());
    pending.push(cost_output(
        &args.out,
        dem,
        cost,
        args.cost_type == CostTypeArg::F32,
    )?);
    Ok(pending)
}
