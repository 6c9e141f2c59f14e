//! Whole-terrain summaries: reachability and the share of forbidden moves.

use lstar_core::{NodeId, Space};

use crate::move_cost::MoveCost;
use crate::space::TerrainSpace;

/// Every cell reachable from `start` under the space's move rule (a flood fill over accepted
/// moves). `start` itself is always reachable when it is a node, even if it is an obstacle; an
/// out-of-range `start` reaches nothing.
///
/// A search from `start` finds a path to `goal` exactly when `reachable(..)[goal]`.
///
/// # Complexity
/// O(cells reached × neighbours) time, one `bool` per cell plus a stack.
///
/// # Example
/// ```
/// use lstar_terrain::{reachable, CostModel, Neighbourhood, Raster, TerrainSpace};
///
/// // A 10 m cliff splits a 1-unit grid: the left column cannot reach the right one.
/// let dem = Raster::new(2, 2, vec![0.0f32, 10.0, 0.0, 10.0]).unwrap();
/// let space = TerrainSpace::new(&dem, Neighbourhood::Eight, CostModel::slope_rule()).unwrap();
/// assert_eq!(reachable(&space, 0), vec![true, false, true, false]);
/// ```
pub fn reachable<C: MoveCost>(space: &TerrainSpace<'_, C>, start: NodeId) -> Vec<bool> {
    let mut seen = vec![false; space.len()];
    if start as usize >= seen.len() {
        return seen;
    }
    seen[start as usize] = true;
    let mut stack = vec![start];
    while let Some(node) = stack.pop() {
        space.for_each_successor(node, |next, _| {
            if !seen[next as usize] {
                seen[next as usize] = true;
                stack.push(next);
            }
        });
    }
    seen
}

/// What the terrain allows, for `lstar info`.
///
/// A *candidate move* is a move of the neighbourhood that stays in the raster, joins two free
/// cells and passes the corner rule; the slope rule forbids some of them. Each direction counts
/// separately, so a pair of cells is two candidate moves.
///
/// ```
/// use lstar_terrain::{CostModel, Neighbourhood, Raster, TerrainInfo, TerrainSpace};
///
/// let dem = Raster::new(2, 1, vec![0.0f32, f32::NAN]).unwrap();
/// let space = TerrainSpace::new(&dem, Neighbourhood::Four, CostModel::slope_rule()).unwrap();
/// let info = TerrainInfo::of(&space);
/// assert_eq!(info.obstacle_share(), 0.5);
/// assert_eq!(info.candidate_moves, 0);
/// assert_eq!(info.forbidden_share(), 0.0);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TerrainInfo {
    /// Cells of the raster.
    pub cells: u64,
    /// Obstacle cells: nodata, masked or too rough.
    pub obstacles: u64,
    /// Candidate moves.
    pub candidate_moves: u64,
    /// Candidate moves the slope rule forbids.
    pub forbidden_moves: u64,
}

impl TerrainInfo {
    /// The counts of a space, decided again from its masks and heights: O(cells × neighbours),
    /// so that building a space does not pay for them.
    #[must_use]
    pub fn of<C: MoveCost>(space: &TerrainSpace<'_, C>) -> Self {
        let counts = space.counts();
        Self {
            cells: space.len() as u64,
            obstacles: counts.obstacles,
            candidate_moves: counts.candidates,
            forbidden_moves: counts.forbidden,
        }
    }

    /// Share of cells that are obstacles, in `[0, 1]`.
    #[must_use]
    pub fn obstacle_share(&self) -> f64 {
        ratio(self.obstacles, self.cells)
    }

    /// Share of candidate moves the slope rule forbids, in `[0, 1]` (0 without candidates).
    #[must_use]
    pub fn forbidden_share(&self) -> f64 {
        ratio(self.forbidden_moves, self.candidate_moves)
    }
}

#[allow(clippy::cast_precision_loss)]
fn ratio(a: u64, b: u64) -> f64 {
    if b == 0 {
        0.0
    } else {
        a as f64 / b as f64
    }
}
