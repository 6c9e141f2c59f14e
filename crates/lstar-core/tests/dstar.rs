//! D* Lite against fresh searches: random grids with random sequences of cost changes, blocked
//! and freed cells, start moves along the current path and restarts from scratch; every replan
//! is compared with a textbook Dijkstra, with a fresh L* search on the changed grid and with a
//! D* Lite that searches from scratch with its own loop, for every way of searching from scratch.
//! Replans cancelled at random expansions, then resumed, give the same answers.

#[path = "../../../testing/dijkstra.rs"]
mod dijkstra;

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;

use dijkstra::dijkstra_cost;
use lstar_core::{DStarError, DStarLite, FreshSearch, LStar, NodeId, ReverseSpace, Space};
use proptest::prelude::*;

const TOL: f64 = 1e-9;
const DIRS: [(i64, i64, f64); 8] = [
    (1, 0, 1.0),
    (0, 1, 1.0),
    (-1, 0, 1.0),
    (0, -1, 1.0),
    (1, 1, std::f64::consts::SQRT_2),
    (-1, 1, std::f64::consts::SQRT_2),
    (-1, -1, std::f64::consts::SQRT_2),
    (1, -1, std::f64::consts::SQRT_2),
];

/// An 8-connected grid; entering cell `v` costs `length · cost[v]`; `None` is blocked.
#[derive(Clone, Debug)]
struct Grid {
    w: usize,
    h: usize,
    cost: Vec<Option<f64>>,
    /// The least cell cost ever allowed, for the octile heuristic (a metric, so D* Lite's
    /// triangle inequality holds).
    min_cost: f64,
    heuristic: bool,
}

impl Grid {
    fn step(&self, node: NodeId, d: usize, back: bool) -> Option<(NodeId, f64)> {
        let (dc, dr, len) = DIRS[d];
        let (dc, dr) = if back { (-dc, -dr) } else { (dc, dr) };
        let (c, r) = (
            (node as usize % self.w) as i64,
            (node as usize / self.w) as i64,
        );
        let (tc, tr) = (c + dc, r + dr);
        if tc < 0 || tr < 0 || tc >= self.w as i64 || tr >= self.h as i64 {
            return None;
        }
        let j = (tr as usize * self.w + tc as usize) as NodeId;
        let (from, to) = if back { (j, node) } else { (node, j) };
        self.cost[from as usize]?;
        let c = self.cost[to as usize]?;
        Some((j, len * c))
    }

    fn neighbours(&self, node: NodeId) -> Vec<NodeId> {
        let mut out = vec![node];
        for &(dc, dr, _) in &DIRS {
            let (c, r) = (
                (node as usize % self.w) as i64,
                (node as usize / self.w) as i64,
            );
            let (tc, tr) = (c + dc, r + dr);
            if tc >= 0 && tr >= 0 && tc < self.w as i64 && tr < self.h as i64 {
                out.push((tr as usize * self.w + tc as usize) as NodeId);
            }
        }
        out
    }
}

impl Space for Grid {
    fn len(&self) -> usize {
        self.w * self.h
    }
    fn for_each_successor<F: FnMut(NodeId, f64)>(&self, node: NodeId, mut visit: F) {
        for d in 0..8 {
            if let Some((j, c)) = self.step(node, d, false) {
                visit(j, c);
            }
        }
    }
    fn heuristic(&self, a: NodeId, b: NodeId) -> f64 {
        if !self.heuristic {
            return 0.0;
        }
        let (w, a, b) = (self.w, a as usize, b as usize);
        let dc = (a % w).abs_diff(b % w) as f64;
        let dr = (a / w).abs_diff(b / w) as f64;
        self.min_cost * (dc.max(dr) + (std::f64::consts::SQRT_2 - 1.0) * dc.min(dr))
    }
    fn dg_min(&self) -> f64 {
        self.min_cost
    }
    fn dg_max(&self) -> Option<f64> {
        Some(10.0 * std::f64::consts::SQRT_2)
    }
}

