//! The graph abstraction every search runs on.

/// A node id: a dense index in `0..space.len()`.
pub type NodeId = u32;

/// A graph with dense node ids, non-negative edge costs and a heuristic.
///
/// The searches keep their state in flat arrays indexed by [`NodeId`], so ids must be dense in
/// `0..len()` and `len()` must stay below `u32::MAX`.
///
/// # Contract
/// - Every edge cost reported by [`for_each_successor`](Space::for_each_successor) is finite and
///   at least [`dg_min`](Space::dg_min).
/// - [`heuristic`](Space::heuristic) is *admissible* (never above the true remaining cost) and
///   *consistent*: `h(u) ≤ c(u, v) + h(v)` for every edge, and `h(goal) = 0`.
///
/// L\* relies on both for exactness; A\* relies on them for optimality without re-expansions.
/// Dijkstra ignores the heuristic.
///
/// # Example
/// A path graph `0 → 1 → 2 → … → n−1` where every edge costs 1:
/// ```
/// use lstar_core::{NodeId, Space};
///
/// struct Line(u32);
/// impl Space for Line {
///     fn len(&self) -> usize { self.0 as usize }
///     fn for_each_successor<F: FnMut(NodeId, f64)>(&self, node: NodeId, mut visit: F) {
///         if node + 1 < self.0 { visit(node + 1, 1.0); }
///     }
///     fn heuristic(&self, node: NodeId, goal: NodeId) -> f64 {
///         f64::from(goal.saturating_sub(node))
///     }
///     fn dg_min(&self) -> f64 { 1.0 }
/// }
///
/// let found = lstar_core::LStar::default().search(&Line(10), 0, 9).unwrap();
/// assert_eq!(found.cost(), Some(9.0));
/// ```
pub trait Space {
    /// Number of nodes. Node ids are `0..len()`.
    fn len(&self) -> usize;

    /// Whether the space has no node.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Calls `visit(successor, edge_cost)` once for every edge leaving `node`.
    ///
    /// Push-style, so that an implementation allocates nothing per expansion.
    fn for_each_successor<F: FnMut(NodeId, f64)>(&self, node: NodeId, visit: F);

    /// An admissible, consistent estimate of the cost from `node` to `goal`. Zero is always valid.
    fn heuristic(&self, node: NodeId, goal: NodeId) -> f64;

    /// The smallest cost any edge can have; must be `> 0` for L\*.
    fn dg_min(&self) -> f64;

    /// An upper bound on edge costs, if known. L\* uses it to size its bucket ring up front; without
    /// it the ring grows on demand.
    fn dg_max(&self) -> Option<f64> {
        None
    }
}

impl<S: Space + ?Sized> Space for &S {
    fn len(&self) -> usize {
        (**self).len()
    }
    fn for_each_successor<F: FnMut(NodeId, f64)>(&self, node: NodeId, visit: F) {
        (**self).for_each_successor(node, visit);
    }
    fn heuristic(&self, node: NodeId, goal: NodeId) -> f64 {
        (**self).heuristic(node, goal)
    }
    fn dg_min(&self) -> f64 {
        (**self).dg_min()
    }
    fn dg_max(&self) -> Option<f64> {
        (**self).dg_max()
    }
}
