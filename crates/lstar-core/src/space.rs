//! The graph abstraction every search runs on.

use core::cell::Cell;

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

    /// Calls `visit(successor, edge_cost)` for the edges leaving `node` whose successor
    /// `wanted` accepts, with the costs [`for_each_successor`](Space::for_each_successor)
    /// reports. `wanted` is asked first, so a search that turns most successors down (the
    /// settled ones) can be spared their costs; the default computes every cost, then asks.
    ///
    /// # Example
    /// ```
    /// use lstar_core::{CsrGraph, Space};
    ///
    /// let graph = CsrGraph::from_edges(3, &[(0, 1, 1.0), (0, 2, 2.0)]).unwrap();
    /// let mut seen = Vec::new();
    /// graph.for_each_successor_if(0, |next| next != 1, |next, cost| seen.push((next, cost)));
    /// assert_eq!(seen, vec![(2, 2.0)]);
    /// ```
    #[inline]
    fn for_each_successor_if<W, F>(&self, node: NodeId, mut wanted: W, mut visit: F)
    where
        W: FnMut(NodeId) -> bool,
        F: FnMut(NodeId, f64),
    {
        self.for_each_successor(node, |next, cost| {
            if wanted(next) {
                visit(next, cost);
            }
        });
    }

    /// Calls `visit(successor, edge_cost)` for the edges leaving `node` whose successor's entry
    /// of `costs` is above `bar` (an id beyond `costs` is not), with the costs
    /// [`for_each_successor`](Space::for_each_successor) reports, and returns how many
    /// successors were tested: the cost field's loop, which skips every successor it cannot
    /// improve. `visit` may lower the entries of `costs` it is called for.
    ///
    /// The default asks [`for_each_successor_if`](Space::for_each_successor_if) one successor
    /// at a time. Override it when the test is cheaper for all successors at once (a grid reads
    /// its neighbours' costs without a branch); the calls of `visit` must stay the same, in the
    /// same order.
    ///
    /// # Example
    /// ```
    /// use std::cell::Cell;
    /// use lstar_core::{CsrGraph, Space};
    ///
    /// let graph = CsrGraph::from_edges(3, &[(0, 1, 1.0), (0, 2, 2.0)]).unwrap();
    /// let mut costs = [0.0, 0.5, f64::INFINITY];
    /// let costs = Cell::from_mut(&mut costs[..]).as_slice_of_cells();
    /// let mut seen = Vec::new();
    /// let tested = graph.for_each_successor_above(0, costs, 1.0, |next, cost| seen.push((next, cost)));
    /// assert_eq!((tested, seen), (2, vec![(2, 2.0)])); // node 1's 0.5 is not above 1
    /// ```
    #[inline]
    fn for_each_successor_above<F: FnMut(NodeId, f64)>(
        &self,
        node: NodeId,
        costs: &[Cell<f64>],
        bar: f64,
        visit: F,
    ) -> u32 {
        let mut tested = 0;
        self.for_each_successor_if(node, counted_above(&mut tested, costs, bar), visit);
        tested
    }

    /// An admissible, consistent estimate of the cost from `node` to `goal`. Zero is always valid.
    fn heuristic(&self, node: NodeId, goal: NodeId) -> f64;

    /// The heuristic towards one fixed `goal`, as a function of the node: what the searches call,
    /// once per improved successor.
    ///
    /// The default calls [`heuristic`](Space::heuristic). Override it when part of the work
    /// depends on the goal alone (its coordinates, its height), so that it is done once per search
    /// instead of once per call. The function must return exactly (to the bit) what
    /// `heuristic(node, goal)` returns, so that every entry point of the crate finds the same
    /// paths.
    ///
    /// # Example
    /// ```
    /// use lstar_core::{NodeId, Space};
    ///
    /// /// A row of cells; the goal's column is looked up once per search.
    /// struct Row { cols: Vec<f64> }
    /// impl Space for Row {
    ///     fn len(&self) -> usize { self.cols.len() }
    ///     fn for_each_successor<F: FnMut(NodeId, f64)>(&self, node: NodeId, mut visit: F) {
    ///         if (node as usize) + 1 < self.cols.len() { visit(node + 1, 1.0); }
    ///     }
    ///     fn heuristic(&self, node: NodeId, goal: NodeId) -> f64 {
    ///         (self.cols[goal as usize] - self.cols[node as usize]).abs()
    ///     }
    ///     fn heuristic_to(&self, goal: NodeId) -> impl Fn(NodeId) -> f64 + '_ {
    ///         let x = self.cols[goal as usize];
    ///         move |node| (x - self.cols[node as usize]).abs()
    ///     }
    ///     fn dg_min(&self) -> f64 { 1.0 }
    /// }
    ///
    /// let row = Row { cols: (0..10).map(f64::from).collect() };
    /// assert_eq!(row.heuristic_to(9)(2), row.heuristic(2, 9));
    /// let found = lstar_core::LStar::default().search(&row, 0, 9).unwrap();
    /// assert_eq!(found.cost(), Some(9.0));
    /// ```
    fn heuristic_to(&self, goal: NodeId) -> impl Fn(NodeId) -> f64 + '_ {
        move |node| self.heuristic(node, goal)
    }

    /// Called by the searches one expansion ahead of expanding `node`: start fetching whatever
    /// [`for_each_successor`](Space::for_each_successor) will read for `node` (with
    /// [`mem::prefetch`](crate::mem::prefetch)), and call `touch` with the ids its successors
    /// will probably have, so that the search prefetches its own state for them. Only a hint:
    /// the ids may be wrong or out of range, and the default does nothing.
    ///
    /// On large maps a best-first search jumps along a long frontier, and waiting for memory
    /// dominates its time; this hook lets that wait overlap the previous expansion.
    ///
    /// # Example
    /// ```
    /// use lstar_core::{mem, NodeId, Space};
    ///
    /// /// A ring of `n` nodes, each joined to the next.
    /// struct Ring { cost: Vec<f64> }
    /// impl Space for Ring {
    ///     fn len(&self) -> usize { self.cost.len() }
    ///     fn for_each_successor<F: FnMut(NodeId, f64)>(&self, node: NodeId, mut visit: F) {
    ///         let next = (node as usize + 1) % self.cost.len();
    ///         visit(next as NodeId, self.cost[node as usize]);
    ///     }
    ///     fn prefetch_successors<F: FnMut(NodeId)>(&self, node: NodeId, mut touch: F) {
    ///         mem::prefetch(&self.cost, node as usize);
    ///         touch((node as usize + 1) as NodeId); // may be out of range: only a hint
    ///     }
    ///     fn heuristic(&self, _: NodeId, _: NodeId) -> f64 { 0.0 }
    ///     fn dg_min(&self) -> f64 { 1.0 }
    /// }
    ///
    /// let ring = Ring { cost: vec![1.0; 8] };
    /// assert_eq!(lstar_core::LStar::default().search(&ring, 0, 7).unwrap().cost(), Some(7.0));
    /// ```
    #[inline]
    fn prefetch_successors<F: FnMut(NodeId)>(&self, node: NodeId, touch: F) {
        let _ = (node, touch);
    }

    /// The smallest cost any edge can have; must be `> 0` for L\*.
    fn dg_min(&self) -> f64;

    /// An upper bound on edge costs, if known. L\* uses it to size its bucket ring up front; without
    /// it the ring grows on demand.
    fn dg_max(&self) -> Option<f64> {
        None
    }

    /// The largest `|next − node|` of any move, if the ids are laid out so that it is bounded
    /// (a raster's neighbourhood: about one row). The cost field uses it to sweep a large
    /// frontier in bands of ids several buckets at once; `None` (the default, for general graphs)
    /// keeps its plain bucket loop.
    fn id_reach(&self) -> Option<usize> {
        None
    }
}

