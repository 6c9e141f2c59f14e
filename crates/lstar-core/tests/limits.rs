//! Limits, input validation and scratch reuse.

mod common;

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;

use common::{random_grid, Conn, Rng};
use lstar_core::{
    AStar, Algorithm, BucketWidth, CsrGraph, Dijkstra, FnSpace, HeapKind, LStar, Limit, Limits,
    NodeId, Outcome, Scratch, SearchError, Space,
};

/// Every configuration the tests cover.
fn algorithms() -> Vec<Algorithm> {
    vec![
        Algorithm::LStar(LStar::default()),
        Algorithm::LStar(LStar::new(0.0).unwrap()),
        Algorithm::LStar(LStar::new(0.99).unwrap()),
        Algorithm::AStar(AStar {
            heap: HeapKind::DecreaseKey,
        }),
        Algorithm::AStar(AStar {
            heap: HeapKind::Lazy,
        }),
        Algorithm::Dijkstra(Dijkstra),
    ]
}

#[test]
fn edgeless_graph_is_searchable() {
    for n in [1usize, 5] {
        let graph = CsrGraph::from_edges(n, &[]).unwrap();
        for a in algorithms() {
            let r = a
                .search_with(&graph, 0, 0, &mut Scratch::new(), &Limits::default())
                .unwrap();
            assert_eq!(r.cost(), Some(0.0), "{}", a.name());
            if n > 1 {
                let r = a
                    .search_with(&graph, 0, 4, &mut Scratch::new(), &Limits::default())
                    .unwrap();
                assert_eq!(r.outcome, Outcome::Unreachable, "{}", a.name());
            }
        }
    }
}

fn grid(seed: u64, side: u32) -> common::Grid {
    random_grid(&mut Rng::new(seed), side, side, Conn::Eight, 0.1, 1.0, 5.0)
}

#[test]
fn max_expansions_stops_the_search() {
    let g = grid(1, 100);
    let goal = g.id(99, 99);
    for a in algorithms() {
        for max in [0u64, 1, 100, 1000] {
            let limits = Limits {
                max_expansions: Some(max),
                ..Limits::default()
            };
            let r = a
                .search_with(&g, 0, goal, &mut Scratch::new(), &limits)
                .unwrap();
            assert_eq!(
                r.outcome,
                Outcome::LimitReached(Limit::Expansions),
                "{}",
                a.name()
            );
            assert_eq!(r.stats.expansions, max, "{}", a.name());
        }
        // A limit the search does not reach changes nothing.
        let unlimited = a
            .search_with(&g, 0, goal, &mut Scratch::new(), &Limits::default())
            .unwrap();
        let limits = Limits {
            max_expansions: Some(unlimited.stats.expansions),
            ..Limits::default()
        };
        let r = a
            .search_with(&g, 0, goal, &mut Scratch::new(), &limits)
            .unwrap();
        assert_eq!(r, unlimited, "{}", a.name());
    }
}

/// A ring of `n` nodes, each linked to its next two, whose callback bumps `counter` and sets
/// `flag` at the `at`-th expansion.
fn counting_ring(
    n: u32,
    counter: Arc<AtomicU64>,
    flag: Option<(Arc<AtomicBool>, u64)>,
    spin: u32,
) -> impl Space {
    FnSpace::new(
        n as usize,
        move |node, visit: &mut dyn FnMut(NodeId, f64)| {
            let done = counter.fetch_add(1, Ordering::Relaxed) + 1;
            if let Some((flag, at)) = &flag {
                if done == *at {
                    flag.store(true, Ordering::Relaxed);
                }
            }
            let mut x = u64::from(node);
            for _ in 0..spin {
                x = std::hint::black_box(x.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1));
            }
            std::hint::black_box(x);
            visit((node + 1) % n, 1.0);
            visit((node + 2) % n, 1.5);
        },
        |_, _| 0.0,
        1.0,
    )
}

