//! Replanning benchmark: a rover drives across a generated DEM and discovers hidden obstacles
//! within its sensor radius; each step is replanned with D* Lite ([`Replanner`]) and, on the same
//! changed map, searched afresh with L* and with A*. Every step's three costs must agree.
//!
//! ```text
//! cargo run --release -p lstar-cli --example replan_drive -- [SIDE] [STEPS] [SENSOR] [ADVANCE] [FRESH]
//! ```
//! Defaults: a 2048² DEM, 200 steps, a 20-cell sensor, 8 cells driven per step, and searches
//! from scratch by a cost field stopped at the start. FRESH is `to-start`, `exhaustive` (the
//! cost field to exhaustion) or `keyed` (D* Lite's own loop).

use std::time::Instant;

use lstar_cli::commands::replan::Hidden;
use lstar_cli::generate::{fractal, FractalSpec};
use lstar_core::{AStar, FreshSearch, LStar, Limits, NodeId, Scratch, Search};
use lstar_terrain::{CostModel, Neighbourhood, Raster, ReplanStep, Replanner, TerrainSpace};

fn arg(i: usize, default: usize) -> usize {
    std::env::args()
        .nth(i)
        .and_then(|a| a.parse().ok())
        .unwrap_or(default)
}

fn fresh_arg() -> FreshSearch {
    match std::env::args().nth(5).as_deref() {
        None | Some("to-start") => FreshSearch::ToStart,
        Some("exhaustive") => FreshSearch::Exhaustive,
        Some("keyed") => FreshSearch::Keyed,
        Some(other) => {
            eprintln!("FRESH must be to-start, exhaustive or keyed, not {other:?}");
            std::process::exit(2);
        }
    }
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn percentile(v: &mut [f64], p: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    #[allow(clippy::cast_precision_loss)]
    v[((v.len() - 1) as f64 * p).round() as usize]
}

/// CPU time of the calling thread, ms (`CLOCK_THREAD_CPUTIME_ID`): the machine may be loaded.
fn cpu_ms() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: a valid clock id and a valid, writable timespec.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    #[allow(clippy::cast_precision_loss)]
    if rc == 0 {
        ts.tv_sec as f64 * 1e3 + ts.tv_nsec as f64 * 1e-6
    } else {
        f64::NAN
    }
}

/// Wall and thread-CPU time since it was started.
#[derive(Clone, Copy)]
struct Clock(Instant, f64);

impl Clock {
    fn start() -> Self {
        Self(Instant::now(), cpu_ms())
    }

    /// (wall ms, CPU ms).
    fn ms(self) -> (f64, f64) {
        (self.0.elapsed().as_secs_f64() * 1e3, cpu_ms() - self.1)
    }
}

/// Per-step times (wall, CPU) and the steps a fresh L* won.
#[derive(Default)]
struct Tally {
    replan: Vec<(f64, f64)>,
    lstar: Vec<(f64, f64)>,
    astar: Vec<(f64, f64)>,
    /// (step, cells revealed, nodes touched, replan ms, L* ms), CPU time.
    losses: Vec<(usize, usize, u64, f64, f64)>,
    fresh: usize,
    revealed: usize,
}

/// A fresh search from the planner's start on its current map: (cost, (wall ms, CPU ms)).
fn fresh<S: Search>(
    algo: &S,
    planner: &Replanner<'_>,
    goal: NodeId,
    scratch: &mut Scratch,
) -> (Option<f64>, (f64, f64)) {
    let t = Clock::start();
    let found = algo
        .search_with(
            planner.space(),
            planner.start(),
            goal,
            scratch,
            &Limits::default(),
        )
        .unwrap();
    (found.cost(), t.ms())
}

/// Checks a replan against the fresh costs; `false` when the goal became unreachable.
fn agree(step: usize, replan: Option<f64>, lstar: Option<f64>, astar: Option<f64>) -> bool {
    let (Some(c), Some(cl), Some(ca)) = (replan, lstar, astar) else {
        assert!(replan.is_none() && lstar.is_none() && astar.is_none());
        return false;
    };
    assert!(
        (c - cl).abs() <= 1e-9 * cl,
        "step {step}: replan {c} vs L* {cl}"
    );
    assert!(
        (c - ca).abs() <= 1e-9 * ca,
        "step {step}: replan {c} vs A* {ca}"
    );
    true
}

