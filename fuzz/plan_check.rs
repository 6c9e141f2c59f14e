//! The `plan` fuzz property, shared by the cargo-fuzz target (`fuzz_targets/plan.rs`) and the
//! stable replay test (`crates/lstar-cli/tests/robustness.rs`), which include this file with
//! `#[path]`.
//!
//! The bytes describe a small terrain problem:
//!
//! | byte | meaning |
//! |---|---|
//! | 0, 1 | width, height: `1 + b % 32` |
//! | 2 | bits 0-1: neighbourhood 4/8/16/8; bit 2: corner cutting; bit 3: no slope rule; bit 4: surface length; bit 5: paper units; bit 6: obstacle mask from the cell bytes' top bit; bit 7: geographic (WGS 84, 0.001° cells) |
//! | 3, 4 | max up / down slope: `b / 32` (255 = +inf) |
//! | 5, 6 | up / down weight: `b / 32` |
//! | 7 | bit 0: roughness term, `k = (b >> 1) / 64` |
//! | 8, 9 | start cell index (little-endian, mod cells) |
//! | 10, 11 | goal cell index |
//! | 12 | L* weight `w = (b % 100) / 100` |
//! | 13 | height scale `(1 + b % 64) / 8` |
//! | 14 | cell size `0.25·(1 + b % 16)` (projected rasters) |
//! | 15.. | one byte per cell, cycled: 255 NaN, 254 +inf, 253 −inf, 252 −0.0, else `(b & 0x7f)·scale` |
//!
//! Properties: L\* (the chosen `w`, and the default), A\* (both heaps) and Dijkstra agree on
//! whether a path exists and on its cost (relative 1e-9); every path starts at the start, ends at
//! the goal, uses only moves the space accepts, and its move costs sum to the reported cost;
//! reusing the scratch state gives the same answer; path metrics compute.

#![allow(dead_code)]

use std::borrow::Cow;

use lstar_core::{
    AStar, Algorithm, Dijkstra, HeapKind, LStar, Limits, Scratch, SearchError, SearchResult,
};
use lstar_terrain::{
    Corners, CostModel, Crs, DsUnits, GeoTransform, Length, Neighbourhood, PathMetrics, Raster,
    Roughness, TerrainOptions, TerrainSpace,
};

/// A decoded problem.
pub struct Problem {
    pub raster: Raster<f32>,
    pub neighbourhood: Neighbourhood,
    pub model: CostModel,
    pub options: TerrainOptions,
    pub start: (usize, usize),
    pub goal: (usize, usize),
    pub w: f64,
}

fn byte(data: &[u8], i: usize) -> u8 {
    data.get(i).copied().unwrap_or(0)
}

/// Decodes a problem from fuzz bytes; `None` if there are too few bytes.
pub fn decode(data: &[u8]) -> Option<Problem> {
    if data.len() < 16 {
        return None;
    }
    let width = 1 + usize::from(data[0] % 32);
    let height = 1 + usize::from(data[1] % 32);
    let flags = data[2];
    let neighbourhood = match flags & 3 {
        0 => Neighbourhood::Four,
        2 => Neighbourhood::Sixteen,
        _ => Neighbourhood::Eight,
    };
    let model = decode_model(data)?;
    let cells = width * height;
    let idx = |lo: u8, hi: u8| usize::from(u16::from_le_bytes([lo, hi])) % cells;
    let (s, g) = (idx(data[8], data[9]), idx(data[10], data[11]));
    let w = f64::from(data[12] % 100) / 100.0;
    let (raster, blocked) = decode_raster(data, width, height)?;
    let options = TerrainOptions {
        corners: if flags & 4 != 0 {
            Corners::AllowCutting
        } else {
            Corners::default()
        },
        obstacles: if flags & 0x40 != 0 {
            Some(Raster::new(width, height, blocked).ok()?)
        } else {
            None
        },
        friction: None,
    };
    Some(Problem {
        raster,
        neighbourhood,
        model,
        options,
        start: (s % width, s / width),
        goal: (g % width, g / width),
        w,
    })
}

