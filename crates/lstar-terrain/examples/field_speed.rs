//! One whole-raster cost field (`lstar_core::CostField`), for settled cells per second and
//! instruction counts per settled cell.
//!
//! `cargo run --release -p lstar-terrain --example field_speed -- [size] [terrain] [queue] [keep]
//! [sources]`
//!
//! - `size`: side of the square DEM (default 2048);
//! - `terrain`: `flat` (every move costs its length: the isotropic workload of
//!   `scripts/bench-cost-surface.sh`), `flat16` (the same with 16 neighbours instead of 8) or
//!   `hills` (a sum of sines on 10 m cells, default slope rule); default `flat`;
//! - `queue`: `buckets` (default) or `heap`;
//! - `keep`: `all` (parents and sources, the default), `cost` (neither: what `lstar cost`
//!   keeps for one source without `--backlinks`) or `codes` (the parents as one-byte move
//!   codes, no sources: what `lstar cost --backlinks` keeps for one source), or `reverse` (the
//!   cost alone over reversed moves: the cost of reaching the source from every cell, what
//!   `CostSurface::compute_toward` and `lstar corridor` search).
//!
//! - `sources`: how many sources (default 1): one at (size/3, size/2), or `k` at
//!   ((7919·i) mod size, (104729·i) mod size) for i < k, the 100-source list of
//!   `scripts/bench-cost-surface.sh`.
//!
//! To exhaustion. Under callgrind, collect `*CostField*run*` to count the search alone.
//! `SWEEP=depth,lag,band,min` in the environment overrides the band sweep's shape
//! (`CostField::with_band_sweep`; depth `0`: the plain bucket loop).

use std::time::Instant;

use lstar_core::{CostField, FieldQueue, Reversed};
use lstar_terrain::{CostModel, CostSurface, GeoTransform, Neighbourhood, Raster, TerrainSpace};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let n: usize = args.first().map_or(2048, |s| s.parse().expect("size"));
    let terrain = args.get(1).map_or("flat", String::as_str);
    let queue = match args.get(2).map_or("buckets", String::as_str) {
        "heap" => FieldQueue::Heap,
        _ => FieldQueue::Buckets,
    };
    let keep = args.get(3).map_or("all", String::as_str);
    let k: usize = args.get(4).map_or(1, |s| s.parse().expect("sources"));
    let dem = dem(n, terrain);
    let moves = if terrain == "flat16" {
        Neighbourhood::Sixteen
    } else {
        Neighbourhood::Eight
    };
    let space = TerrainSpace::new(&dem, moves, CostModel::slope_rule()).expect("terrain space");
    let cells = source_cells(n, k);
    let search = field_search(queue, keep);
    let (t, cpu) = (Instant::now(), cpu_seconds());
    let (settled, generated) = run(&space, &cells, &search, keep);
    let s = t.elapsed().as_secs_f64();
    let on_cpu = cpu_seconds().zip(cpu).map(|(b, a)| b - a);
    #[allow(clippy::cast_precision_loss)]
    let rate = |s: f64| settled as f64 / s / 1e6;
    println!(
        "{n}x{n} {terrain} {queue:?} {keep}, {k} source(s): {} settled, {} edges, {s:.3} s wall, {:.1} M cells/s; \
         on the CPU {}",
        settled,
        generated,
        rate(s),
        on_cpu.map_or("unknown".into(), |c| format!(
            "{c:.3} s, {:.1} M cells/s",
            rate(c)
        ))
    );
}

/// The `n`×`n` DEM of `terrain`: flat on 1 m cells, or hills on 10 m cells.
fn dem(n: usize, terrain: &str) -> Raster<f32> {
    #[allow(clippy::cast_precision_loss)]
    let z: Vec<f32> = (0..n * n)
        .map(|i| match terrain {
            "flat" | "flat16" => 100.0,
            _ => {
                let (x, y) = ((i % n) as f32, (i / n) as f32);
                60.0 * (x / 37.0).sin() * (y / 53.0).cos() + 25.0 * ((x + y) / 23.0).sin()
            }
        })
        .collect();
    let cell = if terrain.starts_with("flat") {
        1.0
    } else {
        10.0
    };
    let gt = GeoTransform::from_gdal([0.0, cell, 0.0, 0.0, 0.0, -cell]).expect("transform");
    Raster::new(n, n, z)
        .expect("raster")
        .with_geotransform(gt)
        .expect("transform")
}

/// The (column, row) of the `k` sources on an `n`×`n` raster.
fn source_cells(n: usize, k: usize) -> Vec<(usize, usize)> {
    if k == 1 {
        vec![(n / 3, n / 2)]
    } else {
        (0..k)
            .map(|i| ((i * 7919) % n, (i * 104_729) % n))
            .collect()
    }
}

/// The search `keep` asks for, with the sweep of `SWEEP` if set.
fn field_search(queue: FieldQueue, keep: &str) -> CostField {
    let all = keep == "all";
    let search = CostField::new()
        .with_queue(queue)
        .with_sources(all)
        .with_parents(all || keep == "codes");
    match std::env::var("SWEEP") {
        Ok(v) => {
            let p: Vec<usize> = v.split(',').map(|x| x.parse().expect("sweep")).collect();
            search.with_band_sweep(p[0], p[1], p[2], p[3])
        }
        Err(_) => search,
    }
}

/// Runs the field from `cells`; the cells settled and the moves generated.
fn run(
    space: &TerrainSpace<'_>,
    cells: &[(usize, usize)],
    search: &CostField,
    keep: &str,
) -> (u64, u64) {
    let nodes: Vec<_> = cells
        .iter()
        .map(|&(c, r)| space.node(c, r).expect("source inside the raster"))
        .collect();
    if keep == "codes" {
        // The surface keeps the parents as move codes; `all` asks for the ids.
        let sources: Vec<(i64, i64)> = cells
            .iter()
            .map(|&(c, r)| {
                (
                    i64::try_from(c).expect("col"),
                    i64::try_from(r).expect("row"),
                )
            })
            .collect();
        let surface = CostSurface::compute(space, &sources, search).expect("surface");
        (surface.field().settled, surface.field().generated)
    } else if keep == "reverse" {
        let field = search.run(&Reversed(space), &nodes).expect("field");
        (field.settled, field.generated)
    } else {
        let field = search.run(space, &nodes).expect("field");
        (field.settled, field.generated)
    }
}

/// Seconds this thread spent on a CPU (Linux: `/proc/thread-self/schedstat`), so that figures
/// on a shared machine do not count the time other processes ran.
fn cpu_seconds() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = text.split_whitespace().next()?.parse().ok()?;
    Some(ns / 1e9)
}
