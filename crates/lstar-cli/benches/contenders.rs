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
    /// `--side N` (repeatable): W1 on generated DEMs of these sides only, no real maps.
    sides: Vec<usize>,
}

fn parse_args() -> Opts {
    let mut opts = Opts {
        quick: false,
        repeat: 3,
        repeat_set: false,
        parts: Vec::new(),
        export: None,
        sides: Vec::new(),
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
            "--side" => {
                let side = args.next().and_then(|v| v.parse().ok()).filter(|&n: &usize| n >= 2);
                opts.sides.push(side.expect("--side N (N >= 2)"));
            }
            "--export-npy" => {
                opts.export = Some(PathBuf::from(args.next().expect("--export-npy DIR")));
            }
            "w1" | "w2" | "w3" | "w4" | "big" => opts.parts.push(a),
            other if other.starts_with("--") => {} // cargo/libtest flags
            other => panic!("unknown argument {other:?}: expected --quick, --repeat N, --side N, --export-npy DIR, w1, w2, w3, w4 or big"),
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
    let (goal, _) = lstar_cli::commands::bench::nearest_reachable(space, &reach, w, h)?;
    Some(((start, goal), reach))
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
            // As the Planner does: the grid loop where it serves, the engine otherwise.
            let limits = Limits::default();
            let r = space
                .search_grid(&a, start, goal, scratch, &limits)
                .unwrap_or_else(|| {
                    a.search_with(space, start, goal, scratch, &limits)
                        .expect("valid query")
                });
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
    let sides: String = opts.sides.iter().map(|n| format!(" --side {n}")).collect();
    format!(
        "CARGO_TARGET_DIR=/work/target-bench cargo bench -p lstar-cli --bench contenders --{}{}{sides} {part}",
        if opts.quick { " --quick" } else { "" },
        if opts.repeat == 3 {
            String::new()
        } else {
            format!(" --repeat {}", opts.repeat)
        }
    )
}

// ---------------------------------------------------------------------------------------------
// One module per workload

#[path = "contenders/big.rs"]
mod big;
#[path = "contenders/export.rs"]
mod export;
#[path = "contenders/w1.rs"]
mod w1;
#[path = "contenders/w2.rs"]
mod w2;
#[path = "contenders/w3.rs"]
mod w3;
#[path = "contenders/w4.rs"]
mod w4;

#[allow(clippy::wildcard_imports)]
use big::*;
#[allow(clippy::wildcard_imports)]
use export::*;
#[allow(clippy::wildcard_imports)]
use w1::*;
#[allow(clippy::wildcard_imports)]
use w2::*;
#[allow(clippy::wildcard_imports)]
use w3::*;
#[allow(clippy::wildcard_imports)]
use w4::*;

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