/// Drives `steps` steps from the first plan's `path`, replanning and timing each.
fn drive(
    planner: &mut Replanner<'_>,
    hidden: &mut Hidden,
    mut path: Vec<NodeId>,
    goal: NodeId,
) -> Tally {
    let (steps, sensor, advance) = (arg(2, 200), arg(3, 20), arg(4, 8));
    let mut tally = Tally::default();
    let mut scratch = Scratch::new();
    for step in 1..=steps {
        let at = planner.space().cell(path[advance.min(path.len() - 1)]);
        let changes = hidden.reveal(at, sensor);
        tally.revealed += changes.len();
        let t = Clock::start();
        planner.move_start(at).unwrap();
        planner.update_cells(&changes).unwrap();
        let result: ReplanStep = planner.replan().unwrap();
        let replan = t.ms();
        let (l, lstar) = fresh(&LStar::default(), planner, goal, &mut scratch);
        let (a, astar) = fresh(&AStar::default(), planner, goal, &mut scratch);
        if !agree(step, result.cost, l, a) {
            println!("step {step}: goal unreachable; stopping");
            break;
        }
        tally.fresh += usize::from(result.fresh);
        if replan.1 > lstar.1 {
            let touched = result.stats.expansions;
            let lost = (step, changes.len(), touched, replan.1, lstar.1);
            tally.losses.push(lost);
        }
        tally.replan.push(replan);
        tally.lstar.push(lstar);
        tally.astar.push(astar);
        path = result.path.expect("a path with a cost");
        if path.len() <= 1 {
            println!("arrived at step {step}");
            break;
        }
    }
    tally
}

/// One line of medians, p90s and ratios, for the wall (`cpu` false) or CPU times.
fn summary(t: &Tally, cpu: bool) {
    let pick = |v: &[(f64, f64)]| -> Vec<f64> {
        v.iter().map(|&(w, c)| if cpu { c } else { w }).collect()
    };
    let (mut rep, mut lst, mut ast) = (pick(&t.replan), pick(&t.lstar), pick(&t.astar));
    let (mr, ml, ma) = (median(&mut rep), median(&mut lst), median(&mut ast));
    let what = if cpu { "CPU " } else { "wall" };
    println!(
        "{what} median ms per step: replan {mr:.3}  fresh L* {ml:.3}  fresh A* {ma:.3}  (L*/replan {:.1}x, A*/replan {:.1}x)",
        ml / mr,
        ma / mr
    );
    println!(
        "{what} p90 ms: replan {:.3}  L* {:.3}  A* {:.3};  max replan {:.3}",
        percentile(&mut rep, 0.9),
        percentile(&mut lst, 0.9),
        percentile(&mut ast, 0.9),
        percentile(&mut rep, 1.0)
    );
}

fn report(t: &Tally) {
    println!(
        "{} steps, {} obstacle cells revealed, {} fresh restarts",
        t.replan.len(),
        t.revealed,
        t.fresh
    );
    summary(t, false);
    summary(t, true);
    println!(
        "steps where the replan took more CPU than a fresh L*: {}",
        t.losses.len()
    );
    for (step, cells, touched, r, l) in t.losses.iter().take(10) {
        println!("  step {step}: {cells} cells revealed, {touched} touched, replan {r:.2} ms vs L* {l:.2} ms");
    }
}

/// The first free cell from (`c`, `r`) along its row or column.
fn free_cell(space: &TerrainSpace<'_>, side: usize, c: usize, r: usize) -> (usize, usize) {
    (0..side)
        .flat_map(|k| [(c + k, r), (c, r + k)])
        .find(|&(c, r)| space.is_free(c, r))
        .expect("a free cell")
}

fn main() {
    let side = arg(1, 2048);
    let how = fresh_arg();
    let dem: Raster<f32> = fractal(&FractalSpec::square(side, 7)).expect("a DEM");
    let space = TerrainSpace::new(&dem, Neighbourhood::Eight, CostModel::slope_rule()).unwrap();
    let (from, to) = (
        free_cell(&space, side, 16, 16),
        free_cell(&space, side, side - 17, side - 17),
    );
    let goal = space.node(to.0, to.1).unwrap();
    let mut hidden = Hidden::generate(&dem, 4.0, 11, to);
    // The first plan includes allocating the planner's state, as the first L* below does.
    let t = Clock::start();
    let mut planner = Replanner::new(space, from, to)
        .unwrap()
        .with_fresh_search(how);
    let first = planner.replan().unwrap();
    let (wall, cpu) = t.ms();
    println!(
        "{side}² DEM, start {from:?}, goal {to:?}, searches from scratch {how:?}: first plan {wall:.1} ms wall, {cpu:.1} ms CPU, {} nodes touched",
        first.stats.expansions
    );
    // Twice: the first search also pays for allocating its scratch, the second does not.
    let mut scratch = Scratch::new();
    for run in ["first", "again"] {
        let (_, (wall, cpu)) = fresh(&LStar::default(), &planner, goal, &mut scratch);
        println!("fresh L* from the start ({run}): {wall:.1} ms wall, {cpu:.1} ms CPU");
    }
    let path = first.path.expect("a first path");
    report(&drive(&mut planner, &mut hidden, path, goal));
}
