//! Unit behaviour of `TerrainSpace`: corner rules, obstacles, lengths, errors.

use std::borrow::Cow;
use std::sync::Arc;

use lstar_core::{Dijkstra, LStar, Space};
use lstar_terrain::{
    reachable, Corners, CostModel, Crs, GeoTransform, Neighbourhood, PathMetrics, Raster,
    Roughness, TerrainError, TerrainInfo, TerrainOptions, TerrainSpace,
};

fn flat(w: usize, h: usize) -> Raster<f32> {
    Raster::filled(w, h, 0.0).unwrap()
}

fn successors(space: &TerrainSpace<'_>, col: usize, row: usize) -> Vec<((usize, usize), f64)> {
    let mut out = Vec::new();
    space.for_each_successor(space.node(col, row).unwrap(), |n, c| {
        out.push((space.cell(n), c))
    });
    out.sort_by_key(|x| x.0);
    out
}

fn with_mask<'a>(
    dem: &'a Raster<f32>,
    blocked: &[(usize, usize)],
    nb: Neighbourhood,
    corners: Corners,
) -> TerrainSpace<'a> {
    let mut mask = Raster::filled(dem.width(), dem.height(), false).unwrap();
    for &(c, r) in blocked {
        mask.data_mut()[r * dem.width() + c] = true;
    }
    let options = TerrainOptions {
        corners,
        obstacles: Some(mask),
        friction: None,
    };
    TerrainSpace::with_options(Cow::Borrowed(dem), nb, CostModel::distance(), &options).unwrap()
}

#[test]
fn moving_ai_lengths_and_corner_rule() {
    let dem = flat(3, 3);
    let space = TerrainSpace::new(&dem, Neighbourhood::Eight, CostModel::distance()).unwrap();
    let s = successors(&space, 1, 1);
    assert_eq!(s.len(), 8);
    assert!(s
        .iter()
        .all(|&((c, r), cost)| cost == if c != 1 && r != 1 { 2f64.sqrt() } else { 1.0 }));
    // Block (1, 0): the diagonals to (0, 0) and (2, 0) pass beside it.
    let strict = with_mask(&dem, &[(1, 0)], Neighbourhood::Eight, Corners::NoCutting);
    let cells: Vec<_> = successors(&strict, 1, 1).into_iter().map(|x| x.0).collect();
    assert_eq!(cells, vec![(0, 1), (0, 2), (1, 2), (2, 1), (2, 2)]);
    let cut = with_mask(&dem, &[(1, 0)], Neighbourhood::Eight, Corners::AllowCutting);
    assert_eq!(successors(&cut, 1, 1).len(), 7);
    // Squeezing between two obstacles needs Corners::Ignore.
    let two = [(1, 0), (0, 1)];
    assert_eq!(
        with_mask(&dem, &two, Neighbourhood::Eight, Corners::AllowCutting).move_cost(0, 4),
        None
    );
    assert_eq!(
        with_mask(&dem, &two, Neighbourhood::Eight, Corners::Ignore).move_cost(0, 4),
        Some(2f64.sqrt())
    );
    assert_eq!(
        with_mask(&dem, &two, Neighbourhood::Eight, Corners::NoCutting).move_cost(0, 4),
        None
    );
}

#[test]
fn knight_moves_need_the_cells_they_cross() {
    let dem = flat(3, 2);
    let space = TerrainSpace::new(&dem, Neighbourhood::Sixteen, CostModel::distance()).unwrap();
    let (from, to) = (space.node(0, 0).unwrap(), space.node(2, 1).unwrap());
    assert_eq!(space.move_cost(from, to), Some(5f64.sqrt()));
    // The segment (0,0) → (2,1) crosses (1,0) and (1,1); (0,1) and (2,0) do not matter.
    for (blocked, allowed) in [
        ((1, 0), false),
        ((1, 1), false),
        ((0, 1), true),
        ((2, 0), true),
    ] {
        let s = with_mask(&dem, &[blocked], Neighbourhood::Sixteen, Corners::NoCutting);
        assert_eq!(s.move_cost(from, to).is_some(), allowed, "{blocked:?}");
    }
    // Paper units: 22 for a knight move.
    let paper = TerrainSpace::new(&dem, Neighbourhood::Sixteen, CostModel::paper()).unwrap();
    assert_eq!(paper.move_cost(from, to), Some(22.0));
    assert!(paper.heuristic(from, to) <= 22.0);
}

