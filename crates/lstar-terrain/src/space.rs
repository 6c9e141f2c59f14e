//! [`TerrainSpace`]: a raster, a neighbourhood and a cost model, as a [`Space`] to search.

#![allow(clippy::many_single_char_names)] // grid arithmetic: (c, r), (a, b, d), z

use std::borrow::Cow;
use std::cell::Cell;

use lstar_core::{NodeId, Space};

use crate::cost::{CostModel, SlopeCost, SlopeLimit};
use crate::error::TerrainError;
use crate::move_cost::MoveCost;
use crate::neighbourhood::{Corners, Neighbourhood, OFFSETS};
use crate::raster::Raster;

mod kernel;
mod masks;
mod reverse;
pub(crate) mod update;

use masks::{ds_table, offsets, roughness, FreeCells, Grid};

/// Division by a fixed `u32` through one 64×64→128-bit multiply (Lemire, Kaser & Kurz, "Faster
/// remainder by direct computation", 2019): with `m = ⌈2⁶⁴/d⌉`, `⌊n/d⌋ = ⌊m·n / 2⁶⁴⌋` for every
/// 32-bit `n` and `d ≥ 2`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct FastDiv {
    d: u32,
    /// Zero for `d = 1`.
    m: u64,
}

impl FastDiv {
    pub(crate) fn new(d: u32) -> Self {
        assert!(d > 0, "division by zero");
        let m = if d == 1 {
            0
        } else {
            u64::MAX / u64::from(d) + 1
        };
        Self { d, m }
    }

    /// `(n % d, n / d)`.
    #[inline]
    pub(crate) fn divmod(self, n: u32) -> (u32, u32) {
        // The high half of a 128-bit product of a u64 and a u32 below 2^64 fits 32 bits.
        #[allow(clippy::cast_possible_truncation)]
        let q = if self.m == 0 {
            n
        } else {
            ((u128::from(self.m) * u128::from(n)) >> 64) as u32
        };
        (n - q * self.d, q)
    }
}

/// Options of a [`TerrainSpace`] beyond the neighbourhood and the cost model.
#[derive(Clone, Debug, Default)]
pub struct TerrainOptions {
    /// When a diagonal or knight move may pass beside obstacles. Default: no corner cutting.
    pub corners: Corners,
    /// Extra obstacles: `true` marks a blocked cell. Must have the elevation raster's width and
    /// height (its georeferencing is not compared).
    pub obstacles: Option<Raster<bool>>,
    /// A friction raster on the elevation raster's grid; its NaN cells are obstacles.
    pub friction: Option<crate::friction::Friction>,
}

/// The heuristic's planar part, with the smallest move lengths over all rows.
#[derive(Clone, Copy, Debug)]
enum Heuristic {
    /// `a·dc + b·dr`.
    Manhattan { a: f64, b: f64 },
    /// `a·dc + b·dr + e·min(dc, dr)` with `e = d − a − b ≤ 0`.
    Octile { a: f64, b: f64, e: f64 },
    /// `c·sqrt((a·dc)² + (b·dr)²)`.
    Euclid { a: f64, b: f64, c: f64 },
}

impl Heuristic {
    /// The same distance times `k` (exact for `k = 1`).
    fn scaled(self, k: f64) -> Self {
        match self {
            Self::Manhattan { a, b } => Self::Manhattan { a: a * k, b: b * k },
            Self::Octile { a, b, e } => Self::Octile {
                a: a * k,
                b: b * k,
                e: e * k,
            },
            Self::Euclid { a, b, c } => Self::Euclid { a, b, c: c * k },
        }
    }
}

/// Move counts of a terrain, for `lstar info`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct MoveCounts {
    pub(crate) obstacles: u64,
    pub(crate) candidates: u64,
    pub(crate) forbidden: u64,
}

