//! Side-by-side benchmarks of L\* against the planners people use.
//!
//! ```text
//! cargo bench -p lstar-cli --bench contenders -- [--quick] [--repeat N] [w1|w2|w3|w4|big]
//! cargo bench -p lstar-cli --bench contenders -- --export-npy DIR   # files for bench/peers/
//! ```
//!
//! - **w1** terrain: real DEMs from `$LSTAR_DATA/dem` and generated fractal DEMs; a corner-to-corner
//!   query and random reachable pairs; L\*, our A\*, our Dijkstra, `pathfinding::astar` and
//!   `pathfinding::dijkstra` on the same space with the same cost.
//! - **w2** Moving AI: every scenario of `dao` and `random`; L\*, our A\*, `pathfinding::astar`.
//! - **w3** scaling: time per expansion and list accesses per expansion, 10⁴ to 10⁸ cells.
//! - **w4** throughput: 10,000 random queries on one 1024² map with rayon, 1 and 2 threads.
//! - **big**: one corner-to-corner L\* query on a 16384² generated DEM, peak RSS.
//!
//! Without a part name, w1–w4 run. `--quick` shrinks every size so the whole run takes well under
//! a minute (CI). Output is markdown. Every result is checked: a mismatch panics, so the process
//! exits non-zero.
//!
//! `pathfinding` needs `Ord` costs, so it gets fixed-point integers with `S = 1e6`: edge costs
//! `ceil(cost·S)` and heuristic `floor(h·S)`, which keeps the heuristic consistent. The float cost
//! of the path it returns (recomputed with `TerrainSpace::move_cost`) must equal ours within
//! `steps/S`.
//!
//! Peak memory: VmHWM from `/proc/self/status`, reset before each contender by writing `5` to
//! `/proc/self/clear_refs` (after `malloc_trim`), reported as the rise over the resident size
//! before the contender ran (its search state), in one process.

#![allow(
    clippy::cast_precision_loss,
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    clippy::too_many_lines,
    clippy::doc_markdown
)]

use std::cell::Cell;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use lstar_cli::generate::{fractal, FractalSpec};
use lstar_core::rng::SplitMix64;
use lstar_core::{AStar, Algorithm, Dijkstra, LStar, Limits, NodeId, Scratch, Space};
use lstar_io::movingai::{find_scen_map, MovingAiMap, Scenario};
use lstar_io::{read_raster, ReadOptions};
use lstar_terrain::{
    reachable, Corners, CostModel, Neighbourhood, Raster, TerrainOptions, TerrainSpace,
};
use rayon::prelude::*;

/// Fixed-point scale of the integer costs given to `pathfinding`.
const S: f64 = 1e6;
/// Seed of every generated DEM.
const SEED: u64 = 0x00C0_FFEE;
/// A first run longer than this (seconds) is followed by two more runs only; the median of the
/// three then includes the first.
const SLOW_RUN_S: f64 = 10.0;
/// Seed of the random queries.
const QUERY_SEED: u64 = 0x51DE_B15E;

// ---------------------------------------------------------------------------------------------
// Options

#[derive(Clone, Debug)]
struct Opts {
    quick: bool,
    repeat: usize,
    repeat_set: bool,
    parts: Vec<String>,
    export: Option<PathBuf>,
    data: PathBuf,
}

fn parse_args() -> Opts {
    let mut opts = Opts {
        quick: false,
        repeat: 3,
        repeat_set: false,
        parts: Vec::new(),
        export: None,
        data: std::env::var_os("LSTAR_DATA").map_or_else(
            || PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data")),
            PathBuf::from,
        ),
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--quick" => opts.quick = true,
            "--bench" => {}
            "--repeat" => {
                opts.repeat = args
                    .next()
                    .and_then(|v| v.parse().ok())
                    .filter(|&n: &usize| n >= 1)
                    .expect("--repeat N (N >= 1)");
                opts.repeat_set = true;
            }
            "--export-npy" => {
                opts.export = Some(PathBuf::from(args.next().expect("--export-npy DIR")));
            }
            "w1" | "w2" | "w3" | "w4" | "big" => opts.parts.push(a),
            other if other.starts_with("--") => {} // cargo/libtest flags
            other => panic!("unknown argument {other:?}: expected --quick, --repeat N, --export-npy DIR, w1, w2, w3, w4 or big"),
        }
    }
    if opts.parts.is_empty() && opts.export.is_none() {
        opts.parts = ["w1", "w2", "w3", "w4"].map(String::from).to_vec();
    }
    opts
}

// ---------------------------------------------------------------------------------------------
// Memory

#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn trim_heap() {
    extern "C" {
        fn malloc_trim(pad: usize) -> i32;
    }
    // SAFETY: glibc's malloc_trim has no precondition.
    unsafe {
        malloc_trim(0);
    }
}

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
fn trim_heap() {}

/// CPU time consumed by the calling thread, seconds (`CLOCK_THREAD_CPUTIME_ID`).
#[cfg(target_os = "linux")]
fn thread_cpu_s() -> f64 {
    #[repr(C)]
    struct Timespec {
        sec: i64,
        nsec: i64,
    }
    extern "C" {
        fn clock_gettime(clock: i32, ts: *mut Timespec) -> i32;
    }
    const CLOCK_THREAD_CPUTIME_ID: i32 = 3;
    let mut ts = Timespec { sec: 0, nsec: 0 };
    // SAFETY: a valid clock id and a valid, writable timespec (64-bit Linux layout).
    let rc = unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    if rc == 0 {
        ts.sec as f64 + ts.nsec as f64 * 1e-9
    } else {
        f64::NAN
    }
}

