//! Many-source searches that settle a whole cost field: per node its least cost from the nearest
//! source, its parent on a least-cost path and that source.
//!
//! The field keeps 8 bytes per node (`g`; 12 with the parents, 16 with the sources too; the
//! parents can be kept in one byte instead, as the code of the move into each node, see
//! [`MoveCodes`]), against 16 for the single-pair engine's slots: a cost surface of a large
//! raster is the product itself, so the state is the output and nothing is copied. A settled
//! node is marked by the sign of its `g` (costs are never negative), which also makes the
//! successor test a single comparison; the signs are cleared when the search ends. The
//! open list holds bare node ids (4 bytes per entry) and discards stale entries when popped.
//! Successors are offered through [`Space::for_each_successor_if`] with the test `g(node) +
//! least < g(next)` first, `least` being [`Space::dg_min`] less a margin of 10⁻⁹ (or 0): no move
//! costs less, so no other successor can be improved, and a space that honours the test (the
//! terrain does) skips the costs of the moves into nodes settled before (half of all moves) or
//! already within a move's least cost of `g(node)`.
//!
//! The default queue is Dial's bucket queue over `g` with buckets `dg_min` wide: every successor
//! lands in a later bucket than its parent, so each bucket is emptied in any order and every
//! settled cost is exact (L\* with `w = 0`). Once the frontier is large (8192 open entries), each
//! bucket is put roughly in id order before it is emptied (a counting pass on the top bits of
//! the ids, with scratch space the size of the bucket): on a raster the frontier is then visited
//! in row sweeps whose cells share cache lines, rather than in the order it was reached. On
//! rasters about 3072 cells wide or more (a space that reports [`Space::id_reach`]), a large
//! frontier is instead emptied 8 buckets at a time in skewed bands of ids, so that the cache
//! lines one bucket touches are still cached when the next bucket touches them; the proof that
//! this order settles every node with its least cost is in the `skew` module. Without targets
//! only: the set of nodes settled when the last target is reached depends on the order.
//! [`FieldQueue::Heap`] is the textbook binary heap, kept for comparison.
//!
//! Ties: a node's parent is the first settled of the nodes that give it its least cost, and
//! costs are compared exactly, so on equal costs (flat terrain has many) the parent (and with
//! several sources, the source) depends on the queue, the order within buckets and the band
//! sweep. Each queue is deterministic (the same input gives the same parents), and every
//! parent is on a least-cost path; the queues may pick different ones. The costs themselves do
//! not depend on the order.

use alloc::collections::BinaryHeap;
use alloc::string::String;
use alloc::sync::Arc;
use alloc::vec;
use alloc::vec::Vec;
use core::cell::Cell;
use core::cmp::Ordering as CmpOrdering;
use core::fmt;
use core::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use crate::mem;
use crate::space::{NodeId, Space};

mod skew;
use skew::{Skewed, Sweep, SWEEP};

/// The parent of a source or of a node that was not settled.
pub const NO_PARENT: u32 = u32::MAX;
/// The source of a node that was not settled.
pub const NO_SOURCE: u32 = u32::MAX;
/// The move code of a source (see [`MoveCodes`]).
pub const CODE_SOURCE: u8 = 0;
/// The move code of a node that was not settled (see [`MoveCodes`]).
pub const CODE_NONE: u8 = 255;
/// How many pops ahead of the bucket's end [`Buckets::peek`] looks.
const AHEAD: usize = 2;
/// Open entries from which a bucket is put in id order before it is emptied: about where the
/// frontier's cache lines (cost, heights, move masks: ~3 per entry) outgrow a 2 MB L2; below,
/// the ordering costs more than it saves (BENCHMARKS.md, "Cost surfaces: each bucket in cell
/// order").
const ORDER_MIN: usize = 8192;
/// Settlements between two reads of the cancel flag and two progress updates.
const POLL: u64 = 4096;
/// What the loop keeps of each node's predecessor: nothing, its id, or the code of the move.
const LINKS_NONE: u8 = 0;
const LINKS_IDS: u8 = 1;
const LINKS_CODES: u8 = 2;

/// One-byte codes for the moves of a space whose moves are fixed id differences
/// (`next − node`), such as a raster's neighbourhood: a field that keeps these codes
/// ([`CostField::with_move_codes`]) needs 1 byte per node for its parents instead of 4, and the
/// codes are the backlink raster itself.
///
/// Move `k` of the list given gets code `k + 1`; [`CODE_SOURCE`] marks a source and
/// [`CODE_NONE`] a node not settled.
///
/// # Example
/// ```
/// use lstar_core::{CostField, CsrGraph, MoveCodes};
///
/// // A path 0 → 1 → 2: the only move is "+1".
/// let graph = CsrGraph::from_edges(3, &[(0, 1, 1.0), (1, 2, 1.0)]).unwrap();
/// let codes = MoveCodes::new(&[1]).unwrap();
/// let field = CostField::new().with_move_codes(codes).run(&graph, &[0]).unwrap();
/// assert_eq!(field.moves, vec![0, 1, 1]);
/// assert_eq!(field.path_to(2), vec![0, 1, 2]);
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MoveCodes {
    /// The smallest difference: `table[d - low]` is the code of difference `d`.
    low: isize,
    table: Vec<u8>,
    /// The difference of code `k + 1`.
    deltas: Vec<isize>,
}