/// A terrain as a search space: node `row·width + col` per cell, edges the moves of a
/// [`Neighbourhood`] that the [`CostModel`] accepts, with their costs from a [`MoveCost`]
/// function `C` (by default the model's own [`SlopeCost`]).
///
/// The model's terrain-level settings (length units, slope rule, vertical scale, roughness)
/// apply around any function: a move's cost is `C::cost(ds, dh)` times the roughness multiplier
/// of the cell it enters, and it is allowed when the slope rule and `C::allows` accept it. `C`
/// is a type parameter, so the search's hot loop is monomorphised for it.
///
/// - **Obstacles**: cells whose height is not finite (nodata), cells marked in
///   [`TerrainOptions::obstacles`], and cells above the roughness limit. They have no moves and
///   no move enters them.
/// - **Moves**: in the raster, into a free cell, past free side cells as [`Corners`] asks, and
///   accepted by the slope rule. Everything but the cost is decided once when the space is
///   built and kept as one 16-bit mask per cell, so that
///   [`for_each_successor`](Space::for_each_successor) only computes costs.
/// - **Lengths**: `ds` per direction from [`DsUnits`](crate::DsUnits). On a geographic raster
///   the cell size is evaluated at the mid-latitude of the two cell centres, so a move and its
///   reverse have the same length.
/// - **Heuristic**: the grid distance with the *smallest* orthogonal and diagonal lengths over
///   all rows (Manhattan for 4 neighbours, octile for 8, Euclidean scaled so that no move is
///   shorter than it for 16), turned into a cost by [`MoveCost::lower_bound`] with the height
///   still to climb or descend to the goal (see [`CostModel`]). Consistent, so L\* and A\* are
///   exact.
///
/// The space borrows or owns the elevation raster ([`Cow`]), so a caller can keep the raster for
/// writing output: [`TerrainSpace::new`] borrows, [`TerrainSpace::owned`] owns.
///
/// Memory: 2 bytes per cell (move masks) plus 1 bit (free cells), plus 4 bytes with a roughness
/// term, on top of the heights.
///
/// # Example
/// ```
/// use lstar_core::{AStar, LStar, Space};
/// use lstar_terrain::{CostModel, Neighbourhood, Raster, TerrainSpace};
///
/// // A 3 × 3 unit-cell grid with a wall of 5 m in the middle column, except at the bottom.
/// let dem = Raster::new(3, 3, vec![0.0f32, 5.0, 0.0,
///                                  0.0, 5.0, 0.0,
///                                  0.0, 0.5, 0.0]).unwrap();
/// let space = TerrainSpace::new(&dem, Neighbourhood::Eight, CostModel::slope_rule()).unwrap();
/// let (start, goal) = (space.node(0, 0).unwrap(), space.node(2, 0).unwrap());
/// let found = LStar::default().search(&space, start, goal).unwrap();
/// let path = found.path().unwrap();
/// assert_eq!(path.nodes.len(), 5); // down, through (1, 2), and back up
/// assert_eq!(space.cell(path.nodes[2]), (1, 2));
/// assert_eq!(AStar::default().search(&space, start, goal).unwrap().cost(), Some(path.cost));
/// assert_eq!(space.dg_min(), 1.0);
/// ```
#[derive(Clone, Debug)]
pub struct TerrainSpace<'a, C: MoveCost = SlopeCost> {
    raster: Cow<'a, Raster<f32>>,
    model: CostModel,
    cost: C,
    limit: SlopeLimit,
    neighbourhood: Neighbourhood,
    corners: Corners,
    width: usize,
    height: usize,
    div: FastDiv,
    offsets: [isize; 16],
    /// Bit `d` set: direction `d` is an accepted move.
    moves: Vec<u16>,
    /// Free cells, one bit each.
    free: Vec<u64>,
    /// Roughness per cell when the model has a roughness term, else empty.
    rough: Vec<f32>,
    /// Friction per cell, when given.
    fric: crate::friction::FrictionTerm,
    /// The least friction factor on lower bounds (1 without a multiplying friction).
    fric_min: f64,
    /// Obstacle-mask bits, with a friction raster only (see `update::marks_of`).
    marks: Vec<u64>,
    /// Planar lengths: 16 per row (geographic) or 16 in all (`uniform`); `∞` where the move
    /// would leave the raster.
    ds: Vec<f64>,
    uniform: bool,
    /// The planar part of the heuristic, already multiplied by the function's least cost per
    /// metre unless `climb_in_heuristic`.
    heuristic: Heuristic,
    /// Whether the heuristic is `C::lower_bound(planar, dz)` rather than the scaled planar part.
    climb_in_heuristic: bool,
    /// What turns `heuristic`'s planar part into a bound that reads no height: the least cost
    /// per metre when `climb_in_heuristic`, else 1 (already scaled).
    flat_scale: f64,
    vs: f64,
    k: f64,
    dg_min: f64,
    dg_max: Option<f64>,
}

fn bit(bits: &[u64], i: usize) -> bool {
    bits[i >> 6] >> (i & 63) & 1 == 1
}

impl<'a> TerrainSpace<'a, SlopeCost> {
    /// A space over a borrowed raster with default options (no corner cutting, no mask).
    ///
    /// # Errors
    /// As [`TerrainSpace::with_options`].
    pub fn new(
        raster: &'a Raster<f32>,
        neighbourhood: Neighbourhood,
        model: CostModel,
    ) -> Result<Self, TerrainError> {
        Self::with_options(
            Cow::Borrowed(raster),
            neighbourhood,
            model,
            &TerrainOptions::default(),
        )
    }