#[test]
fn cancel_flag_stops_within_1024_expansions() {
    for a in algorithms() {
        for at in [1u64, 1000, 1024, 1025, 5000] {
            let flag = Arc::new(AtomicBool::new(false));
            let counter = Arc::new(AtomicU64::new(0));
            let space = counting_ring(100_000, counter, Some((flag.clone(), at)), 0);
            let limits = Limits {
                cancel: Some(flag),
                ..Limits::default()
            };
            // The goal is node n − 1, reachable but far.
            let r = a
                .search_with(&space, 0, 99_999, &mut Scratch::new(), &limits)
                .unwrap();
            assert_eq!(
                r.outcome,
                Outcome::LimitReached(Limit::Cancelled),
                "{}",
                a.name()
            );
            assert!(
                r.stats.expansions >= at,
                "{}: stopped before the flag",
                a.name()
            );
            assert!(
                r.stats.expansions <= at + 1024,
                "{}: {} expansions, flag set at {at}",
                a.name(),
                r.stats.expansions
            );
        }
    }
}

#[test]
fn cancel_flag_set_from_another_thread() {
    let flag = Arc::new(AtomicBool::new(false));
    let counter = Arc::new(AtomicU64::new(0));
    // ~1 µs per expansion, 400,000 nodes: the search would take ~0.5 s or more.
    let space = counting_ring(400_000, counter.clone(), None, 300);
    let limits = Limits {
        cancel: Some(flag.clone()),
        ..Limits::default()
    };
    let setter = {
        let counter = counter.clone();
        std::thread::spawn(move || {
            while counter.load(Ordering::Relaxed) < 20_000 {
                std::thread::yield_now();
            }
            let seen = counter.load(Ordering::SeqCst);
            flag.store(true, Ordering::SeqCst);
            seen
        })
    };
    let r = LStar::default()
        .search_with(&space, 0, 399_999, &mut Scratch::new(), &limits)
        .unwrap();
    let seen = setter.join().unwrap();
    assert_eq!(r.outcome, Outcome::LimitReached(Limit::Cancelled));
    // The flag is read every 1,024 expansions; allow the counter read above to lag a little.
    assert!(
        r.stats.expansions <= seen + 1024 + 64,
        "{} expansions, flag set after {seen}",
        r.stats.expansions
    );
}

#[test]
fn invalid_parameters_are_typed_errors() {
    for w in [1.0, -0.1, f64::NAN, f64::INFINITY, 1.5, -f64::INFINITY] {
        match LStar::new(w) {
            Err(SearchError::InvalidWeight(x)) => assert!(x.is_nan() || x == w),
            other => panic!("w = {w}: {other:?}"),
        }
    }
    assert!(LStar::new(0.0).is_ok());
    assert!(LStar::new(0.999_999).is_ok());
    for df in [0.0, -1.0, f64::NAN, f64::INFINITY, -0.0] {
        for width in [BucketWidth::Exact(df), BucketWidth::Approximate(df)] {
            match LStar::default().with_bucket_width(width) {
                Err(SearchError::InvalidBucketWidth(_)) => {}
                other => panic!("{width:?}: {other:?}"),
            }
        }
    }
    // An exact width above (1 − w)·dg_min.
    let graph = CsrGraph::from_edges(2, &[(0, 1, 2.0)]).unwrap();
    let lstar = LStar::new(0.5).unwrap();
    let too_wide = lstar.with_bucket_width(BucketWidth::Exact(1.5)).unwrap();
    assert_eq!(
        too_wide.search(&graph, 0, 1),
        Err(SearchError::BucketTooWide {
            df: 1.5,
            bound: 1.0
        })
    );
    let ok = lstar.with_bucket_width(BucketWidth::Exact(1.0)).unwrap();
    assert_eq!(ok.search(&graph, 0, 1).unwrap().cost(), Some(2.0));
    let ok = lstar.with_bucket_width(BucketWidth::Exact(0.01)).unwrap();
    assert_eq!(ok.search(&graph, 0, 1).unwrap().cost(), Some(2.0));
    assert!(SearchError::BucketTooWide {
        df: 1.5,
        bound: 1.0
    }
    .to_string()
    .contains("approximate"));
}

