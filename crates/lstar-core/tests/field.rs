//! Many-source cost fields against independent references: Dijkstra from each source separately
//! (the minimum over sources) on random grids, and Bellman–Ford on random graphs with ties; both
//! queues, the cost limit and the target rule.

mod common;

use common::dijkstra::dijkstra_all;
use common::{random_grid, rel_diff, Conn, Rng};
use lstar_core::{
    CostField, CsrGraph, Field, FieldError, FieldOutcome, FieldQueue, MoveCodes, NodeId,
    ReverseSpace, Reversed, Space, CODE_NONE, CODE_SOURCE, NO_PARENT, NO_SOURCE,
};
use proptest::prelude::*;

const TOL: f64 = 1e-9;

/// Bellman–Ford from several sources at once: no queue at all.
fn bellman_ford<S: Space>(space: &S, sources: &[NodeId]) -> Vec<f64> {
    let mut dist = vec![f64::INFINITY; space.len()];
    for &s in sources {
        dist[s as usize] = 0.0;
    }
    loop {
        let mut changed = false;
        for u in 0..space.len() {
            let du = dist[u];
            if du.is_finite() {
                #[allow(clippy::cast_possible_truncation)]
                space.for_each_successor(u as NodeId, |v, c| {
                    if du + c < dist[v as usize] {
                        dist[v as usize] = du + c;
                        changed = true;
                    }
                });
            }
        }
        if !changed {
            return dist;
        }
    }
}

/// The cheapest edge `a → b`.
fn edge<S: Space>(space: &S, a: NodeId, b: NodeId) -> Option<f64> {
    let mut best: Option<f64> = None;
    space.for_each_successor(a, |v, c| {
        if v == b {
            best = Some(best.map_or(c, |x: f64| x.min(c)));
        }
    });
    best
}

/// Checks costs against `reference`, and that parents and sources are consistent: every
/// settled node's parent chain ends at its own source, with the edge costs summing to `g`, and
/// its cost from that source alone (`per_source`) is its field cost.
fn check_field<S: Space>(
    space: &S,
    field: &Field,
    sources: &[NodeId],
    reference: &[f64],
    per_source: Option<&[Vec<f64>]>,
) -> Result<(), String> {
    for (v, (&g, &want)) in field.g.iter().zip(reference).enumerate() {
        if g.is_finite() != want.is_finite() || (g.is_finite() && rel_diff(g, want) > TOL) {
            return Err(format!("node {v}: field {g}, reference {want}"));
        }
        if !g.is_finite() {
            if field.parent[v] != NO_PARENT || field.source[v] != NO_SOURCE {
                return Err(format!("unsettled node {v} has a parent or source"));
            }
            continue;
        }
        let s = field.source[v] as usize;
        let p = field.parent[v];
        if p == NO_PARENT {
            if sources[s] as usize != v {
                return Err(format!("node {v} has no parent but is not source {s}"));
            }
        } else {
            #[allow(clippy::cast_possible_truncation)]
            let c = edge(space, p, v as NodeId).ok_or(format!("{p} → {v} is no edge"))?;
            if rel_diff(field.g[p as usize] + c, g) > TOL || field.source[p as usize] as usize != s
            {
                return Err(format!("node {v}: parent {p} does not lead to it"));
            }
        }
        if let Some(per) = per_source {
            if rel_diff(per[s][v], g) > TOL {
                return Err(format!("node {v}: source {s} alone gives {}", per[s][v]));
            }
        }
    }
    let expected = field.g.iter().filter(|g| g.is_finite()).count() as u64;
    if field.settled != expected {
        return Err(format!("settled {} but {expected} finite", field.settled));
    }
    let counts = field.per_source(sources.len());
    if counts.iter().sum::<u64>() != expected {
        return Err("per-source counts do not add up".into());
    }
    Ok(())
}