impl ReverseSpace for Grid {
    fn for_each_predecessor<F: FnMut(NodeId, f64)>(&self, node: NodeId, mut visit: F) {
        for d in 0..8 {
            if let Some((j, c)) = self.step(node, d, true) {
                visit(j, c);
            }
        }
    }
}

#[derive(Clone, Debug)]
enum Op {
    /// Set cell `i % len`'s cost (`None`: block it).
    Set(usize, Option<f64>),
    /// Advance the start `k` nodes along the current path.
    Advance(usize),
    /// Block the `k`-th node after the start on the current path (detours, often through
    /// nodes farther from the goal than the start).
    BlockOnPath(usize),
    /// Move the start to node `i % len`, anywhere (back along the path, off it).
    Jump(usize),
    /// Forget everything: the next replan searches from scratch.
    Reset,
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        8 => (any::<usize>(), prop::option::weighted(0.7, 1.0f64..10.0))
            .prop_map(|(i, c)| Op::Set(i, c)),
        4 => (1usize..4).prop_map(Op::Advance),
        4 => (1usize..4).prop_map(Op::BlockOnPath),
        1 => any::<usize>().prop_map(Op::Jump),
        1 => Just(Op::Reset),
    ]
}

fn fresh_search() -> impl Strategy<Value = FreshSearch> {
    prop_oneof![
        Just(FreshSearch::Keyed),
        Just(FreshSearch::ToStart),
        Just(FreshSearch::Exhaustive),
    ]
}

/// Replans `planner` and the plain-built `plain` (same start) and checks both against the
/// references.
fn check(grid: &Grid, planner: &mut DStarLite, plain: &mut DStarLite) -> Result<(), TestCaseError> {
    let (start, goal) = (planner.start(), planner.goal());
    prop_assert_eq!(plain.start(), start);
    let got = planner.replan(grid).unwrap().cost;
    let twin = plain.replan(grid).unwrap().cost;
    let want = dijkstra_cost(grid, start, goal);
    let lstar = LStar::default().search(grid, start, goal).unwrap().cost();
    match (got, want, lstar, twin) {
        (None, None, None, None) => {}
        (Some(a), Some(b), Some(c), Some(d)) => {
            prop_assert!(
                (a - b).abs() <= TOL * b.max(1.0),
                "D* Lite {a} vs Dijkstra {b}"
            );
            prop_assert!((c - b).abs() <= TOL * b.max(1.0), "L* {c} vs Dijkstra {b}");
            prop_assert!(
                (a - d).abs() <= TOL * b.max(1.0),
                "D* Lite {a} vs D* Lite built the plain way {d}"
            );
            let path = planner.path(grid).expect("a path when a cost is known");
            prop_assert_eq!(path[0], start);
            prop_assert_eq!(*path.last().unwrap(), goal);
            let mut sum = 0.0;
            for e in path.windows(2) {
                let mut edge = None;
                grid.for_each_successor(e[0], |v, c| {
                    if v == e[1] {
                        edge = Some(c);
                    }
                });
                sum += edge.expect("the path follows edges");
            }
            prop_assert!(
                (sum - b).abs() <= TOL * b.max(1.0),
                "path sums to {sum}, not {b}"
            );
        }
        other => prop_assert!(false, "reachability differs: {other:?}"),
    }
    Ok(())
}

/// Sets cell `i`'s cost and tells the planners.
fn set(grid: &mut Grid, planners: &mut [&mut DStarLite], i: usize, cost: Option<f64>) {
    grid.cost[i] = cost;
    let changed = grid.neighbours(i as NodeId);
    for planner in planners {
        planner.notify(grid, &changed).unwrap();
    }
}