impl MoveCodes {
    /// Codes `1, 2, …` for the id differences `deltas`, in order.
    ///
    /// # Errors
    /// [`FieldError::InvalidMoveCodes`] for none, more than 254, a repeated difference, or
    /// differences spanning more than 2²⁴ ids (the lookup table would be too large).
    pub fn new(deltas: &[isize]) -> Result<Self, FieldError> {
        let bad = |why: &str| Err(FieldError::InvalidMoveCodes(why.into()));
        if deltas.is_empty() || deltas.len() > 254 {
            return bad("between 1 and 254 moves are needed");
        }
        let low = *deltas.iter().min().unwrap_or(&0);
        let high = *deltas.iter().max().unwrap_or(&0);
        let span = high.abs_diff(low) + 1;
        if span > 1 << 24 {
            return bad("the moves span more than 2^24 ids");
        }
        let mut table = vec![CODE_NONE; span];
        for (k, &d) in deltas.iter().enumerate() {
            let slot = &mut table[d.abs_diff(low)];
            if *slot != CODE_NONE {
                return bad("two moves have the same id difference");
            }
            *slot = u8::try_from(k + 1).unwrap_or(CODE_NONE);
        }
        Ok(Self {
            low,
            table,
            deltas: deltas.to_vec(),
        })
    }

    /// The code of the move `from → to`; [`CODE_NONE`] if it is not one of the moves.
    #[inline]
    #[must_use]
    #[allow(clippy::cast_possible_wrap)] // ids are below u32::MAX
    pub fn code(&self, from: NodeId, to: NodeId) -> u8 {
        let d = (to as isize).wrapping_sub(from as isize);
        #[allow(clippy::cast_sign_loss)]
        let slot = d.wrapping_sub(self.low) as usize;
        self.table.get(slot).copied().unwrap_or(CODE_NONE)
    }

    /// The id difference `to − from` of a move code (`None` for a source, an unsettled node or
    /// a code not in the table).
    #[must_use]
    pub fn delta(&self, code: u8) -> Option<isize> {
        self.deltas.get(usize::from(code).checked_sub(1)?).copied()
    }
}

/// Which open list a field search uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FieldQueue {
    /// Dial's bucket queue, buckets `dg_min` wide: O(1) per operation, exact.
    #[default]
    Buckets,
    /// A binary heap keyed on `g` (lazy deletion): O(log n) per operation.
    Heap,
}

/// Why a field search stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FieldOutcome {
    /// Every node reachable from the sources (within the cost limit, if any) was settled.
    Exhausted,
    /// Every target was settled; other nodes may be unsettled.
    TargetsSettled,
    /// The cancel flag was set; the field is incomplete.
    Cancelled,
}

/// Why a field search could not start.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum FieldError {
    /// No source was given.
    NoSource,
    /// A source or target is not a node of the space.
    NodeOutOfRange {
        /// The offending id.
        node: NodeId,
        /// Number of nodes of the space.
        len: usize,
    },
    /// The same node was given twice as a source.
    DuplicateSource {
        /// The node.
        node: NodeId,
        /// 0-based positions of its two occurrences.
        first: usize,
        /// The later position.
        second: usize,
    },
    /// The cost limit must be a number `> 0` (NaN is refused).
    InvalidMaxCost(f64),
    /// The bucket queue needs `dg_min > 0` and finite.
    InvalidDgMin(f64),
    /// The space has `u32::MAX` nodes or more.
    TooManyNodes(usize),
    /// A move code table that cannot be built (see [`MoveCodes::new`]).
    InvalidMoveCodes(String),
}

