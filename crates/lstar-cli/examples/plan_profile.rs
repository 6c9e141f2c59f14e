//! One terrain plan split into its two parts, for instruction counts: preparing the
//! `TerrainSpace` and searching it, each in its own function so that callgrind can count them
//! apart (BENCHMARKS.md, "Close to the machine"). The search runs as the `Planner` runs it (the
//! loop written for the grid, `TerrainSpace::search_grid`, where it serves the algorithm), then
//! again with the generic engine (`profile_generic`), and the two results must be equal.
//!
//! ```text
//! cargo run --release -p lstar-cli --example plan_profile -- [SIDE] [COST] [ALGORITHM] [--npy OUT] [--neighbours N]
//! scripts/profile-plan.sh [SIDE] [COST] [ALGORITHM]   # the same under callgrind: Ir per cell, per expansion
//! ```
//!
//! - `SIDE`: side of the generated (not real) fractal DEM, seed 0xC0FFEE as in the contenders'
//!   W1 (default 1024);
//! - `COST`: a cost function as `lstar plan --cost` takes it (default `slope:up_weight=2`);
//! - `ALGORITHM`: `lstar`, `astar` or `dijkstra` (default `lstar`);
//! - `--npy OUT`: also write the DEM as a `.npy` file for `lstar plan OUT --cell-size CELL`;
//! - `--neighbours N`: 4, 8 (default) or 16.
//!
//! The query is corner to corner, (0, 0) to (SIDE − 1, SIDE − 1), 8 neighbours unless told, the 0.85 slope
//! rule. It prints the cells, the expansions and the wall time of each part.

use std::borrow::Cow;
use std::hint::black_box;
use std::time::Instant;

use lstar_cli::generate::{fractal, FractalSpec};
use lstar_core::{AStar, Algorithm, Dijkstra, LStar, Limits, NodeId, Scratch, SearchResult, Space};
use lstar_terrain::functions::{CostFunction, CostVisitor};
use lstar_terrain::{CostModel, MoveCost, Neighbourhood, Raster, TerrainOptions, TerrainSpace};

/// Builds the space: what callgrind counts as the preparation.
#[inline(never)]
fn profile_prepare<C: MoveCost>(
    raster: &Raster<f32>,
    cost: C,
    neighbourhood: Neighbourhood,
) -> TerrainSpace<'_, C> {
    TerrainSpace::with_cost(
        Cow::Borrowed(raster),
        neighbourhood,
        CostModel::slope_rule(),
        cost,
        &TerrainOptions::default(),
    )
    .expect("space")
}

/// Runs the search as the `Planner` does (the grid loop where it serves the algorithm): what
/// callgrind counts as the search.
#[inline(never)]
fn profile_search<C: MoveCost>(space: &TerrainSpace<'_, C>, algorithm: Algorithm) -> SearchResult {
    let (start, goal) = corners(space);
    let mut scratch = Scratch::new();
    space
        .search_grid(&algorithm, start, goal, &mut scratch, &Limits::default())
        .unwrap_or_else(|| algorithm.search(space, start, goal).expect("search"))
}

/// The same search with the generic engine, for comparison.
#[inline(never)]
fn profile_generic<C: MoveCost>(space: &TerrainSpace<'_, C>, algorithm: Algorithm) -> SearchResult {
    let (start, goal) = corners(space);
    algorithm.search(space, start, goal).expect("search")
}

fn corners<C: MoveCost>(space: &TerrainSpace<'_, C>) -> (NodeId, NodeId) {
    let side = space.width();
    let start = space.node(0, 0).expect("start");
    let goal = space.node(side - 1, side - 1).expect("goal");
    (start, goal)
}

struct Run<'r> {
    raster: &'r Raster<f32>,
    algorithm: Algorithm,
    neighbourhood: Neighbourhood,
}

impl CostVisitor<()> for Run<'_> {
    fn visit<C: MoveCost + 'static>(self, cost: C) {
        let t = Instant::now();
        let space = black_box(profile_prepare(self.raster, cost, self.neighbourhood));
        let prep = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let result = profile_search(&space, self.algorithm);
        let search = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let generic = profile_generic(&space, self.algorithm);
        let generic_secs = t.elapsed().as_secs_f64();
        assert_eq!(generic, result, "the grid loop and the engine differ");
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
            "wall: prepare {:.1} ms, search {:.1} ms (generic engine {:.1} ms)",
            prep * 1e3,
            search * 1e3,
            generic_secs * 1e3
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
    let neighbourhood = match args.iter().position(|a| a == "--neighbours") {
        None => Neighbourhood::Eight,
        Some(i) => {
            let n = args.get(i + 1).cloned().expect("--neighbours 4, 8 or 16");
            args.drain(i..=i + 1);
            match n.as_str() {
                "4" => Neighbourhood::Four,
                "8" => Neighbourhood::Eight,
                "16" => Neighbourhood::Sixteen,
                other => panic!("--neighbours {other:?}: 4, 8 or 16"),
            }
        }
    };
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
        neighbourhood,
    });
}
