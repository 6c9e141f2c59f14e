//! The edges entering a cell, for searches over reversed moves ("the cost to reach B from every
//! cell" under direction-dependent costs such as climbing against descending).

use std::cell::Cell;

use lstar_core::{NodeId, ReverseSpace};

use super::{bits_of, neighbour_offsets, neighbour_reach, TerrainSpace};
use crate::move_cost::MoveCost;
use crate::neighbourhood::Neighbourhood;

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
    /// predecessors it cannot improve, most of them).
    #[inline]
    fn for_each_predecessor_if<W, F>(&self, node: NodeId, wanted: W, visit: F)
    where
        W: FnMut(NodeId) -> bool,
        F: FnMut(NodeId, f64),
    {
        let entering = self.entering(node);
        self.visit_entering(node, entering, wanted, visit);
    }

    /// The predecessors' costs are compared with `bar` all at once, without a branch, unless
    /// the neighbourhood of `node` reaches beyond the ids of `costs` (the first and last rows).
    #[inline]
    fn for_each_predecessor_above<F: FnMut(NodeId, f64)>(
        &self,
        node: NodeId,
        costs: &[Cell<f64>],
        bar: f64,
        visit: F,
    ) -> u32 {
        let i = node as usize;
        let above = self.neighbours_above::<true>(costs, i, bar);
        let entering = self.entering(node);
        self.visit_entering(node, entering & above, |_| true, visit);
        super::moves_in(entering)
    }
}

impl<C: MoveCost> TerrainSpace<'_, C> {
    /// Bit `d` set: the move `d` of the cell `node − offset(d)` is accepted (so that cell is
    /// inside the raster, and the move lands on `node`).
    #[allow(clippy::inline_always)] // the hot loop of the reversed cost field
    #[inline(always)]
    fn entering(&self, node: NodeId) -> u32 {
        let i = node as usize;
        match self.neighbourhood {
            Neighbourhood::Four => self.entering_k::<4>(i),
            Neighbourhood::Eight => self.entering_k::<8>(i),
            Neighbourhood::Sixteen => self.entering_k::<16>(i),
        }
    }

    /// [`entering`](Self::entering) for the `K` moves of the neighbourhood, without a branch.
    #[allow(clippy::inline_always)] // the hot loop of the reversed cost field
    #[inline(always)]
    fn entering_k<const K: usize>(&self, i: usize) -> u32 {
        let offsets = neighbour_offsets::<K, true>(self.width);
        let moves = &self.moves;
        // Bit `d` of the cell the move `d` would come from.
        let enters = |d: usize, mask: u16| mask >> d & 1 == 1;
        let reach = neighbour_reach::<K>(self.width);
        if i < reach || i + reach >= moves.len() {
            // The first and last rows: beyond the raster, where a wrapped id lands too, no move.
            return bits_of(
                offsets,
                |d, u| enters(d, moves.get(u).copied().unwrap_or(0)),
                i,
            );
        }
        // SAFETY: `|offset| ≤ reach` for the first K moves (`neighbour_reach`) and
        // `reach ≤ i < len − reach`, so every `u` is inside the move masks.
        bits_of(
            offsets,
            |d, u| enters(d, *unsafe { moves.get_unchecked(u) }),
            i,
        )
    }

    /// Prices and visits the moves `d` of `entering` into `node` whose first cell `wanted`
    /// accepts, in direction order. What every move into `node` shares (its height, the cost
    /// function's linear weights, the roughness of the cell entered) is read once; each cost
    /// takes the operations of [`TerrainSpace::move_cost`], so the same bits.
    #[allow(clippy::inline_always)] // the hot loop of the reversed cost field
    #[inline(always)]
    fn visit_entering<W, F>(&self, node: NodeId, mut entering: u32, mut wanted: W, mut visit: F)
    where
        W: FnMut(NodeId) -> bool,
        F: FnMut(NodeId, f64),
    {
        let v = node as usize;
        let z = self.raster.data();
        // No move enters a cell beyond the raster.
        let Some(&zv) = z.get(v) else {
            return;
        };
        debug_assert_eq!(self.moves.len(), z.len(), "one move mask per height");
        let zv = f64::from(zv);
        let weights = self.cost.linear_weights().map(|(up, down)| [-down, up]);
        // The roughness term of the cell entered, the same for every move into it.
        let rough = self.rough.get(v).map(|&r| 1.0 + self.k * f64::from(r));
        let fric = self.fric.is_on();
        while entering != 0 {
            let d = entering.trailing_zeros() as usize & 15;
            entering &= entering - 1;
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            let prev = node.wrapping_sub(self.offsets[d] as NodeId);
            if !wanted(prev) {
                continue;
            }
            let u = prev as usize;
            // Bit `d` of `entering` says that the move `d` of `u` is accepted, so `u` is inside
            // the raster (one height per move mask).
            let zu = f64::from(z[u]);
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
