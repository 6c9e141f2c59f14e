//! Searching over reversed edges: "the cost to reach `b` from every node" is a search from `b`
//! whose steps `v → u` cost what the move `u → v` costs.

use crate::space::{NodeId, Space};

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
}

impl<S: ReverseSpace + ?Sized> ReverseSpace for &S {
    fn for_each_predecessor<F: FnMut(NodeId, f64)>(&self, node: NodeId, visit: F) {
        (**self).for_each_predecessor(node, visit);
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
    fn heuristic(&self, _: NodeId, _: NodeId) -> f64 {
        0.0
    }
    fn dg_min(&self) -> f64 {
        self.0.dg_min()
    }
    fn dg_max(&self) -> Option<f64> {
        self.0.dg_max()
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
}
