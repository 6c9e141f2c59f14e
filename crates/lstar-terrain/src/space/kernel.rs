//! A search loop written for the terrain grid: L\* and A\* over a [`TerrainSpace`] with the
//! engine's open lists, but the grid's own successor loop and 12-byte node state
//! ([`lstar_core::kernel`]).
//!
//! It finds what the generic engine finds ([`lstar_core::Search`] over the [`lstar_core::Space`] trait), to
//! the bit: the same moves in the same order, the same float operations for costs, keys and the
//! heuristic, the same open list, so the same path, cost and [`Stats`]. What differs is how:
//! the column and row of the expanded node come from one division per expansion and its
//! successors' by adding the move's offsets (the heuristic of an improved successor divides
//! nothing), a node's parent is the 4-bit number of the move that reached it (the path is
//! rebuilt by walking moves back), and the loop holds the space's state in locals instead of
//! reaching it through a closure.

use lstar_core::kernel::{KernelTable, Slot, CLOSED, CODE_MASK, LOW_BITS, OPEN, REOPENED, UNSEEN};
use lstar_core::queue::{LazyBucketQueue, OpenList, MAX_RING_BUCKETS};
use lstar_core::{
    AStar, Algorithm, HeapKind, LStar, Limits, NodeId, Outcome, Path, Scratch, SearchResult, Stats,
};
use pieces::{GridLimits, Step};

use super::{moves_in, Heuristic, TerrainSpace};
use crate::move_cost::MoveCost;
use crate::neighbourhood::{Neighbourhood, OFFSETS};

/// The tag bits of a generation (the bits above the state and the move code).
const LIVE_MASK: u32 = !((1 << LOW_BITS) - 1);

impl<C: MoveCost> TerrainSpace<'_, C> {
    /// Searches from `start` to `goal` with the loop written for this grid, when `algorithm`
    /// is one it serves: exact L\* (a bucket width within `(1 − w)·dg_min`) and A\* with the
    /// decrease-key heap. `None` for anything else (Dijkstra, the lazy heap, approximate L\*,
    /// ids out of range, a search that cannot start or whose L\* ring would outgrow its
    /// bound): the caller then runs the generic engine, which reports such errors.
    ///
    /// The result equals the generic engine's, path, cost and statistics alike, and
    /// [`Scratch::expanded`] answers for it.
    ///
    /// # Example
    /// ```
    /// use lstar_core::{Algorithm, Limits, Scratch};
    /// use lstar_terrain::{CostModel, Neighbourhood, Raster, TerrainSpace};
    ///
    /// let dem = Raster::new(3, 3, vec![0.0f32, 5.0, 0.0,
    ///                                  0.0, 5.0, 0.0,
    ///                                  0.0, 0.5, 0.0]).unwrap();
    /// let space = TerrainSpace::new(&dem, Neighbourhood::Eight, CostModel::slope_rule()).unwrap();
    /// let (start, goal) = (space.node(0, 0).unwrap(), space.node(2, 0).unwrap());
    /// let mut scratch = Scratch::new();
    /// for algorithm in Algorithm::all() {
    ///     let generic = algorithm.search(&space, start, goal).unwrap();
    ///     let limits = Limits::default();
    ///     match space.search_grid(&algorithm, start, goal, &mut scratch, &limits) {
    ///         Some(grid) => assert_eq!(grid, generic),
    ///         None => assert_eq!(algorithm.name(), "dijkstra"), // left to the engine
    ///     }
    /// }
    /// ```
    pub fn search_grid(
        &self,
        algorithm: &Algorithm,
        start: NodeId,
        goal: NodeId,
        scratch: &mut Scratch,
        limits: &Limits,
    ) -> Option<SearchResult> {
        let n = self.moves.len();
        if n >= u32::MAX as usize || start as usize >= n || goal as usize >= n {
            return None;
        }
        match algorithm {
            Algorithm::LStar(lstar) => self.grid_lstar(lstar, start, goal, scratch, limits),
            Algorithm::AStar(AStar {
                heap: HeapKind::DecreaseKey,
            }) => {
                let parts = scratch.kernel_parts();
                let grid = Grid::new(self, goal, 1.0);
                Some(grid.run_any(start, parts.table, parts.heap, limits))
            }
            _ => None,
        }
    }

    /// Exact L\* with the grid loop, sized and checked as [`LStar`] does.
    fn grid_lstar(
        &self,
        lstar: &LStar,
        start: NodeId,
        goal: NodeId,
        scratch: &mut Scratch,
        limits: &Limits,
    ) -> Option<SearchResult> {
        let (df, exact) = lstar.resolve_df(self).ok()?;
        let span = self.dg_max.map_or(0.0, |d| (1.0 + lstar.w()) * d);
        #[allow(clippy::cast_precision_loss)]
        if !exact || span / df > MAX_RING_BUCKETS as f64 {
            return None;
        }
        let parts = scratch.kernel_parts();
        let queue = parts
            .buckets
            .get_or_insert_with(|| LazyBucketQueue::new(df, span, exact));
        queue.configure(df, span, exact);
        let result = Grid::new(self, goal, lstar.w()).run_any(start, parts.table, queue, limits);
        // An outgrown ring voids the result; the engine reports it.
        queue.overflow().is_none().then_some(result)
    }
}

