//! Replanning against fresh searches: random DEMs, neighbourhoods, corner rules and slope
//! models, with or without a friction raster (multiplying or r.walk's additive term); random
//! sequences of raised and lowered cells, new and removed obstacles, nodata, new friction values
//! (NaN included) and start moves along the current path. After every step the updated space
//! must equal a space built anew on the changed raster, mask and friction (every move mask, and
//! its bounds must hold for every move), and the replan's cost must equal a fresh L* search and
//! Dijkstra on it.

use std::borrow::Cow;

use lstar_core::{Dijkstra, FreshSearch, LStar, NodeId, Space};
use lstar_terrain::{
    CellChange, Change, Corners, CostModel, Friction, FrictionMode, Neighbourhood, Raster,
    ReplanError, Replanner, TerrainOptions, TerrainSpace, UpdateError,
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
    /// Friction values and mode, if the space has a friction raster.
    friction: Option<(Vec<f32>, FrictionMode)>,
}

impl Setup {
    fn space(&self) -> TerrainSpace<'static> {
        let dem = Raster::new(self.w, self.h, self.z.clone()).unwrap();
        let friction = self.friction.as_ref().map(|(values, mode)| {
            Friction::new(Raster::new(self.w, self.h, values.clone()).unwrap(), *mode).unwrap()
        });
        let options = TerrainOptions {
            corners: self.corners,
            obstacles: Some(Raster::new(self.w, self.h, self.mask.clone()).unwrap()),
            friction,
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
    /// A friction value (`None`: NaN); refused without a friction raster.
    Friction(usize, Option<f32>),
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        3 => (any::<usize>(), -2.0f32..4.0).prop_map(|(i, z)| Op::Height(i, z)),
        1 => any::<usize>().prop_map(Op::Nodata),
        3 => (any::<usize>(), prop::bool::weighted(0.6)).prop_map(|(i, b)| Op::Obstacle(i, b)),
        3 => (1usize..4).prop_map(Op::Advance),
        1 => (any::<usize>(), prop::collection::vec(-2.0f32..4.0, 1..6)).prop_map(|(i, z)| Op::Patch(i, z)),
        3 => (any::<usize>(), prop::option::weighted(0.85, 0.1f32..4.0)).prop_map(|(i, f)| Op::Friction(i, f)),
    ]
}

/// No friction, or friction values in 0.5–3 (some NaN) that multiply or add.
fn friction(cells: usize) -> impl Strategy<Value = Option<(Vec<f32>, FrictionMode)>> {
    let mode = prop_oneof![
        Just(FrictionMode::Multiply),
        (0.0f64..2.0).prop_map(|lambda| FrictionMode::Rwalk { lambda }),
    ];
    let values = prop::collection::vec(
        prop::option::weighted(0.9, 0.5f32..3.0).prop_map(|v| v.unwrap_or(f32::NAN)),
        cells,
    );
    prop::option::weighted(0.5, (values, mode))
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
            friction(w * h),
        )
            .prop_map(move |(z, mask, friction)| Setup {
                w,
                h,
                z,
                mask,
                neighbourhood: n,
                corners: c,
                model: model.clone(),
                friction,
            })
    })
}

/// Compares the replanner's space with a fresh one and its replan with fresh searches.
fn check(setup: &Setup, planner: &mut Replanner<'static>) -> Result<(), TestCaseError> {
    let fresh = setup.space();
    let space = planner.space();
    let (dg_min, dg_max) = (space.dg_min(), space.dg_max().unwrap_or(f64::INFINITY));
    for n in 0..fresh.len() as NodeId {
        prop_assert_eq!(space.move_mask(n), fresh.move_mask(n), "mask of node {}", n);
        let mut bounds = Ok(());
        space.for_each_successor(n, |v, c| {
            let want = fresh.move_cost(n, v).unwrap();
            if c.to_bits() != want.to_bits() || c < dg_min * (1.0 - TOL) || c > dg_max * (1.0 + TOL)
            {
                bounds = Err(format!(
                    "move {n} -> {v}: {c} (anew {want}), bounds {dg_min}..{dg_max}"
                ));
            }
        });
        prop_assert!(bounds.is_ok(), "{}", bounds.unwrap_err());
    }
    prop_assert!(space.lower_bound_factor() <= fresh.lower_bound_factor());
    let (start, goal) = (planner.start(), planner.goal());
    let step = planner.replan().unwrap();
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
        Op::Friction(i, f) => changes.push((i % len, Change::Friction(f.unwrap_or(f32::NAN)))),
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
            Change::Friction(f) => match &mut setup.friction {
                Some((values, _)) => values[i] = f,
                None => {
                    let refused = planner.update_cells(&list).unwrap_err();
                    assert!(matches!(
                        refused,
                        ReplanError::Update(UpdateError::NoFriction { index: 0 })
                    ));
                    return;
                }
            },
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
            if let Some((values, _)) = &mut setup.friction {
                values[i] = 1.0;
            }
        }
        let space = setup.space();
        let cell = |i: usize| (i % setup.w, i / setup.w);
        let mut planner = Replanner::new(space, cell(s), cell(g))
            .unwrap()
            .with_restart_share(share)
            .with_fresh_search(how);
        check(&setup, &mut planner)?;
        for op in ops {
            let path = planner.replan().unwrap().path;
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
    let before = planner.replan().unwrap().cost;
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
    let after = planner.replan().unwrap();
    assert_eq!(planner.start(), 0);
    assert!(after.cost.unwrap() > before.unwrap());
}

