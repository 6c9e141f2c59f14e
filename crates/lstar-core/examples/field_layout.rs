//! Would a tiled cell numbering speed up a whole-raster cost field? The same 8-neighbour grid
//! and move costs in two numberings: row-major ids, and ids ordered tile by tile (`T`×`T`
//! tiles, row-major inside a tile), so that a frontier crossing columns touches fewer lines.
//!
//! `cargo run --release -p lstar-core --example field_layout -- [n] [layout] [t] [repeats] [moves]`
//!
//! - `n`: side of the square grid, a power of two (default 2048);
//! - `layout`: `rows` (row-major, plain bucket loop), `sweep` (row-major, reporting
//!   `Space::id_reach` as the terrain does, so the default band sweep runs from 3072 wide),
//!   `tiles` (tiled, plain loop), `tiles-sweep` (tiled, reporting its reach), or `check`
//!   (all of them once each, asserting the costs of every cell are the same to the bit);
//! - `t`: tile side, a power of two dividing `n` (default 32);
//! - `repeats`: searches timed (default 1);
//! - `moves`: `fast` (default: constant id offsets inside a tile, the cell's column and row
//!   through shifts and masks at tile borders) or `shift` (shifts and masks for every move).
//!
//! The row-major layout is the tiled code with one tile of side `n`: both run the same
//! instructions, only the order of the ids differs. A move costs its length times
//! `1 + 4·|Δz|`, `z` a smooth function of (column, row), so every move costs at least 1. The
//! source is (n/3, n/2); the cost alone is kept, to exhaustion. Under callgrind, collect
//! `*CostField*run*` to count the search alone.

use std::time::Instant;

use lstar_core::{mem, CostField, NodeId, Space};

/// The 8 moves: column step, row step, length.
const MOVES: [(i32, i32, f64); 8] = [
    (1, 0, 1.0),
    (-1, 0, 1.0),
    (0, 1, 1.0),
    (0, -1, 1.0),
    (1, 1, std::f64::consts::SQRT_2),
    (-1, 1, std::f64::consts::SQRT_2),
    (1, -1, std::f64::consts::SQRT_2),
    (-1, -1, std::f64::consts::SQRT_2),
];

/// An `n`×`n` grid numbered in `t`×`t` tiles (`t == n`: row-major).
struct Grid {
    /// log2 of the side and of the tile side.
    ln: u32,
    lt: u32,
    /// Heights, by id.
    z: Vec<f32>,
    /// Id offsets of the moves for a cell inside a tile (not on its border).
    off: [NodeId; 8],
    /// Whether interior cells use `off` (otherwise every move goes through `id`).
    fast: bool,
    /// What `id_reach` reports (`None`: the plain bucket loop).
    reach: Option<usize>,
}

impl Grid {
    /// The grid of the row-major heights `rows`, copied into its numbering.
    fn new(rows: &[f32], t: usize, fast: bool, sweep: bool) -> Self {
        let n = (rows.len() as f64).sqrt() as usize;
        assert!(n.is_power_of_two() && t.is_power_of_two() && (4..=n).contains(&t) && n <= 1 << 15);
        // The farthest move in ids: a row down (and a column across) at a tile corner.
        let reach = if t == n { n + 1 } else { n * t + 1 };
        let (ln, lt) = (n.trailing_zeros(), t.trailing_zeros());
        let mut grid = Self {
            ln,
            lt,
            z: Vec::new(),
            off: [0; 8],
            fast,
            reach: sweep.then_some(reach),
        };
        let tile = (1u32 << lt) as i32;
        #[allow(clippy::cast_sign_loss)]
        for (o, &(dc, dr, _)) in grid.off.iter_mut().zip(&MOVES) {
            *o = (dr * tile + dc) as NodeId;
        }
        #[allow(clippy::cast_possible_truncation)]
        let z = (0..(n * n) as NodeId).map(|i| {
            let (c, r) = grid.cell(i);
            rows[((r as usize) << ln) | c as usize]
        });
        grid.z = z.collect();
        grid
    }

    /// The (column, row) of `id`.
    #[inline]
    fn cell(&self, id: NodeId) -> (u32, u32) {
        let tm = (1 << self.lt) - 1;
        let (tile, inner) = (id >> (2 * self.lt), id & ((tm << self.lt) | tm));
        let tiles = self.ln - self.lt;
        let c = ((tile & ((1 << tiles) - 1)) << self.lt) | (inner & tm);
        (c, ((tile >> tiles) << self.lt) | (inner >> self.lt))
    }

    /// The id of (column, row).
    #[inline]
    fn id(&self, c: u32, r: u32) -> NodeId {
        let tm = (1 << self.lt) - 1;
        let tile = ((r >> self.lt) << (self.ln - self.lt)) | (c >> self.lt);
        (tile << (2 * self.lt)) | ((r & tm) << self.lt) | (c & tm)
    }

    /// Whether (column, row) is inside its tile, off the tile's border.
    #[inline]
    fn interior(&self, c: u32, r: u32) -> bool {
        let tm = (1u32 << self.lt) - 1;
        (c & tm).wrapping_sub(1) < tm - 1 && (r & tm).wrapping_sub(1) < tm - 1
    }
}

/// Row-major heights of an `n`×`n` grid: a smooth function in [−1, 1].
fn heights(n: usize) -> Vec<f32> {
    #[allow(clippy::cast_precision_loss)]
    let z = |i: usize| {
        let (x, y) = ((i % n) as f32, (i / n) as f32);
        0.5 * (x / 37.0).sin() * (y / 53.0).cos() + 0.5 * ((x + y) / 23.0).sin()
    };
    (0..n * n).map(z).collect()
}