/// What the loop reads, held in locals: the space, the goal, the weight, the moves' offsets.
struct Grid<'g, 'a, C: MoveCost> {
    space: &'g TerrainSpace<'a, C>,
    z: &'g [f32],
    moves: &'g [u16],
    goal: NodeId,
    /// The goal's column, row and (unscaled) height.
    goal_cell: (u32, u32, f64),
    w: f64,
    /// Per move: index offset.
    offsets: [isize; 16],
    /// Per move: the offset of its target's [`Slot`] in bytes (the index offset times 12), so
    /// that a move reaches its target's slot by one addition where the index would take two
    /// more instructions to scale.
    slot_steps: [isize; 16],
    /// Per move: column and row offsets.
    steps: [Step; 16],
    /// Per move code: the bit of the move back to the cell it came from (0 for code
    /// [`START_CODE`], the start's, which has no parent).
    back: [u16; 16],
    /// `[−down, up]` of [`MoveCost::linear_weights`] (zeros when it is `None`).
    weights: [f64; 2],
    /// A factor that no move's cost falls below once multiplied by its length: 1 for linear
    /// weights `≥ 0` (a move costs its length plus a term `≥ 0`), the least cost per metre less
    /// a margin of 10⁻⁹ (far above rounding) for other functions, 0 with roughness or friction
    /// (a cost is `≥ 0`).
    floor: f64,
    /// The space's heuristic, its products by the distances to the goal's column and row
    /// tabulated ([`Planar`]).
    planar: Planar,
    /// Per column: `[a·dc, e·dc]` for the distance `dc` to the goal's column ([`Planar`]).
    cols: Vec<[f64; 2]>,
    /// Per row: `[b·dr, e·dr]` for the distance `dr` to the goal's row.
    rows: Vec<[f64; 2]>,
    /// [`TerrainSpace::climb_in_heuristic`].
    climb: bool,
}

/// How [`Grid::h`] computes the heuristic's planar part: from the per-column and per-row
/// products `[a·dc, e·dc]` and `[b·dr, e·dr]` (the same products [`TerrainSpace::planar_cells`]
/// forms, so the same bits), or by its formula.
#[derive(Clone, Copy, Debug)]
enum Planar {
    /// Octile (Manhattan as octile with `e = 0`, since `x + 0·m` is `x`) with `e ≤ 0`:
    /// `e·min(dc, dr)` is `max(e·dc, e·dr)`, as rounding is monotone.
    Octile,
    /// Euclid: `c·sqrt((a·dc)² + (b·dr)²)` with `a·dc` and `b·dr` from the tables.
    Euclid { scale: f64 },
    /// Octile with `e > 0` (or NaN), which `TerrainSpace` does not make: the formula.
    Formula { a: f64, b: f64, e: f64 },
}

