//! The founding paper's worked examples (Niewola & Podsędkowski 2018, figures 2 and 3): 4 × 4
//! grids in paper units (10 orthogonal, 14 diagonal), slope limit 0.85, heights as cell weights.
//! Cells are numbered 1–16 row-major; the source is cell 1 (top-left), the destination cell 16
//! (bottom-right).
//!
//! The model is [`CostModel::paper`]: a move costs `ds + max(dh, 0)` (up_weight 1, down_weight 0).

use lstar_core::{AStar, Dijkstra, LStar, NodeId, Space};
use lstar_terrain::{CostModel, Neighbourhood, PathMetrics, Raster, TerrainSpace};

fn grid(heights: [f32; 16]) -> Raster<f32> {
    Raster::new(4, 4, heights.to_vec()).unwrap()
}

/// Paper cell numbers (1-based) to node ids.
fn cells(numbers: &[u32]) -> Vec<NodeId> {
    numbers.iter().map(|n| n - 1).collect()
}

/// Runs the three searches, checks that they agree, and returns the L* path and cost.
fn plan(space: &TerrainSpace<'_>) -> (Vec<NodeId>, f64) {
    let l = LStar::default().search(space, 0, 15).unwrap();
    let a = AStar::default().search(space, 0, 15).unwrap();
    let d = Dijkstra.search(space, 0, 15).unwrap();
    let path = l.path().expect("L* finds a path").clone();
    assert_eq!(a.path(), Some(&path), "A* path differs");
    assert_eq!(d.cost(), Some(path.cost), "Dijkstra cost differs");
    assert_eq!(l.stats.reexpansions, 0);
    (path.nodes, path.cost)
}

#[test]
fn figure_2_takes_the_diagonal() {
    let dem = grid([
        1., 80., 50., 60., //
        10., 10., 30., 60., //
        20., 100., 20., 50., //
        30., 40., 50., 30.,
    ]);
    let space = TerrainSpace::new(&dem, Neighbourhood::Eight, CostModel::paper()).unwrap();
    let (nodes, cost) = plan(&space);
    // 1 → 6 → 11 → 16: three diagonals, climbs 9, 10, 10 (slopes 0.64, 0.71, 0.71).
    // Cost = 3·14 + (9 + 10 + 10) = 42 + 29 = 71. It is also a lower bound for any path
    // (3 diagonals is the shortest planar route, 29 the net climb), so the path is unique.
    assert_eq!(nodes, cells(&[1, 6, 11, 16]));
    assert_eq!(cost, 71.0);
    let m = PathMetrics::compute(&space, &nodes).unwrap();
    assert_eq!(m.planar_length, 42.0);
    assert_eq!(m.ascent, 29.0);
    assert_eq!(m.descent, 0.0);
    assert!((m.max_slope - 10.0 / 14.0).abs() < 1e-15);
    let slopes: Vec<f64> = m.steps[1..].iter().map(|s| s.slope).collect();
    assert_eq!(slopes, vec![9.0 / 14.0, 10.0 / 14.0, 10.0 / 14.0]);
    assert_eq!(m.cost, cost);
    // The orthogonal first steps are too steep: 1 → 5 climbs 9 over 10 (0.9 > 0.85).
    assert_eq!(space.move_cost(0, 4), None);
    assert_eq!(space.move_cost(0, 5), Some(14.0 + 9.0));
}

#[test]
fn figure_3_goes_round_the_steep_step() {
    let dem = grid([
        1., 80., 50., 60., //
        8., 38., 30., 60., //
        10., 100., 30., 50., //
        15., 18., 24., 32.,
    ]);
    let space = TerrainSpace::new(&dem, Neighbourhood::Eight, CostModel::paper()).unwrap();
    // 1 → 6 climbs 37 over 14: slope 2.64, rejected.
    assert_eq!(space.move_cost(0, 5), None);
    let (nodes, cost) = plan(&space);
    // 1 → 5 → 9 → 14 → 15 → 16: climbs 7, 2, 8 (diagonal), 6, 8; slopes 0.7, 0.2, 0.57, 0.6,
    // 0.8. Planar 4·10 + 14 = 54, climb 31 (the net climb, so no path climbs less), cost 85.
    // The only other diagonal towards the goal, 11 → 16, is reached only through 15 → 11
    // (14 → 11 climbs 12 > 0.85·14 = 11.9), which is longer.
    assert_eq!(nodes, cells(&[1, 5, 9, 14, 15, 16]));
    assert_eq!(cost, 85.0);
    let m = PathMetrics::compute(&space, &nodes).unwrap();
    assert_eq!((m.planar_length, m.ascent), (54.0, 31.0));
    assert!(m.steps.iter().all(|s| s.slope.abs() <= 0.85));
    assert_eq!(m.max_slope, 0.8);
    assert_eq!(space.move_cost(13, 10), None); // 14 → 11
}

#[test]
fn paper_heuristic_is_ten_max_plus_four_min() {
    // Flat terrain, so only the planar part of the heuristic remains.
    let dem = Raster::filled(8, 8, 0.0f32).unwrap();
    let space = TerrainSpace::new(&dem, Neighbourhood::Eight, CostModel::paper()).unwrap();
    for (col, row) in [(0, 0), (7, 0), (3, 5), (7, 7), (0, 6)] {
        let h = space.heuristic(space.node(col, row).unwrap(), 0);
        let (dx, dy) = (col as f64, row as f64);
        assert_eq!(h, 10.0 * dx.max(dy) + 4.0 * dx.min(dy));
    }
    // On flat ground it is exact.
    let goal = space.node(7, 3).unwrap();
    let found = LStar::default().search(&space, 0, goal).unwrap();
    assert_eq!(found.cost(), Some(space.heuristic(0, goal)));
    assert_eq!(space.dg_min(), 10.0);
}