#[test]
fn bad_dg_min_is_a_typed_error_for_lstar_only() {
    for dg_min in [0.0, -1.0, f64::NAN, f64::INFINITY, -0.0] {
        let space = FnSpace::new(
            3,
            |node, visit: &mut dyn FnMut(NodeId, f64)| {
                if node < 2 {
                    visit(node + 1, 1.0);
                }
            },
            |_, _| 0.0,
            dg_min,
        );
        for w in [0.0, 0.5] {
            match LStar::new(w).unwrap().search(&space, 0, 2) {
                Err(SearchError::InvalidDgMin(_)) => {}
                other => panic!("dg_min = {dg_min}: {other:?}"),
            }
        }
        // A* and Dijkstra do not need it.
        assert_eq!(
            AStar::default().search(&space, 0, 2).unwrap().cost(),
            Some(2.0)
        );
        assert_eq!(Dijkstra.search(&space, 0, 2).unwrap().cost(), Some(2.0));
    }
    // A zero-cost edge makes dg_min zero.
    let graph = CsrGraph::from_edges(2, &[(0, 1, 0.0)]).unwrap();
    assert_eq!(
        LStar::default().search(&graph, 0, 1),
        Err(SearchError::InvalidDgMin(0.0))
    );
    assert_eq!(
        AStar::default().search(&graph, 0, 1).unwrap().cost(),
        Some(0.0)
    );
}

#[test]
fn nodes_out_of_range_are_typed_errors() {
    let graph = CsrGraph::from_edges(3, &[(0, 1, 1.0)]).unwrap();
    let empty = CsrGraph::from_edges(0, &[]).unwrap();
    for a in algorithms() {
        let mut scratch = Scratch::new();
        let limits = Limits::default();
        for (start, goal, bad) in [
            (3, 0, 3),
            (0, 3, 3),
            (u32::MAX, 0, u32::MAX),
            (0, 1000, 1000),
        ] {
            assert_eq!(
                a.search_with(&graph, start, goal, &mut scratch, &limits),
                Err(SearchError::NodeOutOfRange { node: bad, len: 3 }),
                "{}",
                a.name()
            );
        }
        assert_eq!(
            a.search_with(&empty, 0, 0, &mut scratch, &limits),
            Err(SearchError::NodeOutOfRange { node: 0, len: 0 })
        );
        // The scratch is still usable after errors.
        let r = a.search_with(&graph, 0, 1, &mut scratch, &limits).unwrap();
        assert_eq!(r.cost(), Some(1.0));
    }
    // A space claiming u32::MAX nodes is refused before anything is allocated.
    let huge = FnSpace::new(
        u32::MAX as usize,
        |_, _: &mut dyn FnMut(NodeId, f64)| {},
        |_, _| 0.0,
        1.0,
    );
    for a in algorithms() {
        assert_eq!(
            a.search_with(&huge, 0, 1, &mut Scratch::new(), &Limits::default()),
            Err(SearchError::TooManyNodes(u32::MAX as usize))
        );
    }
}

#[test]
fn ten_thousand_queries_on_one_scratch() {
    let g = grid(42, 48);
    let n = 48 * 48;
    let mut rng = Rng::new(9);
    let all = algorithms();
    let mut scratch = Scratch::new();
    let limits = Limits::default();
    let mut compared = 0;
    for q in 0..10_000u32 {
        let a = all[q as usize % all.len()];
        let (start, goal) = (rng.below(n), rng.below(n));
        // Now and then a query that stops early, leaving nodes in the open list.
        let limits = if q % 13 == 0 {
            Limits {
                max_expansions: Some(u64::from(rng.below(200))),
                ..Limits::default()
            }
        } else {
            limits.clone()
        };
        let reused = a
            .search_with(&g, start, goal, &mut scratch, &limits)
            .unwrap();
        if q % 7 == 0 {
            let fresh = a
                .search_with(&g, start, goal, &mut Scratch::new(), &limits)
                .unwrap();
            assert_eq!(reused, fresh, "query {q}: {}", a.name());
            compared += 1;
        }
    }
    assert!(compared > 1400);
    assert_eq!(scratch.generation(), 10_000);
}