impl fmt::Display for FieldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NoSource => write!(f, "no source given"),
            Self::NodeOutOfRange { node, len } => {
                write!(f, "node {node} is out of range (the space has {len} nodes)")
            }
            Self::DuplicateSource {
                node,
                first,
                second,
            } => write!(
                f,
                "sources {} and {} are the same node {node}",
                first + 1,
                second + 1
            ),
            Self::InvalidMaxCost(c) => write!(f, "cost limit {c} is not a number > 0"),
            Self::InvalidDgMin(d) => write!(
                f,
                "the bucket queue needs a smallest edge cost dg_min > 0, but the space reports {d}"
            ),
            Self::TooManyNodes(n) => write!(f, "{n} nodes exceed the u32 id range"),
            Self::InvalidMoveCodes(why) => write!(f, "move codes: {why}"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for FieldError {}

/// A many-source search: its queue and stopping rules.
///
/// # Example
/// ```
/// use lstar_core::{CostField, CsrGraph, FieldOutcome};
///
/// // 0 → 1 → 2 → 3, and a second source at 3 that reaches 2 more cheaply.
/// let graph = CsrGraph::from_edges(4, &[(0, 1, 1.0), (1, 2, 1.0), (2, 3, 1.0), (3, 2, 0.5)]).unwrap();
/// let field = CostField::new().run(&graph, &[0, 3]).unwrap();
/// assert_eq!(field.outcome, FieldOutcome::Exhausted);
/// assert_eq!(field.g, vec![0.0, 1.0, 0.5, 0.0]);
/// assert_eq!(field.source, vec![0, 0, 1, 1]); // 0-based source numbers
/// assert_eq!(field.path_to(2), vec![3, 2]);
///
/// // Nothing beyond the limit is settled.
/// let near = CostField::new().with_max_cost(0.75).unwrap().run(&graph, &[0]).unwrap();
/// assert_eq!(near.settled, 1);
/// assert!(near.g[1].is_infinite());
/// ```
#[derive(Clone, Debug)]
pub struct CostField {
    queue: FieldQueue,
    max_cost: Option<f64>,
    targets: Vec<NodeId>,
    track_sources: bool,
    track_parents: bool,
    codes: Option<Arc<MoveCodes>>,
    cancel: Option<Arc<AtomicBool>>,
    progress: Option<Arc<AtomicU64>>,
    /// Open entries from which a bucket is put in id order ([`ORDER_MIN`]).
    order_min: usize,
    /// The band sweep for spaces with a bounded id reach; `None`: the plain bucket loop.
    sweep: Option<Sweep>,
}

/// A settled cost field.
#[derive(Clone, Debug, PartialEq)]
pub struct Field {
    /// Least cost from the nearest source; `+∞` where not settled.
    pub g: Vec<f64>,
    /// The previous node on a least-cost path; [`NO_PARENT`] for sources and unsettled nodes.
    /// Empty if not asked for (see [`CostField::with_parents`]) or kept as move codes.
    pub parent: Vec<u32>,
    /// The code of the move into each node ([`MoveCodes`]: [`CODE_SOURCE`] for sources,
    /// [`CODE_NONE`] where not settled); empty unless asked for with
    /// [`CostField::with_move_codes`].
    pub moves: Vec<u8>,
    /// The table the move codes were made with.
    pub codes: Option<Arc<MoveCodes>>,
    /// The 0-based number of the source each node was reached from ([`NO_SOURCE`] if not
    /// settled); empty unless asked for with [`CostField::with_sources`].
    pub source: Vec<u32>,
    /// Nodes settled.
    pub settled: u64,
    /// Edges looked at.
    pub generated: u64,
    /// Why the search stopped.
    pub outcome: FieldOutcome,
}

impl Field {
    /// The nodes from the source to `node`, both included; empty if `node` was not settled or
    /// neither the parents nor the move codes were kept.
    #[must_use]
    pub fn path_to(&self, node: NodeId) -> Vec<NodeId> {
        let mut nodes = Vec::new();
        if !self.g.get(node as usize).is_some_and(|g| g.is_finite()) {
            return nodes;
        }
        if let (Some(codes), false) = (&self.codes, self.moves.is_empty()) {
            let mut at = node;
            nodes.push(at);
            while let Some(d) = codes.delta(self.moves[at as usize]) {
                // A settled node's move leads back to a settled node inside the space.
                #[allow(
                    clippy::cast_possible_truncation,
                    clippy::cast_possible_wrap,
                    clippy::cast_sign_loss
                )]
                {
                    at = (at as isize - d) as NodeId;
                }
                nodes.push(at);
            }
        } else if !self.parent.is_empty() {
            let mut at = node;
            while at != NO_PARENT {
                nodes.push(at);
                at = self.parent[at as usize];
            }
        }
        nodes.reverse();
        nodes
    }

    /// Nodes settled from each source, in source order (needs [`CostField::with_sources`] for
    /// more than one source).
    #[must_use]
    pub fn per_source(&self, sources: usize) -> Vec<u64> {
        if sources == 1 && self.source.is_empty() {
            return vec![self.settled];
        }
        let mut counts = vec![0u64; sources];
        for &s in &self.source {
            if let Some(c) = counts.get_mut(s as usize) {
                *c += 1;
            }
        }
        counts
    }
}

impl Default for CostField {
    fn default() -> Self {
        Self::new()
    }
}

impl CostField {
    /// A search to exhaustion with the bucket queue, keeping the source of each node.
    #[must_use]
    pub fn new() -> Self {
        Self {
            queue: FieldQueue::Buckets,
            max_cost: None,
            targets: Vec::new(),
            track_sources: true,
            track_parents: true,
            codes: None,
            cancel: None,
            progress: None,
            order_min: ORDER_MIN,
            sweep: Some(SWEEP),
        }
    }

    /// The same search with another queue.
    #[must_use]
    pub fn with_queue(self, queue: FieldQueue) -> Self {
        Self { queue, ..self }
    }

    /// Whether to keep the source of each node (4 bytes per node); on by default.
    #[must_use]
    pub fn with_sources(self, track_sources: bool) -> Self {
        Self {
            track_sources,
            ..self
        }
    }

    /// Whether to keep the parent of each node (4 bytes per node), for paths and backlinks; on
    /// by default.
    ///
    /// # Example
    /// ```
    /// use lstar_core::{CostField, CsrGraph};
    ///
    /// let graph = CsrGraph::from_edges(3, &[(0, 1, 1.0), (1, 2, 1.0)]).unwrap();
    /// let lean = CostField::new().with_parents(false).with_sources(false);
    /// let field = lean.run(&graph, &[0]).unwrap();
    /// assert_eq!(field.g, vec![0.0, 1.0, 2.0]);
    /// assert!(field.parent.is_empty() && field.path_to(2).is_empty());
    /// assert_eq!(field.per_source(1), vec![3]); // one source: every settled node is its own
    /// assert_eq!(lean.bytes_per_node(), 8.0);
    /// ```
    #[must_use]
    pub fn with_parents(self, track_parents: bool) -> Self {
        Self {
            track_parents,
            ..self
        }
    }