#[test]
fn nodata_and_mask_are_obstacles() {
    let dem = Raster::new(3, 1, vec![0.0, f32::NAN, 0.0]).unwrap();
    let space = TerrainSpace::new(&dem, Neighbourhood::Eight, CostModel::distance()).unwrap();
    assert!(!space.is_free(1, 0) && space.is_free(0, 0) && !space.is_free(5, 0));
    assert_eq!(reachable(&space, 0), vec![true, false, false]);
    assert!(!LStar::default().search(&space, 0, 2).unwrap().is_found());
    assert_eq!(TerrainInfo::of(&space).obstacles, 1);
    let bad_mask = TerrainOptions {
        obstacles: Some(Raster::filled(2, 1, false).unwrap()),
        ..Default::default()
    };
    let err = TerrainSpace::with_options(
        Cow::Borrowed(&dem),
        Neighbourhood::Four,
        CostModel::distance(),
        &bad_mask,
    );
    assert!(matches!(
        err,
        Err(TerrainError::Misaligned {
            got_w: 2,
            want_w: 3,
            ..
        })
    ));
}

#[test]
fn bad_parameters_are_rejected() {
    let mut dem = flat(2, 2);
    dem.geotransform.pixel_x = 0.0; // the field is public, so the space checks it again
    let err = TerrainSpace::new(&dem, Neighbourhood::Four, CostModel::distance()).unwrap_err();
    assert!(
        matches!(
            err,
            TerrainError::InvalidParameter {
                field: "cell size",
                ..
            }
        ),
        "{err}"
    );
    let mut model = CostModel::slope_rule();
    model.vertical_scale = -1.0;
    let err = TerrainSpace::new(&flat(2, 2), Neighbourhood::Four, model).unwrap_err();
    assert!(matches!(
        err,
        TerrainError::InvalidParameter {
            field: "vertical_scale",
            ..
        }
    ));
    let polar = flat(2, 2)
        .with_geotransform(GeoTransform {
            origin_x: 0.0,
            origin_y: 90.5,
            pixel_x: 1.0,
            pixel_y: -1.0,
        })
        .unwrap()
        .with_crs(Crs::wgs84());
    assert!(TerrainSpace::new(&polar, Neighbourhood::Four, CostModel::distance()).is_err());
}

#[test]
fn geographic_rows_have_their_own_lengths() {
    let dem = flat(3, 3)
        .with_geotransform(GeoTransform {
            origin_x: 0.0,
            origin_y: 61.0,
            pixel_x: 1.0,
            pixel_y: -1.0,
        })
        .unwrap()
        .with_crs(Crs::wgs84());
    let space = TerrainSpace::new(&dem, Neighbourhood::Eight, CostModel::distance()).unwrap();
    let east = |row| {
        space
            .move_cost(space.node(0, row).unwrap(), space.node(1, row).unwrap())
            .unwrap()
    };
    // Rows at 60.5, 59.5, 58.5 N: a degree of longitude grows southwards.
    assert!(east(0) < east(1) && east(1) < east(2));
    assert!((east(0) - lstar_terrain::metres_per_degree_lon(60.5)).abs() < 1e-6);
    // A move and its reverse have the same length (mid-latitude rule).
    let (a, b) = (space.node(0, 0).unwrap(), space.node(1, 1).unwrap());
    assert_eq!(space.move_cost(a, b), space.move_cost(b, a));
    // dg_min is the shortest move, in the northern row.
    assert_eq!(space.dg_min(), east(0));
}

