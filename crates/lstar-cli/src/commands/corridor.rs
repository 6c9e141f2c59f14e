//! `lstar corridor`: per cell, how much more the best route from A to B through it costs than
//! the optimum; forward from A and over reversed moves from B, so climbing and descending keep
//! their own costs.

use anyhow::{bail, Context, Result};
use lstar_core::CostField;
use lstar_io::gdal_metadata;
use lstar_io::render::surface::{surface_png, SurfaceInput, SurfacePoint, SOURCE, TARGET};
use lstar_io::render::DEFAULT_SIZE;
use lstar_terrain::functions::CostVisitor;
use lstar_terrain::{Corridor, MoveCost, Raster};
use serde_json::json;

use crate::cli::{Cli, CorridorArgs};
use crate::commands::cost::space_with;
use crate::commands::cost::{
    aligned, cost_output, flag_bytes_per_cell, flag_inputs, load_within_memory, write_all, Pending,
    Source,
};
use crate::config::{parse_pair, ModelConfig};
use crate::exit::Exit;

fn end(
    raster: &Raster<f32>,
    flag: &str,
    cell: Option<&String>,
    xy: Option<&String>,
) -> Result<Source> {
    match (cell, xy) {
        (Some(text), _) => Ok(Source {
            cell: parse_pair(flag, text)?,
            origin: format!("{flag} {text}"),
            value: None,
        }),
        (None, Some(text)) => {
            let (x, y): (f64, f64) = parse_pair(&format!("{flag}-xy"), text)?;
            let origin = format!("{flag}-xy {text}");
            Ok(Source {
                cell: crate::commands::cost::cell_of_point(raster, &origin, x, y)?,
                origin,
                value: None,
            })
        }
        (None, None) => bail!("give {flag} C,R or {flag}-xy X,Y"),
    }
}

/// Computes the corridor under the chosen cost function, with the time it took.
struct Between<'a> {
    dem: &'a Raster<f32>,
    model: &'a ModelConfig,
    ends: &'a [Source; 2],
}

impl CostVisitor<Result<(Corridor, f64)>> for Between<'_> {
    fn visit<C: MoveCost + 'static>(self, cost: C) -> Result<(Corridor, f64)> {
        let space = space_with(self.dem, self.model, cost)?;
        // Both ends are checked as sources, so errors name the flag.
        crate::commands::cost::source_nodes(&space, &self.ends[..1])?;
        let goal = &self.ends[1];
        // The goal is checked as a target, so its errors call it one.
        let (Ok(c), Ok(r)) = (usize::try_from(goal.cell.0), usize::try_from(goal.cell.1)) else {
            bail!(
                "{}: target cell ({}, {}) is outside the {} x {} raster",
                goal.origin,
                goal.cell.0,
                goal.cell.1,
                space.width(),
                space.height()
            );
        };
        crate::commands::cost::target_node(&space, &goal.origin, (c, r))?;
        let search = CostField::new().with_cancel(crate::interrupt::flag());
        let t = std::time::Instant::now();
        let corridor = Corridor::compute(&space, self.ends[0].cell, self.ends[1].cell, &search)
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        Ok((corridor, t.elapsed().as_secs_f64() * 1e3))
    }
}

/// The PNG of the corridor (the excess, last of `pending`) with A and B marked.
fn picture(
    dem: &Raster<f32>,
    pending: &[Pending],
    ends: &[Source; 2],
    lines: &[String],
    size: Option<u32>,
    unit: &str,
) -> Result<Vec<u8>> {
    let Some(Pending::F64(_, excess, _)) = pending.last() else {
        bail!("internal: no corridor raster to draw");
    };
    let point = |s: &Source, label: &str, colour| -> Result<SurfacePoint> {
        Ok(SurfacePoint {
            cell: (usize::try_from(s.cell.0)?, usize::try_from(s.cell.1)?),
            label: label.to_owned(),
            colour,
        })
    };
    let points = [point(&ends[0], "A", SOURCE)?, point(&ends[1], "B", TARGET)?];
    let input = SurfaceInput {
        dem,
        cost: excess.data(),
        unit,
        levels: None,
        points: &points,
        title: "lstar corridor: extra cost of passing through each cell",
        caption: "Extra cost",
        lines,
    };
    Ok(surface_png(&input, size.unwrap_or(DEFAULT_SIZE))?)
}