    /// A space over a borrowed or owned raster, priced by the model's own [`SlopeCost`].
    ///
    /// # Complexity
    /// O(cells × neighbours) time, once: every move's legality is decided here.
    ///
    /// # Errors
    /// As [`TerrainSpace::with_cost`].
    pub fn with_options(
        raster: Cow<'a, Raster<f32>>,
        neighbourhood: Neighbourhood,
        model: CostModel,
        options: &TerrainOptions,
    ) -> Result<Self, TerrainError> {
        let cost = model.slope_cost();
        Self::with_cost(raster, neighbourhood, model, cost, options)
    }
}

impl<'a, C: MoveCost> TerrainSpace<'a, C> {
    /// A space over a borrowed or owned raster whose moves cost what `cost` says. The model
    /// gives the terrain-level settings: length units, slope rule, vertical scale and roughness;
    /// its `up_weight`, `down_weight` and `length` belong to [`SlopeCost`] and are not used here.
    ///
    /// # Complexity
    /// O(cells × neighbours) time, once: every move's legality is decided here.
    ///
    /// # Errors
    /// - [`TerrainError::InvalidParameter`] if the model's terrain settings or the function's
    ///   parameters ([`MoveCost::validate`]) do not validate, a cell size is zero or not finite,
    ///   a latitude is outside (−90, 90), or a roughness raster has a negative value;
    /// - [`TerrainError::Misaligned`] if the obstacle mask or the roughness raster is not the
    ///   size of the elevation raster.
    pub fn with_cost(
        raster: Cow<'a, Raster<f32>>,
        neighbourhood: Neighbourhood,
        model: CostModel,
        cost: C,
        options: &TerrainOptions,
    ) -> Result<Self, TerrainError> {
        // The model's weights are `SlopeCost`'s: checked by it when it is the function.
        model.validate_terrain()?;
        cost.validate()?;
        let (width, height) = (raster.width(), raster.height());
        if let Some(mask) = &options.obstacles {
            aligned("obstacle mask", (mask.width(), mask.height()), &raster)?;
        }
        let fric = match &options.friction {
            Some(f) => {
                aligned(
                    "friction raster",
                    (f.raster().width(), f.raster().height()),
                    &raster,
                )?;
                f.term()
            }
            None => crate::friction::FrictionTerm::default(),
        };
        let (ds, uniform) = ds_table(&raster, model.ds)?;
        let rough = roughness(&model, &raster)?;
        let mut free = FreeCells::of(&raster, options, &fric, &rough, &model, neighbourhood);
        let finite_is_free = FreeCells::finite_is_free(options, &fric, &model);
        let grid = Grid {
            width,
            height,
            z: raster.data(),
            free: &free.bytes,
            ds: &ds,
            uniform,
            offsets: offsets(width),
        };
        let (moves, (zmin, zmax)) = grid.moves(
            neighbourhood,
            options.corners,
            &model,
            &cost,
            finite_is_free,
        );
        (free.zmin, free.zmax) = (f64::from(zmin), f64::from(zmax));
        let bounds = grid.bounds(neighbourhood, &model, &cost, &free, &fric, &rough)?;
        let marks = update::marks_of(options.obstacles.as_ref(), fric.is_on(), raster.len());
        Ok(Self {
            vs: model.vertical_scale,
            k: model.roughness.as_ref().map_or(0.0, |r| r.k),
            climb_in_heuristic: bounds.climb_in_heuristic,
            flat_scale: bounds.flat_scale,
            limit: model.limit(),
            cost,
            #[allow(clippy::cast_possible_truncation)]
            div: FastDiv::new(width as u32),
            offsets: grid.offsets,
            raster,
            model,
            neighbourhood,
            corners: options.corners,
            width,
            height,
            moves,
            free: free.bits,
            rough,
            marks,
            fric,
            fric_min: bounds.fric_min,
            ds,
            uniform,
            heuristic: bounds.heuristic,
            dg_min: bounds.dg_min,
            dg_max: bounds.dg_max,
        })
    }

    /// The elevation raster.
    #[must_use]
    pub fn raster(&self) -> &Raster<f32> {
        &self.raster
    }

