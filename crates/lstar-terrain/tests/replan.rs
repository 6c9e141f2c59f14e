//! Replanning against fresh searches: random DEMs, neighbourhoods, corner rules and slope
//! models; random sequences of raised and lowered cells, new and removed obstacles, nodata, and
//! start moves along the current path. After every step the updated space must equal a space
//! built anew on the changed raster and mask (every move mask), and the replan's cost must equal
//! a fresh L* search and Dijkstra on it.

use std::borrow::Cow;

use lstar_core::{Dijkstra, FreshSearch, LStar, NodeId, Space};
use lstar_terrain::{
    CellChange, Change, Corners, CostModel, Neighbourhood, Raster, ReplanError, Replanner,
    TerrainOptions, TerrainSpace, UpdateError,
};
use proptest::prelude::*;

const TOL: f64 = 1e-9;

#[derive(Clone, Debug)]
struct Setup {
    w: usize,
    h: usize,
    z: Vec<f32>,
    mask: Vec<bool>,
    neighbourhood: Neighbourhood,
    corners: Corners,
    model: CostModel,
}

impl Setup {
    fn space(&self) -> TerrainSpace<'static> {
        let dem = Raster::new(self.w, self.h, self.z.clone()).unwrap();
        let options = TerrainOptions {
            corners: self.corners,
            obstacles: Some(Raster::new(self.w, self.h, self.mask.clone()).unwrap()),
            friction: None,
        };
        TerrainSpace::with_options(
            Cow::Owned(dem),
            self.neighbourhood,
            self.model.clone(),
            &options,
        )
        .unwrap()
    }
}

#[derive(Clone, Debug)]
enum Op {
    Height(usize, f32),
    Nodata(usize),
    Obstacle(usize, bool),
    Advance(usize),
    /// Several cells at once.
    Patch(usize, Vec<f32>),
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        3 => (any::<usize>(), -2.0f32..4.0).prop_map(|(i, z)| Op::Height(i, z)),
        1 => any::<usize>().prop_map(Op::Nodata),
        3 => (any::<usize>(), prop::bool::weighted(0.6)).prop_map(|(i, b)| Op::Obstacle(i, b)),
        3 => (1usize..4).prop_map(Op::Advance),
        1 => (any::<usize>(), prop::collection::vec(-2.0f32..4.0, 1..6)).prop_map(|(i, z)| Op::Patch(i, z)),
    ]
}

fn setup() -> impl Strategy<Value = Setup> {
    let model = prop_oneof![
        Just(CostModel::slope_rule()),
        (0.0f64..3.0, 0.0f64..1.0).prop_map(|(u, d)| CostModel::slope_rule()
            .with_up_weight(u)
            .unwrap()
            .with_down_weight(d)
            .unwrap()),
        (0.2f64..2.0).prop_map(|s| CostModel::slope_rule().with_slope_limit(s, s).unwrap()),
    ];
    let hood = prop_oneof![
        Just(Neighbourhood::Four),
        Just(Neighbourhood::Eight),
        Just(Neighbourhood::Sixteen)
    ];
    let corners = prop_oneof![
        Just(Corners::NoCutting),
        Just(Corners::AllowCutting),
        Just(Corners::Ignore)
    ];
    (3usize..12, 3usize..12, model, hood, corners).prop_flat_map(|(w, h, model, n, c)| {
        (
            prop::collection::vec(-1.0f32..3.0, w * h),
            prop::collection::vec(prop::bool::weighted(0.15), w * h),
        )
            .prop_map(move |(z, mask)| Setup {
                w,
                h,
                z,
                mask,
                neighbourhood: n,
                corners: c,
                model: model.clone(),
            })
    })
}

