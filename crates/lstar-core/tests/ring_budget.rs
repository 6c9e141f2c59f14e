//! The L* ring has a bucket budget: a space whose costs span too wide a range for `w` gets a typed
//! error naming a weight that fits, instead of an allocation failure.

use lstar_core::{AStar, CsrGraph, Dijkstra, FnSpace, LStar, Limits, Scratch, SearchError};

#[test]
fn too_wide_a_cost_range_is_refused_with_a_weight_that_fits() {
    // Costs from 1e-3 to 1e6: at w = 0.99 the ring would need 199 · 1e9 buckets.
    let graph = CsrGraph::from_edges(3, &[(0, 1, 1e-3), (1, 2, 1e6), (0, 2, 2e6)]).unwrap();
    let err = LStar::default().search(&graph, 0, 2).unwrap_err();
    let SearchError::RingTooLarge { buckets, max_w, .. } = err else {
        panic!("expected RingTooLarge, got {err:?}");
    };
    assert!(buckets > 1e11, "{buckets}");
    assert!(err.to_string().ends_with("use A*"), "{err}");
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

/// An `FnSpace` built from plain functions.
type FnLine = FnSpace<fn(u32, &mut dyn FnMut(u32, f64)), fn(u32, u32) -> f64>;

/// A 3-node line `0 → 1 → 2` with edge costs 1e-3 and 1e9, as an `FnSpace` that reports no
/// `dg_max`.
fn wide_line() -> FnLine {
    fn edges(node: u32, visit: &mut dyn FnMut(u32, f64)) {
        match node {
            0 => visit(1, 1e-3),
            1 => visit(2, 1e9),
            _ => {}
        }
    }
    FnSpace::new(3, edges, |_, _| 0.0, 1e-3)
}

#[test]
fn a_space_without_dg_max_gets_the_error_instead_of_an_allocation_failure() {
    // Without dg_max the ring grows on demand; it used to grow to 2^41 buckets and abort.
    let err = LStar::default().search(&wide_line(), 0, 2).unwrap_err();
    let SearchError::RingTooLarge { buckets, max_w, .. } = err else {
        panic!("expected RingTooLarge, got {err:?}");
    };
    assert!(buckets > 1e13, "{buckets}");
    assert!(max_w.abs() < f64::EPSILON, "{max_w}");
    assert_eq!(
        AStar::default().search(&wide_line(), 0, 2).unwrap().cost(),
        Some(1e9 + 1e-3)
    );
    // The same scratch serves a later search normally.
    let mut scratch = Scratch::new();
    assert!(LStar::default()
        .search_with(&wide_line(), 0, 2, &mut scratch, &Limits::default())
        .is_err());
    let graph = CsrGraph::from_edges(2, &[(0, 1, 1.0)]).unwrap();
    let found = LStar::default()
        .search_with(&graph, 0, 1, &mut scratch, &Limits::default())
        .unwrap();
    assert_eq!(found.cost(), Some(1.0));
}

#[test]
fn fn_space_with_dg_max_is_refused_before_the_search() {
    let err = LStar::default()
        .search(&wide_line().with_dg_max(1e9), 0, 2)
        .unwrap_err();
    let SearchError::RingTooLarge { buckets, .. } = err else {
        panic!("expected RingTooLarge, got {err:?}");
    };
    // (1 + w)·dg_max / ((1 − w)·dg_min) = 1.99e9 / 1e-5.
    assert!((buckets / 1.99e14 - 1.0).abs() < 1e-9, "{buckets}");
    // A moderate range within the budget is searched, and found exactly.
    let narrow = FnSpace::new(
        3,
        |node, visit: &mut dyn FnMut(u32, f64)| {
            if node < 2 {
                visit(node + 1, if node == 0 { 0.5 } else { 40.0 });
            }
        },
        |_, _| 0.0,
        0.5,
    )
    .with_dg_max(40.0);
    assert_eq!(
        LStar::default().search(&narrow, 0, 2).unwrap().cost(),
        Some(40.5)
    );
}

#[test]
fn the_advice_names_a_w_only_when_one_fits() {
    let none = SearchError::RingTooLarge {
        buckets: 1e15,
        max_w: 0.0,
        min_df: None,
    };
    let text = none.to_string();
    assert!(text.ends_with("use A*"), "{text}");
    assert!(!text.contains("w <="), "{text}");
    let some = SearchError::RingTooLarge {
        buckets: 1e9,
        max_w: 0.97,
        min_df: None,
    };
    assert!(
        some.to_string().ends_with("use w <= 0.9700 or A*"),
        "{some}"
    );
}

#[test]
fn a_given_width_too_narrow_is_told_the_width_that_fits() {
    use lstar_core::BucketWidth;
    let graph = CsrGraph::from_edges(3, &[(0, 1, 1.0), (1, 2, 1.0)]).unwrap();
    let lstar = LStar::new(0.0)
        .unwrap()
        .with_bucket_width(BucketWidth::Approximate(5e-324))
        .unwrap();
    let err = lstar.search(&graph, 0, 2).unwrap_err();
    let SearchError::RingTooLarge {
        min_df: Some(min_df),
        ..
    } = err
    else {
        panic!("expected RingTooLarge with a width, got {err:?}");
    };
    assert!(err.to_string().contains("use df >= "), "{err}");
    assert!(!err.to_string().contains("w <="), "{err}");
    // The advised width is enough.
    let wider = LStar::new(0.0)
        .unwrap()
        .with_bucket_width(BucketWidth::Approximate(min_df))
        .unwrap();
    assert!(wider.search(&graph, 0, 2).is_ok());
}
