//! A cost function written outside the crate: one `impl MoveCost`, and every search runs on it.
//!
//! `Scramble` charges 2 s per planar metre plus 3 s per metre of height change either way, and
//! forbids descents steeper than 0.5 on its own (a cut slope). `Stroll` keeps the trait's
//! default lower bound. On random DEMs, L\*, A\* and Dijkstra agree on the cost, the heuristic
//! is consistent on every move, and the metrics recompute the cost from the function.

use std::borrow::Cow;

use lstar_core::{AStar, Dijkstra, LStar, NodeId, Space};
use lstar_terrain::{
    CostModel, CostUnit, GeoTransform, MoveCost, Neighbourhood, PathMetrics, Raster, Roughness,
    SlopeLimit, TerrainOptions, TerrainSpace,
};
use proptest::prelude::*;

/// `2·ds + 3·|dh|`, no descent steeper than 0.5.
#[derive(Clone, Debug)]
struct Scramble;

impl MoveCost for Scramble {
    fn cost(&self, ds: f64, dh: f64) -> f64 {
        2.0 * ds + 3.0 * dh.abs()
    }
    fn allows(&self, ds: f64, dh: f64) -> bool {
        dh >= -0.5 * ds
    }
    fn unit(&self) -> CostUnit {
        CostUnit::Seconds
    }
    fn min_cost_per_metre(&self, _limit: SlopeLimit) -> f64 {
        2.0
    }
    fn lower_bound(&self, planar: f64, dz: f64, _limit: SlopeLimit) -> f64 {
        2.0 * planar + 3.0 * dz.abs().max(0.0) // a NaN dz (nodata goal) adds nothing
    }
    fn lower_bound_uses_dz(&self) -> bool {
        true
    }
    fn max_cost(&self, ds: f64, climb: f64, descent: f64) -> f64 {
        2.0 * ds + 3.0 * climb.max(descent)
    }
}

/// `ds·(1.5 + s²)` for the slope `s = dh/ds`, whose least cost per metre is 1.5 at `s = 0`; the
/// default lower bound.
#[derive(Clone, Debug)]
struct Stroll;

impl MoveCost for Stroll {
    fn cost(&self, ds: f64, dh: f64) -> f64 {
        ds * 1.5 + dh * dh / ds
    }
    fn unit(&self) -> CostUnit {
        CostUnit::Cost
    }
    fn min_cost_per_metre(&self, _limit: SlopeLimit) -> f64 {
        1.5
    }
    fn max_cost(&self, ds: f64, climb: f64, descent: f64) -> f64 {
        let dh = climb.max(descent);
        ds * 1.5 + dh * dh / ds
    }
}

fn dem(w: usize, h: usize, seed: u64) -> Raster<f32> {
    let mut rng = lstar_core::rng::SplitMix64::new(seed);
    let mut next = move || rng.next_f64();
    let z: Vec<f32> = (0..w * h)
        .map(|_| {
            if next() < 0.1 {
                f32::NAN
            } else {
                (next() * 6.0) as f32
            }
        })
        .collect();
    Raster::new(w, h, z)
        .unwrap()
        .with_geotransform(GeoTransform::unit(5.0))
        .unwrap()
}

fn model(rough: bool) -> CostModel {
    let m = CostModel::slope_rule().with_slope_limit(0.9, 1.2).unwrap();
    if rough {
        m.with_roughness(Roughness::relief(0.2)).unwrap()
    } else {
        m
    }
}