/// Runs `lstar corridor`.
///
/// # Errors
/// Bad flags or ends, unreadable input, unwritable outputs.
pub fn run(args: &CorridorArgs, cli: &Cli) -> Result<Exit> {
    if let Some(p) = args.within {
        if !(p.is_finite() && p > 0.0) {
            bail!("--within {p}: expected a percentage > 0");
        }
    }
    let mut outputs = vec![("--out", args.out.as_path())];
    outputs.extend(args.mask.as_deref().map(|p| ("--mask", p)));
    outputs.extend(args.png.as_deref().map(|p| ("--png", p)));
    let mut inputs = vec![("the DEM", args.dem.as_path())];
    inputs.extend(flag_inputs(&args.common));
    crate::output::check_outputs(&inputs, &outputs)?;
    let budget = crate::memory::budget_gib(args.max_memory)?;
    let per_cell = Corridor::BYTES_PER_CELL + flag_bytes_per_cell(&args.common);
    let (model, dem) = load_within_memory(&args.dem, &args.common, per_cell, budget, cli)?;
    let ends = ends(&dem, args)?;
    let resolved = args.common.cost.resolve(&model.model)?;
    let unit = resolved.unit().symbol().to_owned();
    let (corridor, search_ms) = resolved.with_cost(Between {
        dem: &dem,
        model: &model,
        ends: &ends,
    })?;
    if crate::interrupt::interrupted() {
        eprintln!("lstar: interrupted; nothing written");
        return Ok(Exit::Interrupted);
    }
    if !corridor.optimum.is_finite() {
        crate::output::outln!(
            "no corridor: {} cannot be reached from {}",
            ends[1].origin,
            ends[0].origin
        );
        return Ok(Exit::NoPath);
    }
    let mut pending = Vec::new();
    let mask = args.within.map(|p| corridor.within(p));
    if let (Some(file), Some(mask)) = (&args.mask, &mask) {
        let bytes: Vec<u8> = mask.iter().map(|&m| u8::from(m)).collect();
        pending.push(Pending::U8(file.clone(), aligned(&dem, bytes)?, None));
    }
    let inside = mask
        .as_ref()
        .map_or(corridor.excess.len(), |m| m.iter().filter(|&&x| x).count());
    let mut excess = corridor.excess;
    if let Some(mask) = &mask {
        for (e, &keep) in excess.iter_mut().zip(mask) {
            if !keep {
                *e = f64::INFINITY;
            }
        }
    }
    pending.push(cost_output(&args.out, &dem, excess, false)?);
    if let Some(file) = &args.png {
        let lines = vec![format!(
            "excess over the optimum {:.2} {unit} · {inside} cells shown",
            corridor.optimum
        )];
        let bytes = picture(&dem, &pending, &ends, &lines, args.png_size, &unit)
            .with_context(|| file.display().to_string())?;
        pending.push(Pending::Bytes(file.clone(), bytes));
    }
    let metadata = [
        ("LSTAR_PRODUCT".to_owned(), "corridor".to_owned()),
        (gdal_metadata::UNIT_KEY.to_owned(), unit.clone()),
    ];
    if !write_all(&pending, &args.dem, &metadata)? {
        eprintln!("lstar: interrupted; nothing written");
        return Ok(Exit::Interrupted);
    }
    let within = mask.is_some().then_some(inside);
    print_summary(args, corridor.optimum, within, search_ms);
    Ok(Exit::Ok)
}

/// The two ends, `--from`/`--from-xy` and `--to`/`--to-xy`, in different cells.
///
/// # Errors
/// An end that is not a point inside the raster, or both in one cell (the corridor of a
/// zero-cost trip is that cell alone).
fn ends(dem: &Raster<f32>, args: &CorridorArgs) -> Result<[Source; 2]> {
    let (start, goal) = (&args.start, &args.goal);
    let a = end(dem, "--from", start.from.as_ref(), start.from_xy.as_ref())?;
    let b = end(dem, "--to", goal.to.as_ref(), goal.to_xy.as_ref())?;
    if a.cell == b.cell {
        bail!(
            "{} and {} are the same cell ({}, {}): a corridor needs two different ends",
            a.origin,
            b.origin,
            a.cell.0,
            a.cell.1
        );
    }
    Ok([a, b])
}

/// Prints the optimum and, with `--within`, how many cells are `within` it, as JSON or text.
fn print_summary(args: &CorridorArgs, optimum: f64, within: Option<usize>, search_ms: f64) {
    if args.common.json {
        crate::output::outln!(
            "{}",
            json!({"optimum": optimum, "within": args.within, "cells_within": within, "search_ms": search_ms})
        );
    } else {
        crate::output::outln!("corridor: optimum {optimum:.3}, search {search_ms:.1} ms");
        if let (Some(p), Some(inside)) = (args.within, within) {
            crate::output::outln!("  {inside} cells within {p} % of the optimum");
        }
    }
}