    /// Gives the raster back (borrowed or owned, as it came).
    #[must_use]
    pub fn into_raster(self) -> Cow<'a, Raster<f32>> {
        self.raster
    }

    /// The cost model (its terrain-level settings, and the [`SlopeCost`] weights when `C` is
    /// the default).
    #[must_use]
    pub fn model(&self) -> &CostModel {
        &self.model
    }

    /// The move cost function.
    #[must_use]
    pub fn cost_function(&self) -> &C {
        &self.cost
    }

    /// The neighbourhood.
    #[must_use]
    pub fn neighbourhood(&self) -> Neighbourhood {
        self.neighbourhood
    }

    /// The corner rule.
    #[must_use]
    pub fn corners(&self) -> Corners {
        self.corners
    }

    /// Columns.
    #[must_use]
    pub fn width(&self) -> usize {
        self.width
    }

    /// Rows.
    #[must_use]
    pub fn height(&self) -> usize {
        self.height
    }

    /// The node of cell (`col`, `row`), if inside: `row·width + col`.
    #[must_use]
    pub fn node(&self, col: usize, row: usize) -> Option<NodeId> {
        // Raster::new guarantees that every index fits u32.
        #[allow(clippy::cast_possible_truncation)]
        self.raster.index(col, row).map(|i| i as NodeId)
    }

    /// The (`col`, `row`) of a node.
    ///
    /// # Panics
    /// Never for a node `< len()`; a larger id gives a row beyond the raster.
    #[must_use]
    pub fn cell(&self, node: NodeId) -> (usize, usize) {
        let (c, r) = self.div.divmod(node);
        (c as usize, r as usize)
    }

    /// Whether cell (`col`, `row`) is inside and not an obstacle.
    #[must_use]
    pub fn is_free(&self, col: usize, row: usize) -> bool {
        self.raster
            .index(col, row)
            .is_some_and(|i| bit(&self.free, i))
    }

    /// Whether a node is not an obstacle.
    #[must_use]
    pub fn is_free_node(&self, node: NodeId) -> bool {
        (node as usize) < self.moves.len() && bit(&self.free, node as usize)
    }

    /// The roughness of a node, when the model has a roughness term.
    #[must_use]
    pub fn roughness(&self, node: NodeId) -> Option<f64> {
        self.rough.get(node as usize).map(|&r| f64::from(r))
    }

    /// The height of a node.
    #[must_use]
    pub fn z(&self, node: NodeId) -> f32 {
        self.raster.data()[node as usize]
    }

    /// The direction index of the move `from → to`, if it is one of the neighbourhood's.
    fn direction(&self, from: NodeId, to: NodeId) -> Option<usize> {
        if from as usize >= self.moves.len() || to as usize >= self.moves.len() {
            return None;
        }
        let (c0, r0) = self.div.divmod(from);
        let (c1, r1) = self.div.divmod(to);
        #[allow(clippy::cast_possible_wrap)]
        let delta = (c1 as i32 - c0 as i32, r1 as i32 - r0 as i32);
        OFFSETS[..self.neighbourhood.len()]
            .iter()
            .position(|&o| o == delta)
    }

    /// The planar length `ds` and scaled height change `dh` of the move `from → to`, if it is
    /// a move of the neighbourhood inside the raster (accepted or not).
    #[must_use]
    pub fn move_geometry(&self, from: NodeId, to: NodeId) -> Option<(f64, f64)> {
        let d = self.direction(from, to)?;
        let ds = self.ds_of(from, d);
        let z = self.raster.data();
        let dh = self.vs * (f64::from(z[to as usize]) - f64::from(z[from as usize]));
        Some((ds, dh))
    }

    fn ds_of(&self, from: NodeId, d: usize) -> f64 {
        if self.uniform {
            self.ds[d]
        } else {
            self.ds[self.div.divmod(from).1 as usize * 16 + d]
        }
    }

    /// The cost of the move `from → to`, or `None` if it is not an accepted move. Equal, to the
    /// bit, to the cost [`for_each_successor`](Space::for_each_successor) reports.
    #[must_use]
    pub fn move_cost(&self, from: NodeId, to: NodeId) -> Option<f64> {
        let d = self.direction(from, to)?;
        if self.moves[from as usize] >> d & 1 == 0 {
            return None;
        }
        Some(self.cost_of(from as usize, d, to as usize))
    }

    /// The cost of move `d` from cell `from` to cell `to` (both inside the raster): the same
    /// operations as the hot loop, so the same bits.
    #[allow(clippy::inline_always)] // the reversed searches' hot loop
    #[inline(always)]
    pub(crate) fn cost_of(&self, from: usize, d: usize, to: usize) -> f64 {
        let z = self.raster.data();
        let dh = self.vs * (f64::from(z[to]) - f64::from(z[from]));
        // from < len() < u32::MAX.
        #[allow(clippy::cast_possible_truncation)]
        let ds = self.ds_of(from as NodeId, d);
        let cost = match self.cost.linear_weights() {
            Some((up, down)) => ds + [-down, up][usize::from(dh >= 0.0)] * dh,
            None => self.cost.cost(ds, dh),
        };
        debug_assert_eq!(cost.to_bits(), self.cost.cost(ds, dh).to_bits());
        let cost = match self.rough.get(to) {
            Some(&r) => cost * (1.0 + self.k * f64::from(r)),
            None => cost,
        };
        if self.fric.is_on() {
            self.fric.apply(cost, ds, from, to)
        } else {
            cost
        }
    }

    /// The accepted moves of a node as a bit mask over [`Neighbourhood::offsets`].
    #[must_use]
    pub fn move_mask(&self, node: NodeId) -> u16 {
        self.moves.get(node as usize).copied().unwrap_or(0)
    }

    /// Whether some accepted move enters `node` (false for an id beyond the raster).
    ///
    /// O(neighbours): each neighbour's mask is tested for the move towards `node`.
    #[must_use]
    pub fn has_moves_in(&self, node: NodeId) -> bool {
        if node as usize >= self.moves.len() {
            return false;
        }
        let (c, r) = self.cell(node);
        self.neighbourhood
            .offsets()
            .iter()
            .enumerate()
            .any(|(d, &(dc, dr))| {
                let (Some(fc), Some(fr)) = (
                    c.checked_add_signed(-dc as isize),
                    r.checked_add_signed(-dr as isize),
                ) else {
                    return false;
                };
                self.node(fc, fr)
                    .is_some_and(|from| self.move_mask(from) >> d & 1 == 1)
            })
    }

    /// The move counts, decided again cell by cell (O(cells × neighbours)): only `lstar info`
    /// asks, so building the space does not pay for them.
    pub(crate) fn counts(&self) -> MoveCounts {
        let mut counts = MoveCounts::default();
        for i in 0..self.moves.len() {
            if bit(&self.free, i) {
                let (_, candidates, forbidden) = self.decide(i);
                counts.candidates += candidates;
                counts.forbidden += forbidden;
            } else {
                counts.obstacles += 1;
            }
        }
        counts
    }

    /// The planar part of the heuristic between `node` and cell (`c2`, `r2`).
    #[inline]
    fn planar_from(&self, node: NodeId, c2: u32, r2: u32) -> f64 {
        let (c1, r1) = self.div.divmod(node);
        self.planar_cells(c1, r1, c2, r2)
    }

    /// The planar part of the heuristic between cells (`c1`, `r1`) and (`c2`, `r2`).
    #[allow(clippy::inline_always)] // the heuristic of every improved successor
    #[inline(always)]
    fn planar_cells(&self, c1: u32, r1: u32, c2: u32, r2: u32) -> f64 {
        let (dc, dr) = (c1.abs_diff(c2), r1.abs_diff(r2));
        // The minimum taken on the integers: the same value as `f64::min` of the two
        // (exactly converted) distances, without its NaN handling.
        let m = f64::from(dc.min(dr));
        let (dc, dr) = (f64::from(dc), f64::from(dr));
        match self.heuristic {
            Heuristic::Manhattan { a, b } => a * dc + b * dr,
            Heuristic::Octile { a, b, e } => a * dc + b * dr + e * m,
            Heuristic::Euclid { a, b, c } => {
                let (x, y) = (a * dc, b * dr);
                c * (x * x + y * y).sqrt()
            }
        }
    }

    /// A lower bound of the least cost between `node` and `goal` (either way) that reads no
    /// height: the planar distance times the least cost per metre. Weaker than
    /// [`Space::heuristic`] when the cost function bounds climbs, but it stays valid while
    /// heights change, which is what an incremental search that keeps old keys needs.
    #[must_use]
    pub fn height_free_heuristic(&self, node: NodeId, goal: NodeId) -> f64 {
        let (c2, r2) = self.div.divmod(goal);
        self.planar_from(node, c2, r2) * self.flat_scale
    }

    /// The heuristic from `node` to a goal at (`c2`, `r2`) with height `zg` (unscaled, as
    /// stored; NaN for an obstacle goal), one formula for [`Space::heuristic`] and
    /// [`Space::heuristic_to`] so that both give the same bits.
    #[inline]
    fn heuristic_from(&self, z: &[f32], node: NodeId, c2: u32, r2: u32, zg: f64) -> f64 {
        let planar = self.planar_from(node, c2, r2);
        if self.climb_in_heuristic {
            // NaN for a nodata start or goal: lower_bound ignores it.
            let dz = self.vs * (zg - f64::from(z[node as usize]));
            self.cost.lower_bound(planar, dz, self.limit) * self.fric_min
        } else {
            planar
        }
    }

    #[allow(clippy::inline_always)] // the hot loop of every search
    #[inline(always)]
    fn expand<W, F>(&self, node: NodeId, wanted: W, visit: F)
    where
        W: FnMut(NodeId) -> bool,
        F: FnMut(NodeId, f64),
    {
        // Widened once: the loop's bit tricks then need no 16-bit tests or zero extensions.
        let bits = u32::from(self.moves[node as usize]);
        self.expand_moves(node, bits, wanted, visit);
    }

    /// [`costs_above`](Self::costs_above) for this space's neighbourhood.
    #[allow(clippy::inline_always)] // the hot loop of the cost field
    #[inline(always)]
    pub(crate) fn neighbours_above<const BACK: bool>(
        &self,
        costs: &[Cell<f64>],
        i: usize,
        bar: f64,
    ) -> u32 {
        match self.neighbourhood {
            Neighbourhood::Four => self.costs_above::<4, BACK>(costs, i, bar),
            Neighbourhood::Eight => self.costs_above::<8, BACK>(costs, i, bar),
            Neighbourhood::Sixteen => self.costs_above::<16, BACK>(costs, i, bar),
        }
    }

    /// Bit `d` set: the cost of the `d`-th neighbour of cell `i` (the cell move `d` leads to,
    /// or with `BACK` the cell it comes from) is above `bar`, for the `K` neighbours of the
    /// neighbourhood, tested without a branch. A bit of a move leaving the raster is
    /// meaningless (the move mask has it clear), and clear when its id is beyond `costs`.
    #[allow(clippy::inline_always)] // the hot loop of the cost field
    #[inline(always)]
    fn costs_above<const K: usize, const BACK: bool>(
        &self,
        costs: &[Cell<f64>],
        i: usize,
        bar: f64,
    ) -> u32 {
        let above = |g: f64| bar < g;
        let reach = neighbour_reach::<K>(self.width);
        if i < reach || i + reach >= costs.len() {
            // The first and last rows: a neighbour's id may fall outside.
            let offsets = neighbour_offsets::<K, BACK>(self.width);
            return bits_of(
                offsets,
                |_, j| costs.get(j).is_some_and(|g| above(g.get())),
                i,
            );
        }
        // SAFETY: `|offset| ≤ reach` for the first K moves (`neighbour_reach`) and
        // `reach ≤ i < len − reach`, so every `j` is inside `costs`.
        let offsets = neighbour_offsets::<K, BACK>(self.width);
        bits_of(
            offsets,
            |_, j| above(unsafe { costs.get_unchecked(j) }.get()),
            i,
        )
    }

    /// Prices and visits the moves of `bits` from `node` whose cell `wanted` accepts, in
    /// direction order.
    #[allow(clippy::inline_always)] // the hot loop of every search
    #[inline(always)]
    fn expand_moves<W, F>(&self, node: NodeId, mut bits: u32, mut wanted: W, mut visit: F)
    where
        W: FnMut(NodeId) -> bool,
        F: FnMut(NodeId, f64),
    {
        let i = node as usize;
        if bits == 0 {
            return;
        }
        let offsets = &self.offsets;
        let z = self.raster.data();
        debug_assert_eq!(self.moves.len(), z.len(), "one move mask per height");
        debug_assert!(self.rough.is_empty() || self.rough.len() == z.len());
        // Every bit of `bits` is one of `moves[i]`'s, so `j < z.len()` below (see its SAFETY).
        let z0 = f64::from(z[i]);
        let base = if self.uniform {
            0
        } else {
            self.div.divmod(node).1 as usize * 16
        };
        let ds: &[f64; 16] = self.ds[base..base + 16].try_into().expect("16 lengths");
        let vs = self.vs;
        let cost_fn = &self.cost;
        // `[−down, up]`: a move then costs `ds + weights[dh ≥ 0]·dh`, `cost`'s bits by the
        // contract of `linear_weights`, with one multiply and no call.
        let weights = cost_fn.linear_weights().map(|(up, down)| [-down, up]);
        // Tested per move rather than by one loop per variant: `visit` (the search's successor
        // test) then has a single call site and is inlined (two loops, one without the tests,
        // left it out of line: 1,013 Ir per expansion instead of 835, BENCHMARKS.md); the
        // branches always go the same way.
        let rough = !self.rough.is_empty();
        let fric = self.fric.is_on();
        let rough_or_fric = rough || fric;
        while bits != 0 {
            let d = bits.trailing_zeros() as usize & 15;
            bits &= bits - 1;
            // In 32 bits (ids are below u32::MAX, and the move stays inside the raster): the
            // id handed to `wanted` and the index `j` are then the same register, with no
            // truncation between them.
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            let next = node.wrapping_add(offsets[d] as NodeId);
            let j = next as usize;
            debug_assert_eq!(j, i.wrapping_add_signed(offsets[d]));
            debug_assert!(j < z.len(), "move {d} of cell {i} leaves the raster");
            if !wanted(next) {
                continue;
            }
            // SAFETY: `Grid::moves` sets bit `d` of a cell only when the cell `d` leads to is
            // inside the raster, and `j` is that cell's index, so `j < z.len()`; `rough`, when
            // not empty, has one entry per cell too (checked aligned, or computed from `z`).
            let zj = unsafe { *z.get_unchecked(j) };
            let dh = vs * (f64::from(zj) - z0);
            let mut cost = match weights {
                Some(w) => ds[d] + w[usize::from(dh >= 0.0)] * dh,
                None => cost_fn.cost(ds[d], dh),
            };
            debug_assert_eq!(cost.to_bits(), cost_fn.cost(ds[d], dh).to_bits());
            // One test for both terms in the common case of neither.
            if rough_or_fric {
                if rough {
                    cost *= 1.0 + self.k * f64::from(unsafe { *self.rough.get_unchecked(j) });
                }
                if fric {
                    cost = self.fric.apply(cost, ds[d], i, j);
                }
            }
            visit(next, cost);
        }
    }
}

