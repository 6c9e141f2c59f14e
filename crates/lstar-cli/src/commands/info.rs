//! `lstar info`: what a map is, and what the slope rule forbids on it.

use std::borrow::Cow;

use anyhow::Result;
use lstar_terrain::functions::CostVisitor;
use lstar_terrain::{MoveCost, Raster, TerrainInfo, TerrainSpace};
use serde_json::{json, Value};

use crate::cli::{Cli, InfoArgs};
use crate::commands::plan::load;
use crate::config::ModelConfig;
use crate::exit::Exit;

/// The facts `info` reports, as JSON.
pub fn describe<C: MoveCost>(raster: &Raster<f32>, space: &TerrainSpace<'_, C>) -> Value {
    let (mut min, mut max, mut nodata) = (f64::INFINITY, f64::NEG_INFINITY, 0u64);
    for &v in raster.data() {
        if v.is_finite() {
            min = min.min(f64::from(v));
            max = max.max(f64::from(v));
        } else {
            nodata += 1;
        }
    }
    let info = TerrainInfo::of(space);
    // Free cells the slope rule leaves with no move out at all.
    let stranded = (0..raster.len())
        .filter(|&i| {
            let (c, r) = raster.cell_of(i);
            space.is_free(c, r) && space.move_mask(u32::try_from(i).unwrap_or(0)) == 0
        })
        .count() as u64;
    let gt = raster.geotransform;
    #[allow(clippy::cast_precision_loss)]
    let cells = raster.len() as f64;
    #[allow(clippy::cast_precision_loss)]
    let stranded_share = stranded as f64 / cells;
    json!({
        "width": raster.width(),
        "height": raster.height(),
        "cells": raster.len(),
        "cell_size": [gt.pixel_x.abs(), gt.pixel_y.abs()],
        "geographic": raster.crs.geographic,
        "origin": [gt.origin_x, gt.origin_y],
        "crs": raster.crs.label(),
        "epsg": raster.crs.epsg,
        "nodata_value": raster.nodata,
        "min": min.is_finite().then_some(min),
        "max": max.is_finite().then_some(max),
        "nodata_cells": nodata,
        "obstacle_cells": info.obstacles,
        "obstacle_share": info.obstacle_share(),
        "candidate_moves": info.candidate_moves,
        "forbidden_moves": info.forbidden_moves,
        "forbidden_move_share": info.forbidden_share(),
        "stranded_cells": stranded,
        "stranded_cell_share": stranded_share,
        "cost_unit": space.cost_function().unit().symbol(),
        // What `plan` keeps per cell: the grid loop's table (L* and A* on terrain).
        "bytes_per_cell_search_state": lstar_core::kernel::KernelTable::BYTES_PER_NODE,
    })
}

/// Runs `lstar info`.
///
/// # Errors
/// Bad flags or an unreadable map.
pub fn run(args: &InfoArgs, cli: &Cli) -> Result<Exit> {
    let model = ModelConfig::from_args(&args.model, cli.max_cells)?;
    let raster = load(&args.map, &model, cli.quiet)?;
    let cost = args.cost.resolve(&model.model)?;
    let free_model = model.clone();
    let mut model = model;
    let barrier_cells = args
        .barriers
        .apply(&raster, &model.read, &mut model.options)?;
    let friction = args
        .friction
        .apply(&raster, &model.read, cli.quiet, &mut model.options)?;
    let mut value = cost.with_cost(Describe {
        raster: &raster,
        model: &model,
    })?;
    value["cost_function"] = json!(cost.to_string());
    value["barrier_cells"] = json!(barrier_cells);
    if args.barriers.any() {
        // The moves the barriers remove: candidates without them minus candidates with them.
        let free = cost.with_cost(Describe {
            raster: &raster,
            model: &free_model,
        })?;
        let count = |v: &Value| v["candidate_moves"].as_u64().unwrap_or(0);
        value["barrier_moves_removed"] = json!(count(&free).saturating_sub(count(&value)));
    }
    if let Some((lo, hi)) = friction {
        let cells = model.options.friction.as_ref().map_or(0, |f| {
            f.raster()
                .data()
                .iter()
                .zip(raster.data())
                .filter(|(f, z)| !f.is_nan() && z.is_finite())
                .count()
        });
        value["friction_cells"] = json!(cells);
        value["friction_min"] = json!(lo);
        value["friction_max"] = json!(hi);
    }
    if args.json {
        crate::output::outln!("{value}");
    } else {
        print_text(args, &raster, &value, friction.is_some());
    }
    Ok(Exit::Ok)
}

/// The text report: one line per property of `v` (the JSON report).
fn print_text(args: &InfoArgs, raster: &Raster<f32>, v: &Value, friction: bool) {
    crate::output::outln!("{}", args.map.display());
    crate::output::outln!(
        "  size        {} x {} cells ({} cells)",
        v["width"],
        v["height"],
        v["cells"]
    );
    crate::output::outln!(
        "  cell size   {} x {} ({})",
        v["cell_size"][0],
        v["cell_size"][1],
        if raster.crs.geographic {
            "degrees"
        } else {
            "map units"
        }
    );
    crate::output::outln!("  crs         {}", raster.crs.label());
    crate::output::outln!("  elevation   {} .. {}", v["min"], v["max"]);
    crate::output::outln!("  nodata      {} cells", v["nodata_cells"]);
    if args.barriers.any() {
        crate::output::outln!(
            "  barriers    {} cells blocked, {} moves removed",
            v["barrier_cells"],
            v["barrier_moves_removed"]
        );
    }
    if friction {
        crate::output::outln!(
            "  friction    {} cells, {} .. {}",
            v["friction_cells"],
            v["friction_min"],
            v["friction_max"]
        );
    }
    crate::output::outln!(
        "  cost        {} ({})",
        v["cost_function"].as_str().unwrap_or(""),
        v["cost_unit"].as_str().unwrap_or("")
    );
    crate::output::outln!(
        "  slope rule  forbids {:.2} % of {} candidate moves; {:.2} % of cells are obstacles, {:.2} % are stranded (no allowed move out)",
        100.0 * info_f(v, "forbidden_move_share"),
        v["candidate_moves"],
        100.0 * info_f(v, "obstacle_share"),
        100.0 * info_f(v, "stranded_cell_share"),
    );
}

fn info_f(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or(0.0)
}

/// Builds the space with the chosen cost function and describes it.
struct Describe<'a> {
    raster: &'a Raster<f32>,
    model: &'a ModelConfig,
}

impl CostVisitor<Result<Value>> for Describe<'_> {
    fn visit<C: MoveCost + 'static>(self, cost: C) -> Result<Value> {
        let space = TerrainSpace::with_cost(
            Cow::Borrowed(self.raster),
            self.model.neighbourhood,
            self.model.model.clone(),
            cost,
            &self.model.options,
        )?;
        Ok(describe(self.raster, &space))
    }
}
