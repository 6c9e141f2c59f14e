//! Changing cells of a [`TerrainSpace`] in place: new heights, new or removed obstacles. Only
//! the move masks around the changed cells are decided again.

use std::collections::HashSet;

use lstar_core::NodeId;

use super::{bit, TerrainSpace};
use crate::move_cost::MoveCost;
use crate::neighbourhood::{side_cells, Corners, Neighbourhood, OFFSETS};

/// What happens to one cell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Change {
    /// A new height, in the raster's units. NaN makes the cell nodata (an obstacle); a finite
    /// height on a nodata cell frees it. A cell blocked by an obstacle mark stays blocked.
    Height(f32),
    /// `true` blocks the cell; `false` frees it unless its height is nodata.
    Obstacle(bool),
}

/// A change at cell (`col`, `row`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CellChange {
    /// Column.
    pub col: usize,
    /// Row.
    pub row: usize,
    /// What changes.
    pub change: Change,
}

/// Why [`TerrainSpace::update_cells`] refused a set of changes. Nothing was changed then.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum UpdateError {
    /// A change names a cell outside the raster.
    #[error("change {index}: cell ({col}, {row}) is outside the {width} x {height} raster")]
    OutsideRaster {
        /// The change's position in the list (from 0).
        index: usize,
        /// Its column.
        col: usize,
        /// Its row.
        row: usize,
        /// Raster columns.
        width: usize,
        /// Raster rows.
        height: usize,
    },
    /// The cost model has a roughness term, which cell updates do not recompute.
    #[error("cell updates do not support a cost model with a roughness term")]
    Roughness,
    /// The space has a friction raster, which cell updates do not recompute (its bounds and its
    /// obstacle cells are decided when the space is built).
    #[error("cell updates do not support a space with a friction raster")]
    Friction,
}