impl TerrainSpace<'static> {
    /// A space that owns its raster, with default options.
    ///
    /// # Errors
    /// As [`TerrainSpace::with_options`].
    pub fn owned(
        raster: Raster<f32>,
        neighbourhood: Neighbourhood,
        model: CostModel,
    ) -> Result<Self, TerrainError> {
        Self::with_options(
            Cow::Owned(raster),
            neighbourhood,
            model,
            &TerrainOptions::default(),
        )
    }
}

/// `Err(Misaligned)` unless a raster of `got` (width, height) matches the elevation raster.
fn aligned(
    what: &'static str,
    got: (usize, usize),
    raster: &Raster<f32>,
) -> Result<(), TerrainError> {
    let want = (raster.width(), raster.height());
    if got == want {
        Ok(())
    } else {
        Err(TerrainError::Misaligned {
            what,
            got_w: got.0,
            got_h: got.1,
            want_w: want.0,
            want_h: want.1,
        })
    }
}

/// The largest `|offset|` of the first `K` moves on a raster `width` cells wide: one row and
/// one column, or two rows and one column with the knight moves.
#[inline]
pub(crate) const fn neighbour_reach<const K: usize>(width: usize) -> usize {
    if K > 8 {
        2 * width + 1
    } else {
        width + 1
    }
}