/// The move codes of a grid's moves (`None` where two moves share an id difference, on grids
/// narrower than the moves' reach).
fn grid_codes(conn: Conn, width: u32) -> Option<MoveCodes> {
    let w = isize::try_from(width).unwrap();
    let deltas: Vec<isize> = conn
        .moves()
        .iter()
        .map(|&(dc, dr)| isize::try_from(dr).unwrap() * w + isize::try_from(dc).unwrap())
        .collect();
    MoveCodes::new(&deltas).ok()
}

/// The same search keeping move codes instead of parent ids: the same costs and counts, each
/// code the move from the parent `ids` kept, and the same paths.
fn check_codes(ids: &Field, coded: &Field, codes: &MoveCodes) -> Result<(), String> {
    if coded.g != ids.g || (coded.settled, coded.generated) != (ids.settled, ids.generated) {
        return Err("move codes changed the costs or counts".into());
    }
    if !coded.parent.is_empty() || coded.moves.len() != ids.g.len() {
        return Err("move codes not kept instead of the parents".into());
    }
    for (v, &code) in coded.moves.iter().enumerate() {
        #[allow(clippy::cast_possible_truncation)]
        let want = match ids.parent[v] {
            _ if !ids.g[v].is_finite() => CODE_NONE,
            NO_PARENT => CODE_SOURCE,
            p => codes.code(p, v as NodeId),
        };
        if code != want {
            return Err(format!("node {v}: code {code}, the parent gives {want}"));
        }
        #[allow(clippy::cast_possible_truncation)]
        if coded.path_to(v as NodeId) != ids.path_to(v as NodeId) {
            return Err(format!("node {v}: the paths differ"));
        }
    }
    Ok(())
}

fn distinct_sources(rng: &mut Rng, n: u32, k: usize) -> Vec<NodeId> {
    let mut out: Vec<NodeId> = Vec::new();
    while out.len() < k.min(n as usize) {
        let s = rng.below(n);
        if !out.contains(&s) {
            out.push(s);
        }
    }
    out
}