/// [`Grid::planar`], [`Grid::cols`] and [`Grid::rows`] of a space's heuristic towards the cell
/// (`c2`, `r2`).
fn planar_tables(
    heuristic: Heuristic,
    (width, height): (usize, usize),
    (c2, r2): (u32, u32),
) -> (Planar, Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let (a, b, e, planar) = match heuristic {
        Heuristic::Manhattan { a, b } => (a, b, 0.0, Planar::Octile),
        Heuristic::Octile { a, b, e } if e <= 0.0 => (a, b, e, Planar::Octile),
        Heuristic::Octile { a, b, e } => return (Planar::Formula { a, b, e }, vec![], vec![]),
        Heuristic::Euclid { a, b, c } => (a, b, 0.0, Planar::Euclid { scale: c }),
    };
    let table = |len: usize, at: u32, k: f64| {
        (0..len)
            .map(|x| {
                #[allow(clippy::cast_possible_truncation)] // a column or row of the raster
                let d = f64::from((x as u32).abs_diff(at));
                [k * d, e * d]
            })
            .collect()
    };
    (planar, table(width, c2, a), table(height, r2, b))
}

/// [`Grid::floor`] of a space.
fn cost_floor<C: MoveCost>(space: &TerrainSpace<'_, C>) -> f64 {
    if !space.rough.is_empty() || space.fric.is_on() {
        return 0.0;
    }
    match space.cost.linear_weights() {
        Some((up, down)) if up >= 0.0 && down >= 0.0 => 1.0,
        _ => {
            // The contract: `min_cost_per_metre ≤ cost(1, s)` for every allowed slope, and
            // `cost(ds, dh) = ds·cost(1, dh/ds)`.
            let m = space.cost.min_cost_per_metre(space.limit);
            if m.is_finite() && m > 0.0 {
                m * (1.0 - 1e-9)
            } else {
                0.0
            }
        }
    }
}

/// The node being expanded, as its moves read it.
struct Origin<'g> {
    /// Its index, column and row.
    i: usize,
    /// The byte offset of its slot in the node table.
    at: isize,
    c: u32,
    r: u32,
    /// Its height (unscaled) and cost.
    z0: f64,
    g: f64,
    /// The planar lengths of the moves from its row.
    ds: &'g [f64; 16],
}

/// The size of a [`Slot`] (12), as a byte offset.
#[allow(clippy::cast_possible_wrap)] // 12
const SLOT_BYTES: isize = core::mem::size_of::<Slot>() as isize;

/// The move code of the start node (it has no parent): the last code, whose `back` bit is 0.
const START_CODE: u32 = 15;

impl<'g, 'a, C: MoveCost> Grid<'g, 'a, C> {
    fn new(space: &'g TerrainSpace<'a, C>, goal: NodeId, w: f64) -> Self {
        let z = space.raster.data();
        let (c2, r2) = space.div.divmod(goal);
        let steps = core::array::from_fn(|d| Step {
            dc: OFFSETS[d].0,
            dr: OFFSETS[d].1,
        });
        let moves = space.neighbourhood.offsets();
        let (planar, cols, rows) =
            planar_tables(space.heuristic, (space.width, space.height), (c2, r2));
        let back = core::array::from_fn(|d| {
            let reverse = (-OFFSETS[d].0, -OFFSETS[d].1);
            match moves.iter().position(|&o| o == reverse) {
                Some(b) if d < moves.len() && d != START_CODE as usize => 1 << b,
                _ => 0,
            }
        });
        let zg = f64::from(z[goal as usize]);
        Self {
            space,
            z,
            moves: &space.moves,
            goal,
            goal_cell: (c2, r2, zg),
            w,
            offsets: space.offsets,
            slot_steps: space.offsets.map(|o| o * SLOT_BYTES),
            steps,
            back,
            weights: space
                .cost
                .linear_weights()
                .map_or([0.0; 2], |(up, down)| [-down, up]),
            planar,
            cols,
            rows,
            climb: space.climb_in_heuristic,
            floor: cost_floor(space),
        }
    }