#[cfg(not(target_os = "linux"))]
fn thread_cpu_s() -> f64 {
    f64::NAN
}

fn status_kib(field: &str) -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with(field))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|v| v.parse().ok())
        })
        .unwrap_or(0)
}

/// Frees what the allocator keeps, resets VmHWM, and returns the resident size (KiB).
fn reset_peak() -> u64 {
    trim_heap();
    let _ = std::fs::write("/proc/self/clear_refs", "5");
    status_kib("VmRSS:")
}

fn mib(kib: u64) -> f64 {
    kib as f64 / 1024.0
}

// ---------------------------------------------------------------------------------------------
// Machine

fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|v| v.trim().to_owned())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let nproc = std::thread::available_parallelism().map_or(1, std::num::NonZero::get);
    let mem = status_mem_total();
    let date = std::process::Command::new("date")
        .args(["-u", "+%Y-%m-%d %H:%M UTC"])
        .output()
        .ok()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_owned())
        .unwrap_or_default();
    let git = |args: &[&str]| {
        std::process::Command::new("git")
            .arg("-C")
            .arg(env!("CARGO_MANIFEST_DIR"))
            .args(args)
            .output()
            .ok()
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_owned())
            .unwrap_or_default()
    };
    let rev = git(&["rev-parse", "--short", "HEAD"]);
    let dirty = git(&[
        "status",
        "--porcelain",
        "--",
        "../lstar-core",
        "../lstar-terrain",
    ]);
    let rev = if dirty.is_empty() {
        rev
    } else {
        format!("{rev} + uncommitted lstar-core/lstar-terrain changes")
    };
    let load = std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| s.split_whitespace().next().map(str::to_owned))
        .unwrap_or_default();
    format!(
        "nproc = {nproc}, \"{cpu}\", {mem:.0} GiB RAM, {date}, load {load} at start, tree {rev}"
    )
}

fn status_mem_total() -> f64 {
    std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("MemTotal:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|v| v.parse::<f64>().ok())
        })
        .map_or(0.0, |k| k / 1024.0 / 1024.0)
}

// ---------------------------------------------------------------------------------------------
// Queries

/// Picks a start near the top-left corner whose component holds at least half of the free cells
/// (or the largest of the first candidates), and the reachable cell nearest the bottom-right
/// corner. Returns the query and the reachability of the start's component.
fn corner_query(space: &TerrainSpace<'_>) -> Option<((NodeId, NodeId), Vec<bool>)> {
    let (w, h) = (space.width(), space.height());
    let free = (0..space.len() as NodeId)
        .filter(|&n| space.is_free_node(n))
        .count();
    let mut best: Option<(usize, NodeId, Vec<bool>)> = None;
    let mut tried = 0;
    'shells: for shell in 0..(w + h) {
        for dc in 0..=shell {
            let dr = shell - dc;
            if dc >= w || dr >= h || !space.is_free(dc, dr) {
                continue;
            }
            let start = space.node(dc, dr)?;
            if best.as_ref().is_some_and(|b| b.2[start as usize]) {
                continue; // same component as the best so far
            }
            let reach = reachable(space, start);
            let size = reach.iter().filter(|&&r| r).count();
            if best.as_ref().is_none_or(|b| size > b.0) {
                best = Some((size, start, reach));
            }
            tried += 1;
            if 2 * best.as_ref().map_or(0, |b| b.0) >= free || tried >= 32 {
                break 'shells;
            }
        }
    }
    let (_, start, reach) = best?;
    for shell in 0..(w + h) {
        for dc in 0..=shell {
            let dr = shell - dc;
            if dc < w && dr < h {
                let node = space.node(w - 1 - dc, h - 1 - dr)?;
                if reach[node as usize] {
                    return Some(((start, node), reach));
                }
            }
        }
    }
    None
}

/// `n` random pairs of distinct cells of the component `reach`.
fn random_pairs(reach: &[bool], n: usize, seed: u64) -> Vec<(NodeId, NodeId)> {
    let cells: Vec<NodeId> = reach
        .iter()
        .enumerate()
        .filter_map(|(i, &r)| r.then_some(i as NodeId))
        .collect();
    assert!(cells.len() >= 2, "component too small for random pairs");
    let mut rng = SplitMix64::new(seed);
    let len = cells.len() as u64;
    (0..n)
        .map(|_| loop {
            let a = cells[rng.below(len) as usize];
            let b = cells[rng.below(len) as usize];
            if a != b {
                break (a, b);
            }
        })
        .collect()
}

// ---------------------------------------------------------------------------------------------
// Contenders

#[derive(Clone, Copy, Debug)]
enum Contender {
    Ours(Algorithm),
    PfAstar,
    PfDijkstra,
}

impl Contender {
    fn name(self) -> &'static str {
        match self {
            Self::Ours(Algorithm::LStar(_)) => "L*",
            Self::Ours(Algorithm::AStar(_)) => "A* (ours)",
            Self::Ours(Algorithm::Dijkstra(_)) => "Dijkstra (ours)",
            Self::PfAstar => "pathfinding::astar",
            Self::PfDijkstra => "pathfinding::dijkstra",
        }
    }
    fn lstar() -> Self {
        Self::Ours(Algorithm::LStar(LStar::default()))
    }
    fn astar() -> Self {
        Self::Ours(Algorithm::AStar(AStar::default()))
    }
    fn dijkstra() -> Self {
        Self::Ours(Algorithm::Dijkstra(Dijkstra))
    }
}

/// One query's result.
#[derive(Clone, Debug, PartialEq)]
struct QueryResult {
    /// Float cost of the path found (for `pathfinding`: recomputed from the path).
    cost: Option<f64>,
    /// Moves in the path.
    steps: usize,
    expansions: u64,
    list_accesses: u64,
}