#[test]
fn a_goal_walled_in_is_unreachable_then_reachable_again() {
    let dem = Raster::new(5, 5, vec![0.0f32; 25]).unwrap();
    let space = TerrainSpace::new(&dem, Neighbourhood::Sixteen, CostModel::slope_rule()).unwrap();
    let mut planner = Replanner::new(space, (0, 0), (4, 4)).unwrap();
    assert!(planner.replan().unwrap().cost.is_some());
    let ring: Vec<CellChange> = [(2, 2), (3, 2), (4, 2), (2, 3), (2, 4)]
        .into_iter()
        .map(|(col, row)| CellChange {
            col,
            row,
            change: Change::Obstacle(true),
        })
        .collect();
    planner.update_cells(&ring).unwrap();
    let cut = planner.replan().unwrap();
    assert_eq!((cut.cost, cut.path), (None, None));
    planner
        .update_cells(&[CellChange {
            col: 4,
            row: 2,
            change: Change::Obstacle(false),
        }])
        .unwrap();
    let cost = planner.replan().unwrap().cost.unwrap();
    let fresh = fresh_cost(&planner, 0, 24);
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

/// The cost of a fresh L* search on the planner's space, which must find a path.
fn fresh_cost(planner: &Replanner<'_>, start: NodeId, goal: NodeId) -> f64 {
    LStar::default()
        .search(planner.space(), start, goal)
        .unwrap()
        .cost()
        .expect("a path")
}

fn friction_space(dem: &Raster<f32>, values: Vec<f32>, mode: FrictionMode) -> TerrainSpace<'_> {
    let (w, h) = (dem.width(), dem.height());
    let options = TerrainOptions {
        friction: Some(Friction::new(Raster::new(w, h, values).unwrap(), mode).unwrap()),
        ..TerrainOptions::default()
    };
    TerrainSpace::with_options(
        Cow::Borrowed(dem),
        Neighbourhood::Eight,
        CostModel::slope_rule(),
        &options,
    )
    .unwrap()
}

#[test]
fn bad_friction_changes_are_refused_with_their_index() {
    let dem = Raster::new(3, 3, vec![0.0f32; 9]).unwrap();
    let at = |change| CellChange {
        col: 1,
        row: 1,
        change,
    };
    let mut space = friction_space(&dem, vec![2.0; 9], FrictionMode::Multiply);
    for bad in [0.0, -1.0, f32::INFINITY] {
        let changes = [at(Change::Friction(1.0)), at(Change::Friction(bad))];
        let err = space.update_cells(&changes).unwrap_err();
        assert_eq!(
            err,
            UpdateError::BadFriction {
                index: 1,
                col: 1,
                row: 1,
                value: bad,
                expected: "a finite value > 0 (NaN marks an obstacle)"
            }
        );
        assert!(err.to_string().starts_with("change 1: friction"), "{err}");
    }
    // Nothing was applied: the first change of each refused list neither.
    assert_eq!(space.move_cost(3, 4), Some(2.0));
    let mut additive = friction_space(&dem, vec![2.0; 9], FrictionMode::Rwalk { lambda: 1.0 });
    assert!(additive.update_cells(&[at(Change::Friction(0.0))]).is_ok());
    assert!(matches!(
        additive.update_cells(&[at(Change::Friction(-0.5))]),
        Err(UpdateError::BadFriction { index: 0, .. })
    ));
    let mut plain = TerrainSpace::new(&dem, Neighbourhood::Eight, CostModel::slope_rule()).unwrap();
    assert_eq!(
        plain
            .update_cells(&[at(Change::Obstacle(true)), at(Change::Friction(1.0))])
            .unwrap_err(),
        UpdateError::NoFriction { index: 1 }
    );
    assert!(plain.is_free(1, 1));
}

