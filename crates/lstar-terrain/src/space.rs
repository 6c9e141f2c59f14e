//! [`TerrainSpace`]: a raster, a neighbourhood and a cost model, as a [`Space`] to search.

#![allow(clippy::many_single_char_names)] // grid arithmetic: (c, r), (a, b, d), z

use std::borrow::Cow;

use lstar_core::{NodeId, Space};

use crate::cost::{CostModel, DsUnits, RoughnessSource, SlopeCost, SlopeLimit};
use crate::error::TerrainError;
use crate::move_cost::MoveCost;
use crate::neighbourhood::{side_cells, Corners, Neighbourhood, OFFSETS};
use crate::raster::Raster;

mod reverse;
pub(crate) mod update;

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
/// - **Lengths**: `ds` per direction from [`DsUnits`]. On a geographic raster the cell size is
///   evaluated at the mid-latitude of the two cell centres, so a move and its reverse have the
///   same length.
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

/// The planar length of each direction from a row: 16 per table row.
fn ds_table(raster: &Raster<f32>, units: DsUnits) -> Result<(Vec<f64>, bool), TerrainError> {
    let height = raster.height();
    let uniform = units == DsUnits::Paper || !raster.crs.geographic;
    let rows = if uniform { 1 } else { height };
    let mut table = vec![f64::INFINITY; rows * 16];
    for r in 0..rows {
        if !uniform {
            #[allow(clippy::cast_precision_loss)]
            let lat = raster.row_center_y(r as f64);
            if !(lat > -90.0 && lat < 90.0) {
                return Err(TerrainError::InvalidParameter {
                    field: "latitude of a row centre",
                    value: lat,
                    expected: "strictly between -90 and 90 degrees",
                });
            }
        }
        for (d, &(dc, dr)) in OFFSETS.iter().enumerate() {
            if !uniform {
                #[allow(clippy::cast_possible_wrap, clippy::cast_possible_truncation)]
                let to = r as i64 + i64::from(dr);
                #[allow(clippy::cast_possible_wrap)]
                if to < 0 || to >= height as i64 {
                    continue;
                }
            }
            let ds = match units {
                DsUnits::Paper => match (dc.abs(), dr.abs()) {
                    (1, 0) | (0, 1) => DsUnits::PAPER_ORTHOGONAL,
                    (1, 1) => DsUnits::PAPER_DIAGONAL,
                    _ => DsUnits::PAPER_KNIGHT,
                },
                DsUnits::Metric => {
                    // Cell size at the mid-latitude of the two centres.
                    #[allow(clippy::cast_precision_loss)]
                    let (sx, sy) = raster.metric_cell_size(r as f64 + f64::from(dr) / 2.0);
                    let x = f64::from(dc.abs()) * sx;
                    let y = f64::from(dr.abs()) * sy;
                    if dr == 0 {
                        x
                    } else if dc == 0 {
                        y
                    } else {
                        x.hypot(y)
                    }
                }
            };
            if !(ds.is_finite() && ds > 0.0) {
                return Err(TerrainError::InvalidParameter {
                    field: "cell size",
                    value: ds,
                    expected: "a finite length > 0 (check pixel sizes and latitudes)",
                });
            }
            table[r * 16 + d] = ds;
        }
    }
    Ok((table, uniform))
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
    /// - [`TerrainError::InvalidParameter`] if the model does not validate, a cell size is zero
    ///   or not finite, a latitude is outside (−90, 90), or a roughness raster has a negative
    ///   value;
    /// - [`TerrainError::Misaligned`] if the obstacle mask or the roughness raster is not the
    ///   size of the elevation raster.
    pub fn with_cost(
        raster: Cow<'a, Raster<f32>>,
        neighbourhood: Neighbourhood,
        model: CostModel,
        cost: C,
        options: &TerrainOptions,
    ) -> Result<Self, TerrainError> {
        model.validate()?;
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
        let free = FreeCells::of(&raster, options, &fric, &rough, &model);
        let grid = Grid {
            width,
            height,
            z: raster.data(),
            free: &free.bytes,
            ds: &ds,
            uniform,
            offsets: offsets(width),
        };
        let moves = grid.moves(neighbourhood, options.corners, &model, &cost);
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
        let cost = self.cost.cost(ds, dh);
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
    fn expand<F: FnMut(NodeId, f64)>(&self, node: NodeId, mut visit: F) {
        let i = node as usize;
        let mut bits = self.moves[i];
        if bits == 0 {
            return;
        }
        let z = self.raster.data();
        debug_assert_eq!(self.moves.len(), z.len(), "one move mask per height");
        debug_assert!(self.rough.is_empty() || self.rough.len() == z.len());
        // SAFETY (here and for `z[j]`, `rough[j]` below): `moves.len() == z.len()` (both one
        // entry per cell, and neither changes after construction), so the indexing of
        // `moves[i]` above proved `i < z.len()`.
        let z0 = f64::from(unsafe { *z.get_unchecked(i) });
        let base = if self.uniform {
            0
        } else {
            self.div.divmod(node).1 as usize * 16
        };
        let ds: &[f64; 16] = self.ds[base..base + 16].try_into().expect("16 lengths");
        let vs = self.vs;
        let cost_fn = &self.cost;
        // Tested per move rather than by one loop per variant: `visit` (the search's successor
        // test) then has a single call site and is inlined (two loops, one without the tests,
        // left it out of line: 1,013 Ir per expansion instead of 835, BENCHMARKS.md); the
        // branches always go the same way.
        let rough = !self.rough.is_empty();
        let fric = self.fric.is_on();
        while bits != 0 {
            let d = bits.trailing_zeros() as usize & 15;
            bits &= bits - 1;
            let j = i.wrapping_add_signed(self.offsets[d]);
            debug_assert!(j < z.len(), "move {d} of cell {i} leaves the raster");
            // SAFETY: `Grid::moves` sets bit `d` of a cell only when the cell `d` leads to is
            // inside the raster, and `j` is that cell's index, so `j < z.len()`; `rough`, when
            // not empty, has one entry per cell too (checked aligned, or computed from `z`).
            let zj = unsafe { *z.get_unchecked(j) };
            let dh = vs * (f64::from(zj) - z0);
            let mut cost = cost_fn.cost(ds[d], dh);
            if rough {
                cost *= 1.0 + self.k * f64::from(unsafe { *self.rough.get_unchecked(j) });
            }
            if fric {
                cost = self.fric.apply(cost, ds[d], i, j);
            }
            // j < len() < u32::MAX.
            #[allow(clippy::cast_possible_truncation)]
            visit(j as NodeId, cost);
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

/// Roughness per cell when the model has a roughness term, else empty.
fn roughness(model: &CostModel, raster: &Raster<f32>) -> Result<Vec<f32>, TerrainError> {
    Ok(match model.roughness.as_ref().map(|r| &r.source) {
        None => Vec::new(),
        Some(RoughnessSource::Raster(r)) => {
            aligned("roughness raster", (r.width(), r.height()), raster)?;
            if let Some(&bad) = r.data().iter().find(|v| **v < 0.0) {
                return Err(TerrainError::InvalidParameter {
                    field: "roughness raster",
                    value: f64::from(bad),
                    expected: "values >= 0 (NaN marks an obstacle)",
                });
            }
            r.data().to_vec()
        }
        Some(RoughnessSource::Relief) => relief(
            raster.data(),
            raster.width(),
            raster.height(),
            model.vertical_scale,
        ),
    })
}

/// The address offset of each direction on a raster `width` cells wide.
fn offsets(width: usize) -> [isize; 16] {
    #[allow(clippy::cast_possible_wrap)]
    let w = width as isize;
    OFFSETS.map(|(dc, dr)| dc as isize + dr as isize * w)
}

/// The free cells and what the bounds need from them.
struct FreeCells {
    /// One bit per cell, kept by the space.
    bits: Vec<u64>,
    /// One byte per cell (0 or 1), for the vectorised move decisions.
    bytes: Vec<u8>,
    /// The lowest and highest free height (`+∞`, `−∞` without a free cell).
    zmin: f64,
    zmax: f64,
    /// The least and largest roughness multiplier over the free cells (1 without roughness).
    m_min: f64,
    m_max: f64,
}

impl FreeCells {
    /// A cell is free when its height is finite, no obstacle mark or NaN friction blocks it and
    /// its roughness is finite and within the model's limit. Each rule is one pass over a byte
    /// per cell, so the common case (heights only) is one vectorised loop.
    fn of(
        raster: &Raster<f32>,
        options: &TerrainOptions,
        fric: &crate::friction::FrictionTerm,
        rough: &[f32],
        model: &CostModel,
    ) -> Self {
        let z = raster.data();
        let mut bytes: Vec<u8> = z.iter().map(|h| u8::from(h.is_finite())).collect();
        if let Some(mask) = &options.obstacles {
            for (b, &blocked) in bytes.iter_mut().zip(mask.data()) {
                *b &= u8::from(!blocked);
            }
        }
        if fric.is_on() {
            for (i, b) in bytes.iter_mut().enumerate() {
                *b &= u8::from(fric.free(i));
            }
        }
        let (mut m_min, mut m_max) = (f64::INFINITY, 1.0f64);
        if let Some(roughness) = &model.roughness {
            for (b, &r) in bytes.iter_mut().zip(rough) {
                let r = f64::from(r);
                if *b == 0 {
                    continue;
                }
                if r.is_finite() && roughness.limit.is_none_or(|l| r <= l) {
                    let m = 1.0 + roughness.k * r;
                    m_min = m_min.min(m);
                    m_max = m_max.max(m);
                } else {
                    *b = 0;
                }
            }
        }
        if !m_min.is_finite() {
            m_min = 1.0;
        }
        // In f32 (then widened, exactly): the free heights are finite, so min and max are
        // plain comparisons.
        let (lo, hi) = free_range(&bytes, z);
        let bits = bytes
            .chunks(64)
            .map(|chunk| {
                chunk
                    .iter()
                    .enumerate()
                    .fold(0u64, |word, (k, &b)| word | u64::from(b) << k)
            })
            .collect();
        Self {
            bits,
            bytes,
            zmin: f64::from(lo),
            zmax: f64::from(hi),
            m_min,
            m_max,
        }
    }
}

/// The lowest and highest height of the free cells (`+∞`, `−∞` without one), in eight lanes so
/// that the loop is vectorised. Free heights are finite, so min and max are plain comparisons
/// and their order does not matter.
fn free_range(free: &[u8], z: &[f32]) -> (f32, f32) {
    const LANES: usize = 8;
    let (mut lo, mut hi) = ([f32::INFINITY; LANES], [f32::NEG_INFINITY; LANES]);
    let mut add = |k: usize, b: u8, h: f32| {
        let (l, u) = if b != 0 {
            (h, h)
        } else {
            (f32::INFINITY, f32::NEG_INFINITY)
        };
        lo[k] = if l < lo[k] { l } else { lo[k] };
        hi[k] = if u > hi[k] { u } else { hi[k] };
    };
    let (bytes, heights) = (free.chunks_exact(LANES), z.chunks_exact(LANES));
    let tail = bytes.remainder().iter().zip(heights.remainder());
    for (b, h) in bytes.zip(heights) {
        for k in 0..LANES {
            add(k, b[k], h[k]);
        }
    }
    for (&b, &h) in tail {
        add(0, b, h);
    }
    let lo = lo.iter().copied().fold(f32::INFINITY, f32::min);
    let hi = hi.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    (lo, hi)
}

/// What the searches need besides the moves: the heuristic and the edge-cost bounds.
struct Bounds {
    heuristic: Heuristic,
    climb_in_heuristic: bool,
    flat_scale: f64,
    fric_min: f64,
    dg_min: f64,
    dg_max: Option<f64>,
}

/// What deciding the moves needs.
struct Grid<'g> {
    width: usize,
    height: usize,
    z: &'g [f32],
    /// 1 for a free cell, 0 for an obstacle.
    free: &'g [u8],
    ds: &'g [f64],
    uniform: bool,
    offsets: [isize; 16],
}

/// How a diagonal or knight move looks at its side cells, as a constant of [`Stripe::mark`].
const SIDES_IGNORED: u8 = 0;
const SIDES_BOTH: u8 = 1;
const SIDES_EITHER: u8 = 2;

/// The direction of the move back, for the directions that go east or south (`dr > 0`, or
/// `dr = 0` and `dc > 0`): each such direction and its reverse are decided in one pass.
const FORWARD: [(usize, usize); 8] = [
    (0, 2),
    (1, 3),
    (4, 6),
    (5, 7),
    (8, 12),
    (9, 13),
    (10, 14),
    (11, 15),
];

/// A direction's planar length and the slope rule's bounds on `dh` for it: `max_up·ds` and
/// `max_down·ds` (`+∞` without a rule).
#[derive(Clone, Copy)]
struct Bound {
    d: usize,
    ds: f64,
    up: f64,
    down: f64,
}

/// One direction and its reverse over the cells of one row that have a neighbour in that
/// direction: equal-length slices of the sources, the targets and the side cells.
struct Stripe<'s> {
    src_z: &'s [f32],
    dst_z: &'s [f32],
    src_free: &'s [u8],
    dst_free: &'s [u8],
    side_a: &'s [u8],
    side_b: &'s [u8],
    forward: Bound,
    back: Bound,
    vs: f64,
}

impl Stripe<'_> {
    /// Sets the forward bit of `masks[c]` (the sources) and the reverse bit of `back[c]` (for
    /// the targets) where the move is a candidate that the slope rule and `cost` accept. A move
    /// and its reverse share their candidacy (the same two cells and side cells) and, negated,
    /// their `dh`: `vs·(a − b) = −(vs·(b − a))` exactly in floating point. No branch but the
    /// function's own test (none for the default), so the loop is vectorised.
    #[inline(always)]
    #[allow(clippy::inline_always)] // one copy per side rule, each a vectorised loop
    fn mark<C: MoveCost, const SIDES: u8>(
        &self,
        masks: &mut [u16],
        back: &mut [u16],
        model: &CostModel,
        cost: &C,
    ) {
        let n = masks.len();
        let back = &mut back[..n];
        let (src_z, dst_z) = (&self.src_z[..n], &self.dst_z[..n]);
        let (src_free, dst_free) = (&self.src_free[..n], &self.dst_free[..n]);
        let (side_a, side_b) = (&self.side_a[..n], &self.side_b[..n]);
        let (f, b) = (self.forward, self.back);
        for c in 0..n {
            let dh = self.vs * (f64::from(dst_z[c]) - f64::from(src_z[c]));
            let side = match SIDES {
                SIDES_BOTH => side_a[c] & side_b[c],
                SIDES_EITHER => side_a[c] | side_b[c],
                _ => 1,
            };
            let candidate = src_free[c] & dst_free[c] & side;
            // `model.accepts(ds, dh)` with the bounds hoisted: the same comparisons.
            let mut ok = candidate & u8::from(dh <= f.up) & u8::from(-dh <= f.down);
            let mut ok_back = candidate & u8::from(-dh <= b.up) & u8::from(dh <= b.down);
            debug_assert_eq!(ok == 1, candidate == 1 && model.accepts(f.ds, dh));
            debug_assert_eq!(
                ok_back == 1,
                candidate == 1
                    && model.accepts(b.ds, self.vs * (f64::from(src_z[c]) - f64::from(dst_z[c])))
            );
            if ok != 0 && !cost.allows(f.ds, dh) {
                ok = 0;
            }
            if ok_back != 0
                && !cost.allows(b.ds, self.vs * (f64::from(src_z[c]) - f64::from(dst_z[c])))
            {
                ok_back = 0;
            }
            masks[c] |= u16::from(ok) << f.d;
            back[c] = u16::from(ok_back) << b.d;
        }
    }
}

impl Grid<'_> {
    /// The accepted-move mask of every cell, decided for one direction and its reverse at a
    /// time over whole rows: the border is the range of each row a direction covers, not a test
    /// per cell.
    fn moves<C: MoveCost>(
        &self,
        neighbourhood: Neighbourhood,
        corners: Corners,
        model: &CostModel,
        cost: &C,
    ) -> Vec<u16> {
        let mut moves = Vec::with_capacity(self.z.len());
        lstar_core::mem::advise_huge_pages(&moves);
        moves.resize(self.z.len(), 0u16);
        let mut back = vec![0u16; self.width];
        for r in 0..self.height {
            for &(d, d_back) in &FORWARD[..neighbourhood.len() / 2] {
                self.mark_row(&mut moves, &mut back, r, (d, d_back), corners, model, cost);
            }
        }
        moves
    }

    /// The bits of direction `d` in row `r` and of its reverse `d_back` in the row it leads to.
    #[allow(clippy::cast_possible_wrap, clippy::cast_sign_loss)] // indices inside the raster
    #[allow(clippy::too_many_arguments)]
    fn mark_row<C: MoveCost>(
        &self,
        moves: &mut [u16],
        back: &mut [u16],
        r: usize,
        (d, d_back): (usize, usize),
        corners: Corners,
        model: &CostModel,
        cost: &C,
    ) {
        let (w, (dc, dr)) = (self.width as isize, OFFSETS[d]);
        let (dc, dr) = (dc as isize, dr as isize);
        let tr = r as isize + dr;
        if tr >= self.height as isize || dc.abs() >= w {
            return;
        }
        // Columns `lo..lo + n` have their target `(c + dc, tr)` inside the raster.
        let lo = (-dc).max(0);
        let n = (w - dc.abs()) as usize;
        let at = |row: isize, col: isize| (row * w + col) as usize;
        let (src, dst) = (at(r as isize, lo), at(tr, lo + dc));
        let limit = model.limit();
        let bound = |row: usize, d: usize| {
            let ds = self.ds[if self.uniform { 0 } else { row * 16 } + d];
            Bound {
                d,
                ds,
                up: limit.max_up * ds,
                down: limit.max_down * ds,
            }
        };
        let stripe = |a: usize, b: usize| Stripe {
            src_z: &self.z[src..src + n],
            dst_z: &self.z[dst..dst + n],
            src_free: &self.free[src..src + n],
            dst_free: &self.free[dst..dst + n],
            side_a: &self.free[a..a + n],
            side_b: &self.free[b..b + n],
            forward: bound(r, d),
            back: bound(tr as usize, d_back),
            vs: model.vertical_scale,
        };
        let masks = &mut moves[src..src + n];
        // Side cells lie between the source and the target, so inside the raster too.
        let sides =
            side_cells(d).map(|s| s.map(|(sc, sr)| at(r as isize + sr as isize, lo + sc as isize)));
        match (sides, corners) {
            (None, _) | (Some(_), Corners::Ignore) => {
                stripe(dst, dst).mark::<C, SIDES_IGNORED>(masks, back, model, cost);
            }
            (Some([a, b]), Corners::NoCutting) => {
                stripe(a, b).mark::<C, SIDES_BOTH>(masks, back, model, cost);
            }
            (Some([a, b]), Corners::AllowCutting) => {
                stripe(a, b).mark::<C, SIDES_EITHER>(masks, back, model, cost);
            }
        }
        for (m, &bits) in moves[dst..dst + n].iter_mut().zip(&back[..n]) {
            *m |= bits;
        }
    }

    /// Bounds and heuristic of the space, and the overflow check of its magnitudes.
    fn bounds<C: MoveCost>(
        &self,
        neighbourhood: Neighbourhood,
        model: &CostModel,
        cost: &C,
        free: &FreeCells,
        fric: &crate::friction::FrictionTerm,
        rough: &[f32],
    ) -> Result<Bounds, TerrainError> {
        let limit = model.limit();
        let per_metre = cost.min_cost_per_metre(limit);
        let climb_in_heuristic = cost.lower_bound_uses_dz();
        let (heuristic, shortest) = self.heuristic(neighbourhood);
        let fric_min = fric.min_factor(|i| self.free[i] != 0);
        let heuristic = if climb_in_heuristic {
            heuristic
        } else {
            heuristic.scaled(per_metre * fric_min)
        };
        let dg_min = if shortest.is_finite() {
            shortest * per_metre * free.m_min * fric_min
        } else {
            1.0
        };
        let (zmin, zmax) = (free.zmin, free.zmax);
        let relief = if zmax >= zmin {
            model.vertical_scale * (zmax - zmin)
        } else {
            0.0
        };
        let costliest = self.max_move_cost(neighbourhood, cost, limit, relief);
        crate::overflow::check(model, zmax - zmin, rough, costliest, self.z.len())?;
        let longest = self
            .ds
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .fold(0.0, f64::max);
        let max_move = free.m_max * costliest;
        let dg_max = Some(fric.max_cost(max_move, longest)).filter(|v| v.is_finite() && *v > 0.0);
        Ok(Bounds {
            heuristic,
            climb_in_heuristic,
            flat_scale: if climb_in_heuristic {
                per_metre * fric_min
            } else {
                1.0
            },
            fric_min,
            dg_min,
            dg_max,
        })
    }

    /// The largest cost of any move of the neighbourhood before the roughness multiplier, when
    /// no two cells differ by more than `relief` in scaled height.
    fn max_move_cost<C: MoveCost>(
        &self,
        neighbourhood: Neighbourhood,
        cost: &C,
        limit: SlopeLimit,
        relief: f64,
    ) -> f64 {
        let n_dirs = neighbourhood.len();
        self.ds
            .chunks_exact(16)
            .flat_map(|row| row[..n_dirs].iter().copied())
            .filter(|v| v.is_finite())
            .map(|ds| {
                let climb = relief.min(limit.max_up * ds);
                let descent = relief.min(limit.max_down * ds);
                cost.max_cost(ds, climb, descent)
            })
            .fold(0.0, f64::max)
    }

    /// The planar part of the heuristic and the shortest move.
    fn heuristic(&self, neighbourhood: Neighbourhood) -> (Heuristic, f64) {
        let ds = self.ds;
        let n_dirs = neighbourhood.len();
        let dirs_min = |range: core::ops::Range<usize>| {
            ds.chunks_exact(16)
                .flat_map(|row| row[range.clone()].iter().copied())
                .filter(|v| v.is_finite())
                .fold(f64::INFINITY, f64::min)
        };
        let mut a = dirs_min(0..1).min(dirs_min(2..3));
        let mut b = dirs_min(1..2).min(dirs_min(3..4));
        if !a.is_finite() {
            a = if b.is_finite() { b } else { 1.0 };
        }
        if !b.is_finite() {
            b = a;
        }
        let shortest = dirs_min(0..n_dirs);
        let heuristic = match neighbourhood {
            Neighbourhood::Four => Heuristic::Manhattan { a, b },
            Neighbourhood::Eight => {
                let mut d = dirs_min(4..8);
                if !d.is_finite() {
                    d = a + b;
                }
                // Keep the formula a lower bound: d ≤ a + b, and a, b ≤ d.
                let d = d.min(a + b);
                let (a, b) = (a.min(d), b.min(d));
                Heuristic::Octile { a, b, e: d - a - b }
            }
            Neighbourhood::Sixteen => {
                // The largest c with c·(Euclidean length in the smallest cell sizes) below
                // every move's length.
                let mut c: f64 = 1.0;
                for (d, &(dc, dr)) in OFFSETS.iter().enumerate() {
                    let len = dirs_min(d..d + 1);
                    if len.is_finite() {
                        let x = a * f64::from(dc);
                        let y = b * f64::from(dr);
                        c = c.min(len / (x * x + y * y).sqrt());
                    }
                }
                Heuristic::Euclid { a, b, c }
            }
        };
        (heuristic, shortest)
    }
}

