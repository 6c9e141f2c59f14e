//! Expansions per second of L*, A* and Dijkstra on a generated (not real) smooth DEM.
//!
//! `cargo run --release -p lstar-terrain --example terrain_speed -- [size] [neighbours]`
//! (defaults: 4096 and 8). The terrain is a seeded sum of sines on 10 m cells, labelled
//! generated.

use std::time::Instant;

use lstar_core::{AStar, Dijkstra, LStar, Limits, Scratch, Space};
use lstar_terrain::{CostModel, GeoTransform, Neighbourhood, Raster, TerrainSpace};

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().map_or(4096, |s| s.parse().expect("size"));
    let nb = args.next().map_or(Neighbourhood::Eight, |s| {
        Neighbourhood::from_count(s.parse().expect("neighbours")).expect("4, 8 or 16")
    });
    let mut z = Vec::with_capacity(n * n);
    for r in 0..n {
        for c in 0..n {
            let (x, y) = (c as f64 * 10.0, r as f64 * 10.0);
            let v = 40.0 * (x / 900.0).sin() * (y / 1300.0).cos()
                + 15.0 * (x / 230.0 + y / 310.0).sin()
                + 4.0 * (x / 47.0).cos() * (y / 61.0).sin();
            z.push(v as f32);
        }
    }
    let dem = Raster::new(n, n, z)
        .unwrap()
        .with_geotransform(GeoTransform::unit(10.0))
        .unwrap();
    let t = Instant::now();
    let space = TerrainSpace::new(
        &dem,
        nb,
        CostModel::slope_rule().with_slope_limit(0.3, 0.3).unwrap(),
    )
    .unwrap();
    println!(
        "{n}x{n}, {nb:?}: space built in {:.2} s",
        t.elapsed().as_secs_f64()
    );
    // The space alone: every successor of every node, with its heuristic.
    let t = Instant::now();
    let mut sum = 0.0;
    let mut edges = 0u64;
    let goal_probe = space.node(n - 1, n - 1).unwrap();
    for node in 0..space.len() as u32 {
        space.for_each_successor(node, |next, cost| {
            sum += cost + space.heuristic(next, goal_probe);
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
    let (start, goal) = (space.node(0, 0).unwrap(), space.node(n - 1, n - 1).unwrap());
    let mut scratch = Scratch::new();
    let limits = Limits::default();
    for (name, run) in [("lstar", 0), ("astar", 1), ("dijkstra", 2)] {
        let t = Instant::now();
        let result = match run {
            0 => LStar::default().search_with(&space, start, goal, &mut scratch, &limits),
            1 => AStar::default().search_with(&space, start, goal, &mut scratch, &limits),
            _ => Dijkstra.search_with(&space, start, goal, &mut scratch, &limits),
        }
        .unwrap();
        let secs = t.elapsed().as_secs_f64();
        println!(
            "{name:>8}: cost {:?}, {} expansions in {secs:.2} s = {:.1} M/s",
            result.cost(),
            result.stats.expansions,
            result.stats.expansions as f64 / secs / 1e6
        );
    }
}