    /// Keeps the code of the move into each node (1 byte, [`Field::moves`]) instead of the
    /// parent's id (4 bytes): the same links, for spaces whose moves are the id differences
    /// of `codes`. A move outside the table would be recorded as [`CODE_NONE`], so the table
    /// must hold every move of the space.
    ///
    /// # Example
    /// ```
    /// use lstar_core::{CostField, CsrGraph, MoveCodes, CODE_NONE};
    ///
    /// let graph = CsrGraph::from_edges(4, &[(0, 1, 1.0), (1, 3, 1.0), (3, 2, 1.0)]).unwrap();
    /// let codes = MoveCodes::new(&[1, 2, -1]).unwrap();
    /// let search = CostField::new().with_move_codes(codes);
    /// assert_eq!(search.bytes_per_node(), 13.0); // cost 8, source 4, move 1
    /// let field = search.with_max_cost(2.5).unwrap().run(&graph, &[0]).unwrap();
    /// assert_eq!(field.moves, vec![0, 1, CODE_NONE, 2]);
    /// assert!(field.parent.is_empty());
    /// ```
    #[must_use]
    pub fn with_move_codes(self, codes: MoveCodes) -> Self {
        Self {
            codes: Some(Arc::new(codes)),
            track_parents: false,
            ..self
        }
    }

    /// Whether this search keeps the parents, as ids or as move codes.
    #[must_use]
    pub fn keeps_links(&self) -> bool {
        self.track_parents || self.codes.is_some()
    }

    /// Settles nothing whose cost exceeds `max_cost`.
    ///
    /// # Errors
    /// [`FieldError::InvalidMaxCost`] unless `max_cost > 0` (NaN fails).
    pub fn with_max_cost(self, max_cost: f64) -> Result<Self, FieldError> {
        if max_cost > 0.0 {
            Ok(Self {
                max_cost: Some(max_cost),
                ..self
            })
        } else {
            Err(FieldError::InvalidMaxCost(max_cost))
        }
    }

    /// Stops as soon as every node of `targets` is settled (an empty list means no such rule).
    #[must_use]
    pub fn with_targets(self, targets: &[NodeId]) -> Self {
        let mut targets = targets.to_vec();
        targets.sort_unstable();
        targets.dedup();
        Self { targets, ..self }
    }

    /// From how many open entries a bucket is put in id order before it is emptied (the
    /// default is tuned for rasters; `0` always, `usize::MAX` never). The costs do not depend
    /// on it; for tests and measurements.
    #[doc(hidden)]
    #[must_use]
    pub fn with_bucket_order_from(self, order_min: usize) -> Self {
        Self { order_min, ..self }
    }

    /// The shape of the band sweep used on large frontiers of spaces with a bounded
    /// [`Space::id_reach`]: `depth` buckets at a time (`0`: never sweep), `lag` steps between
    /// one bucket and the next (at least 2), bands of at least `band` ids, from `min` open
    /// entries on, whatever the reach (the default sweeps only rasters about 3072 cells wide
    /// or more). The costs do not depend on it; for tests and measurements.
    #[doc(hidden)]
    #[must_use]
    pub fn with_band_sweep(self, depth: usize, lag: usize, band: usize, min: usize) -> Self {
        let sweep = (depth > 0).then_some(Sweep {
            depth,
            lag: lag.max(2),
            band,
            min,
            reach_min: 0,
        });
        Self { sweep, ..self }
    }

    /// Stops with [`FieldOutcome::Cancelled`] soon after `flag` is set (read every 4,096
    /// settlements).
    #[must_use]
    pub fn with_cancel(self, flag: Arc<AtomicBool>) -> Self {
        Self {
            cancel: Some(flag),
            ..self
        }
    }

    /// Stores the number of settled nodes in `counter` every 4,096 settlements, for a progress
    /// bar on another thread.
    #[must_use]
    pub fn with_progress(self, counter: Arc<AtomicU64>) -> Self {
        Self {
            progress: Some(counter),
            ..self
        }
    }

    /// Bytes per node this search keeps for the whole space: `g` (8), the parent and the source
    /// when kept (4 each; the parent as a move code 1); the open list comes on top and scales
    /// with the frontier.
    #[must_use]
    pub fn bytes_per_node(&self) -> f64 {
        let kept = |on: bool| if on { 4.0 } else { 0.0 };
        let code = if self.codes.is_some() { 1.0 } else { 0.0 };
        8.0 + kept(self.track_parents) + kept(self.track_sources) + code
    }

    /// Settles the field of `sources` (source `i` gets number `i`) over `space`.
    ///
    /// # Complexity
    /// With the bucket queue, O(settled nodes + generated edges + `C/dg_min`) where `C` is the
    /// largest settled cost; the heap adds a log factor.
    ///
    /// # Errors
    /// [`FieldError`] for no source, an id out of range, a duplicate source, or a `dg_min` the
    /// bucket queue cannot use.
    pub fn run<S: Space>(&self, space: &S, sources: &[NodeId]) -> Result<Field, FieldError> {
        let n = space.len();
        self.check(n, sources)?;
        match self.queue {
            FieldQueue::Buckets => {
                let df = space.dg_min();
                if !(df.is_finite() && df > 0.0) {
                    return Err(FieldError::InvalidDgMin(df));
                }
                let span = space.dg_max().unwrap_or(df * 64.0);
                let plain = Buckets::new(df, span, self.order_min);
                // The stop on targets depends on the order of settlement: the plain loop keeps
                // the set of cells settled by then as it was.
                match (self.sweep, space.id_reach(), self.targets.is_empty()) {
                    (Some(sweep), Some(reach), true) if reach >= sweep.reach_min => {
                        let mut open = Skewed::new(plain, n, reach, sweep);
                        Ok(self.settle(space, sources, &mut open))
                    }
                    _ => Ok(self.settle(space, sources, &mut { plain })),
                }
            }
            FieldQueue::Heap => Ok(self.settle(space, sources, &mut Heap::default())),
        }
    }

