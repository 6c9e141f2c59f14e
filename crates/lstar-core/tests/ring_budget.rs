//! The L* ring has a bucket budget: a space whose costs span too wide a range for `w` gets a typed
//! error naming a weight that fits, instead of an allocation failure.

use lstar_core::{AStar, CsrGraph, Dijkstra, LStar, SearchError};

#[test]
fn too_wide_a_cost_range_is_refused_with_a_weight_that_fits() {
    // Costs from 1e-3 to 1e6: at w = 0.99 the ring would need 199 · 1e9 buckets.
    let graph = CsrGraph::from_edges(3, &[(0, 1, 1e-3), (1, 2, 1e6), (0, 2, 2e6)]).unwrap();
    let err = LStar::default().search(&graph, 0, 2).unwrap_err();
    let SearchError::RingTooLarge { buckets, max_w } = err else {
        panic!("expected RingTooLarge, got {err:?}");
    };
    assert!(buckets > 1e11, "{buckets}");
    assert!(err.to_string().contains("use w <="), "{err}");
    // No weight fits a 1e9 cost ratio in 2^26 buckets, so the advice is A*.
    assert!(max_w.abs() < f64::EPSILON, "{max_w}");
    assert_eq!(
        AStar::default().search(&graph, 0, 2).unwrap().cost(),
        Some(1e6 + 1e-3)
    );

    // A ratio of 1e6 (the six orders of magnitude of the differential tests): w = 0.99 is
    // refused, the suggested w (≈ 0.97) works and is exact.
    let graph = CsrGraph::from_edges(3, &[(0, 1, 1e-3), (1, 2, 1e3), (0, 2, 2e3)]).unwrap();
    let Err(SearchError::RingTooLarge { max_w, .. }) = LStar::default().search(&graph, 0, 2) else {
        panic!("w = 0.99 should not fit a cost ratio of 1e6");
    };
    assert!(max_w > 0.9 && max_w < 0.99, "{max_w}");
    let found = LStar::new(max_w).unwrap().search(&graph, 0, 2).unwrap();
    assert_eq!(found.cost(), Dijkstra.search(&graph, 0, 2).unwrap().cost());
}