    /// The heuristic of cell `j` at (`c`, `r`), not the start: [`TerrainSpace::heuristic_from`]'s
    /// bits.
    ///
    /// With `LIN` (linear weights, and a goal with a height when the climb counts: see
    /// [`Grid::run_any`]) the climb term is `weights[dz ≥ 0]·dz`, which is
    /// [`MoveCost::lower_bound`]'s bits by the contract of [`MoveCost::linear_weights`] as `dz`
    /// is not NaN: the goal has a height and an improved successor is never a nodata cell.
    #[allow(clippy::inline_always)] // once per improved successor
    #[inline(always)]
    fn h<const LIN: bool>(&self, j: usize, c: u32, r: u32) -> f64 {
        let s = self.space;
        let (c2, r2, zg) = self.goal_cell;
        // `TerrainSpace::planar_cells`, its products read from the tables.
        let planar = match self.planar {
            Planar::Octile => {
                let ([x, ec], [y, er]) = self.products(c, r);
                // `e·min(dc, dr)` for `e ≤ 0`; without `f64::max`'s NaN handling.
                x + y + if ec > er { ec } else { er }
            }
            Planar::Euclid { scale } => {
                let ([x, _], [y, _]) = self.products(c, r);
                scale * (x * x + y * y).sqrt()
            }
            Planar::Formula { a, b, e } => {
                let (dc, dr) = (c.abs_diff(c2), r.abs_diff(r2));
                let m = f64::from(dc.min(dr));
                a * f64::from(dc) + b * f64::from(dr) + e * m
            }
        };
        debug_assert_eq!(planar.to_bits(), s.planar_cells(c, r, c2, r2).to_bits());
        if !self.climb {
            return planar;
        }
        debug_assert!(j < self.z.len());
        // SAFETY: `j` is a node of the space (a move's target inside the raster), so
        // `j < z.len()`.
        let zj = unsafe { *self.z.get_unchecked(j) };
        let dz = s.vs * (zg - f64::from(zj));
        let h = if LIN {
            debug_assert!(!dz.is_nan(), "a nodata cell was reached");
            let [w_down, w_up] = self.weights;
            (planar + if dz >= 0.0 { w_up * dz } else { w_down * dz }) * s.fric_min
        } else {
            s.cost.lower_bound(planar, dz, s.limit) * s.fric_min
        };
        debug_assert_eq!(
            h.to_bits(),
            s.heuristic_from(self.z, NodeId::try_from(j).unwrap_or(0), c2, r2, zg)
                .to_bits(),
            "cell {j}"
        );
        h
    }

    /// The tabulated products of column `c` and row `r` of a cell.
    #[allow(clippy::inline_always)] // once per improved successor
    #[inline(always)]
    fn products(&self, c: u32, r: u32) -> ([f64; 2], [f64; 2]) {
        let (c, r) = (c as usize, r as usize);
        debug_assert!(c < self.cols.len() && r < self.rows.len());
        // SAFETY: (`c`, `r`) is the cell of a node of the space, and the tables have one entry
        // per column and per row of the raster.
        unsafe { (*self.cols.get_unchecked(c), *self.rows.get_unchecked(r)) }
    }

    /// [`Grid::run`] compiled for the space's cost terms: one loop per combination of
    /// roughness and friction, so that the successor loop tests neither, and for a cost
    /// function with [`MoveCost::linear_weights`] (both `≥ 0`) or without.
    fn run_any<Q: OpenList>(
        &self,
        start: NodeId,
        table: &mut KernelTable,
        open: &mut Q,
        limits: &Limits,
    ) -> SearchResult {
        let s = self.space;
        // With weights `≥ 0` a move costs at least its length, which `expand` uses. A goal
        // without a height (NaN) makes every climb bound NaN, which only `lower_bound`
        // handles: that search takes the general loop.
        let linear = s
            .cost
            .linear_weights()
            .is_some_and(|(up, down)| up >= 0.0 && down >= 0.0)
            && !(self.climb && self.goal_cell.2.is_nan());
        match (!s.rough.is_empty(), s.fric.is_on(), linear) {
            (false, false, false) => self.run::<Q, false, false, false>(start, table, open, limits),
            (true, false, false) => self.run::<Q, true, false, false>(start, table, open, limits),
            (false, true, false) => self.run::<Q, false, true, false>(start, table, open, limits),
            (true, true, false) => self.run::<Q, true, true, false>(start, table, open, limits),
            (false, false, true) => self.run::<Q, false, false, true>(start, table, open, limits),
            (true, false, true) => self.run::<Q, true, false, true>(start, table, open, limits),
            (false, true, true) => self.run::<Q, false, true, true>(start, table, open, limits),
            (true, true, true) => self.run::<Q, true, true, true>(start, table, open, limits),
        }
    }