/// Up to 16 successors on the stack: what `pathfinding` iterates, with no allocation.
struct Succ {
    buf: [(NodeId, u64); 16],
    len: u8,
    pos: u8,
}

impl Iterator for Succ {
    type Item = (NodeId, u64);
    #[inline]
    fn next(&mut self) -> Option<Self::Item> {
        if self.pos < self.len {
            let item = self.buf[self.pos as usize];
            self.pos += 1;
            Some(item)
        } else {
            None
        }
    }
}

#[inline]
fn fixed_edge(c: f64) -> u64 {
    (c * S).ceil() as u64
}

#[inline]
fn fixed_h(h: f64) -> u64 {
    (h * S).floor().max(0.0) as u64
}

#[inline]
fn successors(space: &TerrainSpace<'_>, node: NodeId) -> Succ {
    let mut s = Succ {
        buf: [(0, 0); 16],
        len: 0,
        pos: 0,
    };
    space.for_each_successor(node, |j, c| {
        s.buf[s.len as usize] = (j, fixed_edge(c));
        s.len += 1;
    });
    s
}

/// The float cost of a path, move by move, as our searches add it up.
fn path_cost(space: &TerrainSpace<'_>, nodes: &[NodeId]) -> f64 {
    nodes
        .windows(2)
        .map(|p| {
            space
                .move_cost(p[0], p[1])
                .expect("pathfinding returned a move the space does not accept")
        })
        .sum()
}

fn run_query(
    c: Contender,
    space: &TerrainSpace<'_>,
    (start, goal): (NodeId, NodeId),
    scratch: &mut Scratch,
) -> QueryResult {
    match c {
        Contender::Ours(a) => {
            let r = a
                .search_with(space, start, goal, scratch, &Limits::default())
                .expect("valid query");
            QueryResult {
                cost: r.cost(),
                steps: r.path().map_or(0, |p| p.nodes.len() - 1),
                expansions: r.stats.expansions,
                list_accesses: r.stats.list_accesses(),
            }
        }
        Contender::PfAstar | Contender::PfDijkstra => {
            let expansions = Cell::new(0u64);
            let succ = |&n: &NodeId| {
                expansions.set(expansions.get() + 1);
                successors(space, n)
            };
            let found = if matches!(c, Contender::PfAstar) {
                pathfinding::directed::astar::astar(
                    &start,
                    succ,
                    |&n| fixed_h(space.heuristic(n, goal)),
                    |&n| n == goal,
                )
            } else {
                pathfinding::directed::dijkstra::dijkstra(&start, succ, |&n| n == goal)
            };
            QueryResult {
                cost: found.as_ref().map(|(p, _)| path_cost(space, p)),
                steps: found.as_ref().map_or(0, |(p, _)| p.len() - 1),
                // The goal is taken out but not expanded, as in our counters.
                expansions: expansions.get(),
                list_accesses: 0,
            }
        }
    }
}

/// A contender measured on a batch of queries.
#[derive(Clone, Debug)]
struct Measured {
    contender: Contender,
    /// Median wall time of the warm runs, seconds.
    median: f64,
    /// Median CPU time of the same runs (this thread only), seconds: less sensitive than wall
    /// time to other processes on a loaded machine.
    cpu: f64,
    /// The first run (scratch allocated), seconds.
    cold: f64,
    results: Vec<QueryResult>,
    /// Rise of VmHWM over the resident size before the first run, KiB.
    peak_delta: u64,
}

impl Measured {
    fn expansions(&self) -> u64 {
        self.results.iter().map(|r| r.expansions).sum()
    }
    fn list_accesses(&self) -> u64 {
        self.results.iter().map(|r| r.list_accesses).sum()
    }
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_unstable_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    }
}

fn measure(
    c: Contender,
    space: &TerrainSpace<'_>,
    queries: &[(NodeId, NodeId)],
    repeat: usize,
) -> Measured {
    let mut scratch = Scratch::new();
    let base = reset_peak();
    let t = Instant::now();
    let cpu0 = thread_cpu_s();
    let results: Vec<QueryResult> = queries
        .iter()
        .map(|&q| run_query(c, space, q, &mut scratch))
        .collect();
    let cold_cpu = thread_cpu_s() - cpu0;
    let cold = t.elapsed().as_secs_f64();
    let peak = status_kib("VmHWM:");
    // A contender that takes over 10 s once gets two more runs, and the median counts the first.
    let slow = cold > SLOW_RUN_S;
    let mut times = Vec::with_capacity(repeat);
    let mut cpu = Vec::with_capacity(repeat);
    if slow {
        times.push(cold);
        cpu.push(cold_cpu);
    }
    for _ in 0..if slow { 2 } else { repeat } {
        let t = Instant::now();
        let cpu0 = thread_cpu_s();
        for (q, first) in queries.iter().zip(&results) {
            let again = run_query(c, space, *q, &mut scratch);
            assert_eq!(&again, first, "{} is not deterministic", c.name());
        }
        cpu.push(thread_cpu_s() - cpu0);
        times.push(t.elapsed().as_secs_f64());
    }
    drop(scratch);
    Measured {
        contender: c,
        median: median(&mut times),
        cpu: median(&mut cpu),
        cold,
        results,
        peak_delta: peak.saturating_sub(base),
    }
}