fn run(
    mut grid: Grid,
    start: usize,
    goal: usize,
    ops: Vec<Op>,
    how: FreshSearch,
) -> Result<(), TestCaseError> {
    let len = grid.len();
    let (start, goal) = ((start % len) as NodeId, (goal % len) as NodeId);
    let mut planner = DStarLite::new(&grid, start, goal)
        .unwrap()
        .with_fresh_search(&grid, how);
    prop_assert_eq!(planner.fresh_search(), how);
    let mut plain = DStarLite::new(&grid, start, goal)
        .unwrap()
        .with_fresh_search(&grid, FreshSearch::Keyed);
    check(&grid, &mut planner, &mut plain)?;
    for op in ops {
        apply(op, &mut grid, &mut planner, &mut plain);
        check(&grid, &mut planner, &mut plain)?;
    }
    Ok(())
}

/// Applies `op` to the grid and both planners (the path is `planner`'s).
fn apply(op: Op, grid: &mut Grid, planner: &mut DStarLite, plain: &mut DStarLite) {
    let len = grid.len();
    match op {
        Op::Set(i, c) => set(grid, &mut [planner, plain], i % len, c),
        Op::BlockOnPath(k) => {
            if let Some(path) = planner.path(grid) {
                if k + 1 < path.len() {
                    set(grid, &mut [planner, plain], path[k] as usize, None);
                }
            }
        }
        Op::Advance(k) => {
            if let Some(path) = planner.path(grid) {
                let next = path[k.min(path.len() - 1)];
                planner.move_start(grid, next).unwrap();
                plain.move_start(grid, next).unwrap();
            }
        }
        Op::Jump(i) => {
            let node = (i % len) as NodeId;
            planner.move_start(grid, node).unwrap();
            plain.move_start(grid, node).unwrap();
        }
        Op::Reset => planner.reset(grid),
    }
}

fn grid() -> impl Strategy<Value = Grid> {
    (2usize..12, 2usize..12, any::<bool>()).prop_flat_map(|(w, h, heuristic)| {
        prop::collection::vec(prop::option::weighted(0.8, 1.0f64..10.0), w * h).prop_map(
            move |cost| Grid {
                w,
                h,
                cost,
                min_cost: 1.0,
                heuristic,
            },
        )
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1000))]

    #[test]
    fn replans_equal_fresh_searches(
        grid in grid(),
        start in any::<usize>(),
        goal in any::<usize>(),
        ops in prop::collection::vec(op(), 0..25),
        how in fresh_search(),
    ) {
        run(grid, start, goal, ops, how)?;
    }
}

#[test]
fn a_field_search_from_scratch_leaves_little_to_do() {
    let grid = Grid {
        w: 30,
        h: 20,
        cost: (0..600).map(|i| Some(1.0 + f64::from(i % 7))).collect(),
        min_cost: 1.0,
        heuristic: true,
    };
    let (start, goal) = (0, 599);
    let want = dijkstra_cost(&grid, start, goal).unwrap();
    for how in [FreshSearch::ToStart, FreshSearch::Exhaustive] {
        let mut planner = DStarLite::new(&grid, start, goal)
            .unwrap()
            .with_fresh_search(&grid, how);
        let first = planner.replan(&grid).unwrap();
        assert!((first.cost.unwrap() - want).abs() <= TOL * want, "{how:?}");
        // The field settled nodes; D* Lite's loop had only the frontier left.
        assert!(first.stats.expansions > 0);
        assert!(
            planner.queued() < 600,
            "{how:?}: {} queued",
            planner.queued()
        );
        if how == FreshSearch::Exhaustive {
            // Every node reaches the goal, so every node was settled: nothing is inconsistent.
            assert_eq!(planner.queued(), 0);
            assert_eq!(first.stats.expansions, 600);
        }
        let path = planner.path(&grid).unwrap();
        for node in 0..600 {
            let exact = dijkstra_cost(&grid, node, goal).unwrap();
            let known = planner.cost_to_goal(node);
            // Never below the least cost; exact on the path, and everywhere after a search to
            // exhaustion.
            assert!(
                known >= exact * (1.0 - TOL),
                "node {node}: {known} < {exact}"
            );
            if how == FreshSearch::Exhaustive || path.contains(&node) {
                assert!((known - exact).abs() <= TOL * exact.max(1.0), "node {node}");
            }
        }
    }
}