    /// The search: the generic engine's loop (`lstar_core`'s `run`) with the grid's expansion;
    /// `ROUGH` and `FRIC` say whether the space has a roughness and a friction term, `LIN`
    /// whether the cost function has linear weights.
    fn run<Q: OpenList, const ROUGH: bool, const FRIC: bool, const LIN: bool>(
        &self,
        start: NodeId,
        table: &mut KernelTable,
        open: &mut Q,
        limits: &Limits,
    ) -> SearchResult {
        let mut stats = Stats::default();
        let n = self.moves.len();
        let live = table.begin(n);
        let slots = &mut table.slots_mut()[..n];
        slots[start as usize].set(0.0, live | OPEN << 4 | START_CODE);
        let (cs, rs) = self.space.div.divmod(start);
        // The start may be a nodata cell: its bound is the general one (see `Grid::h`).
        let f0 = self.w * self.h::<false>(start as usize, cs, rs);
        open.reset(n, f0);
        open.push(start, f0, 0.0, &mut stats);
        let mut peak = 1usize;
        let mut gate = GridLimits::new(limits);
        let mut generated = 0u64;
        let outcome = loop {
            // A closed node's entry is stale (the node was pushed again since, and expanded).
            let fresh = |node: NodeId| {
                debug_assert!((node as usize) < n);
                // SAFETY: the open list holds only the start (checked below `n` by
                // `search_grid`) and targets of moves, which are inside the raster:
                // `node < n == slots.len()`.
                let tag = unsafe { slots.get_unchecked(node as usize) }.tag;
                debug_assert_eq!(tag & LIVE_MASK, live, "a popped node was reached");
                (tag >> 4 & 3 != CLOSED).then_some((node, tag))
            };
            let Some(((node, tag), ahead)) = open.pop_fresh(&mut stats, fresh) else {
                break Outcome::Unreachable;
            };
            let i = node as usize;
            let popped = tag >> 4 & 3;
            if let Some(ahead) = ahead {
                self.prefetch(slots, ahead as usize);
            }
            let slot = unsafe { slots.get_unchecked_mut(i) }; // SAFETY: as in `fresh`
            slot.tag = live | CLOSED << 4 | tag & CODE_MASK;
            let g = slot.g;
            if node == self.goal {
                let nodes = self.path(slots, start);
                break Outcome::Found(Path { nodes, cost: g });
            }
            if stats.expansions == gate.at {
                if let Some(stop) = gate.check(stats.expansions, open.overflowed()) {
                    break stop;
                }
            }
            stats.expansions += 1;
            if popped == REOPENED {
                stats.reexpansions += 1;
            }
            let back = self.back[(tag & CODE_MASK) as usize];
            generated +=
                self.expand::<Q, ROUGH, FRIC, LIN>(slots, live, i, g, back, open, &mut stats);
            peak = peak.max(open.len());
        };
        stats.generated = generated;
        stats.peak_open = peak as u64;
        SearchResult { outcome, stats }
    }

    /// Relaxes the moves of node `i` (at cost `g_node`); returns how many it has.
    ///
    /// `back` is the bit of the move back to the node's parent (or 0): that move is counted
    /// but not priced. The parent's `g` is at most `g_node` (costs are `≥ 0`, and `g` only
    /// falls), so `g_node + cost ≥ g_parent` for any cost and the engine leaves it too.
    #[allow(clippy::inline_always)] // the hot loop
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn expand<Q: OpenList, const ROUGH: bool, const FRIC: bool, const LIN: bool>(
        &self,
        slots: &mut [Slot],
        live: u32,
        i: usize,
        g_node: f64,
        back: u16,
        open: &mut Q,
        stats: &mut Stats,
    ) -> u64 {
        debug_assert!(i < self.moves.len());
        // SAFETY: `i` is a node the open list held (`run`), so `i < moves.len()`.
        // As `u32`: the loop's `bits &= bits − 1` then sets the flags its test needs.
        let mut bits = u32::from(unsafe { *self.moves.get_unchecked(i) });
        if bits == 0 {
            return 0;
        }
        let back = u32::from(back);
        let count = u64::from(moves_in(bits));
        debug_assert!(
            bits & back == 0 || {
                let parent = i.wrapping_add_signed(self.offsets[back.trailing_zeros() as usize]);
                slots[parent].tag & LIVE_MASK == live && slots[parent].g <= g_node
            }
        );
        bits &= !back;
        let from = self.origin(i, g_node);
        debug_assert_eq!(
            (ROUGH, FRIC),
            (!self.space.rough.is_empty(), self.space.fric.is_on())
        );
        debug_assert!(!LIN || self.space.cost.linear_weights().is_some());
        debug_assert!(!LIN || ROUGH || FRIC || self.floor.to_bits() == 1f64.to_bits());
        while bits != 0 {
            let d = bits.trailing_zeros() as usize & 15;
            bits &= bits - 1;
            self.relax::<Q, ROUGH, FRIC, LIN>(slots, live, &from, d, open, stats);
        }
        count
    }

