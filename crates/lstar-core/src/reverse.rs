//! Searching over reversed edges: "the cost to reach `b` from every node" is a search from `b`
//! whose steps `v → u` cost what the move `u → v` costs.

use core::cell::Cell;

use crate::space::{counted_above, NodeId, Space};

/// A space that can also list the edges entering a node.
///
/// # Contract
/// [`for_each_predecessor`](ReverseSpace::for_each_predecessor) calls `visit(u, c)` exactly for
/// the edges `u → node` that [`Space::for_each_successor`] reports from `u`, with the same cost.
///
/// # Example
/// ```
/// use lstar_core::{CostField, NodeId, ReverseSpace, Reversed, Space};
///
/// /// 0 → 1 → 2, each edge costing its target's number.
/// struct Line;
/// impl Space for Line {
///     fn len(&self) -> usize { 3 }
///     fn for_each_successor<F: FnMut(NodeId, f64)>(&self, node: NodeId, mut visit: F) {
///         if node < 2 { visit(node + 1, f64::from(node + 1)); }
///     }
///     fn heuristic(&self, _: NodeId, _: NodeId) -> f64 { 0.0 }
///     fn dg_min(&self) -> f64 { 1.0 }
/// }
/// impl ReverseSpace for Line {
///     fn for_each_predecessor<F: FnMut(NodeId, f64)>(&self, node: NodeId, mut visit: F) {
///         if node > 0 { visit(node - 1, f64::from(node)); }
///     }
/// }
///
/// // The cost of reaching node 2 from each node.
/// let to_2 = CostField::new().run(&Reversed(&Line), &[2]).unwrap();
/// assert_eq!(to_2.g, vec![3.0, 2.0, 0.0]);
/// ```
pub trait ReverseSpace: Space {
    /// Calls `visit(predecessor, cost of predecessor → node)` for every edge entering `node`.
    fn for_each_predecessor<F: FnMut(NodeId, f64)>(&self, node: NodeId, visit: F);

    /// As [`for_each_predecessor`](ReverseSpace::for_each_predecessor), but only for the
    /// predecessors `u` with `wanted(u)`: the reverse twin of [`Space::for_each_successor_if`],
    /// which the reversed field search calls so that an edge's cost is computed only when it can
    /// improve its end. The default computes every cost and filters; override it when asking
    /// first is cheaper. `wanted` is asked at most once per edge.
    #[inline]
    fn for_each_predecessor_if<W, F>(&self, node: NodeId, mut wanted: W, mut visit: F)
    where
        W: FnMut(NodeId) -> bool,
        F: FnMut(NodeId, f64),
    {
        self.for_each_predecessor(node, |prev, cost| {
            if wanted(prev) {
                visit(prev, cost);
            }
        });
    }

    /// The reverse twin of [`Space::for_each_successor_above`]: `visit(predecessor, cost)` for
    /// the edges entering `node` whose predecessor's entry of `costs` is above `bar`; returns
    /// how many predecessors were tested. The default asks
    /// [`for_each_predecessor_if`](ReverseSpace::for_each_predecessor_if).
    #[inline]
    fn for_each_predecessor_above<F: FnMut(NodeId, f64)>(
        &self,
        node: NodeId,
        costs: &[Cell<f64>],
        bar: f64,
        visit: F,
    ) -> u32 {
        let mut tested = 0;
        self.for_each_predecessor_if(node, counted_above(&mut tested, costs, bar), visit);
        tested
    }
}

impl<S: ReverseSpace + ?Sized> ReverseSpace for &S {
    fn for_each_predecessor<F: FnMut(NodeId, f64)>(&self, node: NodeId, visit: F) {
        (**self).for_each_predecessor(node, visit);
    }
    #[inline]
    fn for_each_predecessor_if<W, F>(&self, node: NodeId, wanted: W, visit: F)
    where
        W: FnMut(NodeId) -> bool,
        F: FnMut(NodeId, f64),
    {
        (**self).for_each_predecessor_if(node, wanted, visit);
    }
    #[inline]
    fn for_each_predecessor_above<F: FnMut(NodeId, f64)>(
        &self,
        node: NodeId,
        costs: &[Cell<f64>],
        bar: f64,
        visit: F,
    ) -> u32 {
        (**self).for_each_predecessor_above(node, costs, bar, visit)
    }
}

/// The reversed view of a space: its successors are the predecessors of the original, with the
/// original costs. Its heuristic is zero (the field searches need none).
#[derive(Clone, Copy, Debug)]
pub struct Reversed<S>(pub S);

impl<S: ReverseSpace> Space for Reversed<S> {
    fn len(&self) -> usize {
        self.0.len()
    }
    #[inline]
    fn for_each_successor<F: FnMut(NodeId, f64)>(&self, node: NodeId, visit: F) {
        self.0.for_each_predecessor(node, visit);
    }
    #[inline]
    fn for_each_successor_if<W, F>(&self, node: NodeId, wanted: W, visit: F)
    where
        W: FnMut(NodeId) -> bool,
        F: FnMut(NodeId, f64),
    {
        self.0.for_each_predecessor_if(node, wanted, visit);
    }
    #[inline]
    fn for_each_successor_above<F: FnMut(NodeId, f64)>(
        &self,
        node: NodeId,
        costs: &[Cell<f64>],
        bar: f64,
        visit: F,
    ) -> u32 {
        self.0.for_each_predecessor_above(node, costs, bar, visit)
    }
    /// The original space's hint: for a neighbourhood closed under reversal (every grid here),
    /// the cells a node's predecessors lie in are those its successors lie in.
    #[inline]
    fn prefetch_successors<F: FnMut(NodeId)>(&self, node: NodeId, touch: F) {
        self.0.prefetch_successors(node, touch);
    }
    fn heuristic(&self, _: NodeId, _: NodeId) -> f64 {
        0.0
    }
    fn dg_min(&self) -> f64 {
        self.0.dg_min()
    }
    fn dg_max(&self) -> Option<f64> {
        self.0.dg_max()
    }
    /// A predecessor is as far in ids as the move into the node.
    fn id_reach(&self) -> Option<usize> {
        self.0.id_reach()
    }
}

impl<S: Space> ReverseSpace for Reversed<S>
where
    Reversed<S>: Space,
    S: ReverseSpace,
{
    fn for_each_predecessor<F: FnMut(NodeId, f64)>(&self, node: NodeId, visit: F) {
        self.0.for_each_successor(node, visit);
    }
    fn for_each_predecessor_if<W, F>(&self, node: NodeId, wanted: W, visit: F)
    where
        W: FnMut(NodeId) -> bool,
        F: FnMut(NodeId, f64),
    {
        self.0.for_each_successor_if(node, wanted, visit);
    }
    fn for_each_predecessor_above<F: FnMut(NodeId, f64)>(
        &self,
        node: NodeId,
        costs: &[Cell<f64>],
        bar: f64,
        visit: F,
    ) -> u32 {
        self.0.for_each_successor_above(node, costs, bar, visit)
    }
}
