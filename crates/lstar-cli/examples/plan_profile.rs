//! One terrain plan split into its two parts, for instruction counts: preparing the
//! `TerrainSpace` and searching it, each in its own function so that callgrind can count them
//! apart (BENCHMARKS.md, "Close to the machine").
//!
//! ```text
//! cargo run --release -p lstar-cli --example plan_profile -- [SIDE] [COST] [ALGORITHM] [--npy OUT]
//! scripts/profile-plan.sh [SIDE] [COST] [ALGORITHM]   # the same under callgrind: Ir per cell, per expansion
//! ```
//!
//! - `SIDE`: side of the generated (not real) fractal DEM, seed 0xC0FFEE as in the contenders'
//!   W1 (default 1024);
//! - `COST`: a cost function as `lstar plan --cost` takes it (default `slope:up_weight=2`);
//! - `ALGORITHM`: `lstar`, `astar` or `dijkstra` (default `lstar`);
//! - `--npy OUT`: also write the DEM as a `.npy` file for `lstar plan OUT --cell-size CELL`.
//!
//! The query is corner to corner, (0, 0) to (SIDE − 1, SIDE − 1), 8 neighbours, the 0.85 slope
//! rule. It prints the cells, the expansions and the wall time of each part.

use std::borrow::Cow;
use std::hint::black_box;
use std::time::Instant;

use lstar_cli::generate::{fractal, FractalSpec};
use lstar_core::{AStar, Algorithm, Dijkstra, LStar, SearchResult, Space};
use lstar_terrain::functions::{CostFunction, CostVisitor};
use lstar_terrain::{CostModel, MoveCost, Neighbourhood, Raster, TerrainOptions, TerrainSpace};

/// Builds the space: what callgrind counts as the preparation.
#[inline(never)]
fn profile_prepare<C: MoveCost>(raster: &Raster<f32>, cost: C) -> TerrainSpace<'_, C> {
    TerrainSpace::with_cost(
        Cow::Borrowed(raster),
        Neighbourhood::Eight,
        CostModel::slope_rule(),
        cost,
        &TerrainOptions::default(),
    )
    .expect("space")
}

/// Runs the search: what callgrind counts as the search.
#[inline(never)]
fn profile_search<C: MoveCost>(space: &TerrainSpace<'_, C>, algorithm: Algorithm) -> SearchResult {
    let side = space.width();
    let start = space.node(0, 0).expect("start");
    let goal = space.node(side - 1, side - 1).expect("goal");
    algorithm.search(space, start, goal).expect("search")
}

struct Run<'r> {
    raster: &'r Raster<f32>,
    algorithm: Algorithm,
}

impl CostVisitor<()> for Run<'_> {
    fn visit<C: MoveCost + 'static>(self, cost: C) {
        let t = Instant::now();
        let space = black_box(profile_prepare(self.raster, cost));
        let prep = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let result = profile_search(&space, self.algorithm);
        let search = t.elapsed().as_secs_f64();
        println!(
            "cells {} expansions {} generated {} cost {:?}",
            space.len(),
            result.stats.expansions,
            result.stats.generated,
            result.cost()
        );
        // A checksum of the move masks, to compare builds and runs (native against valgrind).
        #[allow(clippy::cast_possible_truncation)] // node ids fit u32
        let masks = (0..space.len() as u32).fold(0u64, |h, node| {
            (h ^ u64::from(space.move_mask(node))).wrapping_mul(0x100_0000_01b3)
        });
        println!("mask checksum {masks:016x}");
        println!(
            "wall: prepare {:.1} ms, search {:.1} ms",
            prep * 1e3,
            search * 1e3
        );
    }
}

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let npy = args.iter().position(|a| a == "--npy").map(|i| {
        let out = args.get(i + 1).cloned().expect("--npy OUT");
        args.drain(i..=i + 1);
        out
    });
    let side: usize = args.first().map_or(1024, |s| s.parse().expect("SIDE"));
    let spec = args.get(1).map_or("slope:up_weight=2", String::as_str);
    let algorithm = match args.get(2).map_or("lstar", String::as_str) {
        "lstar" => Algorithm::LStar(LStar::default()),
        "astar" => Algorithm::AStar(AStar::default()),
        "dijkstra" => Algorithm::Dijkstra(Dijkstra),
        other => panic!("unknown algorithm {other:?}: lstar, astar or dijkstra"),
    };
    let raster = fractal(&FractalSpec::square(side, 0xC0FFEE)).expect("generated DEM");
    println!(
        "generated fractal {side}x{side}, seed 0xC0FFEE, cell {} m, cost {spec}, {}",
        raster.geotransform.pixel_x,
        algorithm.name()
    );
    if let Some(out) = npy {
        std::fs::write(&out, lstar_io::npy::to_npy(&raster)).expect("write the .npy");
        println!("wrote {out}");
    }
    let cost = CostFunction::parse(spec).expect("cost function");
    cost.with_cost(Run {
        raster: &raster,
        algorithm,
    });
}