    /// What the moves of node `i` share: its cell, height, cost and row of lengths.
    #[allow(clippy::inline_always)] // the hot loop
    #[inline(always)]
    fn origin(&self, i: usize, g: f64) -> Origin<'g> {
        let s = self.space;
        let z = self.z;
        debug_assert!(s.moves.len() == z.len());
        debug_assert!(s.rough.is_empty() || s.rough.len() == z.len());
        #[allow(clippy::cast_possible_truncation)] // i < len() < u32::MAX
        let (c, r) = s.div.divmod(i as u32);
        // SAFETY: `i < moves.len() == z.len()`.
        let z0 = f64::from(unsafe { *z.get_unchecked(i) });
        let base = if s.uniform { 0 } else { r as usize * 16 };
        debug_assert!(base + 16 <= s.ds.len(), "16 lengths per row, or 16 in all");
        // SAFETY: `ds` holds 16 lengths per row (or 16 in all when `uniform`) and `r` is the
        // row of a cell, so `base + 16 <= ds.len()`.
        let ds = unsafe { &*s.ds.as_ptr().add(base).cast::<[f64; 16]>() };
        #[allow(clippy::cast_possible_wrap)] // a node below u32::MAX, 12 bytes each
        let at = i as isize * SLOT_BYTES;
        Origin {
            i,
            at,
            c,
            r,
            z0,
            g,
            ds,
        }
    }

    /// Relaxes move `d` of the node `from`: skipped before pricing when it cannot improve its
    /// target (see [`Grid::floor`]), else priced, and its target's slot and open entry updated
    /// when it does.
    #[allow(clippy::inline_always)] // the hot loop
    #[inline(always)]
    fn relax<Q: OpenList, const ROUGH: bool, const FRIC: bool, const LIN: bool>(
        &self,
        slots: &mut [Slot],
        live: u32,
        from: &Origin<'_>,
        d: usize,
        open: &mut Q,
        stats: &mut Stats,
    ) {
        let j = from.i.wrapping_add_signed(self.offsets[d]);
        debug_assert!(
            j < self.z.len(),
            "move {d} of cell {} leaves the raster",
            from.i
        );
        debug_assert!(slots.len() == self.z.len());
        let at = from.at + self.slot_steps[d];
        debug_assert_eq!(at.unsigned_abs(), j * size_of::<Slot>());
        // SAFETY: `Grid::moves` sets bit `d` of a cell only when the cell `d` leads to is
        // inside the raster, and `j` is its index, so `j < z.len() == slots.len()`; `at` is
        // `j` times the size of a slot.
        let slot = unsafe { &mut *slots.as_mut_ptr().byte_offset(at) };
        let tag = slot.tag;
        let seen = tag & LIVE_MASK == live;
        // `floor` is 1 for linear weights without roughness or friction: no multiply.
        let least = if LIN && !ROUGH && !FRIC {
            from.ds[d]
        } else {
            from.ds[d] * self.floor
        };
        if seen && from.g + least >= slot.g {
            // The move costs at least `ds[d]·floor` (`Grid::floor`), so `g_node + cost`
            // rounds to at least `g_node + ds[d]·floor`: the test below would skip it too.
            debug_assert!(from.g + self.space.cost_of(from.i, d, j) >= slot.g);
            return;
        }
        let g_next = from.g + self.price::<ROUGH, FRIC, LIN>(from, j, d);
        if seen && g_next >= slot.g {
            return;
        }
        // The state bits: unseen → OPEN, OPEN → OPEN, CLOSED → REOPENED, REOPENED →
        // REOPENED, which is the old state (0 if unseen) with its low bit set; the node is
        // in the open list when that bit was set already.
        let old = if seen { tag & 3 << 4 } else { 0 };
        let in_open = old & OPEN << 4 != 0;
        debug_assert!(!seen || tag >> 4 & 3 != UNSEEN, "a live tag has a state");
        debug_assert_eq!(OPEN | CLOSED, REOPENED);
        #[allow(clippy::cast_possible_truncation)] // d < 16
        slot.set(g_next, live | old | OPEN << 4 | d as u32);
        let step = self.steps[d];
        let (cj, rj) = (
            from.c.wrapping_add_signed(step.dc),
            from.r.wrapping_add_signed(step.dr),
        );
        let f_next = g_next + self.w * self.h::<LIN>(j, cj, rj);
        #[allow(clippy::cast_possible_truncation)] // j < len() < u32::MAX
        let next = j as NodeId;
        if in_open {
            open.decrease(next, f_next, g_next, stats);
        } else {
            open.push(next, f_next, g_next, stats);
        }
    }

    /// The cost of move `d` from `from` to cell `j`: [`TerrainSpace::cost_of`]'s operations,
    /// the function's linear weights used when `LIN`, and no test for a term the space lacks.
    #[allow(clippy::inline_always)] // the hot loop
    #[inline(always)]
    fn price<const ROUGH: bool, const FRIC: bool, const LIN: bool>(
        &self,
        from: &Origin<'_>,
        j: usize,
        d: usize,
    ) -> f64 {
        let s = self.space;
        // SAFETY: `j` is the target of an accepted move (`relax`), inside the raster, and
        // `rough` when not empty has one entry per cell.
        let zj = unsafe { *self.z.get_unchecked(j) };
        let dh = s.vs * (f64::from(zj) - from.z0);
        let ds = from.ds[d];
        let mut cost = if LIN {
            // `MoveCost::cost` to the bit, by its contract.
            ds + self.weights[usize::from(dh >= 0.0)] * dh
        } else {
            s.cost.cost(ds, dh)
        };
        debug_assert!(!LIN || cost.to_bits() == s.cost.cost(ds, dh).to_bits());
        if ROUGH {
            cost *= 1.0 + s.k * f64::from(unsafe { *s.rough.get_unchecked(j) });
        }
        if FRIC {
            cost = s.fric.apply(cost, ds, from.i, j);
        }
        debug_assert!(cost.is_finite() && cost >= 0.0, "edge cost {cost}");
        debug_assert_eq!(cost.to_bits(), s.cost_of(from.i, d, j).to_bits());
        cost
    }

    /// Fetches what the expansion of `node` will read: its move mask, and per row of its
    /// neighbourhood the heights (one line holds the row's three or five, unless they straddle
    /// two) and the slots at both ends (36 or 60 bytes, often on two lines).
    #[inline]
    fn prefetch(&self, slots: &[Slot], node: usize) {
        use lstar_core::mem::prefetch;
        prefetch(self.moves, node);
        let w = self.space.width;
        let row = |centre: usize, reach: usize| {
            // Wrapping: ids beyond the raster are harmless hints.
            prefetch(self.z, centre);
            prefetch(slots, centre.wrapping_sub(reach));
            prefetch(slots, centre.wrapping_add(reach));
        };
        if self.space.neighbourhood == Neighbourhood::Sixteen {
            for k in 0..5 {
                row((node + k * w).wrapping_sub(2 * w), 2);
            }
        } else {
            row(node.wrapping_sub(w), 1);
            row(node, 1);
            row(node.wrapping_add(w), 1);
        }
    }

    /// The path from `start` to the goal, walking the move codes back from the goal.
    fn path(&self, slots: &[Slot], start: NodeId) -> Vec<NodeId> {
        let mut nodes = vec![self.goal];
        let mut node = self.goal as usize;
        while node != start as usize {
            let d = (slots[node].tag & CODE_MASK) as usize;
            node = node.wrapping_add_signed(-self.offsets[d]);
            debug_assert!(nodes.len() <= slots.len(), "the move codes form a cycle");
            #[allow(clippy::cast_possible_truncation)] // a node id
            nodes.push(node as NodeId);
        }
        nodes.reverse();
        nodes
    }
}