impl Space for Grid {
    fn len(&self) -> usize {
        self.z.len()
    }

    fn for_each_successor<F: FnMut(NodeId, f64)>(&self, node: NodeId, visit: F) {
        self.for_each_successor_if(node, |_| true, visit);
    }

    #[inline]
    fn for_each_successor_if<W, F>(&self, node: NodeId, mut wanted: W, mut visit: F)
    where
        W: FnMut(NodeId) -> bool,
        F: FnMut(NodeId, f64),
    {
        let (c, r) = self.cell(node);
        let n = 1u32 << self.ln;
        let inside = self.fast && self.interior(c, r);
        let z0 = f64::from(self.z[node as usize]);
        for (d, &(dc, dr, len)) in MOVES.iter().enumerate() {
            #[allow(clippy::cast_sign_loss)]
            let next = if inside {
                node.wrapping_add(self.off[d])
            } else {
                let (nc, nr) = (c.wrapping_add(dc as u32), r.wrapping_add(dr as u32));
                if nc >= n || nr >= n {
                    continue;
                }
                self.id(nc, nr)
            };
            if wanted(next) {
                let dz = f64::from(self.z[next as usize]) - z0;
                visit(next, len * (1.0 + 4.0 * dz.abs()));
            }
        }
    }

    fn heuristic(&self, _: NodeId, _: NodeId) -> f64 {
        0.0
    }

    /// Hints the three rows of neighbours (wrong ids at tile borders: only hints).
    #[inline]
    fn prefetch_successors<F: FnMut(NodeId)>(&self, node: NodeId, mut touch: F) {
        let (c, r) = self.cell(node);
        for dr in [u32::MAX, 0, 1] {
            let centre = self.id(c, r.wrapping_add(dr));
            for j in [centre.wrapping_sub(1), centre.wrapping_add(1)] {
                mem::prefetch(&self.z, j as usize);
                touch(j);
            }
        }
    }

    fn dg_min(&self) -> f64 {
        1.0
    }

    fn dg_max(&self) -> Option<f64> {
        Some(std::f64::consts::SQRT_2 * 9.0)
    }

    fn id_reach(&self) -> Option<usize> {
        self.reach
    }
}

/// One search from (n/3, n/2): the costs in row-major cell order, cells settled, CPU and wall
/// seconds of the search, and wall seconds of the copy of the costs into row-major order.
fn search(grid: &Grid, n: u32) -> (Vec<f64>, u64, f64, f64, f64) {
    let field = CostField::new().with_sources(false).with_parents(false);
    let source = grid.id(n / 3, n / 2);
    let (t, cpu) = (Instant::now(), cpu_seconds());
    let out = field.run(grid, &[source]).expect("field");
    let wall = t.elapsed().as_secs_f64();
    let on_cpu = cpu_seconds().zip(cpu).map_or(f64::NAN, |(b, a)| b - a);
    let t = Instant::now();
    let costs = (0..n * n)
        .map(|i| out.g[grid.id(i % n, i / n) as usize])
        .collect();
    (costs, out.settled, on_cpu, wall, t.elapsed().as_secs_f64())
}

/// Runs every layout once and asserts their costs are the same to the bit.
fn check(n: usize, fast: bool) {
    let side = u32::try_from(n).expect("side");
    let rows = heights(n);
    // The reference: row-major, every move through shifts and masks, the plain loop.
    let (reference, ..) = search(&Grid::new(&rows, n, false, false), side);
    let mut layouts = vec![(n, false), (n, true)];
    layouts.extend(
        [8, 16, 32, 64]
            .into_iter()
            .filter(|&t| t <= n)
            .flat_map(|t| [(t, false), (t, true)]),
    );
    for (t, sweep) in layouts {
        let (costs, settled, ..) = search(&Grid::new(&rows, t, fast, sweep), side);
        let same = costs
            .iter()
            .zip(&reference)
            .all(|(a, b)| a.to_bits() == b.to_bits());
        assert!(same, "tile {t}, sweep {sweep}: costs differ from row-major");
        println!("{n}x{n} tile {t} sweep {sweep}: {settled} settled, costs identical to row-major");
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize, default: &str| args.get(i).map_or(default.to_string(), Clone::clone);
    let n: usize = arg(0, "2048").parse().expect("n");
    let layout = arg(1, "rows");
    let t: usize = arg(2, "32").parse().expect("t");
    let repeats: usize = arg(3, "1").parse().expect("repeats");
    let fast = arg(4, "fast") == "fast";
    if layout == "check" {
        return check(n, fast);
    }
    let (side, sweep) = match layout.as_str() {
        "rows" => (n, false),
        "sweep" => (n, true),
        "tiles" => (t, false),
        "tiles-sweep" => (t, true),
        _ => panic!("layout: rows, sweep, tiles, tiles-sweep or check"),
    };
    let rows = heights(n);
    let t0 = Instant::now();
    let grid = Grid::new(&rows, side, fast, sweep);
    let copy_in = t0.elapsed().as_secs_f64();
    for _ in 0..repeats {
        let (_, settled, cpu, wall, copy_out) = search(&grid, u32::try_from(n).expect("side"));
        #[allow(clippy::cast_precision_loss)]
        let rate = settled as f64 / cpu / 1e6;
        println!(
            "{n}x{n} {layout} tile {side}: {settled} settled, {cpu:.3} s CPU, {wall:.3} s wall, \
             {rate:.1} M cells/s; heights in {copy_in:.3} s, costs out {copy_out:.3} s wall"
        );
    }
}

/// Seconds this thread spent on a CPU (Linux: `/proc/thread-self/schedstat`).
fn cpu_seconds() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = text.split_whitespace().next()?.parse().ok()?;
    Some(ns / 1e9)
}