#[test]
fn a_space_without_a_usable_dg_min_searches_from_scratch_with_d_star_lites_loop() {
    let grid = Grid {
        w: 5,
        h: 5,
        cost: vec![Some(1.0); 25],
        min_cost: 0.0,
        heuristic: false,
    };
    let mut planner = DStarLite::new(&grid, 0, 24).unwrap();
    assert_eq!(planner.fresh_search(), FreshSearch::ToStart);
    let cost = planner.replan(&grid).unwrap().cost.unwrap();
    assert!((cost - 4.0 * std::f64::consts::SQRT_2).abs() < 1e-12);
}

#[test]
fn a_reset_planner_equals_a_new_one() {
    let mut grid = Grid {
        w: 6,
        h: 5,
        cost: vec![Some(2.0); 30],
        min_cost: 1.0,
        heuristic: true,
    };
    let mut planner = DStarLite::new(&grid, 0, 29).unwrap();
    let first = planner.replan(&grid).unwrap();
    grid.cost[14] = None;
    planner.reset(&grid);
    let again = planner.replan(&grid).unwrap();
    let fresh = DStarLite::new(&grid, 0, 29).unwrap().replan(&grid).unwrap();
    assert_eq!(again.cost, fresh.cost);
    assert_eq!(again.stats.expansions, fresh.stats.expansions);
    assert!(first.cost.unwrap() <= again.cost.unwrap());
}

#[test]
fn bad_nodes_are_refused_and_the_planner_stays_usable() {
    let grid = Grid {
        w: 4,
        h: 4,
        cost: vec![Some(1.0); 16],
        min_cost: 1.0,
        heuristic: true,
    };
    assert_eq!(
        DStarLite::new(&grid, 0, 16).unwrap_err(),
        DStarError::NodeOutOfRange { node: 16, len: 16 }
    );
    let mut planner = DStarLite::new(&grid, 0, 15).unwrap();
    assert!(planner.move_start(&grid, 99).is_err());
    assert!(planner.notify(&grid, &[3, 40]).is_err());
    let small = Grid {
        w: 2,
        h: 2,
        cost: vec![Some(1.0); 4],
        ..grid.clone()
    };
    assert_eq!(
        planner.replan(&small).unwrap_err(),
        DStarError::SpaceChanged {
            expected: 16,
            got: 4
        }
    );
    let cost = planner.replan(&grid).unwrap().cost.unwrap();
    assert!((cost - 3.0 * std::f64::consts::SQRT_2).abs() < 1e-12);
    assert_eq!(planner.start(), 0);
}

#[test]
fn an_unreachable_goal_is_an_answer_and_replanning_recovers() {
    let mut grid = Grid {
        w: 3,
        h: 3,
        cost: vec![Some(1.0); 9],
        min_cost: 1.0,
        heuristic: true,
    };
    let mut planner = DStarLite::new(&grid, 0, 8).unwrap();
    assert!(planner.replan(&grid).unwrap().cost.is_some());
    for i in [2u32, 4, 6, 5, 7] {
        grid.cost[i as usize] = None;
        planner.notify(&grid, &grid.neighbours(i)).unwrap();
    }
    assert_eq!(planner.replan(&grid).unwrap().cost, None);
    assert_eq!(planner.path(&grid), None);
    grid.cost[4] = Some(1.0);
    planner.notify(&grid, &grid.neighbours(4)).unwrap();
    let cost = planner.replan(&grid).unwrap().cost.unwrap();
    assert!((cost - 2.0 * std::f64::consts::SQRT_2).abs() < 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Cancelling

/// The grid, setting `flag` at the `k`-th call for a node's predecessors: within an expansion
/// of D* Lite's loop, a settlement of a search from scratch or a raise, so that the planner
/// sees the flag at its next read, anywhere in a replan.
struct Tripwire<'g> {
    grid: &'g Grid,
    left: AtomicU64,
    flag: &'g AtomicBool,
}

impl<'g> Tripwire<'g> {
    fn new(grid: &'g Grid, k: u64, flag: &'g AtomicBool) -> Self {
        if k == 0 {
            flag.store(true, Ordering::Relaxed);
        }
        Self {
            grid,
            left: AtomicU64::new(k),
            flag,
        }
    }
}

impl Space for Tripwire<'_> {
    fn len(&self) -> usize {
        self.grid.len()
    }
    fn for_each_successor<F: FnMut(NodeId, f64)>(&self, node: NodeId, visit: F) {
        self.grid.for_each_successor(node, visit);
    }
    fn heuristic(&self, a: NodeId, b: NodeId) -> f64 {
        self.grid.heuristic(a, b)
    }
    fn dg_min(&self) -> f64 {
        self.grid.dg_min()
    }
    fn dg_max(&self) -> Option<f64> {
        self.grid.dg_max()
    }
}