    fn check(&self, n: usize, sources: &[NodeId]) -> Result<(), FieldError> {
        if n >= u32::MAX as usize {
            return Err(FieldError::TooManyNodes(n));
        }
        if sources.is_empty() {
            return Err(FieldError::NoSource);
        }
        for &node in sources.iter().chain(&self.targets) {
            if node as usize >= n {
                return Err(FieldError::NodeOutOfRange { node, len: n });
            }
        }
        let mut order: Vec<(NodeId, usize)> = sources.iter().copied().zip(0..).collect();
        order.sort_unstable();
        for pair in order.windows(2) {
            if pair[0].0 == pair[1].0 {
                return Err(FieldError::DuplicateSource {
                    node: pair[0].0,
                    first: pair[0].1,
                    second: pair[1].1,
                });
            }
        }
        Ok(())
    }

    /// Seeds the sources, runs the loop, and keeps only what was settled.
    fn settle<S: Space, Q: Frontier>(&self, space: &S, sources: &[NodeId], open: &mut Q) -> Field {
        let links = if self.codes.is_some() {
            LINKS_CODES
        } else if self.track_parents {
            LINKS_IDS
        } else {
            LINKS_NONE
        };
        let mut state = State::new(space.len(), self.track_sources, links);
        for (i, &s) in sources.iter().enumerate() {
            state.g[s as usize] = 0.0;
            if let Some(slot) = state.source.get_mut(s as usize) {
                *slot = u32::try_from(i).unwrap_or(NO_SOURCE); // fewer than u32::MAX nodes
            }
            if let Some(slot) = state.code.get_mut(s as usize) {
                *slot = CODE_SOURCE;
            }
            open.push(s, 0.0);
        }
        let mut counts = Counts::default();
        let (s, p) = (&mut state, &mut counts);
        let outcome = match (self.track_sources, links) {
            (true, LINKS_IDS) => self.drain::<S, Q, true, LINKS_IDS>(space, open, s, p),
            (true, LINKS_CODES) => self.drain::<S, Q, true, LINKS_CODES>(space, open, s, p),
            (true, _) => self.drain::<S, Q, true, LINKS_NONE>(space, open, s, p),
            (false, LINKS_IDS) => self.drain::<S, Q, false, LINKS_IDS>(space, open, s, p),
            (false, LINKS_CODES) => self.drain::<S, Q, false, LINKS_CODES>(space, open, s, p),
            (false, _) => self.drain::<S, Q, false, LINKS_NONE>(space, open, s, p),
        };
        if let Some(p) = &self.progress {
            p.store(counts.settled, Ordering::Relaxed);
        }
        state.into_field(counts, outcome, self.codes.clone())
    }

    /// The one loop: pop, skip stale entries, settle, relax the successors. `SOURCES`: whether
    /// the source of each node is kept; `LINKS`: what is kept of its parent (`LINKS_*`);
    /// constants, so the loop has no test for them.
    fn drain<S: Space, Q: Frontier, const SOURCES: bool, const LINKS: u8>(
        &self,
        space: &S,
        open: &mut Q,
        state: &mut State,
        counts: &mut Counts,
    ) -> FieldOutcome {
        let limit = self.max_cost.unwrap_or(f64::INFINITY);
        let mut remaining = self.targets.len();
        let State {
            g,
            parent,
            source,
            code,
        } = state;
        let codes = self.codes.as_deref();
        // Why a bucket's entries may be settled in any order (checked in debug builds).
        let dg_min = space.dg_min();
        let least = least_move_cost(dg_min);
        loop {
            let Some(node) = open.pop() else {
                return FieldOutcome::Exhausted;
            };
            let i = node as usize;
            let g_node = g[i];
            if g_node.is_sign_negative() {
                continue; // settled: a stale entry
            }
            // Fetch what the next settlement reads while this one runs: the frontier of a large
            // raster is far larger than the caches.
            if let Some(ahead) = open.peek() {
                crate::mem::prefetch(g, ahead as usize);
                space.prefetch_successors(ahead, |id| crate::mem::prefetch(g, id as usize));
            }
            g[i] = -g_node;
            counts.settled += 1;
            if let Some(stop) = self.stop_after(node, &mut remaining, counts.settled) {
                return stop;
            }
            let src = if SOURCES { source[i] } else { NO_SOURCE };
            // Shared by the two closures below: the test reads it, the update writes it.
            let cells = Cell::from_mut(&mut g[..]).as_slice_of_cells();
            // A move costs `≥ least`, so `g_node + cost` rounds to `≥ bar`: only a successor
            // above `bar` can be improved; settled ones hold `-g ≤ 0` and fail too. Their costs
            // are then never computed (about half of all moves lead to a node settled before,
            // and many others to one already within a move's least cost of `g_node`).
            let bar = g_node + least;
            let tested = space.for_each_successor_above(node, cells, bar, |next, cost| {
                debug_assert!(
                    cost >= dg_min || dg_min.is_nan(),
                    "move {node} -> {next} costs {cost} < dg_min"
                );
                let g_next = g_node + cost;
                let j = next as usize;
                if g_next < cells[j].get() && g_next <= limit {
                    cells[j].set(g_next);
                    if LINKS == LINKS_IDS {
                        parent[j] = node;
                    }
                    if LINKS == LINKS_CODES {
                        code[j] = codes.map_or(CODE_NONE, |c| c.code(node, next));
                    }
                    if SOURCES {
                        source[j] = src;
                    }
                    open.push(next, g_next);
                }
            });
            counts.generated += u64::from(tested);
        }
    }