/// The test of [`Space::for_each_successor_above`]'s default (and its reverse twin's), one node
/// at a time: whether the node's entry of `costs` is above `bar`, counted in `tested`.
#[inline]
pub(crate) fn counted_above<'a>(
    tested: &'a mut u32,
    costs: &'a [Cell<f64>],
    bar: f64,
) -> impl FnMut(NodeId) -> bool + 'a {
    move |node| {
        *tested += 1;
        costs.get(node as usize).is_some_and(|g| bar < g.get())
    }
}

impl<S: Space + ?Sized> Space for &S {
    fn len(&self) -> usize {
        (**self).len()
    }
    fn for_each_successor<F: FnMut(NodeId, f64)>(&self, node: NodeId, visit: F) {
        (**self).for_each_successor(node, visit);
    }
    fn for_each_successor_if<W, F>(&self, node: NodeId, wanted: W, visit: F)
    where
        W: FnMut(NodeId) -> bool,
        F: FnMut(NodeId, f64),
    {
        (**self).for_each_successor_if(node, wanted, visit);
    }
    #[inline]
    fn for_each_successor_above<F: FnMut(NodeId, f64)>(
        &self,
        node: NodeId,
        costs: &[Cell<f64>],
        bar: f64,
        visit: F,
    ) -> u32 {
        (**self).for_each_successor_above(node, costs, bar, visit)
    }
    fn heuristic(&self, node: NodeId, goal: NodeId) -> f64 {
        (**self).heuristic(node, goal)
    }
    fn heuristic_to(&self, goal: NodeId) -> impl Fn(NodeId) -> f64 + '_ {
        (**self).heuristic_to(goal)
    }
    #[inline]
    fn prefetch_successors<F: FnMut(NodeId)>(&self, node: NodeId, touch: F) {
        (**self).prefetch_successors(node, touch);
    }
    fn dg_min(&self) -> f64 {
        (**self).dg_min()
    }
    fn dg_max(&self) -> Option<f64> {
        (**self).dg_max()
    }
    fn id_reach(&self) -> Option<usize> {
        (**self).id_reach()
    }
}