impl<C: MoveCost> TerrainSpace<'_, C> {
    /// Applies `changes` in order and decides again the moves of the changed cells and of the
    /// cells whose moves reach them (or pass beside them), so that the space is what building it
    /// anew on the changed raster and mask gives (the same masks, costs and heuristic).
    ///
    /// Returns the nodes whose outgoing moves changed (added, removed or re-priced), sorted:
    /// what [`lstar_core::DStarLite::notify`] needs. A borrowed raster is copied on the first
    /// height change. Costs O(changes × neighbourhood²).
    ///
    /// `dg_max` only grows (to the largest cost of a move decided again), so it stays an
    /// upper bound; `dg_min` and the heuristic do not depend on heights.
    ///
    /// # Errors
    /// [`UpdateError::OutsideRaster`] for a change outside the raster,
    /// [`UpdateError::Roughness`] with a roughness term and [`UpdateError::Friction`] with a
    /// friction raster; the space is unchanged then.
    ///
    /// # Example
    /// ```
    /// use lstar_core::{LStar, Search};
    /// use lstar_terrain::{CellChange, Change, CostModel, Neighbourhood, Raster, TerrainSpace};
    ///
    /// let dem = Raster::new(3, 3, vec![0.0f32; 9]).unwrap();
    /// let mut space = TerrainSpace::new(&dem, Neighbourhood::Eight, CostModel::slope_rule()).unwrap();
    /// let (a, b) = (space.node(0, 1).unwrap(), space.node(2, 1).unwrap());
    /// assert_eq!(LStar::default().search(&space, a, b).unwrap().cost(), Some(2.0));
    /// let wall = [0, 1].map(|row| CellChange { col: 1, row, change: Change::Obstacle(true) });
    /// let changed = space.update_cells(&wall).unwrap();
    /// assert!(changed.contains(&a));
    /// // Round the wall's end without cutting its corners: down, across, up.
    /// assert_eq!(LStar::default().search(&space, a, b).unwrap().cost(), Some(4.0));
    /// ```
    pub fn update_cells(&mut self, changes: &[CellChange]) -> Result<Vec<NodeId>, UpdateError> {
        if !self.rough.is_empty() {
            return Err(UpdateError::Roughness);
        }
        if self.fric.is_on() {
            return Err(UpdateError::Friction);
        }
        let (width, height) = (self.width, self.height);
        if let Some((index, c)) = changes
            .iter()
            .enumerate()
            .find(|(_, c)| c.col >= width || c.row >= height)
        {
            return Err(UpdateError::OutsideRaster {
                index,
                col: c.col,
                row: c.row,
                width,
                height,
            });
        }
        let region = self.region(changes);
        let raised = self.apply(changes);

        let mut edited = Vec::new();
        let mut top = self.dg_max.unwrap_or(0.0);
        for &i in &region {
            let (mask, _, _) = self.decide(i);
            let old = std::mem::replace(&mut self.moves[i], mask);
            let reprices = mask != 0
                && (raised.contains(&i) || self.targets(i, mask).any(|(_, j)| raised.contains(&j)));
            if old != mask || reprices {
                // Cells are < len() < u32::MAX.
                #[allow(clippy::cast_possible_truncation)]
                edited.push(i as NodeId);
            }
            for (d, _) in self.targets(i, mask) {
                top = top.max(self.cost.cost(self.ds_row(i)[d], self.dh(i, d)));
            }
        }
        if self.dg_max.is_some() {
            self.dg_max = Some(top);
        }
        Ok(edited)
    }

    /// The cells whose moves may change: within the neighbourhood's reach of a changed cell.
    fn region(&self, changes: &[CellChange]) -> Vec<usize> {
        let reach = if self.neighbourhood == Neighbourhood::Sixteen {
            2
        } else {
            1
        };
        let mut cells = Vec::with_capacity(changes.len() * (2 * reach + 1) * (2 * reach + 1));
        for c in changes {
            for r in c.row.saturating_sub(reach)..(c.row + reach + 1).min(self.height) {
                for q in c.col.saturating_sub(reach)..(c.col + reach + 1).min(self.width) {
                    cells.push(r * self.width + q);
                }
            }
        }
        cells.sort_unstable();
        cells.dedup();
        cells
    }

    /// Writes the changes; returns the cells whose height changed.
    fn apply(&mut self, changes: &[CellChange]) -> HashSet<usize> {
        let mut raised = HashSet::new();
        for c in changes {
            let i = c.row * self.width + c.col;
            let was_free = bit(&self.free, i);
            let free = match c.change {
                Change::Height(h) => {
                    let z = &mut self.raster.to_mut().data_mut()[i];
                    let blocked_by_mark = !was_free && z.is_finite();
                    if z.to_bits() != h.to_bits() {
                        *z = h;
                        raised.insert(i);
                    }
                    h.is_finite() && !blocked_by_mark
                }
                Change::Obstacle(block) => !block && self.raster.data()[i].is_finite(),
            };
            if free {
                self.free[i >> 6] |= 1 << (i & 63);
            } else {
                self.free[i >> 6] &= !(1 << (i & 63));
            }
        }
        raised
    }

    /// The accepted-move mask of cell `i` with its candidate and forbidden counts: the rules of
    /// the space's construction, for one cell.
    pub(super) fn decide(&self, i: usize) -> (u16, u64, u64) {
        if !bit(&self.free, i) {
            return (0, 0, 0);
        }
        let (c, r) = (i % self.width, i / self.width);
        #[allow(clippy::cast_possible_wrap)]
        let (ci, ri, wi, hi) = (c as i64, r as i64, self.width as i64, self.height as i64);
        let z0 = f64::from(self.raster.data()[i]);
        let row_ds = self.ds_row(i);
        let (mut bits, mut cand, mut forb) = (0u16, 0, 0);
        for (d, &(dc, dr)) in OFFSETS[..self.neighbourhood.len()].iter().enumerate() {
            let (tc, tr) = (ci + i64::from(dc), ri + i64::from(dr));
            if tc < 0 || tr < 0 || tc >= wi || tr >= hi {
                continue;
            }
            let j = i.wrapping_add_signed(self.offsets[d]);
            if !bit(&self.free, j) || !self.passes_corners(i, d) {
                continue;
            }
            cand += 1;
            let dh = self.vs * (f64::from(self.raster.data()[j]) - z0);
            if self.model.accepts(row_ds[d], dh) && self.cost.allows(row_ds[d], dh) {
                bits |= 1 << d;
            } else {
                forb += 1;
            }
        }
        (bits, cand, forb)
    }

    fn passes_corners(&self, i: usize, d: usize) -> bool {
        let Some(sides) = side_cells(d) else {
            return true;
        };
        #[allow(clippy::cast_possible_wrap)]
        let w = self.width as isize;
        let [a, b] = sides.map(|(sc, sr)| {
            bit(
                &self.free,
                i.wrapping_add_signed(sc as isize + sr as isize * w),
            )
        });
        match self.corners {
            Corners::NoCutting => a && b,
            Corners::AllowCutting => a || b,
            Corners::Ignore => true,
        }
    }

    fn ds_row(&self, i: usize) -> &[f64] {
        let base = if self.uniform {
            0
        } else {
            (i / self.width) * 16
        };
        &self.ds[base..base + 16]
    }

    fn dh(&self, i: usize, d: usize) -> f64 {
        let z = self.raster.data();
        let j = i.wrapping_add_signed(self.offsets[d]);
        self.vs * (f64::from(z[j]) - f64::from(z[i]))
    }

    /// The (direction, cell) of each move in `mask` from cell `i`.
    fn targets(&self, i: usize, mask: u16) -> impl Iterator<Item = (usize, usize)> + '_ {
        (0..16)
            .filter(move |d| mask >> d & 1 == 1)
            .map(move |d| (d, i.wrapping_add_signed(self.offsets[d])))
    }
}