/// Local relief `vs·(max − min)` of the finite heights in each 3×3 window.
fn relief(z: &[f32], width: usize, height: usize, vs: f64) -> Vec<f32> {
    let mut out = vec![f32::NAN; z.len()];
    for r in 0..height {
        for c in 0..width {
            if !z[r * width + c].is_finite() {
                continue;
            }
            let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
            for rr in r.saturating_sub(1)..(r + 2).min(height) {
                for cc in c.saturating_sub(1)..(c + 2).min(width) {
                    let v = z[rr * width + cc];
                    if v.is_finite() {
                        lo = lo.min(v);
                        hi = hi.max(v);
                    }
                }
            }
            #[allow(clippy::cast_possible_truncation)]
            {
                out[r * width + c] = (vs * (f64::from(hi) - f64::from(lo))) as f32;
            }
        }
    }
    out
}

impl<C: MoveCost> Space for TerrainSpace<'_, C> {
    fn len(&self) -> usize {
        self.moves.len()
    }

    #[inline]
    fn for_each_successor<F: FnMut(NodeId, f64)>(&self, node: NodeId, visit: F) {
        self.expand(node, visit);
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
        let i = node as usize;
        lstar_core::mem::prefetch(&self.moves, i);
        let z = self.raster.data();
        let w = self.width;
        // Wrapping: ids beyond the raster are harmless hints.
        let mut row = |centre: usize, reach: usize| {
            for j in [centre.wrapping_sub(reach), centre.wrapping_add(reach)] {
                lstar_core::mem::prefetch(z, j);
                #[allow(clippy::cast_possible_truncation)]
                touch(j as NodeId);
            }
        };
        if self.neighbourhood == Neighbourhood::Sixteen {
            for k in 0..5 {
                row((i + k * w).wrapping_sub(2 * w), 2);
            }
        } else {
            row(i.wrapping_sub(w), 1);
            row(i, 1);
            row(i.wrapping_add(w), 1);
        }
    }

    fn dg_min(&self) -> f64 {
        self.dg_min
    }

    fn dg_max(&self) -> Option<f64> {
        self.dg_max
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A seeded splitmix64 stream in `[0, 1)`.
    fn uniform(state: &mut u64) -> f64 {
        *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut x = *state;
        x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        #[allow(clippy::cast_precision_loss)]
        let u = (x ^ (x >> 31)) as f64 / 18_446_744_073_709_551_616.0;
        u
    }

    /// The row-wise mask builder against the per-cell rules `update_cells` uses (an
    /// independent formulation of the same decisions), on small random rasters with nodata,
    /// obstacle marks, every neighbourhood, corner rule and border shape, metric and geographic.
    #[test]
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)] // small random sizes
    fn row_wise_masks_match_the_per_cell_rules() {
        use crate::raster::{Crs, GeoTransform};
        let mut state = 7u64;
        for case in 0..400 {
            let w = 1 + (uniform(&mut state) * 7.0) as usize;
            let h = 1 + (uniform(&mut state) * 7.0) as usize;
            let z: Vec<f32> = (0..w * h)
                .map(|_| {
                    let u = uniform(&mut state);
                    if u < 0.1 {
                        f32::NAN
                    } else {
                        (uniform(&mut state) * 3.0) as f32
                    }
                })
                .collect();
            let mut dem = Raster::new(w, h, z).unwrap();
            if case % 3 == 0 {
                let step = 1.0 / 1200.0;
                let gt = GeoTransform {
                    origin_x: 10.0,
                    origin_y: 60.0,
                    pixel_x: step,
                    pixel_y: -step,
                };
                dem = dem.with_geotransform(gt).unwrap().with_crs(Crs::wgs84());
            }
            let marks: Vec<bool> = (0..w * h).map(|_| uniform(&mut state) < 0.1).collect();
            let neighbourhood = [
                Neighbourhood::Four,
                Neighbourhood::Eight,
                Neighbourhood::Sixteen,
            ][case % 3];
            let corners =
                [Corners::NoCutting, Corners::AllowCutting, Corners::Ignore][case / 3 % 3];
            let options = TerrainOptions {
                corners,
                obstacles: Some(Raster::new(w, h, marks).unwrap()),
                friction: None,
            };
            let limit = 0.2 + uniform(&mut state);
            let model = if case % 7 == 0 {
                CostModel::slope_rule().without_slope_limit()
            } else {
                CostModel::slope_rule()
                    .with_slope_limit(limit, limit * 1.5)
                    .unwrap()
            };
            let space =
                TerrainSpace::with_options(Cow::Borrowed(&dem), neighbourhood, model, &options)
                    .unwrap();
            for i in 0..w * h {
                assert_eq!(space.moves[i], space.decide(i).0, "case {case}, cell {i}");
            }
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