    /// Whether the search stops once `node` is settled (the `settled`-th): the last of the
    /// targets (`remaining` of them not settled yet), or a cancel seen at a poll.
    #[inline]
    fn stop_after(
        &self,
        node: NodeId,
        remaining: &mut usize,
        settled: u64,
    ) -> Option<FieldOutcome> {
        if *remaining > 0 && self.targets.binary_search(&node).is_ok() {
            *remaining -= 1;
            if *remaining == 0 {
                return Some(FieldOutcome::TargetsSettled);
            }
        }
        (settled % POLL == 0 && self.poll(settled)).then_some(FieldOutcome::Cancelled)
    }

    /// Publishes progress; whether the search is to stop.
    fn poll(&self, settled: u64) -> bool {
        if let Some(p) = &self.progress {
            p.store(settled, Ordering::Relaxed);
        }
        self.cancel
            .as_ref()
            .is_some_and(|c| c.load(Ordering::Relaxed))
    }
}

/// A cost no move falls below, for the successor test: `dg_min` less a margin of 10⁻⁹, far
/// above the rounding of a `dg_min` computed as a product; 0 (no move skipped) for a `dg_min`
/// that is not a positive number.
fn least_move_cost(dg_min: f64) -> f64 {
    if dg_min > 0.0 && dg_min.is_finite() {
        dg_min * (1.0 - 1e-9)
    } else {
        0.0
    }
}

/// What a search counts.
#[derive(Clone, Copy, Default)]
struct Counts {
    settled: u64,
    generated: u64,
}

/// The per-node arrays of a search: they become the [`Field`].
struct State {
    g: Vec<f64>,
    /// Empty unless parents are kept.
    parent: Vec<u32>,
    /// Empty unless sources are kept.
    source: Vec<u32>,
    /// Empty unless move codes are kept.
    code: Vec<u8>,
}

impl State {
    /// Ordinary pages, not huge ones: on virtual machines that hand free memory back to the
    /// host, a fresh 2 MiB page costs far more to fault in than its fewer TLB misses save
    /// (BENCHMARKS.md, "Cost surfaces: the search loop").
    fn new(n: usize, track_sources: bool, links: u8) -> Self {
        // Every array is written whole here: its pages are mapped in one call.
        let kept = |on: bool, value: u32| {
            if on {
                mem::filled(n, value)
            } else {
                Vec::new()
            }
        };
        Self {
            g: mem::filled(n, f64::INFINITY),
            parent: kept(links == LINKS_IDS, NO_PARENT),
            source: kept(track_sources, NO_SOURCE),
            code: if links == LINKS_CODES {
                mem::filled(n, CODE_NONE)
            } else {
                Vec::new()
            },
        }
    }

    /// The field: settled costs made positive again, and the tentative costs of nodes left
    /// open cleared, as they are not results. After exhaustion there are none (every node
    /// given a cost was queued, so settled).
    fn into_field(
        mut self,
        counts: Counts,
        outcome: FieldOutcome,
        codes: Option<Arc<MoveCodes>>,
    ) -> Field {
        if outcome == FieldOutcome::Exhausted {
            self.g.iter_mut().for_each(|g| *g = g.abs());
        } else {
            for (i, g) in self.g.iter_mut().enumerate() {
                if g.is_sign_negative() {
                    *g = -*g;
                } else if g.is_finite() {
                    *g = f64::INFINITY;
                    if let Some(p) = self.parent.get_mut(i) {
                        *p = NO_PARENT;
                    }
                    if let Some(s) = self.source.get_mut(i) {
                        *s = NO_SOURCE;
                    }
                    if let Some(c) = self.code.get_mut(i) {
                        *c = CODE_NONE;
                    }
                }
            }
        }
        Field {
            g: self.g,
            parent: self.parent,
            source: self.source,
            moves: self.code,
            codes,
            settled: counts.settled,
            generated: counts.generated,
            outcome,
        }
    }
}

/// The open list of a field search: node ids keyed on the `g` they were pushed with.
trait Frontier {
    fn push(&mut self, node: NodeId, g: f64);
    /// The next node to settle (possibly a stale entry of a settled node).
    fn pop(&mut self) -> Option<NodeId>;
    /// An entry [`Frontier::pop`] will return soon, if one is known cheaply: a hint for
    /// prefetching.
    fn peek(&self) -> Option<NodeId>;
}

/// Dial's queue: a ring of unsorted buckets of width `df` over `g`. The bucket being emptied is
/// kept apart from the ring, so that a pop is a bare `Vec::pop` and a peek a bare index.
struct Buckets {
    /// `1 / df`: bucket numbers by a multiplication (monotone in `g`, like the division).
    per_df: f64,
    /// The bucket being emptied, number `base`.
    cur: Vec<NodeId>,
    /// The later buckets: a power of two of them, so that slots are found with a mask. The
    /// slot of `base` is always empty (its entries are in `cur`).
    ring: Vec<Vec<NodeId>>,
    /// Absolute index of the bucket being emptied.
    base: u64,
    /// Entries in `ring`, not counting `cur`.
    pending: usize,
    /// Scratch space of [`bin_order`].
    spare: Vec<NodeId>,
    counts: Vec<u32>,
    /// See [`CostField::with_bucket_order_from`].
    order_min: usize,
}