#[test]
fn generation_wrap_gives_the_same_results() {
    let g = grid(5, 40);
    let n = 40 * 40;
    let mut rng = Rng::new(3);
    let mut scratch = Scratch::new();
    let limits = Limits::default();
    // Close every reachable node in generation 1 (the goal is a blocked cell), so that stale
    // stamps of generation 1 lie everywhere.
    let blocked = (0..n).find(|&i| !g.free(i)).unwrap();
    let start = (0..n).find(|&i| g.free(i)).unwrap();
    let first = Dijkstra
        .search_with(&g, start, blocked, &mut scratch, &limits)
        .unwrap();
    assert_eq!(first.outcome, Outcome::Unreachable);
    assert!(first.stats.expansions > u64::from(n) / 2);
    assert_eq!(scratch.generation(), 1);
    // The last generation, then the wrap back to 1: stale stamps must not look live.
    scratch.force_generation(Scratch::MAX_GENERATION - 1);
    for a in algorithms() {
        let tiny = a
            .search_with(&g, start, start, &mut scratch, &limits)
            .unwrap();
        assert_eq!(scratch.generation(), Scratch::MAX_GENERATION);
        assert_eq!(tiny.cost(), Some(0.0));
        let (s, t) = (rng.below(n), rng.below(n));
        let reused = a.search_with(&g, s, t, &mut scratch, &limits).unwrap();
        assert_eq!(scratch.generation(), 1, "{}", a.name());
        let fresh = a
            .search_with(&g, s, t, &mut Scratch::new(), &limits)
            .unwrap();
        assert_eq!(reused, fresh, "after the wrap: {}", a.name());
        // Back to generation 1 with stale stamps everywhere for the next configuration.
        scratch.force_generation(0);
        a.search_with(&g, start, blocked, &mut scratch, &limits)
            .unwrap();
        scratch.force_generation(Scratch::MAX_GENERATION - 1);
    }
    scratch.force_generation(Scratch::MAX_GENERATION - 3);
    let mut wrapped = false;
    for q in 0..12u32 {
        for a in algorithms() {
            let (start, goal) = (rng.below(n), rng.below(n));
            let reused = a
                .search_with(&g, start, goal, &mut scratch, &limits)
                .unwrap();
            let fresh = a
                .search_with(&g, start, goal, &mut Scratch::new(), &limits)
                .unwrap();
            assert_eq!(reused, fresh, "query {q}: {}", a.name());
            wrapped |= scratch.generation() < 100;
        }
    }
    assert!(wrapped, "the generation never wrapped");
    assert!(scratch.generation() >= 1);
    // Forcing the generation back clears the stamps, so results still match.
    scratch.force_generation(2);
    for a in algorithms() {
        let reused = a.search_with(&g, 0, n - 1, &mut scratch, &limits).unwrap();
        let fresh = a
            .search_with(&g, 0, n - 1, &mut Scratch::new(), &limits)
            .unwrap();
        assert_eq!(reused, fresh, "{}", a.name());
    }
}

#[test]
fn scratch_follows_a_larger_space() {
    let small = grid(1, 10);
    let large = grid(2, 60);
    let mut scratch = Scratch::new();
    for a in algorithms() {
        for (space, goal) in [(&small, 99u32), (&large, 3599), (&small, 50)] {
            let reused = a
                .search_with(space, 0, goal, &mut scratch, &Limits::default())
                .unwrap();
            let fresh = a
                .search_with(space, 0, goal, &mut Scratch::new(), &Limits::default())
                .unwrap();
            assert_eq!(reused, fresh, "{}", a.name());
        }
    }
}

#[test]
fn bytes_per_node() {
    assert_eq!(
        Scratch::bytes_per_node(&Algorithm::LStar(LStar::default())),
        16
    );
    assert!(Scratch::bytes_per_node(&Algorithm::AStar(AStar::default())) <= 24);
    assert_eq!(
        Scratch::bytes_per_node(&Algorithm::AStar(AStar {
            heap: HeapKind::Lazy
        })),
        16
    );
}
