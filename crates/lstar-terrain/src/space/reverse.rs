//! The edges entering a cell, for searches over reversed moves ("the cost to reach B from every
//! cell" under direction-dependent costs such as climbing against descending).

use lstar_core::{NodeId, ReverseSpace};

use super::TerrainSpace;
use crate::move_cost::MoveCost;

impl<C: MoveCost> ReverseSpace for TerrainSpace<'_, C> {
    /// Every accepted move `u → node`, with the cost [`TerrainSpace::move_cost`] gives it (the
    /// same bits as the forward expansion of `u`; the direction is known, so it is not searched
    /// for).
    ///
    /// # Example
    /// ```
    /// use lstar_core::{CostField, LStar, Reversed};
    /// use lstar_terrain::{CostModel, Neighbourhood, Raster, TerrainSpace};
    ///
    /// // A slope: climbing costs twice its height, descending half.
    /// let dem = Raster::new(3, 1, vec![0.0f32, 0.5, 1.0]).unwrap();
    /// let model = CostModel::slope_rule().with_up_weight(2.0).unwrap().with_down_weight(0.5).unwrap();
    /// let space = TerrainSpace::new(&dem, Neighbourhood::Eight, model).unwrap();
    /// let top = space.node(2, 0).unwrap();
    /// let to_top = CostField::new().run(&Reversed(&space), &[top]).unwrap();
    /// let up = LStar::default().search(&space, space.node(0, 0).unwrap(), top).unwrap();
    /// assert_eq!(to_top.g[0], up.cost().unwrap()); // 2 + 2·1
    /// assert_eq!(to_top.g[0], 4.0);
    /// ```
    #[inline]
    fn for_each_predecessor<F: FnMut(NodeId, f64)>(&self, node: NodeId, visit: F) {
        self.for_each_predecessor_if(node, |_| true, visit);
    }

    /// Asks `wanted` before the move's cost is computed (the reversed field search skips the
    /// predecessors it cannot improve, most of them). What every move into `node` shares (its
    /// height, the cost function's linear weights, the roughness of the cell entered) is read
    /// once; each cost takes the operations of [`TerrainSpace::move_cost`], so the same bits.
    #[inline]
    fn for_each_predecessor_if<W, F>(&self, node: NodeId, mut wanted: W, mut visit: F)
    where
        W: FnMut(NodeId) -> bool,
        F: FnMut(NodeId, f64),
    {
        let v = node as usize;
        let len = self.moves.len();
        let z = self.raster.data();
        // No move enters a cell beyond the raster.
        let Some(&zv) = z.get(v) else {
            return;
        };
        debug_assert_eq!(len, z.len(), "one move mask per height");
        let zv = f64::from(zv);
        let weights = self.cost.linear_weights().map(|(up, down)| [-down, up]);
        // The roughness term of the cell entered, the same for every move into it.
        let rough = self.rough.get(v).map(|&r| 1.0 + self.k * f64::from(r));
        let fric = self.fric.is_on();
        for d in 0..self.neighbourhood.len() {
            // In 32 bits, as the forward expansion: ids are below u32::MAX, so `prev` and the
            // index `u` are one register with no truncation between them.
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            let prev = node.wrapping_sub(self.offsets[d] as NodeId);
            let u = prev as usize;
            // Bit `d` of `u` set means the move `d` from `u` stays inside the raster and lands
            // on `u + offset`, which is `node`; a wrapped `u` beyond the raster fails `u < len`.
            if u < len && self.moves[u] >> d & 1 == 1 && wanted(prev) {
                // SAFETY: `u < len == z.len()` (one move mask per height, fixed at construction).
                let zu = f64::from(unsafe { *z.get_unchecked(u) });
                let dh = self.vs * (zv - zu);
                let ds = self.ds_of(prev, d);
                let mut cost = match weights {
                    Some(w) => ds + w[usize::from(dh >= 0.0)] * dh,
                    None => self.cost.cost(ds, dh),
                };
                if let Some(factor) = rough {
                    cost *= factor;
                }
                if fric {
                    cost = self.fric.apply(cost, ds, u, v);
                }
                debug_assert_eq!(cost.to_bits(), self.cost_of(u, d, v).to_bits());
                visit(prev, cost);
            }
        }
    }
}
