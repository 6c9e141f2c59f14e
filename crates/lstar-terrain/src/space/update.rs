//! Changing cells of a [`TerrainSpace`] in place: new heights, new or removed obstacles, new
//! friction values. Only the move masks around the changed cells are decided again.

use std::collections::HashSet;

use lstar_core::NodeId;

use super::{bit, Grid, TerrainSpace};
use crate::move_cost::MoveCost;
use crate::neighbourhood::{side_cells, Corners, Neighbourhood, OFFSETS};

/// What happens to one cell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Change {
    /// A new height, in the raster's units. NaN makes the cell nodata (an obstacle); a finite
    /// height on a nodata cell frees it. A cell blocked by an obstacle mark stays blocked.
    Height(f32),
    /// `true` blocks the cell; `false` frees it unless its height (or friction) is nodata.
    Obstacle(bool),
    /// A new friction value (a space built with a friction raster only), applied as at build:
    /// a move uses the mean of its two cells. NaN makes the cell an obstacle; a value on a NaN
    /// cell frees it unless its height is nodata or it carries an obstacle mark. To multiply,
    /// the value must be `> 0`; r.walk's additive term takes `≥ 0`.
    Friction(f32),
}

fn set_bit(bits: &mut [u64], i: usize, on: bool) {
    if on {
        bits[i >> 6] |= 1 << (i & 63);
    } else {
        bits[i >> 6] &= !(1 << (i & 63));
    }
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
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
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
    /// A friction change on a space built without a friction raster.
    #[error("change {index}: a friction change needs a space built with a friction raster")]
    NoFriction {
        /// The change's position in the list (from 0).
        index: usize,
    },
    /// A friction value the space's friction mode does not take.
    #[error("change {index}: friction {value} at cell ({col}, {row}) is not {expected}")]
    BadFriction {
        /// The change's position in the list (from 0).
        index: usize,
        /// Its column.
        col: usize,
        /// Its row.
        row: usize,
        /// The value.
        value: f32,
        /// What the mode takes.
        expected: &'static str,
    },
}