/// Small pieces of the loop.
mod pieces {
    use core::sync::atomic::{AtomicBool, Ordering};

    use lstar_core::{Limit, Limits, Outcome};

    /// Expansions between two reads of the cancel flag (as the engine).
    const CANCEL_POLL: u64 = 1024;

    /// A move: its column and row offsets.
    #[derive(Clone, Copy, Debug)]
    pub(super) struct Step {
        pub(super) dc: i32,
        pub(super) dr: i32,
    }

    /// The engine's limit checkpoint: looked at only when the expansion count reaches `at`.
    pub(super) struct GridLimits<'l> {
        pub(super) at: u64,
        max_expansions: u64,
        cancel: Option<&'l AtomicBool>,
    }

    impl<'l> GridLimits<'l> {
        pub(super) fn new(limits: &'l Limits) -> Self {
            Self {
                at: 0,
                max_expansions: limits.max_expansions.unwrap_or(u64::MAX),
                cancel: limits.cancel.as_deref(),
            }
        }

        /// The outcome that stops the search after `expansions` expansions, if any; else moves
        /// the checkpoint on.
        pub(super) fn check(&mut self, expansions: u64, overflowed: bool) -> Option<Outcome> {
            if overflowed {
                // The result is void; the caller hands the search to the engine.
                return Some(Outcome::Unreachable);
            }
            if expansions >= self.max_expansions {
                return Some(Outcome::LimitReached(Limit::Expansions));
            }
            if expansions % CANCEL_POLL == 0
                && self.cancel.is_some_and(|c| c.load(Ordering::Relaxed))
            {
                return Some(Outcome::LimitReached(Limit::Cancelled));
            }
            self.at = (expansions / CANCEL_POLL + 1)
                .saturating_mul(CANCEL_POLL)
                .min(self.max_expansions);
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use lstar_core::rng::SplitMix64;

    use super::{planar_tables, Heuristic, Planar};

    /// The tables' octile and Euclid values against the formula of `planar_cells`, to the bit,
    /// on rasters far larger than the searches of `tests/grid_search.rs` can afford.
    #[test]
    fn tables_give_the_formulas_bits() {
        let mut rng = SplitMix64::new(0x007A_B1E5);
        for _ in 0..200 {
            let (a, b) = (0.01 + 100.0 * rng.next_f64(), 0.01 + 100.0 * rng.next_f64());
            let e = (a * a + b * b).sqrt() - a - b;
            #[allow(clippy::cast_possible_truncation)] // below 2^20
            let (width, height) = (1 + rng.below(1 << 20) as u32, 1 + rng.below(1 << 20) as u32);
            #[allow(clippy::cast_possible_truncation)]
            let goal = (
                rng.below(u64::from(width)) as u32,
                rng.below(u64::from(height)) as u32,
            );
            let size = (width as usize, height as usize);
            for heuristic in [
                Heuristic::Octile { a, b, e },
                Heuristic::Manhattan { a, b },
                Heuristic::Euclid {
                    a,
                    b,
                    c: 1.0 + rng.next_f64(),
                },
            ] {
                let (planar, cols, rows) = planar_tables(heuristic, size, goal);
                for _ in 0..200 {
                    #[allow(clippy::cast_possible_truncation)]
                    let (c, r) = (
                        rng.below(u64::from(width)) as u32,
                        rng.below(u64::from(height)) as u32,
                    );
                    let (dc, dr) = (c.abs_diff(goal.0), r.abs_diff(goal.1));
                    let m = f64::from(dc.min(dr));
                    let (dc, dr) = (f64::from(dc), f64::from(dr));
                    let ([x, ec], [y, er]) = (cols[c as usize], rows[r as usize]);
                    let (want, got) = match (heuristic, planar) {
                        (Heuristic::Octile { a, b, e }, Planar::Octile) => (
                            a * dc + b * dr + e * m,
                            x + y + if ec > er { ec } else { er },
                        ),
                        (Heuristic::Manhattan { a, b }, Planar::Octile) => {
                            (a * dc + b * dr, x + y + if ec > er { ec } else { er })
                        }
                        (Heuristic::Euclid { a, b, c }, Planar::Euclid { scale }) => {
                            let (p, q) = (a * dc, b * dr);
                            (c * (p * p + q * q).sqrt(), scale * (x * x + y * y).sqrt())
                        }
                        other => panic!("unexpected table kind {other:?}"),
                    };
                    assert_eq!(want.to_bits(), got.to_bits(), "{heuristic:?} at ({c}, {r})");
                }
            }
        }
    }
}
