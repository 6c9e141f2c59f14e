//! Property tests on random DEMs: smooth (a sum of sines) and rough (uniform noise), up to
//! 48 × 48 cells, 4, 8 and 16 neighbours, projected (possibly non-square cells) or geographic.

use lstar_core::{AStar, Dijkstra, LStar, NodeId, SearchResult, Space};
use lstar_terrain::{
    reachable, Corners, CostModel, Crs, GeoTransform, Length, Neighbourhood, PathMetrics, Raster,
    Roughness, TerrainOptions, TerrainSpace,
};
use proptest::prelude::*;
use std::borrow::Cow;

#[derive(Clone, Debug)]
struct Case {
    width: usize,
    height: usize,
    heights: Vec<f32>,
    geotransform: GeoTransform,
    geographic: bool,
    neighbourhood: Neighbourhood,
    corners: Corners,
    model: CostModel,
    start: (usize, usize),
    goal: (usize, usize),
    /// Factor in (0, 1) applied to both slope limits for the "stricter" run.
    tighten: f64,
}

fn dem() -> impl Strategy<Value = (usize, usize, Vec<f32>)> {
    (
        2usize..=48,
        2usize..=48,
        any::<bool>(),
        0.0f64..0.25,
        any::<u64>(),
    )
        .prop_map(|(w, h, smooth, holes, seed)| {
            // A small deterministic generator, so that a failing case shrinks by its seed.
            let mut rng = lstar_core::rng::SplitMix64::new(seed);
            let mut next = move || rng.next_f64();
            let waves: Vec<(f64, f64, f64, f64)> = (0..4)
                .map(|_| (next() * 3.0, next() * 0.5, next() * 0.5, next() * 6.3))
                .collect();
            let amp = 0.5 + next() * 4.0;
            let mut z = Vec::with_capacity(w * h);
            for r in 0..h {
                for c in 0..w {
                    let v = if next() < holes {
                        f64::NAN
                    } else if smooth {
                        waves
                            .iter()
                            .map(|&(a, fx, fy, p)| a * (fx * c as f64 + fy * r as f64 + p).sin())
                            .sum::<f64>()
                    } else {
                        next() * amp
                    };
                    z.push(v as f32);
                }
            }
            (w, h, z)
        })
}

fn model() -> impl Strategy<Value = CostModel> {
    (
        0.1f64..1.5,
        0.1f64..1.5,
        0.0f64..3.0,
        0.0f64..1.0,
        any::<bool>(),
        0usize..3,
        prop::bool::weighted(0.2),
    )
        .prop_map(|(up, down, wu, wd, surface, rough, paper)| {
            let mut m = CostModel::slope_rule()
                .with_slope_limit(up, down)
                .unwrap()
                .with_up_weight(wu)
                .unwrap()
                .with_down_weight(wd)
                .unwrap();
            if surface {
                m = m.with_length(Length::Surface);
            }
            if paper {
                m = m.with_units(lstar_terrain::DsUnits::Paper);
            }
            match rough {
                1 => m.with_roughness(Roughness::relief(0.3)).unwrap(),
                2 => m
                    .with_roughness(Roughness::relief(0.1).with_limit(3.0))
                    .unwrap(),
                _ => m,
            }
        })
}

fn case() -> impl Strategy<Value = Case> {
    (
        dem(),
        prop_oneof![
            Just(Neighbourhood::Four),
            Just(Neighbourhood::Eight),
            Just(Neighbourhood::Sixteen)
        ],
        prop_oneof![
            3 => Just(Corners::NoCutting),
            1 => Just(Corners::AllowCutting),
            1 => Just(Corners::Ignore)
        ],
        model(),
        (
            0.3f64..3.0,
            0.3f64..3.0,
            prop::bool::weighted(0.3),
            -80.0f64..80.0,
        ),
        (any::<prop::sample::Index>(), any::<prop::sample::Index>()),
        (any::<prop::sample::Index>(), any::<prop::sample::Index>()),
        0.2f64..0.95,
    )
        .prop_map(
            |((width, height, mut heights), neighbourhood, corners, model, cell, s, g, tighten)| {
                let (px, py, geographic, lat) = cell;
                let geotransform = if geographic {
                    // 3-arc-second cells (about 90 m): scale heights so that slopes stay comparable.
                    for z in &mut heights {
                        *z *= 90.0;
                    }
                    let step = 1.0 / 1200.0;
                    GeoTransform {
                        origin_x: 10.0,
                        origin_y: lat,
                        pixel_x: step,
                        pixel_y: -step,
                    }
                } else {
                    GeoTransform {
                        origin_x: 0.0,
                        origin_y: 0.0,
                        pixel_x: px,
                        pixel_y: -py,
                    }
                };
                Case {
                    start: (s.0.index(width), s.1.index(height)),
                    goal: (g.0.index(width), g.1.index(height)),
                    width,
                    height,
                    heights,
                    geotransform,
                    geographic,
                    neighbourhood,
                    corners,
                    model,
                    tighten,
                }
            },
        )
}

fn raster(case: &Case) -> Raster<f32> {
    let mut r = Raster::new(case.width, case.height, case.heights.clone())
        .unwrap()
        .with_geotransform(case.geotransform)
        .unwrap();
    if case.geographic {
        r = r.with_crs(Crs::wgs84());
    }
    r
}