/// The largest bucket number [`Buckets::bucket`] gives (2⁶²): far beyond any ring.
const BUCKET_CAP: f64 = 4_611_686_018_427_387_904.0;

/// Bins of [`bin_order`].
const BINS: usize = 256;

/// Orders `ids` by their top bits over the range they span (a one-pass counting sort into
/// [`BINS`] bins, each keeping the order it had): close to sorted, for a fraction of a sort's work.
fn bin_order(ids: &mut Vec<NodeId>, spare: &mut Vec<NodeId>, counts: &mut Vec<u32>) {
    let (mut lo, mut hi) = (NodeId::MAX, 0);
    for &id in ids.iter() {
        lo = lo.min(id);
        hi = hi.max(id);
    }
    let span = hi - lo;
    let bits = 32 - span.leading_zeros();
    let shift = bits.saturating_sub(BINS.trailing_zeros());
    counts.clear();
    counts.resize(BINS + 1, 0);
    for &id in ids.iter() {
        counts[((id - lo) >> shift) as usize + 1] += 1;
    }
    for b in 1..=BINS {
        counts[b] += counts[b - 1];
    }
    spare.clear();
    spare.resize(ids.len(), 0);
    for &id in ids.iter() {
        let at = &mut counts[((id - lo) >> shift) as usize];
        spare[*at as usize] = id;
        *at += 1;
    }
    core::mem::swap(ids, spare);
}

impl Buckets {
    fn new(df: f64, span: f64, order_min: usize) -> Self {
        // Keys of open nodes lie within `dg_max` of the current bucket's start.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        // `as usize` + 1 rather than `ceil`, which `core` lacks: a bucket more changes nothing.
        let size =
            (((span / df) as usize).saturating_add(1).clamp(1, 1 << 24) + 2).next_power_of_two();
        Self {
            per_df: 1.0 / df,
            cur: Vec::new(),
            ring: (0..size).map(|_| Vec::new()).collect(),
            base: 0,
            pending: 0,
            spare: Vec::new(),
            counts: Vec::new(),
            order_min,
        }
    }

    /// The bucket of a key `g ≥ 0`: clamped to `[0, BUCKET_CAP]` (one `minsd` and one
    /// `maxsd`) and converted without the saturating conversion's range tests: the same value
    /// as `as u64` for every key `≥ 0` below the cap, which no ring reaches.
    #[inline]
    #[allow(clippy::cast_sign_loss)]
    fn bucket(&self, g: f64) -> u64 {
        let b = g * self.per_df;
        // Comparisons rather than `f64::min`/`max`, so that each is a single instruction; a
        // NaN fails the first and becomes the cap.
        let b = if b < BUCKET_CAP { b } else { BUCKET_CAP };
        let b = if b > 0.0 { b } else { 0.0 };
        // SAFETY: `0 ≤ b ≤ 2⁶²` and `b` is not NaN, so its truncation fits an `i64`, as
        // `to_int_unchecked` requires.
        (unsafe { b.to_int_unchecked::<i64>() }) as u64
    }

    #[inline]
    #[allow(clippy::cast_possible_truncation)]
    fn slot(&self, bucket: u64) -> usize {
        (bucket & (self.ring.len() as u64 - 1)) as usize
    }

    /// Moves on to the next bucket that holds entries, put in id order if the frontier is
    /// large; false if there is none.
    #[inline(never)]
    fn advance(&mut self) -> bool {
        let more = self.next_bucket();
        if more {
            self.order_if_large();
        }
        more
    }

    /// Moves on to the next bucket that holds entries (into `cur`, in the order they came);
    /// false if there is none.
    fn next_bucket(&mut self) -> bool {
        if self.pending == 0 {
            return false;
        }
        loop {
            self.base += 1;
            let slot = self.slot(self.base);
            if !self.ring[slot].is_empty() {
                // `cur` is empty: it becomes the ring's empty slot, keeping its capacity.
                core::mem::swap(&mut self.cur, &mut self.ring[slot]);
                self.pending -= self.cur.len();
                return true;
            }
        }
    }

    /// Puts `cur` in rough id order once the frontier is large.
    fn order_if_large(&mut self) {
        if self.cur.len() + self.pending >= self.order_min {
            // No entry of a bucket improves another of it (moves cost ≥ `df`), so the order
            // is free: by id, the frontier's cells are visited in row sweeps that share cache
            // lines, not scattered.
            bin_order(&mut self.cur, &mut self.spare, &mut self.counts);
        }
    }
}

impl Frontier for Buckets {
    #[inline]
    fn push(&mut self, node: NodeId, g: f64) {
        let b = self.bucket(g);
        // A rounding step can land a successor in the current bucket, never before it.
        if b <= self.base {
            self.cur.push(node);
            return;
        }
        if b - self.base >= self.ring.len() as u64 {
            self.grow_for(node, b);
            return;
        }
        let slot = self.slot(b);
        self.ring[slot].push(node);
        self.pending += 1;
    }