fn random_graph(rng: &mut Rng, n: u32, edges: u32, ties: bool) -> CsrGraph {
    let list: Vec<(NodeId, NodeId, f64)> = (0..edges)
        .map(|_| {
            let c = if ties {
                0.5 * f64::from(1 + rng.below(3))
            } else {
                0.1 + 10.0 * rng.unit()
            };
            (rng.below(n), rng.below(n), c)
        })
        .collect();
    CsrGraph::from_edges(n as usize, &list).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn grids_equal_dijkstra_per_source(seed in any::<u64>(), conn in 0usize..3, k in 1usize..10) {
        let mut rng = Rng::new(seed);
        let conn = [Conn::Four, Conn::Eight, Conn::Sixteen][conn];
        let (w, h) = (2 + rng.below(30), 2 + rng.below(30));
        // Uniform weights half the time: many ties.
        let hi = if rng.unit() < 0.5 { 1.0 } else { 8.0 };
        let grid = random_grid(&mut rng, w, h, conn, 0.25, 1.0, hi);
        let sources = distinct_sources(&mut rng, w * h, k);
        let per: Vec<Vec<f64>> = sources.iter().map(|&s| dijkstra_all(&grid, s)).collect();
        let reference: Vec<f64> = (0..grid.len())
            .map(|v| per.iter().map(|d| d[v]).fold(f64::INFINITY, f64::min))
            .collect();
        for queue in [FieldQueue::Buckets, FieldQueue::Heap] {
            let field = CostField::new().with_queue(queue).run(&grid, &sources).unwrap();
            prop_assert_eq!(field.outcome, FieldOutcome::Exhausted);
            check_field(&grid, &field, &sources, &reference, Some(&per))
                .map_err(|e| TestCaseError::fail(format!("{queue:?}: {e}")))?;
            if let Some(codes) = grid_codes(conn, w) {
                let coded = CostField::new().with_queue(queue).with_move_codes(codes.clone())
                    .run(&grid, &sources).unwrap();
                check_codes(&field, &coded, &codes).map_err(|e| TestCaseError::fail(format!("{queue:?}: {e}")))?;
            }
            // Keeping fewer arrays changes no cost (the same pops in the same order).
            for (sources_kept, parents_kept) in [(false, false), (true, false), (false, true)] {
                let lean = CostField::new().with_queue(queue).with_sources(sources_kept)
                    .with_parents(parents_kept).run(&grid, &sources).unwrap();
                prop_assert_eq!(&lean.g, &field.g);
                prop_assert_eq!((lean.settled, lean.generated), (field.settled, field.generated));
                prop_assert_eq!(lean.parent.is_empty(), !parents_kept);
                prop_assert_eq!(lean.source.is_empty(), !sources_kept);
                if parents_kept {
                    prop_assert_eq!(&lean.parent, &field.parent);
                }
                if sources_kept {
                    prop_assert_eq!(&lean.source, &field.source);
                } else if sources.len() == 1 {
                    prop_assert_eq!(lean.per_source(1), field.per_source(1));
                }
            }
        }
    }

    /// Large grids of equal weights: every straight move costs exactly `dg_min`, the buckets'
    /// width, and buckets hold hundreds of entries. Each bucket put in id order or left in the
    /// order it was filled, the costs are the same to the bit, equal the heap's (a different
    /// order altogether) to the bit and Dijkstra's; the parents, which may differ on ties, each
    /// lie on a least-cost path.
    #[test]
    fn reordered_buckets_change_no_cost(seed in any::<u64>(), conn in 0usize..3, k in 1usize..4) {
        let mut rng = Rng::new(seed);
        let conn = [Conn::Four, Conn::Eight, Conn::Sixteen][conn];
        let (w, h) = (40 + rng.below(120), 40 + rng.below(120));
        let blocked = 0.1 * rng.unit();
        let grid = random_grid(&mut rng, w, h, conn, blocked, 1.0, 1.0);
        prop_assert_eq!(grid.dg_min(), 1.0);
        let sources = distinct_sources(&mut rng, w * h, k);
        let per: Vec<Vec<f64>> = sources.iter().map(|&s| dijkstra_all(&grid, s)).collect();
        let reference: Vec<f64> = (0..grid.len())
            .map(|v| per.iter().map(|d| d[v]).fold(f64::INFINITY, f64::min))
            .collect();
        let buckets = CostField::new().with_bucket_order_from(0).run(&grid, &sources).unwrap();
        let unordered = CostField::new().with_bucket_order_from(usize::MAX).run(&grid, &sources).unwrap();
        let heap = CostField::new().with_queue(FieldQueue::Heap).run(&grid, &sources).unwrap();
        let same = |a: &Field, b: &Field| a.g.iter().zip(&b.g).all(|(x, y)| x.to_bits() == y.to_bits());
        prop_assert!(same(&buckets, &unordered) && same(&buckets, &heap));
        prop_assert_eq!(buckets.settled, unordered.settled);
        check_field(&grid, &buckets, &sources, &reference, Some(&per))
            .map_err(|e| TestCaseError::fail(format!("buckets: {e}")))?;
        // The same input gives the same parents.
        let again = CostField::new().with_bucket_order_from(0).run(&grid, &sources).unwrap();
        prop_assert_eq!(&again.parent, &buckets.parent);
    }

    #[test]
    fn graphs_equal_bellman_ford(seed in any::<u64>(), k in 1usize..8, ties in any::<bool>()) {
        let mut rng = Rng::new(seed);
        let n = 2 + rng.below(60);
        let m = n * (1 + rng.below(4));
        let graph = random_graph(&mut rng, n, m, ties);
        let sources = distinct_sources(&mut rng, n, k);
        let reference = bellman_ford(&graph, &sources);
        for queue in [FieldQueue::Buckets, FieldQueue::Heap] {
            let field = CostField::new().with_queue(queue).run(&graph, &sources).unwrap();
            check_field(&graph, &field, &sources, &reference, None)
                .map_err(|e| TestCaseError::fail(format!("{queue:?}: {e}")))?;
        }
    }

    #[test]
    fn cost_limit_settles_exactly_the_nodes_within_it(seed in any::<u64>(), k in 1usize..5) {
        let mut rng = Rng::new(seed);
        let (w, h) = (4 + rng.below(30), 4 + rng.below(30));
        let grid = random_grid(&mut rng, w, h, Conn::Eight, 0.2, 1.0, 4.0);
        let sources = distinct_sources(&mut rng, w * h, k);
        let full = bellman_ford(&grid, &sources);
        let finite: Vec<f64> = full.iter().copied().filter(|d| d.is_finite()).collect();
        let top = finite.iter().copied().fold(0.0, f64::max);
        let limit = (top * rng.unit()).max(0.01);
        for queue in [FieldQueue::Buckets, FieldQueue::Heap] {
            let field = CostField::new().with_queue(queue).with_max_cost(limit).unwrap()
                .run(&grid, &sources).unwrap();
            let lean = CostField::new().with_queue(queue).with_max_cost(limit).unwrap()
                .with_sources(false).with_parents(false).run(&grid, &sources).unwrap();
            prop_assert_eq!(&lean.g, &field.g);
            let codes = grid_codes(Conn::Eight, w).unwrap();
            let coded = CostField::new().with_queue(queue).with_max_cost(limit).unwrap()
                .with_move_codes(codes.clone()).run(&grid, &sources).unwrap();
            check_codes(&field, &coded, &codes).map_err(TestCaseError::fail)?;
            for (v, (&g, &d)) in field.g.iter().zip(&full).enumerate() {
                if d <= limit * (1.0 - TOL) {
                    prop_assert!(rel_diff(g, d) <= TOL, "{:?} node {} within the limit: {} vs {}", queue, v, g, d);
                } else if d > limit * (1.0 + TOL) {
                    prop_assert!(g.is_infinite(), "{:?} node {} beyond the limit settled at {}", queue, v, g);
                }
                prop_assert!(g <= limit || g.is_infinite(), "{:?} node {} written at {} > {}", queue, v, g, limit);
            }
        }
    }

    #[test]
    fn targets_rule_settles_every_target(seed in any::<u64>(), k in 1usize..5, t in 1usize..12) {
        let mut rng = Rng::new(seed);
        let (w, h) = (4 + rng.below(30), 4 + rng.below(30));
        let grid = random_grid(&mut rng, w, h, Conn::Eight, 0.15, 1.0, 4.0);
        let sources = distinct_sources(&mut rng, w * h, k);
        let targets = distinct_sources(&mut rng, w * h, t);
        let full = bellman_ford(&grid, &sources);
        let field = CostField::new().with_targets(&targets).run(&grid, &sources).unwrap();
        let lean = CostField::new().with_targets(&targets).with_parents(false).with_sources(false)
            .run(&grid, &sources).unwrap();
        prop_assert_eq!(&lean.g, &field.g);
        prop_assert_eq!(lean.outcome, field.outcome);
        // Nodes left open are cleared in the codes as in the parents.
        let codes = grid_codes(Conn::Eight, w).unwrap();
        let coded = CostField::new().with_targets(&targets).with_move_codes(codes.clone())
            .run(&grid, &sources).unwrap();
        check_codes(&field, &coded, &codes).map_err(TestCaseError::fail)?;
        let all_reachable = targets.iter().all(|&t| full[t as usize].is_finite());
        let expected = if all_reachable { FieldOutcome::TargetsSettled } else { FieldOutcome::Exhausted };
        prop_assert_eq!(field.outcome, expected);
        for &t in &targets {
            let (g, d) = (field.g[t as usize], full[t as usize]);
            prop_assert!((g.is_infinite() && d.is_infinite()) || rel_diff(g, d) <= TOL, "target {}: {} vs {}", t, g, d);
        }
        // Whatever was settled is exact.
        for (v, &g) in field.g.iter().enumerate() {
            if g.is_finite() {
                prop_assert!(rel_diff(g, full[v]) <= TOL, "node {}", v);
            }
        }
    }

    #[test]
    fn reversed_field_is_the_cost_to_the_source(seed in any::<u64>()) {
        let mut rng = Rng::new(seed);
        let n = 2 + rng.below(40);
        let graph = random_graph(&mut rng, n, n * 3, false);
        let b = rng.below(n);
        let rev = Backwards::of(&graph);
        let to_b = CostField::new().run(&Reversed(&rev), &[b]).unwrap();
        for u in 0..n {
            let d = dijkstra_all(&graph, u)[b as usize];
            let g = to_b.g[u as usize];
            prop_assert!((g.is_infinite() && d.is_infinite()) || rel_diff(g, d) <= TOL, "{} → {}: {} vs {}", u, b, g, d);
        }
    }
}

