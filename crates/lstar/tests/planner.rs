//! The planner's checks and results against a plain Dijkstra on the same terrain.

use lstar::{
    AStar, Algorithm, CellProblem, CostModel, CostUnit, Dijkstra, Endpoint, Error, Limits,
    MoveCost, Neighbourhood, NodeId, Outcome, Planner, Raster, Scratch, SlopeLimit, Space,
    TerrainOptions,
};
use proptest::prelude::*;

fn cell_problem(err: &Error) -> (Endpoint, usize, usize, CellProblem) {
    match err {
        Error::Cell {
            endpoint,
            col,
            row,
            problem,
        } => (*endpoint, *col, *row, *problem),
        other => panic!("not a cell error: {other}"),
    }
}

/// 4 × 3 unit cells: an obstacle at (1, 0); (3, 2) is free but walled in by a 9 m step.
fn walled() -> Raster<f32> {
    #[rustfmt::skip]
    let z = vec![
        0.0, f32::NAN, 0.0, 0.0,
        0.0, 0.0, 0.0, 0.0,
        0.0, 0.0, 0.0, 9.0,
    ];
    Raster::new(4, 3, z).unwrap()
}

#[test]
fn start_and_goal_are_checked_before_any_search() {
    let planner = Planner::builder().build(walled()).unwrap();
    let mut scratch = Scratch::new();
    let cases = [
        (
            (4, 0),
            (0, 0),
            (
                Endpoint::Start,
                4,
                0,
                CellProblem::Outside {
                    width: 4,
                    height: 3,
                },
            ),
            "start cell (4, 0) is outside the 4 x 3 raster",
        ),
        (
            (0, 0),
            (0, 3),
            (
                Endpoint::Goal,
                0,
                3,
                CellProblem::Outside {
                    width: 4,
                    height: 3,
                },
            ),
            "goal cell (0, 3) is outside the 4 x 3 raster",
        ),
        (
            (1, 0),
            (0, 0),
            (Endpoint::Start, 1, 0, CellProblem::Obstacle),
            "start cell (1, 0) is an obstacle",
        ),
        (
            (0, 0),
            (3, 2),
            (Endpoint::Goal, 3, 2, CellProblem::NoMove),
            "goal cell (3, 2) has no allowed move into it",
        ),
        (
            (3, 2),
            (0, 0),
            (Endpoint::Start, 3, 2, CellProblem::NoMove),
            "start cell (3, 2) has no allowed move out of it",
        ),
    ];
    for (from, to, want, text) in cases {
        let err = planner.plan(from, to, &mut scratch).unwrap_err();
        assert_eq!(cell_problem(&err), want, "{from:?} -> {to:?}");
        assert!(err.to_string().starts_with(text), "{err}");
        assert!(!err.to_string().contains("--"), "names a flag: {err}");
    }
    // No search ran for any of them: the scratch is still unused.
    assert_eq!(scratch.generation(), 0);
    // A walled-in cell is its own path.
    let plan = planner.plan((3, 2), (3, 2), &mut scratch).unwrap();
    assert_eq!(plan.cost(), Some(0.0));
    let plan = planner.plan((0, 0), (3, 1), &mut scratch).unwrap();
    assert_eq!(plan.cost(), Some(4.0)); // no corner cutting past the obstacle at (1, 0)
    let m = plan.metrics.as_ref().unwrap();
    assert_eq!(m.cost, plan.cost().unwrap());
    assert_eq!((m.steps[0].col, m.steps[0].row), (0, 0));
}

#[test]
fn errors_of_every_crate_convert() {
    let err = Planner::from_file("no/such/dem.asc").unwrap_err();
    assert!(matches!(err, Error::Io(_)));
    assert!(err.to_string().contains("no/such/dem.asc"), "{err}");

    let mask = Raster::new(2, 2, vec![false; 4]).unwrap();
    let err = Planner::builder()
        .options(TerrainOptions {
            obstacles: Some(mask),
            ..TerrainOptions::default()
        })
        .build(walled())
        .unwrap_err();
    assert!(matches!(err, Error::Terrain(_)));
    assert!(err.to_string().contains("obstacle mask is 2 x 2"), "{err}");

    // An L* ring that cannot hold these costs: the search refuses to start.
    #[rustfmt::skip]
    let z = vec![0.0f32, 1e6, 0.0, 0.0];
    let planner = Planner::builder()
        .model(
            CostModel::slope_rule()
                .without_slope_limit()
                .with_up_weight(1e6)
                .unwrap(),
        )
        .build(Raster::new(2, 2, z).unwrap())
        .unwrap();
    let err = planner
        .plan((0, 0), (1, 1), &mut Scratch::new())
        .unwrap_err();
    assert!(matches!(err, Error::Search(_)), "{err}");
}

