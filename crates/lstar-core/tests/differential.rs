//! Differential property tests: L\* (several `w`), A\* (both heaps) and Dijkstra must agree with
//! each other and with an independent reference Dijkstra on random grids and random graphs, and
//! every path they return must be valid.
//!
//! Instances per run: 3 × 300 grids, 600 graphs, 300 uniform-cost grids, 100 wide-range grids,
//! 300 approximate-L\* grids, plus the fixed adversarial cases: about 2,200 in all.

mod common;

use common::dijkstra::dijkstra_cost;
use common::{check_result, random_grid, Conn, Grid, Rng};
use lstar_core::{
    AStar, BucketWidth, CsrGraph, Dijkstra, HeapKind, LStar, Limits, NodeId, Outcome, Scratch,
    SearchResult, Space,
};
use proptest::prelude::*;

/// Runs every search on one instance and checks it. `ws` are the L\* weights to try.
fn check_all<S: Space>(
    space: &S,
    start: NodeId,
    goal: NodeId,
    ws: &[f64],
    scratch: &mut Scratch,
) -> Result<(), String> {
    let reference = dijkstra_cost(space, start, goal);
    let limits = Limits::default();
    let mut results: Vec<(String, SearchResult)> = Vec::new();
    for &w in ws {
        let lstar = LStar::new(w).map_err(|e| e.to_string())?;
        // Fresh scratch and reused scratch must give the same result.
        let fresh = lstar
            .search(space, start, goal)
            .map_err(|e| e.to_string())?;
        let reused = lstar
            .search_with(space, start, goal, scratch, &limits)
            .map_err(|e| e.to_string())?;
        if fresh != reused {
            return Err(format!("L* w={w}: reused scratch differs from fresh"));
        }
        if fresh.stats.reexpansions != 0 {
            return Err(format!(
                "L* w={w} with the safe width re-expanded {} nodes",
                fresh.stats.reexpansions
            ));
        }
        // Stale pops are the older entries of nodes pushed again (lazy deletion): at most one
        // per relink.
        if fresh.stats.stale_pops > fresh.stats.relinks {
            return Err(format!("L* w={w}: more stale pops than relinks"));
        }
        results.push((format!("L* w={w}"), fresh));
    }
    for heap in [HeapKind::DecreaseKey, HeapKind::Lazy] {
        let r = AStar { heap }
            .search_with(space, start, goal, scratch, &limits)
            .map_err(|e| e.to_string())?;
        results.push((format!("A* {heap:?}"), r));
    }
    let d = Dijkstra
        .search_with(space, start, goal, scratch, &limits)
        .map_err(|e| e.to_string())?;
    results.push(("Dijkstra".into(), d));
    for (label, r) in &results {
        check_result(space, start, goal, reference, r, 0.0, label)?;
        let s = &r.stats;
        if s.reexpansions > s.expansions || s.stale_pops > s.pops || s.expansions > s.pops {
            return Err(format!("{label}: inconsistent stats {s:?}"));
        }
        if r.is_found() != reference.is_some() {
            return Err(format!("{label}: reachability"));
        }
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn grid_case(
    conn: Conn,
    width: u32,
    height: u32,
    blocked: f64,
    lo: f64,
    ratio: f64,
    seed: u64,
    w: f64,
) -> Result<(), String> {
    let mut rng = Rng::new(seed);
    let grid = random_grid(&mut rng, width, height, conn, blocked, lo, lo * ratio);
    let n = width * height;
    let start = rng.below(n);
    let goal = rng.below(n);
    let mut scratch = Scratch::new();
    check_all(
        &grid,
        start,
        goal,
        &[0.0, w, 0.99, LStar::DEFAULT_W],
        &mut scratch,
    )?;
    // A second query on the same scratch, towards another goal.
    let goal2 = rng.below(n);
    check_all(&grid, goal, goal2, &[w], &mut scratch)
}

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    // 300 cases per neighbourhood.
    #![proptest_config(config(900))]

    #[test]
    fn grids_4_8_and_16_connected(
        conn in prop::sample::select(vec![Conn::Four, Conn::Eight, Conn::Sixteen]),
        width in 1u32..=64, height in 1u32..=64, blocked in 0.0f64..0.45,
        lo in 0.05f64..10.0, ratio in 1.0f64..50.0, seed: u64, w in 0.0f64..0.99,
    ) {
        grid_case(conn, width, height, blocked, lo, ratio, seed, w)
            .map_err(TestCaseError::fail)?;
    }
}

type Point = (f64, f64);
type Edge = (NodeId, NodeId, f64);

/// A random sparse directed graph. Nodes get points in the plane; an edge costs at least the
/// distance between its ends, so the straight-line distance is a consistent heuristic.
fn random_graph(rng: &mut Rng, n: u32, degree: f64, lo: f64, hi: f64) -> (Vec<Point>, Vec<Edge>) {
    let points: Vec<(f64, f64)> = (0..n)
        .map(|_| (rng.unit() * 10.0, rng.unit() * 10.0))
        .collect();
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let m = (f64::from(n) * degree) as usize;
    let mut edges = Vec::with_capacity(m);
    for _ in 0..m {
        let a = rng.below(n);
        // Mostly local edges, some long ones.
        let b = if rng.unit() < 0.8 {
            (a + 1 + rng.below(5)) % n
        } else {
            rng.below(n)
        };
        let (pa, pb) = (points[a as usize], points[b as usize]);
        let dist = ((pa.0 - pb.0).powi(2) + (pa.1 - pb.1).powi(2)).sqrt();
        edges.push((a, b, dist + lo + (hi - lo) * rng.unit()));
    }
    (points, edges)
}

proptest! {
    #![proptest_config(config(600))]

    #[test]
    fn sparse_graphs(
        n in 1u32..400, degree in 0.5f64..4.0, lo in 0.01f64..2.0, spread in 0.0f64..5.0,
        seed: u64, w in 0.0f64..0.99, embed: bool,
    ) {
        let mut rng = Rng::new(seed);
        let (points, edges) = random_graph(&mut rng, n, degree, lo, lo + spread);
        let zero = CsrGraph::from_edges(n as usize, &edges).unwrap();
        let start = rng.below(n);
        let goal = rng.below(n);
        let mut scratch = Scratch::new();
        if embed {
            let graph = zero.with_heuristic(move |a: NodeId, b: NodeId| {
                let (pa, pb) = (points[a as usize], points[b as usize]);
                ((pa.0 - pb.0).powi(2) + (pa.1 - pb.1).powi(2)).sqrt()
            });
            check_all(&graph, start, goal, &[0.0, w, 0.99], &mut scratch)
                .map_err(TestCaseError::fail)?;
        } else {
            check_all(&zero, start, goal, &[0.0, w, 0.99], &mut scratch)
                .map_err(TestCaseError::fail)?;
        }
    }
}

/// A 4-connected grid where every free cell has weight `c`: every edge costs exactly `dg_min`.
/// With the Manhattan heuristic, each step towards the goal raises `f` by exactly
/// `(1 − w)·dg_min = df`, so keys land on bucket boundaries.
fn uniform_grid(rng: &mut Rng, width: u32, height: u32, blocked: f64, c: f64) -> Grid {
    let weight = (0..width * height)
        .map(|_| if rng.unit() < blocked { None } else { Some(c) })
        .collect();
    Grid::new(width, height, Conn::Four, weight)
}

proptest! {
    #![proptest_config(config(300))]

    #[test]
    fn every_cost_equals_dg_min(
        width in 1u32..=64, height in 1u32..=64, blocked in 0.0f64..0.35,
        c in prop::sample::select(vec![0.1, 1.0 / 3.0, 1e-3, 0.7, 1.0, 7.0, 123.456]),
        w in prop::sample::select(vec![0.0, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99]),
        seed: u64, blind: bool,
    ) {
        let mut rng = Rng::new(seed);
        let mut grid = uniform_grid(&mut rng, width, height, blocked, c);
        if blind {
            grid.h_scale = 0.0;
        }
        let n = width * height;
        let (start, goal) = (rng.below(n), rng.below(n));
        check_all(&grid, start, goal, &[w, 0.0], &mut Scratch::new())
            .map_err(TestCaseError::fail)?;
    }

    #[test]
    fn costs_spanning_six_orders(
        width in 1u32..=48, height in 1u32..=48, blocked in 0.0f64..0.3,
        conn in prop::sample::select(vec![Conn::Four, Conn::Eight, Conn::Sixteen]),
        seed: u64, w in 0.0f64..0.6,
    ) {
        let mut rng = Rng::new(seed);
        let grid = random_grid(&mut rng, width, height, conn, blocked, 1e-3, 1e3);
        let n = width * height;
        let (start, goal) = (rng.below(n), rng.below(n));
        check_all(&grid, start, goal, &[0.0, w], &mut Scratch::new())
            .map_err(TestCaseError::fail)?;
    }

    /// Approximate L\*: a bucket width above the exact bound expands each node at most once, and
    /// costs at most `df + (k − 1)·(df − (1 − w)·dg_min)` of optimality, `k ≤ C*/dg_min` the edges
    /// of an optimal path (`BucketWidth::Approximate`).
    #[test]
    fn approximate_lstar_within_its_bound(
        width in 1u32..=64, height in 1u32..=64, blocked in 0.0f64..0.4,
        conn in prop::sample::select(vec![Conn::Four, Conn::Eight, Conn::Sixteen]),
        lo in 0.1f64..5.0, ratio in 1.0f64..20.0, factor in 1.5f64..200.0,
        seed: u64, w in 0.0f64..0.95,
    ) {
        let mut rng = Rng::new(seed);
        let grid = random_grid(&mut rng, width, height, conn, blocked, lo, lo * ratio);
        let n = width * height;
        let (start, goal) = (rng.below(n), rng.below(n));
        let dg_min = grid.dg_min();
        let df = (1.0 - w) * dg_min * factor;
        let lstar = LStar::new(w).unwrap().with_bucket_width(BucketWidth::Approximate(df)).unwrap();
        prop_assert_eq!(lstar.resolve_df(&grid).unwrap(), (df, false));
        let r = lstar.search(&grid, start, goal).unwrap();
        let reference = dijkstra_cost(&grid, start, goal);
        let edges = reference.map_or(1.0, |c| (c / dg_min).floor().max(1.0));
        let slack = df + (edges - 1.0) * (df - (1.0 - w) * dg_min) + 1e-9 * df;
        check_result(&grid, start, goal, reference, &r, slack, "approximate L*")
            .map_err(TestCaseError::fail)?;
        let s = r.stats;
        prop_assert_eq!(s.reexpansions, 0);
        prop_assert!(s.expansions <= u64::from(n), "{} expansions on {} nodes", s.expansions, n);
    }
}

/// Approximate L\* on a graph built so that a node is closed with a poor `g` first: it stays
/// closed (no re-expansion), and the cost pays for it, within the bound.
#[test]
fn approximate_lstar_never_reopens() {
    // 0 → 2 (0.1) is listed before 0 → 1 (0.3), so node 1 ends up at the head of bucket 0 and is
    // expanded first, with g = 0.3; the better route 2 → 5 → 1 (g = 0.25) comes too late.
    let edges = [
        (0, 2, 0.1),
        (0, 1, 0.3),
        (2, 5, 0.1),
        (5, 1, 0.05),
        (1, 3, 1.0),
        (3, 4, 1.0),
    ];
    let graph = CsrGraph::from_edges(6, &edges).unwrap();
    let df = 0.5;
    let lstar = LStar::new(0.0)
        .unwrap()
        .with_bucket_width(BucketWidth::Approximate(df))
        .unwrap();
    let r = lstar.search(&graph, 0, 4).unwrap();
    assert_eq!(r.stats.reexpansions, 0, "{:?}", r.stats);
    assert_eq!(r.path().unwrap().nodes, vec![0, 1, 3, 4]);
    assert!((r.cost().unwrap() - 2.3).abs() < 1e-12);
    // The exact width finds the optimum, 2.25 over k = 5 edges; the bound allows
    // 0.5 + 4 · (0.5 − 0.05) above it.
    let exact = LStar::new(0.0).unwrap().search(&graph, 0, 4).unwrap();
    assert_eq!(exact.stats.reexpansions, 0);
    assert!((exact.cost().unwrap() - 2.25).abs() < 1e-12);
    assert!(r.cost().unwrap() < 2.25 + df + 4.0 * (df - 0.05));
}

#[test]
fn one_cell_map() {
    let grid = Grid::new(1, 1, Conn::Eight, vec![Some(2.0)]);
    for algorithm in lstar_core::Algorithm::all() {
        let r = algorithm
            .search_with(&grid, 0, 0, &mut Scratch::new(), &Limits::default())
            .unwrap();
        assert_eq!(r.path().unwrap().nodes, vec![0]);
        assert_eq!(r.cost(), Some(0.0));
        assert_eq!(r.stats.expansions, 0);
    }
}

#[test]
fn one_row_and_one_column_maps() {
    let mut rng = Rng::new(7);
    for conn in [Conn::Four, Conn::Eight, Conn::Sixteen] {
        for (w, h) in [(1, 64), (64, 1), (2, 64), (64, 2), (1, 2), (2, 1)] {
            let grid = random_grid(&mut rng, w, h, conn, 0.0, 0.5, 3.0);
            let n = w * h;
            check_all(&grid, 0, n - 1, &[0.0, 0.5, 0.99], &mut Scratch::new()).unwrap();
            let expected: f64 = if w == 1 || h == 1 {
                // A single row: the path is forced.
                (0..n - 1)
                    .map(|i| {
                        (grid.weight[i as usize].unwrap() + grid.weight[i as usize + 1].unwrap())
                            / 2.0
                    })
                    .sum()
            } else {
                continue;
            };
            let r = LStar::default().search(&grid, 0, n - 1).unwrap();
            assert!(common::rel_diff(r.cost().unwrap(), expected) < 1e-12);
            assert_eq!(r.path().unwrap().nodes, (0..n).collect::<Vec<_>>());
        }
    }
}

#[test]
fn goal_behind_a_wall_is_unreachable() {
    for conn in [Conn::Four, Conn::Eight] {
        // A 32×32 grid with a full wall at x = 20 (16-connected moves would jump a 1-wide wall).
        let (w, h) = (32u32, 32u32);
        let weight = (0..w * h)
            .map(|i| {
                if i % w == 20 {
                    None
                } else {
                    Some(1.0 + f64::from(i % 7) * 0.1)
                }
            })
            .collect();
        let grid = Grid::new(w, h, conn, weight);
        let (start, goal) = (grid.id(3, 5), grid.id(30, 28));
        for algorithm in lstar_core::Algorithm::all().into_iter().chain([
            lstar_core::Algorithm::AStar(AStar {
                heap: HeapKind::Lazy,
            }),
            lstar_core::Algorithm::LStar(LStar::new(0.0).unwrap()),
        ]) {
            let r = algorithm
                .search_with(&grid, start, goal, &mut Scratch::new(), &Limits::default())
                .unwrap();
            assert_eq!(r.outcome, Outcome::Unreachable, "{}", algorithm.name());
            // Every free cell left of the wall is expanded exactly once.
            assert_eq!(
                r.stats.expansions,
                u64::from(20 * h),
                "{}",
                algorithm.name()
            );
        }
    }
    // A 16-connected grid needs a wall two cells thick.
    let (w, h) = (32u32, 32u32);
    let weight = (0..w * h)
        .map(|i| {
            if matches!(i % w, 20 | 21) {
                None
            } else {
                Some(1.5)
            }
        })
        .collect();
    let grid = Grid::new(w, h, Conn::Sixteen, weight);
    check_all(
        &grid,
        grid.id(0, 0),
        grid.id(31, 31),
        &[0.0, 0.5, 0.99],
        &mut Scratch::new(),
    )
    .unwrap();
    assert!(!LStar::default()
        .search(&grid, 0, grid.id(31, 31))
        .unwrap()
        .is_found());
}

#[test]
fn start_equals_goal() {
    let mut rng = Rng::new(11);
    let grid = random_grid(&mut rng, 40, 40, Conn::Eight, 0.2, 1.0, 4.0);
    let mut scratch = Scratch::new();
    for node in [0, 17, 799, 1599] {
        check_all(&grid, node, node, &[0.0, 0.5, 0.99], &mut scratch).unwrap();
        for algorithm in lstar_core::Algorithm::all() {
            let r = algorithm
                .search_with(&grid, node, node, &mut scratch, &Limits::default())
                .unwrap();
            assert_eq!(r.path().unwrap().nodes, vec![node]);
            assert_eq!(r.cost(), Some(0.0));
        }
    }
}