/// A graph with its predecessor lists, for the reverse view.
struct Backwards<'g> {
    forward: &'g CsrGraph,
    back: Vec<Vec<(NodeId, f64)>>,
}

impl<'g> Backwards<'g> {
    fn of(forward: &'g CsrGraph) -> Self {
        let mut back = vec![Vec::new(); forward.len()];
        for u in 0..forward.len() {
            #[allow(clippy::cast_possible_truncation)]
            forward.for_each_successor(u as NodeId, |v, c| back[v as usize].push((u as NodeId, c)));
        }
        Self { forward, back }
    }
}

impl Space for Backwards<'_> {
    fn len(&self) -> usize {
        self.forward.len()
    }
    fn for_each_successor<F: FnMut(NodeId, f64)>(&self, node: NodeId, visit: F) {
        self.forward.for_each_successor(node, visit);
    }
    fn heuristic(&self, _: NodeId, _: NodeId) -> f64 {
        0.0
    }
    fn dg_min(&self) -> f64 {
        self.forward.dg_min()
    }
    fn dg_max(&self) -> Option<f64> {
        self.forward.dg_max()
    }
}

impl ReverseSpace for Backwards<'_> {
    fn for_each_predecessor<F: FnMut(NodeId, f64)>(&self, node: NodeId, mut visit: F) {
        for &(u, c) in &self.back[node as usize] {
            visit(u, c);
        }
    }
}

