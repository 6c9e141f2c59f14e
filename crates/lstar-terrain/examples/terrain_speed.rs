//! Expansions per second of L*, A* and Dijkstra on a generated (not real) smooth DEM.
//!
//! `cargo run --release -p lstar-terrain --example terrain_speed -- [size] [neighbours] [slope]
//! [algorithms] [repeats]`
//!
//! - `size`: side of the square DEM (default 4096);
//! - `neighbours`: 4, 8 or 16 (default 8);
//! - `slope`: `default` for [`CostModel::slope_rule`] as it is (limits 0.85), or a number for a
//!   symmetric slope limit (default `0.3`, a hillier test);
//! - `algorithms`: a comma-separated subset of `lstar,astar,dijkstra,scan,lstar-engine,astar-engine`
//!   (default `scan,lstar,astar,dijkstra`; `scan` enumerates every node's successors once,
//!   without searching). `lstar` and `astar` run as the `Planner` runs them, with the loop written
//!   for the grid (`TerrainSpace::search_grid`); `lstar-engine` and `astar-engine` run the same
//!   searches with the generic engine, for comparison;
//! - `repeats`: searches per algorithm on one reused `Scratch` (default 3). The first search of
//!   the first algorithm also pays for allocating and faulting in the per-node state; the
//!   median of the later ones is the warm figure (a single repeat reports the cold one).
//!
//! `LSTAR_W=<w>` sets the L\* weight (default `LStar::DEFAULT_W`). The heights are allocated on
//! huge pages (`lstar_core::mem::advise_huge_pages`) unless `LSTAR_SMALL_PAGES` is set.
//!
//! The terrain is a seeded sum of sines on 10 m cells, labelled generated.

#[path = "common/sines.rs"]
mod sines;

use std::time::Instant;

use lstar_core::{AStar, Algorithm, Dijkstra, LStar, Limits, Scratch, SearchResult, Space};
use lstar_terrain::{CostModel, GeoTransform, Neighbourhood, Raster, TerrainSpace};

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().map_or(4096, |s| s.parse().expect("size"));
    let nb = args.next().map_or(Neighbourhood::Eight, |s| {
        Neighbourhood::from_count(s.parse().expect("neighbours")).expect("4, 8 or 16")
    });
    let slope = args.next().unwrap_or_else(|| "0.3".into());
    let model = if slope == "default" {
        CostModel::slope_rule()
    } else {
        let s: f64 = slope.parse().expect("slope limit");
        CostModel::slope_rule().with_slope_limit(s, s).unwrap()
    };
    let which = args
        .next()
        .unwrap_or_else(|| "scan,lstar,astar,dijkstra".into());
    let repeats: usize = args.next().map_or(3, |s| s.parse().expect("repeats"));
    let dem = sines_dem(n);
    let t = Instant::now();
    let space = TerrainSpace::new(&dem, nb, model).unwrap();
    println!(
        "{n}x{n}, {nb:?}, slope {slope}: space built in {:.2} s",
        t.elapsed().as_secs_f64()
    );
    if which.split(',').any(|w| w == "scan") {
        scan(&space, n);
    }
    let (start, goal) = (space.node(0, 0).unwrap(), space.node(n - 1, n - 1).unwrap());
    let lstar = std::env::var("LSTAR_W").map_or(LStar::default(), |w| {
        LStar::new(w.parse().expect("LSTAR_W=<number>")).expect("0 <= w < 1")
    });
    let mut scratch = Scratch::new();
    let limits = Limits::default();
    for name in ["lstar", "astar", "dijkstra", "lstar-engine", "astar-engine"] {
        if !which.split(',').any(|w| w == name) {
            continue;
        }
        let mut times = Vec::new();
        let mut last: Option<SearchResult> = None;
        for _ in 0..repeats.max(1) {
            let t = Instant::now();
            let algorithm = match name {
                "lstar" | "lstar-engine" => Algorithm::LStar(lstar),
                "astar" | "astar-engine" => Algorithm::AStar(AStar::default()),
                _ => Algorithm::Dijkstra(Dijkstra),
            };
            let grid = if name.ends_with("-engine") {
                None
            } else {
                space.search_grid(&algorithm, start, goal, &mut scratch, &limits)
            };
            let result = grid
                .map_or_else(
                    || algorithm.search_with(&space, start, goal, &mut scratch, &limits),
                    Ok,
                )
                .unwrap();
            times.push(t.elapsed().as_secs_f64());
            last = Some(result);
        }
        report(name, &last.expect("one search"), &times);
    }
}

/// The generated `n x n` DEM: a sum of sines on 10 m cells, on huge pages unless
/// `LSTAR_SMALL_PAGES` is set.
fn sines_dem(n: usize) -> Raster<f32> {
    let mut z = Vec::with_capacity(n * n);
    // The heights are the caller's memory: ask for huge pages before filling them, as the
    // search state does (LSTAR_SMALL_PAGES=1 to compare without).
    if std::env::var_os("LSTAR_SMALL_PAGES").is_none() {
        lstar_core::mem::advise_huge_pages(&z);
    }
    sines::push_sines(&mut z, n);
    Raster::new(n, n, z)
        .unwrap()
        .with_geotransform(GeoTransform::unit(10.0))
        .unwrap()
}

/// The space alone: every successor of every node, with its heuristic, then without.
fn scan(space: &TerrainSpace<'_>, n: usize) {
    let t = Instant::now();
    let mut sum = 0.0;
    let mut edges = 0u64;
    let goal_probe = space.node(n - 1, n - 1).unwrap();
    let h = space.heuristic_to(goal_probe);
    for node in 0..space.len() as u32 {
        space.for_each_successor(node, |next, cost| {
            sum += cost + h(next);
            edges += 1;
        });
    }
    let secs = t.elapsed().as_secs_f64();
    println!(
        "   space: {} nodes, {edges} edges in {secs:.2} s = {:.1} M nodes/s (checksum {sum:.3e})",
        space.len(),
        space.len() as f64 / secs / 1e6
    );
    let t = Instant::now();
    let mut sum = 0.0;
    for node in 0..space.len() as u32 {
        space.for_each_successor(node, |_, cost| sum += cost);
    }
    let secs = t.elapsed().as_secs_f64();
    println!(
        "   successors only: {:.1} M nodes/s (checksum {sum:.3e})",
        space.len() as f64 / secs / 1e6
    );
}

/// One algorithm's line: the last search's result, the first (cold) time and the median of the
/// later (warm) ones.
fn report(name: &str, result: &SearchResult, times: &[f64]) {
    let cold = times[0];
    let mut warm = times[1.min(times.len() - 1)..].to_vec();
    warm.sort_by(f64::total_cmp);
    let median = warm[warm.len() / 2];
    let e = result.stats.expansions as f64;
    println!(
        "{name:>8}: cost {:?}, {} expansions, first {cold:.3} s, median of the rest {median:.3} s \
         = {:.1} M/s ({} reexpansions, {} list accesses, peak open {})",
        result.cost(),
        result.stats.expansions,
        e / median / 1e6,
        result.stats.reexpansions,
        result.stats.list_accesses(),
        result.stats.peak_open,
    );
}
