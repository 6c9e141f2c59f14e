//! The terrain as D\* Lite sees it: the same moves, and a heuristic that reads no height.
//!
//! D\* Lite keeps the keys it queued under earlier heuristics and corrects them only for start
//! moves (`km`). A heuristic with a climb term (the slope model with an uphill weight, every
//! function whose lower bound uses `dz`) changes when a height does, and the kept keys stop
//! being lower bounds: a replan can then stop before it reaches the optimum. The planar bound
//! is weaker but holds for every height the cells may take.

use lstar_core::{NodeId, ReverseSpace, Space};

use crate::move_cost::MoveCost;
use crate::space::TerrainSpace;

/// A borrowed [`TerrainSpace`] whose heuristic is [`TerrainSpace::height_free_heuristic`].
pub(super) struct HeightFree<'s, 'a, C: MoveCost>(pub(super) &'s TerrainSpace<'a, C>);

impl<C: MoveCost> Space for HeightFree<'_, '_, C> {
    fn len(&self) -> usize {
        self.0.len()
    }

    fn for_each_successor<F: FnMut(NodeId, f64)>(&self, node: NodeId, visit: F) {
        self.0.for_each_successor(node, visit);
    }

    fn heuristic(&self, node: NodeId, goal: NodeId) -> f64 {
        self.0.height_free_heuristic(node, goal)
    }

    fn dg_min(&self) -> f64 {
        self.0.dg_min()
    }

    fn dg_max(&self) -> Option<f64> {
        self.0.dg_max()
    }
}

impl<C: MoveCost> ReverseSpace for HeightFree<'_, '_, C> {
    fn for_each_predecessor<F: FnMut(NodeId, f64)>(&self, node: NodeId, visit: F) {
        self.0.for_each_predecessor(node, visit);
    }
}