#[test]
fn roughness_costs_and_limits() {
    // A spike of 4 in the middle of a flat 5 x 1 strip: relief 4 around it.
    let dem = Raster::new(5, 1, vec![0.0, 0.0, 4.0, 0.0, 0.0]).unwrap();
    let rough = CostModel::distance()
        .with_roughness(Roughness::relief(0.5))
        .unwrap();
    let space = TerrainSpace::new(&dem, Neighbourhood::Four, rough.clone()).unwrap();
    assert_eq!(space.roughness(0), Some(0.0));
    assert_eq!(space.roughness(1), Some(4.0));
    assert_eq!(space.move_cost(0, 1), Some(3.0)); // 1·(1 + 0.5·4)
    assert_eq!(space.move_cost(1, 0), Some(1.0));
    let found = Dijkstra.search(&space, 0, 4).unwrap();
    // Entering cells 1, 2, 3 (relief 4) costs 3 each, entering cell 4 (relief 0) costs 1.
    assert_eq!(found.cost(), Some(3.0 + 3.0 + 3.0 + 1.0));
    let m = PathMetrics::compute(&space, &found.path().unwrap().nodes).unwrap();
    assert_eq!(m.cost, 10.0);
    // With a limit of 3 the three middle cells are obstacles.
    let limited = CostModel::distance()
        .with_roughness(Roughness::relief(0.5).with_limit(3.0))
        .unwrap();
    let space = TerrainSpace::new(&dem, Neighbourhood::Four, limited).unwrap();
    assert_eq!(TerrainInfo::of(&space).obstacles, 3);
    // From a user raster: must align and be non-negative.
    let user = Arc::new(Raster::new(5, 1, vec![0.0, 1.0, 0.0, 0.0, -1.0]).unwrap());
    let m = CostModel::distance()
        .with_roughness(Roughness::from_raster(1.0, user))
        .unwrap();
    assert!(matches!(
        TerrainSpace::new(&dem, Neighbourhood::Four, m),
        Err(TerrainError::InvalidParameter {
            field: "roughness raster",
            ..
        })
    ));
    let small = Arc::new(Raster::filled(4, 1, 0.0f32).unwrap());
    let m = CostModel::distance()
        .with_roughness(Roughness::from_raster(1.0, small))
        .unwrap();
    assert!(matches!(
        TerrainSpace::new(&dem, Neighbourhood::Four, m),
        Err(TerrainError::Misaligned { .. })
    ));
}

#[test]
fn info_counts_forbidden_moves_and_owned_space_gives_the_raster_back() {
    // Two cells 1 apart in height on unit cells: 1 > 0.85, so both moves are forbidden.
    let dem = Raster::new(2, 1, vec![0.0f32, 1.0]).unwrap();
    let space =
        TerrainSpace::owned(dem.clone(), Neighbourhood::Four, CostModel::slope_rule()).unwrap();
    let info = TerrainInfo::of(&space);
    assert_eq!((info.candidate_moves, info.forbidden_moves), (2, 2));
    assert_eq!(info.forbidden_share(), 1.0);
    let loose = CostModel::slope_rule().with_slope_limit(1.0, 0.0).unwrap();
    let space2 = TerrainSpace::new(&dem, Neighbourhood::Four, loose).unwrap();
    assert_eq!(TerrainInfo::of(&space2).forbidden_moves, 1); // down is forbidden (limit 0)
    assert_eq!(space2.move_cost(0, 1), Some(2.0));
    assert_eq!(space.into_raster().into_owned(), dem);
    assert!(matches!(
        PathMetrics::compute(&space2, &[1, 0]),
        Err(TerrainError::InvalidPath {
            index: 1,
            from: 1,
            to: 0
        })
    ));
}

#[test]
fn vertical_scale_applies_to_slopes_and_costs() {
    let dem = Raster::new(2, 1, vec![0.0f32, 2.0])
        .unwrap()
        .with_geotransform(GeoTransform::unit(10.0))
        .unwrap();
    let feet = CostModel::slope_rule().with_vertical_scale(0.3048).unwrap();
    let space = TerrainSpace::new(&dem, Neighbourhood::Four, feet).unwrap();
    assert_eq!(space.move_cost(0, 1), Some(10.0 + 2.0 * 0.3048));
    let steep = CostModel::slope_rule().with_vertical_scale(5.0).unwrap();
    let space = TerrainSpace::new(&dem, Neighbourhood::Four, steep).unwrap();
    assert_eq!(space.move_cost(0, 1), None); // 10 over 10 > 0.85
}