impl ReverseSpace for Tripwire<'_> {
    fn for_each_predecessor<F: FnMut(NodeId, f64)>(&self, node: NodeId, visit: F) {
        if self.left.load(Ordering::Relaxed) == 1 {
            self.flag.store(true, Ordering::Relaxed);
        }
        let left = self.left.load(Ordering::Relaxed);
        self.left.store(left.saturating_sub(1), Ordering::Relaxed);
        self.grid.for_each_predecessor(node, visit);
    }
}

/// Replans with the flag set at each of the calls `trips` in turn, until a replan finishes
/// (it must then be exact), clearing the flag after each. Returns how many were cancelled.
fn interrupted(
    grid: &Grid,
    planner: &mut DStarLite,
    flag: &AtomicBool,
    trips: &[u64],
) -> Result<usize, TestCaseError> {
    let mut cancelled = 0;
    for &k in trips {
        let outcome = planner.replan(&Tripwire::new(grid, k, flag));
        let was_set = flag.swap(false, Ordering::Relaxed);
        match outcome {
            Err(DStarError::Cancelled) => {
                prop_assert!(was_set, "cancelled without the flag");
                cancelled += 1;
            }
            Ok(done) => {
                let want = dijkstra_cost(grid, planner.start(), planner.goal());
                match (done.cost, want) {
                    (None, None) => {}
                    (Some(a), Some(b)) => prop_assert!((a - b).abs() <= TOL * b.max(1.0)),
                    other => prop_assert!(false, "reachability differs: {other:?}"),
                }
                break;
            }
            Err(e) => prop_assert!(false, "{e}"),
        }
    }
    Ok(cancelled)
}

/// A planner with the cancel flag, read every `poll` expansions, and a twin without.
fn cancellable(
    grid: &Grid,
    (start, goal): (NodeId, NodeId),
    how: FreshSearch,
    flag: &Arc<AtomicBool>,
    poll: u32,
) -> (DStarLite, DStarLite) {
    let planner = DStarLite::new(grid, start, goal)
        .unwrap()
        .with_fresh_search(grid, how)
        .with_cancel(Arc::clone(flag))
        .with_cancel_poll(poll);
    let plain = DStarLite::new(grid, start, goal)
        .unwrap()
        .with_fresh_search(grid, FreshSearch::Keyed);
    (planner, plain)
}

/// One step of a cancelled drive: a change, replans cancelled at `trips`, and whether to
/// finish the replan (and check it) before the next change.
type CancelStep = (Op, Vec<u64>, bool);