/// The id offsets of the first `K` moves (negated with `BACK`: where each move comes from),
/// from the constant table and the width rather than a stored table, so that the compiler sees
/// each as a fixed displacement from the cell's row.
#[allow(clippy::inline_always)] // the hot loops
#[inline(always)]
pub(crate) fn neighbour_offsets<const K: usize, const BACK: bool>(width: usize) -> [isize; K] {
    #[allow(clippy::cast_possible_wrap)] // the width is below u32::MAX
    let w = width as isize;
    core::array::from_fn(|d| {
        let (dc, dr) = OFFSETS[d];
        let forward = dr as isize * w + dc as isize;
        if BACK {
            -forward
        } else {
            forward
        }
    })
}

/// Bit `d` set: `test(d, i + offsets[d])`, for every `d`, without a branch (the `test` must
/// have none either).
#[allow(clippy::inline_always)] // the hot loops
#[inline(always)]
pub(crate) fn bits_of<const K: usize>(
    offsets: [isize; K],
    test: impl Fn(usize, usize) -> bool,
    i: usize,
) -> u32 {
    let mut bits = 0;
    for (d, offset) in offsets.into_iter().enumerate() {
        bits |= u32::from(test(d, i.wrapping_add_signed(offset))) << d;
    }
    bits
}

