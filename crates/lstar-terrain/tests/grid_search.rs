//! The search loop written for the grid (`TerrainSpace::search_grid`) against the generic
//! engine on random rasters: the same result to the bit (path, cost and every counter), the
//! same expanded cells, under limits too, for L\* (several `w`) and A\*, with nodata, obstacle
//! marks, slope limits, 4/8/16 neighbours, every corner rule, roughness, friction, geographic
//! cells and several cost functions.

use std::borrow::Cow;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use lstar_core::{
    AStar, Algorithm, BucketWidth, Dijkstra, HeapKind, LStar, Limits, NodeId, Scratch, Search,
    Space,
};
use lstar_terrain::functions::{Rwalk, Tobler};
use lstar_terrain::{
    Corners, CostModel, Crs, Friction, FrictionMode, GeoTransform, Length, MoveCost, Neighbourhood,
    Raster, Roughness, TerrainOptions, TerrainSpace,
};
use proptest::prelude::*;

#[path = "../../../testing/random.rs"]
mod random;
use random::Rng;

/// Heights: smooth or noisy, some on a 0.25 grid so that slopes hit the limit exactly.
fn heights(w: usize, h: usize, holes: f64, rng: &mut Rng) -> Vec<f32> {
    let (smooth, amp, grid) = (rng.unit() < 0.5, 0.5 + rng.unit() * 6.0, rng.unit() < 0.3);
    let (fx, fy, p) = (rng.unit() * 0.7, rng.unit() * 0.7, rng.unit() * 6.0);
    (0..w * h)
        .map(|i| {
            let (c, r) = ((i % w) as f64, (i / w) as f64);
            let v = if rng.unit() < holes {
                f64::NAN
            } else if smooth {
                amp * (fx * c + fy * r + p).sin() + amp * 0.5 * (fy * c - fx * r).cos()
            } else {
                rng.unit() * amp
            };
            if grid {
                ((v * 4.0).round() / 4.0) as f32
            } else {
                v as f32
            }
        })
        .collect()
}

fn raster(w: usize, h: usize, holes: f64, geographic: bool, rng: &mut Rng) -> Raster<f32> {
    let z = heights(w, h, holes, rng);
    let raster = Raster::new(w, h, z).unwrap();
    if geographic {
        let lat = -60.0 + rng.unit() * 120.0;
        let gt = GeoTransform {
            origin_x: 10.0,
            pixel_x: 1e-4 * (1.0 + rng.unit()),
            origin_y: lat,
            pixel_y: -1e-4 * (1.0 + rng.unit()),
        };
        raster.with_geotransform(gt).unwrap().with_crs(Crs::wgs84())
    } else {
        let cell = 0.5 + rng.unit() * 5.0;
        raster.with_geotransform(GeoTransform::unit(cell)).unwrap()
    }
}

fn model(rng: &mut Rng) -> CostModel {
    let (up, down) = (0.1 + rng.unit() * 1.4, 0.1 + rng.unit() * 1.4);
    let mut m = CostModel::slope_rule()
        .with_slope_limit(up, down)
        .unwrap()
        .with_up_weight(rng.unit() * 3.0)
        .unwrap()
        .with_down_weight(rng.unit())
        .unwrap();
    if rng.unit() < 0.3 {
        m = m.with_length(Length::Surface);
    }
    match (rng.unit() * 4.0) as u32 {
        0 => m.with_roughness(Roughness::relief(0.3)).unwrap(),
        1 => m
            .with_roughness(Roughness::relief(0.1).with_limit(3.0))
            .unwrap(),
        _ => m,
    }
}

fn options(w: usize, h: usize, rng: &mut Rng) -> TerrainOptions {
    let corners =
        [Corners::NoCutting, Corners::AllowCutting, Corners::Ignore][(rng.unit() * 3.0) as usize];
    let obstacles = (rng.unit() < 0.3).then(|| {
        let marks = (0..w * h).map(|_| rng.unit() < 0.1).collect();
        Raster::new(w, h, marks).unwrap()
    });
    let friction = (rng.unit() < 0.25).then(|| {
        let f = rng.friction_factors(w * h);
        let mode = if rng.unit() < 0.5 {
            FrictionMode::Multiply
        } else {
            FrictionMode::Rwalk {
                lambda: rng.unit() * 2.0,
            }
        };
        Friction::new(Raster::new(w, h, f).unwrap(), mode).unwrap()
    });
    TerrainOptions {
        corners,
        obstacles,
        friction,
    }
}

fn algorithms() -> Vec<Algorithm> {
    vec![
        Algorithm::LStar(LStar::default()),
        Algorithm::LStar(LStar::new(0.5).unwrap()),
        Algorithm::LStar(LStar::new(0.0).unwrap()),
        Algorithm::AStar(AStar::default()),
    ]
}