#[test]
fn bad_sources_and_limits_are_refused() {
    let graph = CsrGraph::from_edges(3, &[(0, 1, 1.0)]).unwrap();
    assert_eq!(CostField::new().run(&graph, &[]), Err(FieldError::NoSource));
    assert_eq!(
        CostField::new().run(&graph, &[0, 3]),
        Err(FieldError::NodeOutOfRange { node: 3, len: 3 })
    );
    assert_eq!(
        CostField::new().run(&graph, &[2, 0, 2]),
        Err(FieldError::DuplicateSource {
            node: 2,
            first: 0,
            second: 2
        })
    );
    for bad in [0.0, -1.0, f64::NAN] {
        assert!(matches!(
            CostField::new().with_max_cost(bad),
            Err(FieldError::InvalidMaxCost(_))
        ));
    }
    let err = CostField::new().run(&graph, &[1, 1]).unwrap_err();
    assert_eq!(err.to_string(), "sources 1 and 2 are the same node 1");
}

#[test]
fn ring_grows_when_dg_max_is_unknown() {
    // FnSpace reports no dg_max: costs spanning 1 to 1000 must still come out right.
    let succ = |node: NodeId, visit: &mut dyn FnMut(NodeId, f64)| {
        if node < 50 {
            visit(node + 1, if node % 7 == 0 { 1000.0 } else { 1.0 });
            visit((node + 13) % 51, 3.5);
        }
    };
    let space = lstar_core::FnSpace::new(51, succ, |_, _| 0.0, 1.0);
    assert!(space.dg_max().is_none());
    let field = CostField::new().run(&space, &[0]).unwrap();
    let reference = bellman_ford(&space, &[0]);
    check_field(&space, &field, &[0], &reference, None).unwrap();
}