fn space<'a>(case: &Case, dem: &'a Raster<f32>, model: CostModel) -> TerrainSpace<'a> {
    let options = TerrainOptions {
        corners: case.corners,
        obstacles: None,
        friction: None,
    };
    TerrainSpace::with_options(Cow::Borrowed(dem), case.neighbourhood, model, &options).unwrap()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// Runs L*, A* and Dijkstra, checks they agree, and returns the L* result.
fn run_all(
    space: &TerrainSpace<'_>,
    start: NodeId,
    goal: NodeId,
) -> Result<SearchResult, TestCaseError> {
    let l = LStar::default().search(space, start, goal).unwrap();
    let a = AStar::default().search(space, start, goal).unwrap();
    let d = Dijkstra.search(space, start, goal).unwrap();
    prop_assert_eq!(l.is_found(), a.is_found());
    prop_assert_eq!(l.is_found(), d.is_found());
    if let (Some(cl), Some(ca), Some(cd)) = (l.cost(), a.cost(), d.cost()) {
        prop_assert!(close(cl, cd), "L* {} vs Dijkstra {}", cl, cd);
        prop_assert!(close(ca, cd), "A* {} vs Dijkstra {}", ca, cd);
    }
    Ok(l)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn searches_agree_and_paths_obey_the_rule(case in case()) {
        let dem = raster(&case);
        let space = space(&case, &dem, case.model.clone());
        let start = space.node(case.start.0, case.start.1).unwrap();
        let goal = space.node(case.goal.0, case.goal.1).unwrap();
        let result = run_all(&space, start, goal)?;

        // Found exactly when the flood fill reaches the goal.
        let reach = reachable(&space, start);
        prop_assert_eq!(result.is_found(), reach[goal as usize]);

        let limit = case.model.slope.unwrap();
        if let Some(path) = result.path() {
            prop_assert_eq!(path.nodes.first(), Some(&start));
            prop_assert_eq!(path.nodes.last(), Some(&goal));
            let m = PathMetrics::compute(&space, &path.nodes).unwrap();
            prop_assert!(close(m.cost, path.cost), "metrics {} vs search {}", m.cost, path.cost);
            for (i, step) in m.steps.iter().enumerate().skip(1) {
                prop_assert!(space.is_free(step.col, step.row));
                prop_assert!(step.dh <= limit.max_up * step.ds, "step {} climbs {} over {}", i, step.dh, step.ds);
                prop_assert!(-step.dh <= limit.max_down * step.ds, "step {} drops {} over {}", i, step.dh, step.ds);
                let (dc, dr) = (
                    step.col as i32 - m.steps[i - 1].col as i32,
                    step.row as i32 - m.steps[i - 1].row as i32,
                );
                prop_assert!(case.neighbourhood.offsets().contains(&(dc, dr)));
            }
            prop_assert!(m.max_slope <= limit.max_up.max(limit.max_down) + 1e-12);
            prop_assert!(m.surface_length >= m.planar_length);
            // Every move costs at least its planar length.
            prop_assert!(path.cost >= m.planar_length * (1.0 - 1e-12));
        }

        // Stricter limits never make the trip cheaper, and never connect what was disconnected.
        let strict_model = case.model.clone()
            .with_slope_limit(limit.max_up * case.tighten, limit.max_down * case.tighten)
            .unwrap();
        let strict = space_strict(&case, &dem, strict_model);
        let tight = run_all(&strict, start, goal)?;
        match (result.cost(), tight.cost()) {
            (Some(loose), Some(t)) => prop_assert!(t >= loose * (1.0 - 1e-12), "strict {} < loose {}", t, loose),
            (None, Some(_)) => prop_assert!(false, "a stricter limit found a path the loose one did not"),
            _ => {}
        }
    }

    #[test]
    fn heuristic_is_consistent_and_bounds_hold(case in case()) {
        let dem = raster(&case);
        let space = space(&case, &dem, case.model.clone());
        let goal = space.node(case.goal.0, case.goal.1).unwrap();
        prop_assert_eq!(space.heuristic(goal, goal), 0.0);
        let dg_max = space.dg_max();
        for node in 0..space.len() as NodeId {
            let h = space.heuristic(node, goal);
            prop_assert!(h.is_finite() && h >= 0.0);
            let mut bad = None;
            space.for_each_successor(node, |next, cost| {
                let slack = 1e-9 * cost.max(h);
                if !(cost >= space.dg_min() * (1.0 - 1e-12)
                    && dg_max.is_none_or(|m| cost <= m * (1.0 + 1e-12))
                    && h <= cost + space.heuristic(next, goal) + slack
                    && space.move_cost(node, next) == Some(cost))
                {
                    bad = Some((next, cost));
                }
            });
            prop_assert!(bad.is_none(), "edge {} -> {:?}, h {}, dg_min {}, dg_max {:?}", node, bad, h, space.dg_min(), dg_max);
        }
    }
}

fn space_strict<'a>(case: &Case, dem: &'a Raster<f32>, model: CostModel) -> TerrainSpace<'a> {
    space(case, dem, model)
}