/// The grid loop equals the engine: result, and the expanded cells, with and without limits.
fn check<C: MoveCost>(space: &TerrainSpace<'_, C>, start: NodeId, goal: NodeId, cap: u64) {
    let mut scratch = Scratch::new();
    let mut grid_scratch = Scratch::new();
    for algorithm in algorithms() {
        for limits in [
            Limits::default(),
            Limits {
                max_expansions: Some(cap),
                cancel: None,
            },
        ] {
            let generic = algorithm
                .search_with(space, start, goal, &mut scratch, &limits)
                .unwrap();
            let grid = space
                .search_grid(&algorithm, start, goal, &mut grid_scratch, &limits)
                .expect("the grid loop serves exact L* and A*");
            assert_eq!(grid, generic, "{}", algorithm.name());
            let cost = (
                grid.cost().map(f64::to_bits),
                generic.cost().map(f64::to_bits),
            );
            assert_eq!(cost.0, cost.1, "cost bits, {}", algorithm.name());
            for node in 0..space.len() as NodeId {
                assert_eq!(
                    grid_scratch.expanded(node),
                    scratch.expanded(node),
                    "node {node}"
                );
            }
        }
    }
}

fn space<'r, C: MoveCost>(
    raster: &'r Raster<f32>,
    nb: Neighbourhood,
    model: CostModel,
    cost: C,
    options: &TerrainOptions,
) -> Option<TerrainSpace<'r, C>> {
    // Some random settings do not make a space (a roughness raster of one value, say).
    TerrainSpace::with_cost(Cow::Borrowed(raster), nb, model, cost, options).ok()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn grid_search_equals_the_engine(
        w in 1usize..24, h in 1usize..24, seed in any::<u64>(), nb in 0usize..3,
        holes in 0.0f64..0.3, geographic in prop::bool::weighted(0.25),
        s in any::<prop::sample::Index>(), g in any::<prop::sample::Index>(), cap in 0u64..40,
    ) {
        let mut rng = Rng(seed);
        let raster = raster(w, h, holes, geographic, &mut rng);
        let nb = [Neighbourhood::Four, Neighbourhood::Eight, Neighbourhood::Sixteen][nb];
        let model = model(&mut rng);
        let options = options(w, h, &mut rng);
        let (start, goal) = (s.index(w * h) as NodeId, g.index(w * h) as NodeId);
        if let Some(sp) = space(&raster, nb, model.clone(), model.slope_cost(), &options) {
            check(&sp, start, goal, cap);
        }
        if let Some(sp) = space(&raster, nb, model.clone(), Tobler::on_path(), &options) {
            check(&sp, start, goal, cap);
        }
        if let Some(sp) = space(&raster, nb, model, Rwalk::default(), &options) {
            check(&sp, start, goal, cap);
        }
    }
}

/// What the grid loop leaves to the engine, and a cancelled search.
#[test]
fn unsupported_searches_fall_back_and_cancel_stops() {
    let mut rng = Rng(7);
    let raster = raster(40, 30, 0.05, false, &mut rng);
    let sp = TerrainSpace::new(&raster, Neighbourhood::Eight, CostModel::slope_rule()).unwrap();
    let (start, goal) = (0, sp.len() as NodeId - 1);
    let mut scratch = Scratch::new();
    let limits = Limits::default();
    let approximate = LStar::default()
        .with_bucket_width(BucketWidth::Approximate(1e3))
        .unwrap();
    for algorithm in [
        Algorithm::Dijkstra(Dijkstra),
        Algorithm::AStar(AStar {
            heap: HeapKind::Lazy,
        }),
        Algorithm::LStar(approximate),
    ] {
        assert!(sp
            .search_grid(&algorithm, start, goal, &mut scratch, &limits)
            .is_none());
    }
    let lstar = Algorithm::LStar(LStar::default());
    assert!(sp
        .search_grid(&lstar, start, sp.len() as NodeId, &mut scratch, &limits)
        .is_none());
    let cancel = Limits {
        max_expansions: None,
        cancel: Some(Arc::new(AtomicBool::new(true))),
    };
    let grid = sp
        .search_grid(&lstar, start, goal, &mut scratch, &cancel)
        .unwrap();
    let generic = lstar
        .search_with(&sp, start, goal, &mut Scratch::new(), &cancel)
        .unwrap();
    assert_eq!(grid, generic);
    assert_eq!(
        grid.outcome,
        lstar_core::Outcome::LimitReached(lstar_core::Limit::Cancelled)
    );
    // A reused scratch: a second search gives the same again, after an engine search on it.
    let first = sp
        .search_grid(&lstar, start, goal, &mut scratch, &limits)
        .unwrap();
    let _ = Search::search_with(&lstar, &sp, goal, start, &mut scratch, &limits).unwrap();
    let again = sp
        .search_grid(&lstar, start, goal, &mut scratch, &limits)
        .unwrap();
    assert_eq!(first, again);
    assert_eq!(first, lstar.search(&sp, start, goal).unwrap());
}