/// Compares the replanner's space with a fresh one and its replan with fresh searches.
fn check(setup: &Setup, planner: &mut Replanner<'static>) -> Result<(), TestCaseError> {
    let fresh = setup.space();
    let space = planner.space();
    for n in 0..fresh.len() as NodeId {
        prop_assert_eq!(space.move_mask(n), fresh.move_mask(n), "mask of node {}", n);
    }
    let (start, goal) = (planner.start(), planner.goal());
    let step = planner.replan();
    let dijkstra = Dijkstra.search(&fresh, start, goal).unwrap().cost();
    let lstar = LStar::default().search(&fresh, start, goal).unwrap().cost();
    match (step.cost, dijkstra, lstar) {
        (None, None, None) => prop_assert!(step.path.is_none()),
        (Some(a), Some(b), Some(c)) => {
            prop_assert!(
                (a - b).abs() <= TOL * b.max(1.0),
                "replan {a} vs Dijkstra {b}"
            );
            prop_assert!((c - b).abs() <= TOL * b.max(1.0), "L* {c} vs Dijkstra {b}");
            let path = step.path.expect("a path with a cost");
            prop_assert_eq!(path[0], start);
            prop_assert_eq!(*path.last().unwrap(), goal);
            let sum: f64 = path
                .windows(2)
                .map(|e| fresh.move_cost(e[0], e[1]).expect("an accepted move"))
                .sum();
            prop_assert!(
                (sum - b).abs() <= TOL * b.max(1.0),
                "path costs {sum}, not {b}"
            );
        }
        other => prop_assert!(false, "reachability differs: {other:?}"),
    }
    Ok(())
}

fn apply(setup: &mut Setup, planner: &mut Replanner<'static>, op: Op, path: Option<&[NodeId]>) {
    let len = setup.w * setup.h;
    let cell = |i: usize| (i % setup.w, i / setup.w);
    let mut changes = Vec::new();
    match op {
        Op::Height(i, z) => changes.push((i % len, Change::Height(z))),
        Op::Nodata(i) => changes.push((i % len, Change::Height(f32::NAN))),
        Op::Obstacle(i, b) => changes.push((i % len, Change::Obstacle(b))),
        Op::Patch(i, zs) => {
            for (k, z) in zs.into_iter().enumerate() {
                changes.push(((i + k) % len, Change::Height(z)));
            }
        }
        Op::Advance(k) => {
            if let Some(path) = path {
                let next = path[k.min(path.len() - 1)] as usize;
                // Only the current start (path[0]) can be an obstacle on the path.
                let moved = planner.move_start(cell(next));
                assert_eq!(moved.is_ok(), planner.space().is_free_node(next as NodeId));
            }
        }
    }
    let list: Vec<CellChange> = changes
        .iter()
        .map(|&(i, change)| {
            let (col, row) = cell(i);
            CellChange { col, row, change }
        })
        .collect();
    for &(i, change) in &changes {
        // The documented semantics, on the reference's raster and mask.
        match change {
            Change::Height(z) => {
                let blocked_by_mark = setup.mask[i] && setup.z[i].is_finite();
                setup.z[i] = z;
                // A nodata cell given a height loses its mark.
                if !blocked_by_mark {
                    setup.mask[i] = false;
                }
            }
            Change::Obstacle(b) => setup.mask[i] = b,
        }
    }
    planner.update_cells(&list).unwrap();
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn replans_equal_fresh_searches_on_the_changed_terrain(
        mut setup in setup(),
        ends in (any::<usize>(), any::<usize>()),
        ops in prop::collection::vec(op(), 1..20),
        share in prop_oneof![Just(0.25), Just(f64::INFINITY), Just(0.0)],
        how in prop_oneof![
            Just(FreshSearch::ToStart),
            Just(FreshSearch::Exhaustive),
            Just(FreshSearch::Keyed)
        ],
    ) {
        let len = setup.w * setup.h;
        let (s, g) = (ends.0 % len, ends.1 % len);
        for i in [s, g] {
            setup.mask[i] = false;
        }
        let space = setup.space();
        let cell = |i: usize| (i % setup.w, i / setup.w);
        let mut planner = Replanner::new(space, cell(s), cell(g))
            .unwrap()
            .with_restart_share(share)
            .with_fresh_search(how);
        check(&setup, &mut planner)?;
        for op in ops {
            let path = planner.replan().path;
            apply(&mut setup, &mut planner, op, path.as_deref());
            check(&setup, &mut planner)?;
        }
    }
}

