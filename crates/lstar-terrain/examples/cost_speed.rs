//! One cold search with a named cost function, for instruction counts per expansion.
//!
//! `cargo run --release -p lstar-terrain --example cost_speed -- [size] [neighbours] [slope]
//! [cost] [algorithm]`
//!
//! - `size`: side of the square DEM (default 1024); `neighbours`: 4, 8 or 16 (default 8);
//! - `slope`: a symmetric slope limit (default 0.3);
//! - `cost`: a registry specification, `slope`, `tobler`, `rwalk:b=7`, … (default `slope`);
//! - `algorithm`: `lstar`, `astar` or `dijkstra` (default `lstar`).
//!
//! The DEM and the query are those of the `terrain_speed` example: a seeded sum of sines on
//! 10 m cells (generated), from (0, 0) to the opposite corner. Under callgrind, collect
//! `*search_with*` to count the search alone.

#[path = "common/sines.rs"]
mod sines;

use std::borrow::Cow;

use lstar_core::{AStar, Dijkstra, LStar, Limits, Scratch};
use lstar_terrain::functions::{CostFunction, CostVisitor};
use lstar_terrain::{
    CostModel, GeoTransform, MoveCost, Neighbourhood, Raster, TerrainOptions, TerrainSpace,
};

struct Run<'a> {
    dem: &'a Raster<f32>,
    nb: Neighbourhood,
    model: CostModel,
    algorithm: String,
}

impl CostVisitor<()> for Run<'_> {
    fn visit<C: MoveCost + 'static>(self, cost: C) {
        let space = TerrainSpace::with_cost(
            Cow::Borrowed(self.dem),
            self.nb,
            self.model,
            cost,
            &TerrainOptions::default(),
        )
        .unwrap();
        let n = self.dem.width();
        let (start, goal) = (space.node(0, 0).unwrap(), space.node(n - 1, n - 1).unwrap());
        let (mut scratch, limits) = (Scratch::new(), Limits::default());
        let found = match self.algorithm.as_str() {
            "lstar" => LStar::default().search_with(&space, start, goal, &mut scratch, &limits),
            "astar" => AStar::default().search_with(&space, start, goal, &mut scratch, &limits),
            _ => Dijkstra.search_with(&space, start, goal, &mut scratch, &limits),
        }
        .unwrap();
        println!(
            "cost {:?} {}, expansions {}",
            found.cost(),
            space.cost_function().unit(),
            found.stats.expansions
        );
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().map_or(1024, |s| s.parse().expect("size"));
    let nb = args.next().map_or(Neighbourhood::Eight, |s| {
        Neighbourhood::from_count(s.parse().expect("neighbours")).expect("4, 8 or 16")
    });
    let s: f64 = args.next().map_or(0.3, |s| s.parse().expect("slope limit"));
    let cost: CostFunction = args
        .next()
        .map_or_else(CostFunction::default, |s| s.parse().expect("cost function"));
    let algorithm = args.next().unwrap_or_else(|| "lstar".into());
    let mut z = Vec::with_capacity(n * n);
    sines::push_sines(&mut z, n);
    let dem = Raster::new(n, n, z)
        .unwrap()
        .with_geotransform(GeoTransform::unit(10.0))
        .unwrap();
    let model = CostModel::slope_rule().with_slope_limit(s, s).unwrap();
    println!("{n}x{n}, {nb:?}, slope limit {s}, cost {cost}");
    cost.with_cost(Run {
        dem: &dem,
        nb,
        model,
        algorithm,
    });
}