/// `3·ds + |dh|`, in seconds.
#[derive(Clone, Debug)]
struct Slow;

impl MoveCost for Slow {
    fn cost(&self, ds: f64, dh: f64) -> f64 {
        3.0 * ds + dh.abs()
    }
    fn unit(&self) -> CostUnit {
        CostUnit::Seconds
    }
    fn min_cost_per_metre(&self, _limit: SlopeLimit) -> f64 {
        3.0
    }
    fn max_cost(&self, ds: f64, climb: f64, descent: f64) -> f64 {
        3.0 * ds + climb.max(descent)
    }
}

#[test]
fn a_cost_function_of_ones_own() {
    let planner = Planner::builder()
        .neighbourhood(Neighbourhood::Four)
        .cost(Slow)
        .build(Raster::new(3, 1, vec![0.0f32, 0.5, 0.25]).unwrap())
        .unwrap();
    assert_eq!(planner.space().cost_function().unit(), CostUnit::Seconds);
    let plan = planner.plan((0, 0), (2, 0), &mut Scratch::new()).unwrap();
    assert_eq!(plan.cost(), Some(6.0 + 0.5 + 0.25));
}

#[test]
fn limits_stop_the_search() {
    let planner = Planner::builder()
        .limits(Limits {
            max_expansions: Some(1),
            cancel: None,
        })
        .build(Raster::new(8, 1, vec![0.0f32; 8]).unwrap())
        .unwrap();
    let plan = planner.plan((0, 0), (7, 0), &mut Scratch::new()).unwrap();
    assert!(matches!(plan.outcome, Outcome::LimitReached(_)));
    assert!(plan.metrics.is_none() && !plan.is_found());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    /// Whatever the planner answers, a plain Dijkstra over the same space agrees: the same cost
    /// when it plans, no path when it reports a cell without an allowed move.
    #[test]
    fn agrees_with_dijkstra(
        w in 1usize..12, h in 1usize..12, seed in any::<u64>(), astar in any::<bool>(),
        s in any::<prop::sample::Index>(), g in any::<prop::sample::Index>(),
    ) {
        let mut state = seed | 1;
        let z: Vec<f32> = (0..w * h)
            .map(|_| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                match state % 8 {
                    0 => f32::NAN,
                    v => (v as f32) * 0.6,
                }
            })
            .collect();
        let algorithm = if astar { Algorithm::AStar(AStar::default()) } else { Algorithm::all()[0] };
        let planner = Planner::builder()
            .algorithm(algorithm)
            .build(Raster::new(w, h, z).unwrap())
            .unwrap();
        let space = planner.space();
        let (a, b) = (s.index(w * h), g.index(w * h));
        let (from, to) = ((a % w, a / w), (b % w, b / w));
        let reference = Dijkstra.search(space, a as NodeId, b as NodeId).unwrap();
        match planner.plan(from, to, &mut Scratch::new()) {
            Ok(plan) => {
                prop_assert!(space.is_free_node(a as NodeId) && space.is_free_node(b as NodeId));
                match (plan.cost(), reference.cost()) {
                    (Some(x), Some(y)) => prop_assert!((x - y).abs() <= 1e-9 * y.max(1.0)),
                    (None, None) => {}
                    other => prop_assert!(false, "{other:?}"),
                }
                if let Some(m) = &plan.metrics {
                    prop_assert!((m.cost - plan.cost().unwrap()).abs() <= 1e-9 * m.cost.max(1.0));
                }
            }
            Err(err) => {
                let (_, _, _, problem) = cell_problem(&err);
                match problem {
                    CellProblem::Obstacle => prop_assert!(
                        !space.is_free_node(a as NodeId) || !space.is_free_node(b as NodeId)
                    ),
                    CellProblem::NoMove => prop_assert!(reference.cost().is_none()),
                    other => prop_assert!(false, "{other:?}"),
                }
            }
        }
        prop_assert!(space.len() == w * h);
    }
}