/// Checks every contender against the first (L\*): our searches agree to 1e-9 relative, and
/// `pathfinding`'s float cost is at least ours and within `steps/S` of it.
fn check_agreement(label: &str, all: &[Measured]) {
    let reference = &all[0];
    for m in &all[1..] {
        for (i, (a, b)) in reference.results.iter().zip(&m.results).enumerate() {
            match (a.cost, b.cost) {
                (None, None) => {}
                (Some(x), Some(y)) => {
                    let ok = match m.contender {
                        Contender::Ours(_) => (x - y).abs() <= 1e-9 * x.abs().max(1.0),
                        _ => {
                            let slack = b.steps as f64 / S + 1e-9 * x.abs().max(1.0);
                            y >= x - 1e-9 * x.abs().max(1.0) && y - x <= slack
                        }
                    };
                    assert!(
                        ok,
                        "{label}: query {i}: {} cost {y} vs {} cost {x} (steps {})",
                        m.contender.name(),
                        reference.contender.name(),
                        b.steps
                    );
                }
                _ => panic!(
                    "{label}: query {i}: {} found {:?}, {} found {:?}",
                    m.contender.name(),
                    b.cost,
                    reference.contender.name(),
                    a.cost
                ),
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Output

fn is_dijkstra(c: Contender) -> bool {
    matches!(
        c,
        Contender::PfDijkstra | Contender::Ours(Algorithm::Dijkstra(_))
    )
}

fn fmt_int(n: u64) -> String {
    let s = n.to_string();
    let mut out = String::new();
    for (i, ch) in s.chars().enumerate() {
        if i > 0 && (s.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(ch);
    }
    out
}

fn fmt_ms(s: f64) -> String {
    let ms = s * 1e3;
    if ms >= 100.0 {
        format!("{ms:.0}")
    } else if ms >= 10.0 {
        format!("{ms:.1}")
    } else {
        format!("{ms:.2}")
    }
}

fn out(s: &str) {
    let mut stdout = std::io::stdout().lock();
    let _ = writeln!(stdout, "{s}");
    let _ = stdout.flush();
}

fn header(title: &str, command: &str) {
    out(&format!("\n### {title}\n"));
    out(&format!("Command: `{command}`  "));
    out(&format!("Machine: {}\n", machine()));
}

fn command(opts: &Opts, part: &str) -> String {
    format!(
        "CARGO_TARGET_DIR=/work/target-bench cargo bench -p lstar-cli --bench contenders --{}{} {part}",
        if opts.quick { " --quick" } else { "" },
        if opts.repeat == 3 {
            String::new()
        } else {
            format!(" --repeat {}", opts.repeat)
        }
    )
}

// ---------------------------------------------------------------------------------------------
// W1 terrain

struct Terrain {
    label: String,
    raster: Raster<f32>,
    /// Random pairs to ask on it.
    pairs: usize,
}

fn generated(side: usize) -> Raster<f32> {
    fractal(&FractalSpec::square(side, SEED)).expect("generated DEM")
}

fn w1_maps(opts: &Opts) -> Vec<Terrain> {
    let mut maps = Vec::new();
    let dem = opts.data.join("dem");
    let real: &[(&str, &str)] = if opts.quick {
        &[]
    } else {
        &[
            ("N44W072.hgt", "N44W072.hgt (SRTM3, real)"),
            (
                "topotoolbox_bigtujunga_30m.tif",
                "bigtujunga 30 m (SRTM-1, real)",
            ),
        ]
    };
    for (file, label) in real {
        let path = dem.join(file);
        match read_raster(&path, &ReadOptions::default()) {
            Ok(raster) => maps.push(Terrain {
                label: (*label).to_owned(),
                raster,
                pairs: 20,
            }),
            Err(e) => out(&format!(
                "> skipped {}: {e} (set LSTAR_DATA)",
                path.display()
            )),
        }
    }
    let sides: &[(usize, usize)] = if opts.quick {
        &[(128, 5), (256, 5)]
    } else {
        &[(1024, 20), (4096, 20), (8192, 3)]
    };
    for &(side, pairs) in sides {
        maps.push(Terrain {
            label: format!("fractal {side}² (generated, seed {SEED:#x})"),
            raster: generated(side),
            pairs,
        });
    }
    maps
}

fn w1(opts: &Opts) {
    header(
        "W1 terrain: same map, same cost, five planners",
        &command(opts, "w1"),
    );
    out(&format!(
        "Slope rule (0.85 up/down, cost ds + 1·climb), 8 neighbours, no corner cutting. \
         pathfinding gets fixed-point costs, S = {S:.0e}: edges ceil(cost·S), heuristic floor(h·S). \
         Time: median of {} warm runs (scratch reused); cold = first run, scratch allocated; a \
         contender whose first run exceeds {SLOW_RUN_S} s gets 2 more runs and the median of the 3. \
         Dijkstra (both) runs only the corner query on maps above 2²² cells, and not at all above 2²⁴. Peak: rise of VmHWM over the resident size before the contender (its search state), \
         one process, VmHWM reset through /proc/self/clear_refs.\n",
        opts.repeat
    ));
    out("| map | cells | query | contender | median ms | CPU ms | cold ms | expansions | M exp/s (CPU) | list accesses | peak MiB | cost |");
    out("|---|---:|---|---|---:|---:|---:|---:|---:|---:|---:|---:|");
    let contenders = [
        Contender::lstar(),
        Contender::astar(),
        Contender::dijkstra(),
        Contender::PfAstar,
        Contender::PfDijkstra,
    ];
    let mut ratios = String::new();
    for map in w1_maps(opts) {
        let space = TerrainSpace::new(&map.raster, Neighbourhood::Eight, CostModel::slope_rule())
            .expect("terrain space");
        let Some((corner, reach)) = corner_query(&space) else {
            out(&format!("> {}: no corner query", map.label));
            continue;
        };
        let pairs = random_pairs(&reach, map.pairs, QUERY_SEED);
        drop(reach);
        let (sc, sr) = space.cell(corner.0);
        let (gc, gr) = space.cell(corner.1);
        for (qlabel, queries) in [
            (format!("corner ({sc},{sr})→({gc},{gr})"), vec![corner]),
            (format!("{} random pairs", pairs.len()), pairs),
        ] {
            // Dijkstra settles most of the map per query: on the large maps it runs on the corner
            // query only (its expansion count is known from it), to keep the run within reach.
            let with_dijkstra =
                (queries.len() == 1 && space.len() <= 1 << 24) || space.len() <= 1 << 22;
            let all: Vec<Measured> = contenders
                .iter()
                .filter(|c| with_dijkstra || !is_dijkstra(**c))
                .map(|&c| measure(c, &space, &queries, opts.repeat))
                .collect();
            check_agreement(&format!("{} {qlabel}", map.label), &all);
            for m in &all {
                let cost = if queries.len() == 1 {
                    m.results[0]
                        .cost
                        .map_or("none".into(), |c| format!("{c:.3}"))
                } else {
                    format!(
                        "Σ {:.1}",
                        m.results.iter().filter_map(|r| r.cost).sum::<f64>()
                    )
                };
                let la = m.list_accesses();
                out(&format!(
                    "| {} | {} | {} | {} | {} | {} | {} | {} | {:.1} | {} | {:.0} | {} |",
                    map.label,
                    fmt_int(space.len() as u64),
                    qlabel,
                    m.contender.name(),
                    fmt_ms(m.median),
                    fmt_ms(m.cpu),
                    fmt_ms(m.cold),
                    fmt_int(m.expansions()),
                    m.expansions() as f64 / m.cpu / 1e6,
                    if la == 0 { "–".into() } else { fmt_int(la) },
                    mib(m.peak_delta),
                    cost
                ));
            }
            let _ = write!(ratios, "- {} / {qlabel}: L* is", map.label);
            for m in &all[1..] {
                let _ = write!(
                    ratios,
                    " {:.2}× ({:.2}× CPU) faster than {};",
                    m.median / all[0].median,
                    m.cpu / all[0].cpu,
                    m.contender.name()
                );
            }
            ratios.push('\n');
        }
    }
    out(&format!(
        "\nRatios (median wall time, and CPU time, of the contender / L*'s):\n\n{ratios}"
    ));
}

// ---------------------------------------------------------------------------------------------
// W2 Moving AI

/// Digits after the decimal point of the last field of each problem line.
fn printed_decimals(path: &Path) -> Vec<usize> {
    let text = std::fs::read_to_string(path).expect("scenario text");
    text.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with("version"))
        .map(|l| {
            let last = l.split_whitespace().last().unwrap_or("");
            last.split_once('.').map_or(0, |(_, d)| d.len())
        })
        .collect()
}

#[derive(Default)]
struct W2Stats {
    times_us: Vec<f64>,
    mismatches: usize,
    examples: Vec<String>,
}

fn w2(opts: &Opts) {
    header("W2 Moving AI", &command(opts, "w2"));
    out("Octile moves (1, √2), no corner cutting, distance cost. Tolerance per problem: half a unit \
         of the printed decimals of the optimum + 1e-4. A zero optimum with start ≠ goal marks an \
         unreachable problem: no path expected. Each query timed alone (scratch reused for ours; \
         pathfinding allocates per call), maps loaded and spaces built outside the timing.\n");
    out("| set | maps | problems | contender | mean µs | median µs | total s | mismatches | unreachable |");
    out("|---|---:|---:|---|---:|---:|---:|---:|---:|");
    let root = opts.data.join("movingai");
    let contenders = [Contender::lstar(), Contender::astar(), Contender::PfAstar];
    let mut total_mismatches = 0;
    let mut ratio_lines = String::new();
    for set in ["dao", "random"] {
        let scen_dir = root.join("scenarios").join(set);
        let Ok(rd) = std::fs::read_dir(&scen_dir) else {
            out(&format!("> skipped {}: not found", scen_dir.display()));
            continue;
        };
        let mut scens: Vec<PathBuf> = rd
            .filter_map(Result::ok)
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|e| e == "scen"))
            .collect();
        scens.sort();
        if opts.quick {
            scens.truncate(3);
        }
        let mut stats: Vec<W2Stats> = contenders.iter().map(|_| W2Stats::default()).collect();
        let (mut problems, mut unreachable) = (0usize, 0usize);
        let maps_dir = root.join("maps");
        for scen_path in &scens {
            let scen = Scenario::read(scen_path).expect("scenario");
            let decimals = printed_decimals(scen_path);
            assert_eq!(
                decimals.len(),
                scen.entries.len(),
                "{}",
                scen_path.display()
            );
            let map_path = find_scen_map(scen_path, Some(&maps_dir)).expect("map of scenario");
            let map = MovingAiMap::read(&map_path, ReadOptions::DEFAULT_MAX_CELLS).expect("map");
            let raster = map.to_raster().expect("raster");
            let space = TerrainSpace::new(&raster, Neighbourhood::Eight, CostModel::distance())
                .expect("space");
            let mut entries: Vec<_> = scen.entries.iter().zip(&decimals).collect();
            if opts.quick {
                entries.truncate(200);
            }
            problems += entries.len();
            for (ci, &c) in contenders.iter().enumerate() {
                let mut scratch = Scratch::new();
                let st = &mut stats[ci];
                for (e, &dec) in &entries {
                    let start = space.node(e.start.0, e.start.1).expect("start inside");
                    let goal = space.node(e.goal.0, e.goal.1).expect("goal inside");
                    let t = Instant::now();
                    let r = run_query(c, &space, (start, goal), &mut scratch);
                    st.times_us.push(t.elapsed().as_secs_f64() * 1e6);
                    let expect_none = e.optimal_length == 0.0 && start != goal;
                    if ci == 0 && expect_none {
                        unreachable += 1;
                    }
                    let tol = 0.5 * 10f64.powi(-(dec as i32)) + 1e-4;
                    let ok = match r.cost {
                        None => expect_none,
                        Some(cost) => !expect_none && (cost - e.optimal_length).abs() <= tol,
                    };
                    if !ok {
                        st.mismatches += 1;
                        if st.examples.len() < 5 {
                            st.examples.push(format!(
                                "{} {}: {:?}→{:?} optimum {} got {:?}",
                                c.name(),
                                scen_path.file_name().unwrap_or_default().to_string_lossy(),
                                e.start,
                                e.goal,
                                e.optimal_length,
                                r.cost
                            ));
                        }
                    }
                }
            }
        }
        for (c, st) in contenders.iter().zip(&mut stats) {
            let total: f64 = st.times_us.iter().sum();
            let mean = total / st.times_us.len().max(1) as f64;
            let med = median(&mut st.times_us);
            out(&format!(
                "| {set} | {} | {} | {} | {:.1} | {:.1} | {:.2} | {} | {} |",
                scens.len(),
                fmt_int(problems as u64),
                c.name(),
                mean,
                med,
                total / 1e6,
                st.mismatches,
                unreachable
            ));
            total_mismatches += st.mismatches;
            for ex in &st.examples {
                out(&format!("> mismatch: {ex}"));
            }
        }
        let mean = |i: usize| stats[i].times_us.iter().sum::<f64>();
        let _ = writeln!(
            ratio_lines,
            "- {set}: by mean, L* is {:.2}× faster than our A*, {:.2}× than pathfinding::astar; \
             by median {:.2}× and {:.2}×",
            mean(1) / mean(0),
            mean(2) / mean(0),
            stats[1].times_us[stats[1].times_us.len() / 2]
                / stats[0].times_us[stats[0].times_us.len() / 2],
            stats[2].times_us[stats[2].times_us.len() / 2]
                / stats[0].times_us[stats[0].times_us.len() / 2],
        );
    }
    out(&format!("\n{ratio_lines}"));
    assert_eq!(total_mismatches, 0, "W2: mismatches against the optima");
}

// ---------------------------------------------------------------------------------------------
// W3 scaling

fn w3(opts: &Opts) {
    header("W3 scaling", &command(opts, "w3"));
    out(&format!(
        "Generated fractal DEMs (seed {SEED:#x}), slope rule, 8 neighbours, corner-to-corner query. \
         Median of {} warm runs (up to 30 on small maps: {} × 10⁶ / cells), wall and CPU time of \
         the searching thread; the scaling column uses CPU time, less disturbed by other \
         processes. Peak: rise of VmHWM over the resident size before the search (scratch \
         allocated in the cold run), per cell.\n",
        opts.repeat, opts.repeat
    ));
    out("| cells | side | contender | median ms | CPU ms | expansions | ns/expansion | CPU ns/expansion | list accesses/expansion | peak B/cell | CPU ns/exp vs 10⁵ |");
    out("|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|");
    let sides: &[usize] = if opts.quick {
        &[100, 316, 1000]
    } else {
        &[100, 316, 1000, 3162, 10000]
    };
    let mut reference: [Option<f64>; 2] = [None, None];
    for &side in sides {
        let raster = generated(side);
        let space = TerrainSpace::new(&raster, Neighbourhood::Eight, CostModel::slope_rule())
            .expect("space");
        let Some((q, reach)) = corner_query(&space) else {
            continue;
        };
        drop(reach);
        // Small maps get more runs (up to 30), so that each size is timed for a similar while.
        let repeat = (opts.repeat * 1_000_000 / space.len().max(1)).clamp(opts.repeat, 30);
        let all: Vec<Measured> = [Contender::lstar(), Contender::astar()]
            .iter()
            .map(|&c| measure(c, &space, &[q], repeat))
            .collect();
        check_agreement(&format!("W3 {side}²"), &all);
        for (i, m) in all.iter().enumerate() {
            let e = m.expansions().max(1) as f64;
            let ns_wall = m.median * 1e9 / e;
            let ns = m.cpu * 1e9 / e;
            if side == 316 {
                reference[i] = Some(ns);
            }
            out(&format!(
                "| {} | {side} | {} | {} | {} | {} | {:.1} | {:.1} | {:.2} | {:.1} | {} |",
                fmt_int(space.len() as u64),
                m.contender.name(),
                fmt_ms(m.median),
                fmt_ms(m.cpu),
                fmt_int(m.expansions()),
                ns_wall,
                ns,
                m.list_accesses() as f64 / e,
                m.peak_delta as f64 * 1024.0 / space.len() as f64,
                reference[i].map_or("–".into(), |r| format!("{:.2}×", ns / r)),
            ));
        }
    }
    out(&format!(
        "\nSearch state per cell (Scratch::bytes_per_node): L* {} B, A* {} B.",
        Scratch::bytes_per_node(&Algorithm::LStar(LStar::default())),
        Scratch::bytes_per_node(&Algorithm::AStar(AStar::default()))
    ));
}

// ---------------------------------------------------------------------------------------------
// W4 throughput

fn w4(opts: &Opts) {
    header("W4 throughput", &command(opts, "w4"));
    let (side, n) = if opts.quick {
        (256, 500)
    } else {
        (1024, 10_000)
    };
    // 10,000 long queries take minutes per pass: one run per mode unless --repeat is given.
    let repeat = if opts.repeat_set || opts.quick {
        opts.repeat
    } else {
        1
    };
    let raster = generated(side);
    let space =
        TerrainSpace::new(&raster, Neighbourhood::Eight, CostModel::slope_rule()).expect("space");
    let (_, reach) = corner_query(&space).expect("a component");
    let queries = random_pairs(&reach, n, QUERY_SEED ^ 0x44);
    drop(reach);
    out(&format!(
        "fractal {side}² (generated, seed {SEED:#x}), slope rule, {n} random pairs of the main \
         component. Sequential: one Scratch reused. rayon: `par_iter().map_init(Scratch::new, ..)` \
         in a pool of 1 or 2 threads. Median of {repeat} run(s) per mode (the sequential one is the \
         reference); every parallel result checked bit-for-bit against it.\n"
    ));
    out(
        "| contender | mode | threads | median s | queries/s | expansions | speed-up vs 1 thread |",
    );
    out("|---|---|---:|---:|---:|---:|---:|");
    // A* doubles the run time of the full run: L* only there.
    let contenders: &[Contender] = if opts.quick {
        &[Contender::lstar(), Contender::astar()]
    } else {
        &[Contender::lstar()]
    };
    for &c in contenders {
        let mut scratch = Scratch::new();
        let t = Instant::now();
        let seq: Vec<QueryResult> = queries
            .iter()
            .map(|&q| run_query(c, &space, q, &mut scratch))
            .collect();
        let mut times = vec![t.elapsed().as_secs_f64()];
        let expansions: u64 = seq.iter().map(|r| r.expansions).sum();
        for _ in 1..repeat {
            let t = Instant::now();
            for (q, r) in queries.iter().zip(&seq) {
                assert_eq!(&run_query(c, &space, *q, &mut scratch), r);
            }
            times.push(t.elapsed().as_secs_f64());
        }
        let t_seq = median(&mut times);
        out(&format!(
            "| {} | sequential | 1 | {:.3} | {:.0} | {} | – |",
            c.name(),
            t_seq,
            n as f64 / t_seq,
            fmt_int(expansions)
        ));
        let mut t1 = None;
        for threads in [1usize, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("pool");
            let mut times = Vec::new();
            for _ in 0..repeat {
                let t = Instant::now();
                let par: Vec<QueryResult> = pool.install(|| {
                    queries
                        .par_iter()
                        .map_init(Scratch::new, |s, &q| run_query(c, &space, q, s))
                        .collect()
                });
                times.push(t.elapsed().as_secs_f64());
                assert_eq!(par, seq, "{} with {threads} threads differs", c.name());
            }
            let t = median(&mut times);
            let base = *t1.get_or_insert(t);
            out(&format!(
                "| {} | rayon | {threads} | {:.3} | {:.0} | {} | {:.2}× |",
                c.name(),
                t,
                n as f64 / t,
                fmt_int(expansions),
                base / t
            ));
        }
    }
}

// ---------------------------------------------------------------------------------------------
// big: 16384² within 24 GiB

fn big(opts: &Opts) {
    header("16384² corner to corner", &command(opts, "big"));
    let side = if opts.quick { 2048 } else { 16384 };
    let t = Instant::now();
    let raster = generated(side);
    let gen = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let space =
        TerrainSpace::new(&raster, Neighbourhood::Eight, CostModel::slope_rule()).expect("space");
    let build = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let (q, reach) = corner_query(&space).expect("corner query");
    drop(reach);
    let pick = t.elapsed().as_secs_f64();
    let before = status_kib("VmRSS:");
    let t = Instant::now();
    let r = LStar::default()
        .search_with(&space, q.0, q.1, &mut Scratch::new(), &Limits::default())
        .expect("search");
    let search = t.elapsed().as_secs_f64();
    let hwm = status_kib("VmHWM:");
    out(&format!(
        "fractal {side}² (generated, seed {SEED:#x}), {} cells, slope rule. generate {gen:.1} s, \
         build space {build:.1} s, pick query (flood fill) {pick:.1} s, L* search {search:.1} s, \
         {} expansions, cost {:?}. Resident before the search {:.2} GiB; peak RSS of the whole \
         process (VmHWM, including generation) {:.2} GiB.",
        fmt_int(space.len() as u64),
        fmt_int(r.stats.expansions),
        r.cost(),
        before as f64 / 1024.0 / 1024.0,
        hwm as f64 / 1024.0 / 1024.0
    ));
    assert!(r.is_found(), "no path corner to corner");
}

// ---------------------------------------------------------------------------------------------
// Export for the peers

fn write_npy(path: &Path, raster: &Raster<f32>) {
    let mut head = format!(
        "{{'descr': '<f4', 'fortran_order': False, 'shape': ({}, {}), }}",
        raster.height(),
        raster.width()
    );
    while (10 + head.len() + 1) % 64 != 0 {
        head.push(' ');
    }
    head.push('\n');
    let mut bytes = Vec::with_capacity(10 + head.len() + 4 * raster.len());
    bytes.extend_from_slice(b"\x93NUMPY\x01\x00");
    bytes.extend_from_slice(&(head.len() as u16).to_le_bytes());
    bytes.extend_from_slice(head.as_bytes());
    for v in raster.data() {
        bytes.extend_from_slice(&v.to_le_bytes());
    }
    std::fs::write(path, bytes).expect("write npy");
}

fn write_asc(path: &Path, raster: &Raster<f32>, cell: f64) {
    let mut s = format!(
        "ncols {}\nnrows {}\nxllcorner 0\nyllcorner 0\ncellsize {cell:?}\nNODATA_value -9999\n",
        raster.width(),
        raster.height()
    );
    for row in raster.data().chunks(raster.width()) {
        for (i, v) in row.iter().enumerate() {
            if i > 0 {
                s.push(' ');
            }
            if v.is_finite() {
                let _ = write!(s, "{v:?}");
            } else {
                s.push_str("-9999");
            }
        }
        s.push('\n');
    }
    std::fs::write(path, s).expect("write asc");
}

/// Runs one query with L\* on a space built with `neighbourhood`, `corners` and `model`, timing
/// the median of `repeat` runs.
fn ours_on(
    raster: &Raster<f32>,
    neighbourhood: Neighbourhood,
    corners: Corners,
    model: CostModel,
    q: (NodeId, NodeId),
    repeat: usize,
) -> (f64, usize, f64, f64) {
    let options = TerrainOptions {
        corners,
        obstacles: None,
        friction: None,
    };
    let space = TerrainSpace::with_options(
        std::borrow::Cow::Borrowed(raster),
        neighbourhood,
        model,
        &options,
    )
    .expect("space");
    let m = measure(Contender::lstar(), &space, &[q], repeat);
    let a = measure(Contender::astar(), &space, &[q], repeat);
    check_agreement("export", &[m.clone(), a.clone()]);
    let r = &m.results[0];
    (r.cost.expect("path"), r.steps, m.median, a.median)
}

fn export(opts: &Opts, dir: &Path) {
    std::fs::create_dir_all(dir).expect("export dir");
    let side = if opts.quick { 256 } else { 1024 };
    let raster = generated(side);
    let cell = raster.geotransform.pixel_x;
    let space =
        TerrainSpace::new(&raster, Neighbourhood::Eight, CostModel::slope_rule()).expect("space");
    let (q, reach) = corner_query(&space).expect("corner query");
    drop(reach);
    let (s, g) = (space.cell(q.0), space.cell(q.1));
    drop(space);
    let npy = dir.join(format!("fractal{side}.npy"));
    let asc = dir.join(format!("fractal{side}.asc"));
    write_npy(&npy, &raster);
    write_asc(&asc, &raster, cell);
    let k = 1.0;
    let walk = CostModel::slope_rule()
        .without_slope_limit()
        .with_up_weight(k)
        .expect("model");
    let r = opts.repeat;
    let dist8 = ours_on(
        &raster,
        Neighbourhood::Eight,
        Corners::Ignore,
        CostModel::distance(),
        q,
        r,
    );
    let dist8_nc = ours_on(
        &raster,
        Neighbourhood::Eight,
        Corners::NoCutting,
        CostModel::distance(),
        q,
        r,
    );
    let walk8 = ours_on(
        &raster,
        Neighbourhood::Eight,
        Corners::Ignore,
        walk.clone(),
        q,
        r,
    );
    let walk16 = ours_on(
        &raster,
        Neighbourhood::Sixteen,
        Corners::Ignore,
        walk.clone(),
        q,
        r,
    );
    let walk8_nc = ours_on(
        &raster,
        Neighbourhood::Eight,
        Corners::NoCutting,
        walk,
        q,
        r,
    );
    let slope = ours_on(
        &raster,
        Neighbourhood::Eight,
        Corners::NoCutting,
        CostModel::slope_rule(),
        q,
        r,
    );
    let entry = |(cost, steps, t, ta): (f64, usize, f64, f64)| {
        format!(
            "{{\"cost\": {cost:?}, \"steps\": {steps}, \"lstar_ms\": {:.3}, \"astar_ms\": {:.3}}}",
            t * 1e3,
            ta * 1e3
        )
    };
    let json = format!(
        "{{\n  \"dem\": \"fractal {side}² (generated, seed {SEED:#x})\",\n  \"npy\": {:?},\n  \"asc\": {:?},\n  \
         \"width\": {side},\n  \"height\": {side},\n  \"cell_size\": {cell:?},\n  \
         \"start\": [{}, {}],\n  \"goal\": [{}, {}],\n  \"up_weight_k\": {k:?},\n  \
         \"distance_8_ignore_corners\": {},\n  \"distance_8_no_cutting\": {},\n  \
         \"walk_8_ignore_corners\": {},\n  \"walk_16_ignore_corners\": {},\n  \
         \"walk_8_no_cutting\": {},\n  \"slope_rule_8\": {}\n}}\n",
        npy.display().to_string(),
        asc.display().to_string(),
        s.0,
        s.1,
        g.0,
        g.1,
        entry(dist8),
        entry(dist8_nc),
        entry(walk8),
        entry(walk16),
        entry(walk8_nc),
        entry(slope),
    );
    std::fs::write(dir.join("query.json"), &json).expect("write json");
    out(&format!(
        "Exported {} and {} (cell size {cell} m); query and our costs in {}:\n\n```json\n{json}```",
        npy.display(),
        asc.display(),
        dir.join("query.json").display()
    ));
}

// ---------------------------------------------------------------------------------------------

fn main() {
    let opts = parse_args();
    let t = Instant::now();
    out(&format!(
        "## lstar contenders{}\n",
        if opts.quick { " (--quick)" } else { "" }
    ));
    if let Some(dir) = opts.export.clone() {
        export(&opts, &dir);
    }
    for part in &opts.parts {
        match part.as_str() {
            "w1" => w1(&opts),
            "w2" => w2(&opts),
            "w3" => w3(&opts),
            "w4" => w4(&opts),
            "big" => big(&opts),
            _ => unreachable!(),
        }
    }
    out(&format!(
        "\nAll results checked; total {:.1} s.",
        t.elapsed().as_secs_f64()
    ));
}