fn run_cancelled(
    mut grid: Grid,
    ends: (usize, usize),
    first: Vec<u64>,
    steps: Vec<CancelStep>,
    (how, poll): (FreshSearch, u32),
) -> Result<(), TestCaseError> {
    let len = grid.len();
    let ends = ((ends.0 % len) as NodeId, (ends.1 % len) as NodeId);
    let flag = Arc::new(AtomicBool::new(false));
    let (mut planner, mut plain) = cancellable(&grid, ends, how, &flag, poll);
    interrupted(&grid, &mut planner, &flag, &first)?;
    check(&grid, &mut planner, &mut plain)?;
    for (op, trips, finish) in steps {
        // After a cancelled replan the path may be stale: still a valid choice of cells.
        apply(op, &mut grid, &mut planner, &mut plain);
        interrupted(&grid, &mut planner, &flag, &trips)?;
        if finish {
            check(&grid, &mut planner, &mut plain)?;
        }
    }
    check(&grid, &mut planner, &mut plain)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(600))]

    /// Cancel after k expansions (k random, one to three times in a row), clear, replan: the
    /// cost a fresh search gives; and so again after further changes, moves and resets, made
    /// on a planner whose last replan was cancelled or not.
    #[test]
    fn cancelled_replans_resume_exactly(
        grid in grid(),
        ends in (any::<usize>(), any::<usize>()),
        first in prop::collection::vec(0u64..150, 0..4),
        steps in prop::collection::vec(
            (op(), prop::collection::vec(0u64..80, 0..4), any::<bool>()), 0..12),
        how in fresh_search(),
        poll in 1u32..6,
    ) {
        run_cancelled(grid, ends, first, steps, (how, poll))?;
    }
}

/// Every cancel point of a first plan and of a repair, one at a time, for every way of
/// searching from scratch: the resumed replan equals Dijkstra.
#[test]
fn a_replan_cancelled_at_any_expansion_resumes_exactly() {
    let mut grid = Grid {
        w: 14,
        h: 11,
        cost: (0..154)
            .map(|i: u32| (i % 11 != 5).then(|| 1.0 + f64::from(i * 7 % 9)))
            .collect(),
        min_cost: 1.0,
        heuristic: true,
    };
    let flag = Arc::new(AtomicBool::new(false));
    let mut total = 0;
    for how in [
        FreshSearch::Keyed,
        FreshSearch::ToStart,
        FreshSearch::Exhaustive,
    ] {
        for k in 0..400 {
            grid.cost[80] = Some(1.0);
            let (mut planner, mut plain) = cancellable(&grid, (2, 150), how, &flag, 1);
            let cancelled = interrupted(&grid, &mut planner, &flag, &[k]).unwrap();
            check(&grid, &mut planner, &mut plain).unwrap();
            // A wall on the path: the repair raises and lowers nodes.
            let path = planner.path(&grid).unwrap();
            let on = path[path.len() / 2] as usize;
            set(&mut grid, &mut [&mut planner, &mut plain], on, None);
            let repair = interrupted(&grid, &mut planner, &flag, &[k]).unwrap();
            check(&grid, &mut planner, &mut plain).unwrap();
            grid.cost[on] = Some(1.0 + (on as u32 * 7 % 9) as f64);
            total += cancelled + repair;
            if cancelled + repair == 0 {
                break;
            }
        }
    }
    assert!(total > 100, "only {total} replans were cancelled");
}

#[test]
fn a_flag_set_before_the_replan_cancels_it_at_once_and_changes_nothing() {
    let grid = Grid {
        w: 6,
        h: 6,
        cost: vec![Some(1.0); 36],
        min_cost: 1.0,
        heuristic: true,
    };
    let flag = Arc::new(AtomicBool::new(true));
    let mut planner = DStarLite::new(&grid, 0, 35)
        .unwrap()
        .with_cancel(Arc::clone(&flag));
    assert_eq!(planner.replan(&grid), Err(DStarError::Cancelled));
    assert_eq!(planner.queued(), 0);
    flag.store(false, Ordering::Relaxed);
    let done = planner.replan(&grid).unwrap();
    assert!((done.cost.unwrap() - 5.0 * std::f64::consts::SQRT_2).abs() < 1e-12);
    planner.set_cancel(None);
    flag.store(true, Ordering::Relaxed);
    assert!(planner.replan(&grid).is_ok());
}