#[test]
fn bad_changes_and_starts_are_refused_and_the_planner_stays_usable() {
    let dem = Raster::new(4, 3, vec![0.0f32; 12]).unwrap();
    let space = TerrainSpace::new(&dem, Neighbourhood::Eight, CostModel::slope_rule()).unwrap();
    assert_eq!(
        Replanner::new(space.clone(), (4, 0), (3, 2)).unwrap_err(),
        ReplanError::OutsideRaster {
            what: "start",
            col: 4,
            row: 0,
            width: 4,
            height: 3
        }
    );
    let mut planner = Replanner::new(space, (0, 0), (3, 2)).unwrap();
    let before = planner.replan().cost;
    let bad = [
        CellChange {
            col: 1,
            row: 1,
            change: Change::Obstacle(true),
        },
        CellChange {
            col: 0,
            row: 9,
            change: Change::Obstacle(true),
        },
    ];
    assert_eq!(
        planner.update_cells(&bad).unwrap_err(),
        ReplanError::Update(UpdateError::OutsideRaster {
            index: 1,
            col: 0,
            row: 9,
            width: 4,
            height: 3
        })
    );
    assert!(planner.space().is_free(1, 1), "nothing applied");
    planner.update_cells(&bad[..1]).unwrap();
    assert_eq!(
        planner.move_start((1, 1)).unwrap_err(),
        ReplanError::Obstacle {
            what: "start",
            col: 1,
            row: 1
        }
    );
    assert!(planner.move_start((9, 9)).is_err());
    let after = planner.replan();
    assert_eq!(planner.start(), 0);
    assert!(after.cost.unwrap() > before.unwrap());
}

#[test]
fn a_goal_walled_in_is_unreachable_then_reachable_again() {
    let dem = Raster::new(5, 5, vec![0.0f32; 25]).unwrap();
    let space = TerrainSpace::new(&dem, Neighbourhood::Sixteen, CostModel::slope_rule()).unwrap();
    let mut planner = Replanner::new(space, (0, 0), (4, 4)).unwrap();
    assert!(planner.replan().cost.is_some());
    let ring: Vec<CellChange> = [(2, 2), (3, 2), (4, 2), (2, 3), (2, 4)]
        .into_iter()
        .map(|(col, row)| CellChange {
            col,
            row,
            change: Change::Obstacle(true),
        })
        .collect();
    planner.update_cells(&ring).unwrap();
    let cut = planner.replan();
    assert_eq!((cut.cost, cut.path), (None, None));
    planner
        .update_cells(&[CellChange {
            col: 4,
            row: 2,
            change: Change::Obstacle(false),
        }])
        .unwrap();
    let cost = planner.replan().cost.unwrap();
    let fresh = LStar::default()
        .search(planner.space(), 0, 24)
        .unwrap()
        .cost()
        .unwrap();
    assert!((cost - fresh).abs() <= TOL * fresh);
}

#[test]
fn roughness_models_are_refused() {
    let dem = Raster::new(3, 3, vec![0.0f32; 9]).unwrap();
    let model = CostModel::slope_rule()
        .with_roughness(lstar_terrain::Roughness::relief(0.1))
        .unwrap();
    let mut space = TerrainSpace::new(&dem, Neighbourhood::Eight, model).unwrap();
    let change = CellChange {
        col: 1,
        row: 1,
        change: Change::Height(2.0),
    };
    assert_eq!(
        space.update_cells(&[change]).unwrap_err(),
        UpdateError::Roughness
    );
    assert_eq!(space.z(4), 0.0);
}

#[test]
fn friction_rasters_are_refused() {
    let dem = Raster::new(3, 3, vec![0.0f32; 9]).unwrap();
    let friction = lstar_terrain::Friction::new(
        Raster::new(3, 3, vec![2.0f32; 9]).unwrap(),
        lstar_terrain::FrictionMode::Multiply,
    )
    .unwrap();
    let options = lstar_terrain::TerrainOptions {
        friction: Some(friction),
        ..lstar_terrain::TerrainOptions::default()
    };
    let mut space = TerrainSpace::with_options(
        std::borrow::Cow::Borrowed(&dem),
        Neighbourhood::Eight,
        CostModel::slope_rule(),
        &options,
    )
    .unwrap();
    let change = CellChange {
        col: 1,
        row: 1,
        change: Change::Obstacle(true),
    };
    assert_eq!(
        space.update_cells(&[change]).unwrap_err(),
        UpdateError::Friction
    );
    assert!(space.has_moves_in(4));
}