    #[inline]
    fn pop(&mut self) -> Option<NodeId> {
        loop {
            if let Some(node) = self.cur.pop() {
                return Some(node);
            }
            if !self.advance() {
                return None;
            }
        }
    }

    /// The entry after next (the next one was hinted at the previous pop): the loop is short
    /// enough that one settlement does not hide the fetch.
    #[inline]
    fn peek(&self) -> Option<NodeId> {
        let n = self.cur.len();
        self.cur
            .get(n.wrapping_sub(AHEAD))
            .or(self.cur.last())
            .copied()
    }
}

impl Buckets {
    /// Grows the ring for a key beyond it (only without a known `dg_max`).
    #[cold]
    fn grow_for(&mut self, node: NodeId, b: u64) {
        // Re-file by the bucket each entry sits in now: entries of one slot share a bucket.
        let size = self.ring.len() as u64;
        let mut new_size = size;
        while b - self.base >= new_size {
            new_size *= 2;
        }
        let old = core::mem::replace(&mut self.ring, (0..new_size).map(|_| Vec::new()).collect());
        for (slot, entries) in old.into_iter().enumerate() {
            // The absolute bucket of this slot: the first at or after `base` with this residue
            // (the slot of `base` itself is empty).
            let slot = slot as u64;
            let offset = (slot + size - self.base % size) % size;
            let abs = self.base + offset;
            let to = self.slot(abs);
            self.ring[to].extend(entries);
        }
        let to = self.slot(b);
        self.ring[to].push(node);
        self.pending += 1;
    }
}

/// A binary-heap entry ordered so that the lowest `g` comes out first.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Entry(f64, NodeId);

impl Eq for Entry {}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<CmpOrdering> {
        Some(self.cmp(other))
    }
}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> CmpOrdering {
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

/// The binary heap with lazy deletion: superseded entries are popped, then skipped as settled.
#[derive(Default)]
struct Heap(BinaryHeap<Entry>);

impl Frontier for Heap {
    fn push(&mut self, node: NodeId, g: f64) {
        self.0.push(Entry(g, node));
    }

    fn pop(&mut self) -> Option<NodeId> {
        self.0.pop().map(|Entry(_, node)| node)
    }

    fn peek(&self) -> Option<NodeId> {
        self.0.peek().map(|&Entry(_, node)| node)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `0 → 1` costs 1.2, `0 → 2` 2.1, `1 → 2` 1; counts the moves whose cost is asked for.
    struct Triangle {
        dg_min: f64,
        priced: Cell<u32>,
    }

    impl Space for Triangle {
        fn len(&self) -> usize {
            3
        }
        fn for_each_successor<F: FnMut(NodeId, f64)>(&self, node: NodeId, visit: F) {
            self.for_each_successor_if(node, |_| true, visit);
        }
        fn for_each_successor_if<W, F>(&self, node: NodeId, mut wanted: W, mut visit: F)
        where
            W: FnMut(NodeId) -> bool,
            F: FnMut(NodeId, f64),
        {
            let edges: &[(NodeId, f64)] = match node {
                0 => &[(1, 1.2), (2, 2.1)],
                1 => &[(2, 1.0)],
                _ => &[],
            };
            for &(next, cost) in edges {
                if wanted(next) {
                    self.priced.set(self.priced.get() + 1);
                    visit(next, cost);
                }
            }
        }
        fn heuristic(&self, _: NodeId, _: NodeId) -> f64 {
            0.0
        }
        fn dg_min(&self) -> f64 {
            self.dg_min
        }
    }

    /// The clamped conversion gives the saturating one's bucket for every key `≥ 0` below the
    /// cap, and stays defined beyond it (the cap) and for NaN.
    #[test]
    fn bucket_numbers_are_the_saturating_conversions() {
        let queue = Buckets::new(0.37, 10.0, ORDER_MIN);
        let mut g = 0.0f64;
        while g < 1e17 {
            for key in [g, f64::from_bits(g.to_bits() + 1), g * 1.000_000_1] {
                #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
                let want = (key * queue.per_df) as u64;
                assert_eq!(queue.bucket(key), want, "key {key}");
            }
            g = g * 1.7 + 0.05;
        }
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let cap = BUCKET_CAP as u64;
        for key in [1e300, f64::INFINITY, f64::NAN] {
            assert_eq!(queue.bucket(key), cap, "key {key}");
        }
        assert_eq!(queue.bucket(-1.0), 0);
    }

    /// Node 2 is reached at 2.1 before node 1 (at 1.2, one bucket lower) is settled, and no
    /// move costs less than `dg_min` = 1: `1 → 2` cannot improve node 2 and is not priced. With
    /// a looser `dg_min` of 0.4 it must be priced.
    #[test]
    fn moves_within_dg_min_of_the_node_are_not_priced() {
        for queue in [FieldQueue::Buckets, FieldQueue::Heap] {
            for (dg_min, priced) in [(1.0, 2), (0.4, 3)] {
                let space = Triangle {
                    dg_min,
                    priced: Cell::new(0),
                };
                let field = CostField::new()
                    .with_queue(queue)
                    .run(&space, &[0])
                    .unwrap();
                assert_eq!(field.g, [0.0, 1.2, 2.1], "{queue:?}, dg_min {dg_min}");
                assert_eq!(space.priced.get(), priced, "{queue:?}, dg_min {dg_min}");
            }
        }
    }
}