/// The cost model of bytes 2-7, 12 and 13 (see the table above).
fn decode_model(data: &[u8]) -> Option<CostModel> {
    let flags = data[2];
    let slope = |b: u8| {
        if b == 255 {
            f64::INFINITY
        } else {
            f64::from(b) / 32.0
        }
    };
    let mut model = if flags & 0x20 != 0 {
        CostModel::paper().with_units(DsUnits::Paper)
    } else {
        CostModel::slope_rule()
    };
    model = if flags & 8 != 0 {
        model.without_slope_limit()
    } else {
        model
            .with_slope_limit(slope(data[3]), slope(data[4]))
            .ok()?
    };
    // data[12] >= 200 draws the weights, roughness and vertical scale from the whole range of
    // f64 (0, subnormals, 1e±308, f64::MAX), not only plausible values: the space must then be
    // refused with a typed error or searched correctly.
    let whole = data[12] >= 200;
    let param = |b: u8, plausible: f64| if whole { wide(b) } else { plausible };
    model = model
        .with_up_weight(param(data[5], f64::from(data[5]) / 32.0))
        .ok()?
        .with_down_weight(param(data[6], f64::from(data[6]) / 32.0))
        .ok()?;
    if flags & 0x10 != 0 {
        model = model.with_length(Length::Surface);
    }
    if data[7] & 1 != 0 {
        let k = param(data[7] >> 1, f64::from(data[7] >> 1) / 64.0);
        model = model.with_roughness(Roughness::relief(k)).ok()?;
    }
    if whole {
        model = model.with_vertical_scale(wide(data[13])).ok()?;
    }
    Some(model)
}

/// The georeferenced heights of bytes 13, 14 and 15.. (see the table above), and the cells whose
/// byte has its top bit set (the obstacle mask when bit 6 of byte 2 asks for one).
fn decode_raster(data: &[u8], width: usize, height: usize) -> Option<(Raster<f32>, Vec<bool>)> {
    let cells = width * height;
    let scale = f32::from(1 + data[13] % 64) / 8.0;
    let cell_size = 0.25 * f64::from(1 + data[14] % 16);
    let body = &data[15..];
    let mut z = Vec::with_capacity(cells);
    let mut blocked = Vec::with_capacity(cells);
    for i in 0..cells {
        let b = if body.is_empty() {
            0
        } else {
            body[i % body.len()]
        };
        z.push(match b {
            255 => f32::NAN,
            254 => f32::INFINITY,
            253 => f32::NEG_INFINITY,
            252 => -0.0,
            _ => f32::from(b & 0x7f) * scale,
        });
        blocked.push(b & 0x80 != 0);
    }
    let raster = Raster::new(width, height, z).ok()?;
    let raster = if data[2] & 0x80 != 0 {
        raster
            .with_geotransform(GeoTransform {
                origin_x: 10.0,
                origin_y: 45.0 + f64::from(data[14] % 40),
                pixel_x: 0.001,
                pixel_y: -0.001,
            })
            .ok()?
            .with_crs(Crs::wgs84())
    } else {
        raster
            .with_geotransform(GeoTransform::unit(cell_size))
            .ok()?
    };
    Some((raster, blocked))
}