/// The obstacle mask as bits, kept for a space with a friction raster only: there a blocked
/// cell of finite height may be blocked by its friction, by its mark or by both, and a friction
/// change must know which. Without friction a blocked cell of finite height has a mark.
pub(super) fn marks_of(
    mask: Option<&crate::raster::Raster<bool>>,
    friction: bool,
    cells: usize,
) -> Vec<u64> {
    if !friction {
        return Vec::new();
    }
    let mut marks = vec![0u64; cells.div_ceil(64)];
    if let Some(mask) = mask {
        for (i, _) in mask.data().iter().enumerate().filter(|(_, &m)| m) {
            marks[i >> 6] |= 1 << (i & 63);
        }
    }
    marks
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
    /// upper bound; `dg_min` and the heuristic do not depend on heights. With a friction raster
    /// that multiplies, they depend on the least friction of a free cell: when a change brings
    /// a free cell below the least one they assumed, they are computed again for it (see
    /// [`TerrainSpace::lower_bound_factor`]); they are not raised when friction rises, so they
    /// stay bounds but may be weaker than a space built anew would have.
    ///
    /// # Errors
    /// [`UpdateError::OutsideRaster`] for a change outside the raster,
    /// [`UpdateError::Roughness`] with a roughness term, [`UpdateError::NoFriction`] and
    /// [`UpdateError::BadFriction`] for a friction change the space cannot take; the space is
    /// unchanged then.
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
        self.validate(changes)?;
        let region = self.region(changes);
        let new_costs = self.apply(changes);

        let mut edited = Vec::new();
        let mut top = self.dg_max.unwrap_or(0.0);
        for &i in &region {
            let (mask, _, _) = self.decide(i);
            let old = std::mem::replace(&mut self.moves[i], mask);
            let reprices = mask != 0
                && (new_costs.contains(&i)
                    || self.targets(i, mask).any(|(_, j)| new_costs.contains(&j)));
            if old != mask || reprices {
                // Cells are < len() < u32::MAX.
                #[allow(clippy::cast_possible_truncation)]
                edited.push(i as NodeId);
            }
            for (d, j) in self.targets(i, mask) {
                top = top.max(self.cost_of(i, d, j));
            }
        }
        if self.dg_max.is_some() {
            self.dg_max = Some(top);
        }
        self.lower_bounds_for(changes);
        Ok(edited)
    }

    /// The factor on the lower bounds (heuristic, `dg_min`) for friction: the least friction of
    /// a free cell they assume, with a friction raster that multiplies; 1 otherwise. A change
    /// that lowers it changes the heuristic, which an incremental search must start over for.
    #[must_use]
    pub fn lower_bound_factor(&self) -> f64 {
        self.fric_min
    }

    /// Refuses changes outside the raster and friction changes the space cannot take.
    fn validate(&self, changes: &[CellChange]) -> Result<(), UpdateError> {
        let (width, height) = (self.width, self.height);
        for (index, c) in changes.iter().enumerate() {
            let (col, row) = (c.col, c.row);
            if col >= width || row >= height {
                return Err(UpdateError::OutsideRaster {
                    index,
                    col,
                    row,
                    width,
                    height,
                });
            }
            if let Change::Friction(value) = c.change {
                if !self.fric.is_on() {
                    return Err(UpdateError::NoFriction { index });
                }
                if let Err(expected) = self.fric.check(value) {
                    return Err(UpdateError::BadFriction {
                        index,
                        col,
                        row,
                        value,
                        expected,
                    });
                }
            }
        }
        Ok(())
    }

    /// Lowers the bounds when a changed cell is now free with less friction than they assume.
    fn lower_bounds_for(&mut self, changes: &[CellChange]) {
        if !self.fric.multiplies() {
            return;
        }
        let least = changes
            .iter()
            .map(|c| c.row * self.width + c.col)
            .filter(|&i| bit(&self.free, i))
            .map(|i| f64::from(self.fric.values[i]))
            .fold(self.fric_min, f64::min);
        if least < self.fric_min {
            self.set_fric_min(least);
        }
    }

    /// The heuristic, `dg_min` and the height-free scale for the least friction `m`, by the
    /// formulas of the constructor (no roughness term here), so that the bits are those of a
    /// space built anew with that least friction.
    fn set_fric_min(&mut self, m: f64) {
        let grid = Grid {
            width: self.width,
            height: self.height,
            z: self.raster.data(),
            // The heuristic reads the lengths only.
            free: &[],
            ds: &self.ds,
            uniform: self.uniform,
            offsets: self.offsets,
        };
        let (heuristic, shortest) = grid.heuristic(self.neighbourhood);
        let per_metre = self.cost.min_cost_per_metre(self.limit);
        self.heuristic = if self.climb_in_heuristic {
            heuristic
        } else {
            heuristic.scaled(per_metre * m)
        };
        self.dg_min = if shortest.is_finite() {
            shortest * per_metre * m
        } else {
            1.0
        };
        self.flat_scale = if self.climb_in_heuristic {
            per_metre * m
        } else {
            1.0
        };
        self.fric_min = m;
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

    /// Writes the changes; returns the cells whose height or friction changed (whose moves are
    /// re-priced).
    fn apply(&mut self, changes: &[CellChange]) -> HashSet<usize> {
        let mut repriced = HashSet::new();
        for c in changes {
            let i = c.row * self.width + c.col;
            let was_free = bit(&self.free, i);
            let z_old = self.raster.data()[i];
            // Without friction, a blocked cell of finite height is blocked by a mark.
            let mut marked = if self.marks.is_empty() {
                !was_free && z_old.is_finite()
            } else {
                bit(&self.marks, i)
            };
            match c.change {
                Change::Height(h) => {
                    if z_old.to_bits() != h.to_bits() {
                        self.raster.to_mut().data_mut()[i] = h;
                        repriced.insert(i);
                    }
                    // A nodata cell given a height loses its mark.
                    marked &= z_old.is_finite();
                }
                Change::Obstacle(block) => marked = block,
                Change::Friction(f) => {
                    if self.fric.values[i].to_bits() != f.to_bits() {
                        self.fric.values[i] = f;
                        repriced.insert(i);
                    }
                }
            }
            if !self.marks.is_empty() {
                set_bit(&mut self.marks, i, marked);
            }
            let free = self.raster.data()[i].is_finite() && !marked && self.fric.free(i);
            set_bit(&mut self.free, i, free);
        }
        repriced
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

    /// The (direction, cell) of each move in `mask` from cell `i`.
    fn targets(&self, i: usize, mask: u16) -> impl Iterator<Item = (usize, usize)> + '_ {
        (0..16)
            .filter(move |d| mask >> d & 1 == 1)
            .map(move |d| (d, i.wrapping_add_signed(self.offsets[d])))
    }
}