/// The number of moves in a mask: `count_ones` by a table of bytes, which the baseline x86-64
/// target (no `popcnt`) otherwise computes in 15 instructions (and a counter in the loop, one
/// per move).
#[inline]
pub(crate) fn moves_in(bits: u32) -> u32 {
    const ONES: [u8; 256] = {
        let mut ones = [0; 256];
        ones[1] = 1;
        let mut b = 2;
        while b < 256 {
            ones[b] = ones[b / 2] + ones[b % 2];
            b += 1;
        }
        ones
    };
    debug_assert!(bits >> 16 == 0, "a mask of 16 moves");
    // At most 8 + 8: the sum fits the byte.
    u32::from(ONES[bits as usize & 255] + ONES[bits as usize >> 8 & 255])
}

impl<C: MoveCost> Space for TerrainSpace<'_, C> {
    fn len(&self) -> usize {
        self.moves.len()
    }

    #[inline]
    fn for_each_successor<F: FnMut(NodeId, f64)>(&self, node: NodeId, visit: F) {
        self.expand(node, |_| true, visit);
    }

    /// The cost of a move is computed only if `wanted` accepts its cell.
    #[inline]
    fn for_each_successor_if<W, F>(&self, node: NodeId, wanted: W, visit: F)
    where
        W: FnMut(NodeId) -> bool,
        F: FnMut(NodeId, f64),
    {
        self.expand(node, wanted, visit);
    }

    /// The neighbours' costs are compared with `bar` all at once, without a branch, unless the
    /// neighbourhood of `node` reaches beyond the ids of `costs` (the first and last rows).
    #[inline]
    fn for_each_successor_above<F: FnMut(NodeId, f64)>(
        &self,
        node: NodeId,
        costs: &[Cell<f64>],
        bar: f64,
        visit: F,
    ) -> u32 {
        let i = node as usize;
        let Some(&moves) = self.moves.get(i) else {
            return 0;
        };
        let bits = u32::from(moves);
        let above = self.neighbours_above::<false>(costs, i, bar);
        self.expand_moves(node, bits & above, |_| true, visit);
        moves_in(bits)
    }

    #[inline]
    fn heuristic(&self, node: NodeId, goal: NodeId) -> f64 {
        let (c2, r2) = self.div.divmod(goal);
        let zg = if self.climb_in_heuristic {
            f64::from(self.raster.data()[goal as usize])
        } else {
            0.0
        };
        self.heuristic_from(self.raster.data(), node, c2, r2, zg)
    }

    /// The goal's column, row and height, and the heights themselves, are looked up once per
    /// search.
    #[inline]
    fn heuristic_to(&self, goal: NodeId) -> impl Fn(NodeId) -> f64 + '_ {
        let (c2, r2) = self.div.divmod(goal);
        let z = self.raster.data();
        // An out-of-range goal gets NaN, which the climb term ignores (f64::max).
        let zg = z.get(goal as usize).map_or(f64::NAN, |&z| f64::from(z));
        move |node| self.heuristic_from(z, node, c2, r2, zg)
    }

    /// Fetches the move mask and the heights the expansion of `node` reads, and lets the search
    /// fetch its state for the cells around it: the ends of each row of the neighbourhood.
    #[inline]
    fn prefetch_successors<F: FnMut(NodeId)>(&self, node: NodeId, mut touch: F) {
        lstar_core::mem::prefetch(&self.moves, node as usize);
        let z = self.raster.data();
        // The width fits: it is at most the number of cells, below u32::MAX.
        #[allow(clippy::cast_possible_truncation)]
        let w = self.width as NodeId;
        // In 32 bits, so that the id handed to `touch` and the index are one register (no
        // truncation between them). Wrapping: ids beyond the raster are harmless hints.
        let mut row = |centre: NodeId, reach: NodeId| {
            for j in [centre.wrapping_sub(reach), centre.wrapping_add(reach)] {
                lstar_core::mem::prefetch(z, j as usize);
                touch(j);
            }
        };
        if self.neighbourhood == Neighbourhood::Sixteen {
            for k in 0..5u32 {
                row(
                    node.wrapping_add(k.wrapping_mul(w))
                        .wrapping_sub(w.wrapping_mul(2)),
                    2,
                );
            }
        } else {
            row(node.wrapping_sub(w), 1);
            row(node, 1);
            row(node.wrapping_add(w), 1);
        }
    }

    fn dg_min(&self) -> f64 {
        self.dg_min
    }

    fn dg_max(&self) -> Option<f64> {
        self.dg_max
    }

    /// The farthest move in ids: `width + 1` for 8 neighbours, `2·width + 1` for 16.
    fn id_reach(&self) -> Option<usize> {
        let moves = &self.offsets[..self.neighbourhood.len()];
        moves.iter().map(|d| d.unsigned_abs()).max()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moves_in_is_count_ones() {
        for bits in 0..1u32 << 16 {
            assert_eq!(moves_in(bits), bits.count_ones(), "{bits:#b}");
        }
    }

    #[test]
    fn fast_div_matches_division() {
        for d in [
            1u32,
            2,
            3,
            7,
            10,
            1201,
            4096,
            65_535,
            1 << 20,
            u32::MAX - 1,
            u32::MAX,
        ] {
            let f = FastDiv::new(d);
            for n in [
                0u32,
                1,
                2,
                d - 1,
                d,
                d.wrapping_add(1),
                12_345_678,
                u32::MAX - 1,
                u32::MAX,
            ] {
                assert_eq!(f.divmod(n), (n % d, n / d), "{n} / {d}");
            }
        }
    }
}