/// A parameter from the whole range: zero, subnormal, tiny, ordinary and huge magnitudes, up to
/// `f64::MAX`, chosen by `b`.
fn wide(b: u8) -> f64 {
    const MAGNITUDES: [f64; 12] = [
        0.0,
        5e-324,
        2.2e-308,
        1e-300,
        1e-3,
        1.0,
        1e3,
        1e100,
        1e200,
        1e300,
        1e308,
        f64::MAX,
    ];
    let m = MAGNITUDES[usize::from(b) % MAGNITUDES.len()];
    // A mantissa in [1, 2) from the high bits, saturating at f64::MAX.
    (m * (1.0 + f64::from(b / 12) / 32.0)).min(f64::MAX)
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

fn check_path(space: &TerrainSpace<'_>, name: &str, r: &SearchResult, start: u32, goal: u32) {
    let Some(path) = r.path() else { return };
    assert_eq!(
        path.nodes.first(),
        Some(&start),
        "{name}: path must begin at the start"
    );
    assert_eq!(
        path.nodes.last(),
        Some(&goal),
        "{name}: path must end at the goal"
    );
    let mut sum = 0.0;
    for pair in path.nodes.windows(2) {
        let cost = space
            .move_cost(pair[0], pair[1])
            .unwrap_or_else(|| panic!("{name}: path uses a forbidden move {pair:?}"));
        assert!(cost > 0.0 && cost.is_finite(), "{name}: move cost {cost}");
        sum += cost;
    }
    assert!(
        close(sum, path.cost),
        "{name}: move costs sum to {sum}, reported {}",
        path.cost
    );
    let metrics = PathMetrics::compute(space, &path.nodes).expect("metrics of a valid path");
    assert!(
        close(metrics.cost, path.cost),
        "{name}: metrics cost {}",
        metrics.cost
    );
}

/// Decodes and checks; panics on a violated property.
pub fn check(data: &[u8]) {
    let Some(p) = decode(data) else { return };
    let Ok(space) = TerrainSpace::with_options(
        Cow::Borrowed(&p.raster),
        p.neighbourhood,
        p.model.clone(),
        &p.options,
    ) else {
        return;
    };
    let start = space.node(p.start.0, p.start.1).expect("start inside");
    let goal = space.node(p.goal.0, p.goal.1).expect("goal inside");
    let limits = Limits::default();
    let reference = Dijkstra
        .search_with(&space, start, goal, &mut Scratch::new(), &limits)
        .expect("Dijkstra cannot fail on a terrain space");
    check_path(&space, "dijkstra", &reference, start, goal);
    if !space.is_free_node(start) || !space.is_free_node(goal) {
        // An obstacle end: nobody may find a path (unless start == goal, which is trivial).
        if start != goal {
            assert!(
                !reference.is_found(),
                "dijkstra found a path from/to an obstacle"
            );
        }
    }
    let algorithms = [
        Algorithm::LStar(LStar::new(p.w).expect("w in [0, 1)")),
        Algorithm::LStar(LStar::default()),
        Algorithm::AStar(AStar::default()),
        Algorithm::AStar(AStar {
            heap: HeapKind::Lazy,
        }),
    ];
    let mut shared = Scratch::new();
    for algo in algorithms {
        let name = algo.name();
        let r = match algo.search_with(&space, start, goal, &mut Scratch::new(), &limits) {
            Ok(r) => r,
            // Costs spanning too wide a range for the weight: a typed refusal, not a result.
            Err(SearchError::RingTooLarge { .. }) if matches!(algo, Algorithm::LStar(_)) => {
                continue;
            }
            Err(e) => panic!("{name}: {e}"),
        };
        assert_eq!(
            r.is_found(),
            reference.is_found(),
            "{name} and dijkstra disagree on reachability"
        );
        if let (Some(a), Some(b)) = (r.cost(), reference.cost()) {
            assert!(close(a, b), "{name} cost {a} != dijkstra {b}");
        }
        check_path(&space, name, &r, start, goal);
        // The same search twice on shared scratch state (generation stamps) and a reversed
        // query in between must give the same answer.
        let again = algo
            .search_with(&space, start, goal, &mut shared, &limits)
            .unwrap();
        let _ = algo
            .search_with(&space, goal, start, &mut shared, &limits)
            .unwrap();
        let third = algo
            .search_with(&space, start, goal, &mut shared, &limits)
            .unwrap();
        for x in [&again, &third] {
            assert_eq!(
                x.is_found(),
                r.is_found(),
                "{name}: scratch reuse changed the outcome"
            );
            if let (Some(a), Some(b)) = (x.cost(), r.cost()) {
                assert!(
                    close(a, b),
                    "{name}: scratch reuse changed the cost {b} -> {a}"
                );
            }
        }
    }
}