#[test]
fn a_lower_friction_restarts_the_replanner_and_its_cost_stays_exact() {
    let dem = Raster::new(8, 5, vec![0.0f32; 40]).unwrap();
    let space = friction_space(&dem, vec![2.0; 40], FrictionMode::Multiply);
    assert_eq!(space.lower_bound_factor(), 2.0);
    let mut planner = Replanner::new(space, (0, 2), (7, 2))
        .unwrap()
        .with_restart_share(f64::INFINITY);
    assert_eq!(planner.replan().unwrap().cost, Some(14.0));
    // A cheap row 0, and a costlier middle row: the path moves up.
    let mut changes: Vec<CellChange> = (0..8)
        .map(|col| CellChange {
            col,
            row: 0,
            change: Change::Friction(0.5),
        })
        .collect();
    changes.extend((1..7).map(|col| CellChange {
        col,
        row: 2,
        change: Change::Friction(3.0),
    }));
    planner.update_cells(&changes).unwrap();
    assert_eq!(planner.space().lower_bound_factor(), 0.5);
    let step = planner.replan().unwrap();
    assert!(step.fresh, "a lower bound fell: the replan starts over");
    let fresh = fresh_cost(&planner, 16, 23);
    assert!((step.cost.unwrap() - fresh).abs() <= TOL * fresh);
    assert!(step.cost.unwrap() < 14.0);
    // A friction that rises does not lower the bounds: a repair, not a restart.
    planner
        .update_cells(&[CellChange {
            col: 3,
            row: 0,
            change: Change::Friction(f32::NAN),
        }])
        .unwrap();
    let step = planner.replan().unwrap();
    assert!(!step.fresh);
    let fresh = fresh_cost(&planner, 16, 23);
    assert!((step.cost.unwrap() - fresh).abs() <= TOL * fresh);
}

#[test]
fn a_cancelled_replan_keeps_its_changes_pending_and_the_next_one_is_exact() {
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::Arc;
    let z: Vec<f32> = (0..40 * 30).map(|i| ((i * 37) % 11) as f32 * 0.2).collect();
    let dem = Raster::new(40, 30, z).unwrap();
    let space = TerrainSpace::new(&dem, Neighbourhood::Eight, CostModel::slope_rule()).unwrap();
    let flag = Arc::new(AtomicBool::new(true));
    let mut planner = Replanner::new(space, (1, 1), (38, 28))
        .unwrap()
        .with_cancel(Arc::clone(&flag));
    let goal = planner.goal();
    assert_eq!(planner.replan(), Err(ReplanError::Cancelled));
    flag.store(false, Ordering::Relaxed);
    let first = planner.replan().unwrap();
    assert!(first.fresh);
    let want = fresh_cost(&planner, planner.start(), goal);
    assert!((first.cost.unwrap() - want).abs() <= TOL * want);
    // A small wall on the path: a repair, cancelled, then more of the wall, then done.
    let path = first.path.unwrap();
    let wall = |k: usize| {
        let (col, row) = planner.space().cell(path[k]);
        CellChange {
            col,
            row,
            change: Change::Obstacle(true),
        }
    };
    let (a, b) = (wall(20), wall(21));
    planner.update_cells(&[a]).unwrap();
    flag.store(true, Ordering::Relaxed);
    assert_eq!(planner.replan(), Err(ReplanError::Cancelled));
    planner.update_cells(&[b]).unwrap();
    planner.move_start(planner.space().cell(path[3])).unwrap();
    flag.store(false, Ordering::Relaxed);
    let step = planner.replan().unwrap();
    assert!(!step.fresh, "two cells of a long path: a repair");
    let want = fresh_cost(&planner, planner.start(), goal);
    assert!((step.cost.unwrap() - want).abs() <= TOL * want);
    planner.set_cancel(None);
    flag.store(true, Ordering::Relaxed);
    assert!(planner.replan().is_ok());
}