/// The three searches agree, the path's metrics give the same cost, and `h` is consistent.
fn check<C: MoveCost>(space: &TerrainSpace<'_, C>, start: NodeId, goal: NodeId) {
    let l = LStar::default().search(space, start, goal).unwrap();
    let a = AStar::default().search(space, start, goal).unwrap();
    let d = Dijkstra.search(space, start, goal).unwrap();
    assert_eq!(l.is_found(), d.is_found());
    assert_eq!(a.is_found(), d.is_found());
    if let (Some(lc), Some(ac), Some(dc)) = (l.cost(), a.cost(), d.cost()) {
        assert!(
            (lc - dc).abs() <= 1e-9 * dc.max(1.0),
            "L* {lc} vs Dijkstra {dc}"
        );
        assert!(
            (ac - dc).abs() <= 1e-9 * dc.max(1.0),
            "A* {ac} vs Dijkstra {dc}"
        );
        let metrics = PathMetrics::compute(space, &l.path().unwrap().nodes).unwrap();
        assert!((metrics.cost - lc).abs() <= 1e-9 * lc.max(1.0));
    }
    let h = space.heuristic_to(goal);
    let mut entered = vec![false; space.len()];
    for u in 0..space.len() as NodeId {
        space.for_each_successor(u, |v, c| {
            entered[v as usize] = true;
            assert!(c >= space.dg_min() * (1.0 - 1e-12), "{c} below dg_min");
            assert!(
                c <= space.dg_max().unwrap() * (1.0 + 1e-12),
                "{c} above dg_max"
            );
            assert!(h(u) <= c + h(v) + 1e-9, "h({u}) > c({u},{v}) + h({v})");
        });
    }
    for (v, &e) in entered.iter().enumerate() {
        assert_eq!(space.has_moves_in(v as NodeId), e, "moves into {v}");
    }
    assert!(!space.has_moves_in(space.len() as NodeId));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn searches_agree_on_a_custom_function(
        w in 2usize..24, h in 2usize..24, seed in any::<u64>(), nb in 0usize..3, rough in any::<bool>(),
        s in any::<prop::sample::Index>(), g in any::<prop::sample::Index>(),
    ) {
        let raster = dem(w, h, seed);
        let nb = [Neighbourhood::Four, Neighbourhood::Eight, Neighbourhood::Sixteen][nb];
        let (start, goal) = (s.index(w * h) as NodeId, g.index(w * h) as NodeId);
        let options = TerrainOptions::default();
        let scramble =
            TerrainSpace::with_cost(Cow::Borrowed(&raster), nb, model(rough), Scramble, &options)
                .unwrap();
        check(&scramble, start, goal);
        let stroll =
            TerrainSpace::with_cost(Cow::Borrowed(&raster), nb, model(rough), Stroll, &options)
                .unwrap();
        check(&stroll, start, goal);
    }
}

#[test]
fn the_function_prices_and_forbids_moves() {
    // One row of 5 m cells: up 2 m, then down 3 m (slope 0.6, steeper than Scramble's 0.5).
    let raster = Raster::new(3, 1, vec![0.0f32, 2.0, -1.0])
        .unwrap()
        .with_geotransform(GeoTransform::unit(5.0))
        .unwrap();
    let space = TerrainSpace::with_cost(
        Cow::Borrowed(&raster),
        Neighbourhood::Four,
        model(false),
        Scramble,
        &TerrainOptions::default(),
    )
    .unwrap();
    assert_eq!(space.cost_function().unit(), CostUnit::Seconds);
    assert_eq!(space.move_cost(0, 1), Some(2.0 * 5.0 + 3.0 * 2.0));
    assert_eq!(space.move_cost(1, 0), Some(2.0 * 5.0 + 3.0 * 2.0)); // descent 0.4: allowed
    assert_eq!(space.move_cost(1, 2), None); // descent 0.6: the function forbids it
    assert_eq!(space.move_cost(2, 1), Some(2.0 * 5.0 + 3.0 * 3.0));
    assert_eq!(space.dg_min(), 10.0);
    assert!(LStar::default()
        .search(&space, 0, 2)
        .unwrap()
        .cost()
        .is_none());
    assert_eq!(
        LStar::default().search(&space, 2, 0).unwrap().cost(),
        Some(19.0 + 16.0)
    );
}
