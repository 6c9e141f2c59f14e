//! The search engine shared by L\*, A\* and Dijkstra, and their configurations.

use alloc::sync::Arc;
use alloc::vec::Vec;
use core::fmt;
use core::sync::atomic::{AtomicBool, Ordering};

use crate::queue::{DecreaseKeyHeap, LazyBucketQueue, LazyHeap, OpenList, MAX_RING_BUCKETS};
use crate::readable::Readable;
use crate::space::{NodeId, Space};
use crate::stats::Stats;

const NO_PARENT: u32 = u32::MAX;
const UNSEEN: u32 = 0;
const OPEN: u32 = 1;
const CLOSED: u32 = 2;
/// Open again after having been closed: its next expansion is a re-expansion.
const REOPENED: u32 = 3;
const STATE_BITS: u32 = 2;
const STATE_MASK: u32 = (1 << STATE_BITS) - 1;
/// Generations wrap below this, at which point the stamps are cleared once.
const MAX_GENERATION: u32 = u32::MAX >> STATE_BITS;
/// Expansions between two reads of the cancel flag.
const CANCEL_POLL: u64 = 1024;

/// A found path: node ids from start to goal, and its cost.
#[derive(Clone, Debug, PartialEq)]
pub struct Path {
    /// The nodes from start to goal, both included.
    pub nodes: Vec<NodeId>,
    /// The sum of the edge costs along `nodes`.
    pub cost: f64,
}

/// Which limit stopped a search.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Limit {
    /// [`Limits::max_expansions`] was reached.
    Expansions,
    /// The [`Limits::cancel`] flag was set.
    Cancelled,
}

/// How a search ended. A search cannot fail once it has started.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// A least-cost path (within the documented error bound for approximate L\*).
    Found(Path),
    /// The goal cannot be reached from the start.
    Unreachable,
    /// A limit stopped the search before it finished.
    LimitReached(Limit),
}

/// The outcome of a search together with its counters.
#[derive(Clone, Debug, PartialEq)]
pub struct SearchResult {
    /// How the search ended.
    pub outcome: Outcome,
    /// What it did.
    pub stats: Stats,
}

impl Outcome {
    /// The path, if one was found.
    #[must_use]
    pub fn path(&self) -> Option<&Path> {
        match self {
            Outcome::Found(path) => Some(path),
            _ => None,
        }
    }

    /// The path cost, if a path was found.
    #[must_use]
    pub fn cost(&self) -> Option<f64> {
        self.path().map(|p| p.cost)
    }
}

impl SearchResult {
    /// The path cost, if a path was found.
    #[must_use]
    pub fn cost(&self) -> Option<f64> {
        self.outcome.cost()
    }

    /// The path, if one was found.
    #[must_use]
    pub fn path(&self) -> Option<&Path> {
        self.outcome.path()
    }

    /// Whether a path was found.
    #[must_use]
    pub fn is_found(&self) -> bool {
        self.path().is_some()
    }
}

/// Why a search could not start. Each variant names the offending value.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum SearchError {
    /// The L\* weight must lie in `[0, 1)`.
    InvalidWeight(f64),
    /// A bucket width must be a finite number `> 0`.
    InvalidBucketWidth(f64),
    /// An explicit exact bucket width exceeds the safe bound `(1 − w)·dg_min`; use
    /// [`BucketWidth::Approximate`] to accept the error that brings.
    BucketTooWide {
        /// The requested width.
        df: f64,
        /// The largest width that keeps L\* exact for this space.
        bound: f64,
    },
    /// L\* needs `dg_min > 0` and finite; the space reported this.
    InvalidDgMin(f64),
    /// The start or the goal is not a node of the space.
    NodeOutOfRange {
        /// The offending id.
        node: NodeId,
        /// Number of nodes of the space.
        len: usize,
    },
    /// The space has `u32::MAX` nodes or more.
    TooManyNodes(usize),
    /// The L\* bucket ring this space needs, `(1 + w)·dg_max / df` buckets, exceeds
    /// [`LStar::MAX_RING_BUCKETS`]: the edge costs span too wide a range for this `w`. Use a
    /// smaller `w` (at most `max_w`), or A\*.
    ///
    /// A space that reports its [`dg_max`](Space::dg_max) gets this before the search starts. One
    /// that does not gets it as soon as a key falls beyond the largest ring; `buckets` and `max_w`
    /// are then derived from the span the search met, a lower bound of the true one.
    RingTooLarge {
        /// Buckets the ring would need.
        buckets: f64,
        /// The largest weight whose ring fits (0 if none does: then only A\* helps).
        max_w: f64,
        /// With a given bucket width, the smallest width whose ring fits (`None` with the safe
        /// width, which only a smaller `w` widens).
        min_df: Option<f64>,
    },
}

impl fmt::Display for SearchError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidWeight(w) => {
                write!(f, "L* weight w = {} is outside [0, 1)", Readable(*w))
            }
            Self::InvalidBucketWidth(df) => write!(
                f,
                "bucket width df = {} is not a finite number > 0",
                Readable(*df)
            ),
            Self::BucketTooWide { df, bound } => write!(
                f,
                "bucket width df = {} exceeds the exact bound (1 - w)*dg_min = {}; \
                 ask for an approximate search to allow it",
                Readable(*df),
                Readable(*bound)
            ),
            Self::InvalidDgMin(d) => write!(
                f,
                "L* needs a smallest edge cost dg_min > 0, but the space reports {d}"
            ),
            Self::NodeOutOfRange { node, len } => {
                write!(f, "node {node} is out of range (the space has {len} nodes)")
            }
            Self::TooManyNodes(n) => write!(f, "{n} nodes exceed the u32 id range"),
            Self::RingTooLarge {
                buckets,
                max_w,
                min_df,
            } => {
                write!(
                    f,
                    "the L* bucket ring would need {buckets:.3e} buckets (more than {}): the edge \
                     costs span too wide a range for ",
                    LStar::MAX_RING_BUCKETS
                )?;
                if let Some(min_df) = min_df {
                    return write!(f, "this bucket width; use df >= {min_df:.3e} or A*");
                }
                // Below 1e-4 the advice would print as "w <= 0.0000": only A* helps then.
                if *max_w >= 1e-4 {
                    write!(f, "this w; use w <= {max_w:.4} or A*")
                } else {
                    f.write_str("L* at any w; use A*")
                }
            }
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for SearchError {}

/// Limits that stop a search early with [`Outcome::LimitReached`].
#[derive(Clone, Debug, Default)]
pub struct Limits {
    /// Stop after this many expansions.
    pub max_expansions: Option<u64>,
    /// Stop when another thread sets this flag. It is read every 1,024 expansions, so a search
    /// stops at most 1,024 expansions after the flag is set.
    pub cancel: Option<Arc<AtomicBool>>,
}

/// The state of one node: 16 bytes, so that the stamp test and `g` share one cache line.
#[derive(Clone, Copy, Debug)]
struct Slot {
    g: f64,
    parent: u32,
    /// `generation << STATE_BITS | state`; a stamp of an older generation means unseen.
    stamp: u32,
}

impl Slot {
    /// The slot's state in the generation whose stamps are `live | state`: `UNSEEN` for a
    /// stamp of any other generation.
    #[inline]
    fn state(&self, live: u32) -> u32 {
        if self.stamp & !STATE_MASK == live {
            self.stamp & STATE_MASK
        } else {
            UNSEEN
        }
    }
}

const FRESH: Slot = Slot {
    g: f64::INFINITY,
    parent: NO_PARENT,
    stamp: 0,
};

/// Per-node search state, reused across searches through generation stamps. An array of
/// 16-byte structs rather than three arrays: a successor test reads one cache line, not two
/// (measured in BENCHMARKS.md).
#[derive(Clone, Debug, Default)]
struct NodeTable {
    slots: Vec<Slot>,
    generation: u32,
}

impl NodeTable {
    /// Starts a new search over `nodes` nodes in O(1) amortised: nothing is cleared unless the
    /// generation counter wraps.
    fn begin(&mut self, nodes: usize) {
        crate::mem::grow_to(&mut self.slots, nodes, FRESH);
        self.generation += 1;
        if self.generation > MAX_GENERATION {
            self.clear_stamps();
            self.generation = 1;
        }
    }

    /// Starts a generation for `nodes` nodes with `start` open at `g = 0`. Returns `live`: the
    /// stamps of this generation are `live | state`, and any other stamp means unseen.
    fn begin_at(&mut self, nodes: usize, start: NodeId) -> u32 {
        self.begin(nodes);
        let live = self.generation << STATE_BITS;
        self.slots[start as usize] = Slot {
            g: 0.0,
            parent: NO_PARENT,
            stamp: live | OPEN,
        };
        live
    }

    fn clear_stamps(&mut self) {
        for slot in &mut self.slots {
            slot.stamp = 0;
        }
    }

    /// The state of `node` in the current generation (`UNSEEN` for an id beyond the table).
    fn state(&self, node: NodeId) -> u32 {
        match self.slots.get(node as usize) {
            Some(slot) if slot.stamp >> STATE_BITS == self.generation => slot.stamp & STATE_MASK,
            _ => UNSEEN,
        }
    }

    fn path_to(&self, goal: NodeId) -> Vec<NodeId> {
        let mut nodes = Vec::new();
        let mut node = goal;
        while node != NO_PARENT {
            nodes.push(node);
            node = self.slots[node as usize].parent;
        }
        nodes.reverse();
        nodes
    }
}

/// Search state reusable across queries, in the manner of `regex-automata`'s `Cache`.
///
/// A new query does not clear the per-node arrays: generation stamps tell stale entries from
/// live ones, so 10,000 queries on one map pay for the nodes they touch, not for the map.
/// Keep one `Scratch` per thread.
#[derive(Clone, Debug, Default)]
pub struct Scratch {
    nodes: NodeTable,
    buckets: Option<LazyBucketQueue>,
    heap: DecreaseKeyHeap,
    lazy: LazyHeap,
    /// The state of a search loop written for one space ([`crate::kernel`]).
    kernel: crate::kernel::KernelTable,
    /// Whether the last search used `kernel` rather than `nodes`.
    kernel_last: bool,
}

impl Scratch {
    /// Empty scratch state; it grows to the first space it is used on.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Bytes of per-node search state for an algorithm: `g` (8), parent (4) and stamp (4) in one
    /// 16-byte slot, plus the open list's own per-node arrays (L\*: none, its bucket entries are
    /// pooled; A\* decrease-key: 4 for the heap position; lazy: 0). Heap entries (24 bytes per
    /// open node), L\* bucket entries (8 per entry held) and the L\* ring come on top and scale
    /// with the open list, not with the map.
    #[must_use]
    pub fn bytes_per_node(algorithm: &Algorithm) -> usize {
        let base = core::mem::size_of::<f64>() + 2 * core::mem::size_of::<u32>();
        base + match algorithm {
            Algorithm::LStar(_)
            | Algorithm::AStar(AStar {
                heap: HeapKind::Lazy,
            }) => 0,
            Algorithm::AStar(_) | Algorithm::Dijkstra(_) => core::mem::size_of::<u32>(),
        }
    }

    /// Whether `node` was closed (taken out of the open list) by the most recent search run on
    /// this scratch, whatever its algorithm: the nodes it expanded, plus the goal when a path was
    /// found. A node closed and later re-opened counts as expanded. `false` for ids the search
    /// did not reach or that are beyond its space, and before any search.
    ///
    /// O(1) and allocation-free, so a caller can tint expanded cells without wrapping its space.
    ///
    /// # Example
    /// ```
    /// use lstar_core::{CsrGraph, LStar, Limits, Scratch};
    ///
    /// // 0 → 1 → 2, and a dead end 0 → 3 that costs too much to be worth expanding.
    /// let graph = CsrGraph::from_edges(4, &[(0, 1, 1.0), (1, 2, 1.0), (0, 3, 9.0)]).unwrap();
    /// let mut scratch = Scratch::new();
    /// assert!(!scratch.expanded(0));
    /// let found = LStar::default()
    ///     .search_with(&graph, 0, 2, &mut scratch, &Limits::default())
    ///     .unwrap();
    /// assert_eq!(found.cost(), Some(2.0));
    /// let expanded: Vec<bool> = (0..5).map(|n| scratch.expanded(n)).collect();
    /// assert_eq!(expanded, [true, true, true, false, false]); // goal included; 4 is out of range
    /// ```
    #[must_use]
    pub fn expanded(&self, node: NodeId) -> bool {
        let state = if self.kernel_last {
            self.kernel.state(node)
        } else {
            self.nodes.state(node)
        };
        matches!(state, CLOSED | REOPENED)
    }

    /// The node table and open lists for a search loop written for one space; that search
    /// becomes the one [`Scratch::expanded`] answers for.
    pub fn kernel_parts(&mut self) -> crate::kernel::KernelParts<'_> {
        self.kernel_last = true;
        crate::kernel::KernelParts {
            table: &mut self.kernel,
            buckets: &mut self.buckets,
            heap: &mut self.heap,
        }
    }

    /// The generation after which the stamps are cleared and counting restarts at 1.
    #[doc(hidden)]
    pub const MAX_GENERATION: u32 = MAX_GENERATION;

    /// The generation of the last search (0 before the first); for tests of the wrap-around.
    #[doc(hidden)]
    #[must_use]
    pub fn generation(&self) -> u32 {
        self.nodes.generation
    }

    /// Sets the generation counter (at most [`Scratch::MAX_GENERATION`]), so that tests can reach
    /// the wrap-around without 2³⁰ searches. Results do not change: moving forward leaves every
    /// stamp stale, and moving back clears them.
    #[doc(hidden)]
    pub fn force_generation(&mut self, generation: u32) {
        let generation = generation.min(MAX_GENERATION);
        if generation < self.nodes.generation {
            self.nodes.clear_stamps();
        }
        self.nodes.generation = generation;
    }

    /// The L\* bucket queue of the last L\* search, for inspection in tests.
    #[must_use]
    pub fn bucket_queue(&self) -> Option<&LazyBucketQueue> {
        self.buckets.as_ref()
    }
}

/// A space whose heuristic is zero: what turns the engine into Dijkstra.
struct Blind<'a, S>(&'a S);

impl<S: Space> Space for Blind<'_, S> {
    fn len(&self) -> usize {
        self.0.len()
    }
    #[inline]
    fn for_each_successor<F: FnMut(NodeId, f64)>(&self, node: NodeId, visit: F) {
        self.0.for_each_successor(node, visit);
    }
    #[inline]
    fn heuristic(&self, _: NodeId, _: NodeId) -> f64 {
        0.0
    }
    #[inline]
    fn heuristic_to(&self, _: NodeId) -> impl Fn(NodeId) -> f64 + '_ {
        |_| 0.0
    }
    #[inline]
    fn prefetch_successors<F: FnMut(NodeId)>(&self, node: NodeId, touch: F) {
        self.0.prefetch_successors(node, touch);
    }
    fn dg_min(&self) -> f64 {
        self.0.dg_min()
    }
}

fn check_nodes<S: Space>(space: &S, start: NodeId, goal: NodeId) -> Result<(), SearchError> {
    let len = space.len();
    if len >= u32::MAX as usize {
        return Err(SearchError::TooManyNodes(len));
    }
    for node in [start, goal] {
        if node as usize >= len {
            return Err(SearchError::NodeOutOfRange { node, len });
        }
    }
    Ok(())
}

/// The one engine: best-first search on `f = g + w·h`, goal tested on extraction. With `REOPEN`,
/// a closed node whose `g` improves is opened again (which a consistent heuristic with an exact
/// open list never triggers beyond float rounding); without it, a closed node stays closed, so
/// each node is expanded at most once (approximate L\*).
///
/// The successor loop is the hot path of every search (BENCHMARKS.md, "Search core"): it reads
/// one 16-byte slot, tests its stamp and `g` against register-held values, and counts edges in a
/// local; the open list and the heuristic are touched only for improved successors.
fn run<S: Space, Q: OpenList, const REOPEN: bool>(
    space: &S,
    start: NodeId,
    goal: NodeId,
    w: f64,
    table: &mut NodeTable,
    open: &mut Q,
    limits: &Limits,
) -> SearchResult {
    let mut stats = Stats::default();
    let n = space.len();
    let live = table.begin_at(n, start);
    let heuristic = space.heuristic_to(goal);
    let f0 = w * heuristic(start);
    open.reset(n, f0);
    let slots = &mut table.slots[..n];
    open.push(start, f0, 0.0, &mut stats);
    let mut peak = 1usize;
    let mut gate = Checkpoint::new(limits);
    let mut generated = 0u64;

    let outcome = loop {
        let Some(node) = open.pop(&mut stats) else {
            break Outcome::Unreachable;
        };
        let popped_state = slots[node as usize].state(live);
        if popped_state == CLOSED {
            stats.stale_pops += 1;
            continue;
        }
        // Start fetching what the next expansion will read while this one runs: on large maps
        // the frontier is far larger than the caches, and memory latency dominates. (After the
        // stale test, so that a stale pop costs no prefetch.)
        if let Some(ahead) = open.peek() {
            crate::mem::prefetch(slots, ahead as usize);
            space.prefetch_successors(ahead, |id| crate::mem::prefetch(slots, id as usize));
        }
        let slot = &mut slots[node as usize];
        slot.stamp = live | CLOSED;
        let g_node = slot.g;
        if node == goal {
            break Outcome::Found(Path {
                nodes: table.path_to(goal),
                cost: g_node,
            });
        }
        if stats.expansions == gate.at {
            if let Some(stop) = gate.check(stats.expansions, open.overflowed()) {
                break stop;
            }
        }
        stats.expansions += 1;
        if popped_state == REOPENED {
            stats.reexpansions += 1;
        }
        space.for_each_successor(node, |next, cost| {
            generated += 1;
            debug_assert!(cost.is_finite() && cost >= 0.0, "edge cost {cost}");
            // Bounds-checked: the one guard against a space that breaks its id contract.
            let g_next = g_node + cost;
            if let Some(in_open) = relax::<REOPEN>(&mut slots[next as usize], node, g_next, live) {
                let f_next = g_next + w * heuristic(next);
                if in_open {
                    open.decrease(next, f_next, g_next, &mut stats);
                } else {
                    open.push(next, f_next, g_next, &mut stats);
                }
            }
        });
        peak = peak.max(open.len());
    };
    stats.generated = generated;
    stats.peak_open = peak as u64;
    SearchResult { outcome, stats }
}

/// Gives `slot` the path through `parent` at cost `g` if that improves it (and, without
/// `REOPEN`, if the node is not closed). Returns whether the node was in the open list before,
/// or `None` if nothing changed.
#[allow(clippy::inline_always)] // the successor test of every search
#[inline(always)]
fn relax<const REOPEN: bool>(slot: &mut Slot, parent: NodeId, g: f64, live: u32) -> Option<bool> {
    let seen = slot.stamp & !STATE_MASK == live;
    if seen && g >= slot.g {
        return None;
    }
    let old_state = slot.stamp & STATE_MASK;
    if !REOPEN && seen && old_state == CLOSED {
        return None;
    }
    let (new_state, in_open) = match (seen, old_state) {
        (false, _) => (OPEN, false),
        (true, CLOSED) => (REOPENED, false),
        (true, s) => (s, true),
    };
    *slot = Slot {
        g,
        parent,
        stamp: live | new_state,
    };
    Some(in_open)
}

/// When the engine looks at its limits: only when the expansion count reaches `at`, the next
/// multiple of the cancel poll or the expansion limit if lower (the same semantics as testing
/// both at every expansion).
struct Checkpoint<'l> {
    at: u64,
    max_expansions: u64,
    cancel: Option<&'l AtomicBool>,
}

impl<'l> Checkpoint<'l> {
    fn new(limits: &'l Limits) -> Self {
        Self {
            at: 0,
            max_expansions: limits.max_expansions.unwrap_or(u64::MAX),
            cancel: limits.cancel.as_deref(),
        }
    }

    /// The outcome that stops the search after `expansions` expansions, if any; else moves the
    /// checkpoint on.
    fn check(&mut self, expansions: u64, overflowed: bool) -> Option<Outcome> {
        if overflowed {
            // The result is void; the caller reports the overflow.
            return Some(Outcome::Unreachable);
        }
        if expansions >= self.max_expansions {
            return Some(Outcome::LimitReached(Limit::Expansions));
        }
        if expansions % CANCEL_POLL == 0 && self.cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
            return Some(Outcome::LimitReached(Limit::Cancelled));
        }
        self.at = (expansions / CANCEL_POLL + 1)
            .saturating_mul(CANCEL_POLL)
            .min(self.max_expansions);
        None
    }
}

/// The engine without reopening, kept out of line so that the exact engine is compiled as it is
/// alone, inlined into its caller (BENCHMARKS.md, "Approximate L\*": no change per exact search).
#[inline(never)]
fn run_approximate<S: Space>(
    space: &S,
    start: NodeId,
    goal: NodeId,
    w: f64,
    table: &mut NodeTable,
    open: &mut LazyBucketQueue,
    limits: &Limits,
) -> SearchResult {
    run::<S, LazyBucketQueue, false>(space, start, goal, w, table, open, limits)
}

/// How L\* chooses its bucket width `df`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BucketWidth {
    /// `df = (1 − w)·dg_min`, the widest width that keeps the search exact.
    Safe,
    /// An explicit width; must not exceed `(1 − w)·dg_min`, or the search returns
    /// [`SearchError::BucketTooWide`].
    Exact(f64),
    /// Any width `> 0`, accepting error. Nodes of one bucket are expanded in any order, so a node
    /// may be closed before its `g` is optimal; it is then never reopened, so every node is
    /// expanded at most once ([`Stats::reexpansions`] stays 0) and the search does no more work
    /// than a pass over the space. A width within the exact bound `(1 − w)·dg_min` gives the
    /// exact search.
    ///
    /// The price is a bound that grows with the path. With a consistent heuristic, keys never
    /// decrease along an edge, so buckets are emptied in order and a node closed too early got,
    /// through a worse parent, a key at most one bucket above the one its optimal parent would
    /// give: along an optimal path of `k` edges `e₁…e_k`, each edge adds less than
    /// `df − (1 − w)·c(eᵢ)` to the error, and the goal leaving its bucket while a node of that
    /// path is still open adds less than `df`. So the returned cost `C` satisfies
    /// `C* ≤ C < C* + df + (k − 1)·(df − (1 − w)·dg_min)`, at most `C* + k·df`, with
    /// `k ≤ C*/dg_min` (docs/design.md, "Approximate L\*"). Nothing better holds in general: a
    /// detour found first in every bucket is kept.
    Approximate(f64),
}

/// L\*: best-first search whose open list is a ring of unsorted buckets of width `df` over
/// `f = g + w·h` (Niewola & Podsędkowski, J. Intell. Robot. Syst. 91, 2018).
///
/// With a consistent heuristic and `df ≤ (1 − w)·dg_min`, every successor lands in a strictly
/// later bucket than its parent, so every node of the lowest non-empty bucket already has its
/// optimal `g`: the bucket is emptied in any order (LIFO here) and the result is exactly optimal,
/// with float costs.
///
/// # Complexity
/// O(1) per open-list operation; each empty bucket the scan passes costs O(1/64) thanks to a
/// bitmap. Memory: 16 bytes per node (see [`Scratch::bytes_per_node`]), 8 bytes per bucket entry
/// held (a node whose `g` improves while open is pushed again, [`LazyBucketQueue`]), plus the
/// bucket ring:
/// about 4.1 bytes × `(1 + w)/(1 − w) · dg_max/dg_min` buckets, since open keys span at most
/// `(1 + w)·dg_max` and buckets are `(1 − w)·dg_min` wide. On terrain and grids that ratio is
/// small (≈ 282 buckets for Moving AI maps at the default `w`), but on a graph whose edge costs
/// span six orders of magnitude it reaches 2·10⁸ buckets (≈ 800 MB) at `w = 0.99`: choose a
/// smaller `w` there (`w = 0.5` needs 3·10⁶).
///
/// # Example
/// ```
/// use lstar_core::{CsrGraph, LStar};
///
/// let graph = CsrGraph::from_edges(3, &[(0, 1, 0.5), (1, 2, 0.25), (0, 2, 1.0)]).unwrap();
/// let result = LStar::new(0.5).unwrap().search(&graph, 0, 2).unwrap();
/// assert_eq!(result.cost(), Some(0.75));
/// assert_eq!(result.stats.reexpansions, 0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LStar {
    w: f64,
    width: BucketWidth,
}

impl Default for LStar {
    fn default() -> Self {
        Self {
            w: Self::DEFAULT_W,
            width: BucketWidth::Safe,
        }
    }
}

impl LStar {
    /// The default heuristic weight, chosen by measurement (see BENCHMARKS.md, "Search core").
    ///
    /// A higher `w` means fewer expansions but narrower buckets (`df = (1 − w)·dg_min`) and a
    /// larger ring (`(1 + w)/(1 − w)·dg_max/dg_min` buckets). On the 2048×2048 bench the query's
    /// instruction count is lowest at 0.99 (0.95: 1.434 G, 0.99: 1.409 G, 0.999: 1.453 G). On a
    /// generated 4096×4096 DEM with the default slope rule, 0.99 halves the expansions of 0.95
    /// (1.56 M instead of 3.07 M, as the climb term makes `h` strong) and runs fastest
    /// (0.999 expands 1.20 M nodes but scans more empty buckets and was not faster).
    pub const DEFAULT_W: f64 = 0.99;

    /// The most buckets an L\* ring may take (2²⁶, 256 MiB of heads), so that a space whose
    /// edge costs span many orders of magnitude gets [`SearchError::RingTooLarge`] instead of an
    /// allocation failure.
    pub const MAX_RING_BUCKETS: u64 = MAX_RING_BUCKETS;

    /// L\* with weight `w` and the safe bucket width.
    ///
    /// # Errors
    /// [`SearchError::InvalidWeight`] unless `0 ≤ w < 1`.
    pub fn new(w: f64) -> Result<Self, SearchError> {
        if (0.0..1.0).contains(&w) {
            Ok(Self {
                w,
                width: BucketWidth::Safe,
            })
        } else {
            Err(SearchError::InvalidWeight(w))
        }
    }

    /// The same search with another bucket width rule.
    ///
    /// # Errors
    /// [`SearchError::InvalidBucketWidth`] if an explicit width is not finite and `> 0`.
    pub fn with_bucket_width(self, width: BucketWidth) -> Result<Self, SearchError> {
        if let BucketWidth::Exact(df) | BucketWidth::Approximate(df) = width {
            if !(df.is_finite() && df > 0.0) {
                return Err(SearchError::InvalidBucketWidth(df));
            }
        }
        Ok(Self { width, ..self })
    }

    /// The heuristic weight `w`.
    #[must_use]
    pub fn w(&self) -> f64 {
        self.w
    }

    /// The bucket width rule.
    #[must_use]
    pub fn bucket_width(&self) -> BucketWidth {
        self.width
    }

    /// The width this search uses on `space`, and whether it is exact.
    ///
    /// # Errors
    /// [`SearchError::InvalidDgMin`] or [`SearchError::BucketTooWide`].
    pub fn resolve_df<S: Space>(&self, space: &S) -> Result<(f64, bool), SearchError> {
        let dg_min = space.dg_min();
        if !(dg_min.is_finite() && dg_min > 0.0) {
            return Err(SearchError::InvalidDgMin(dg_min));
        }
        let bound = (1.0 - self.w) * dg_min;
        match self.width {
            BucketWidth::Safe => Ok((bound, true)),
            BucketWidth::Exact(df) if df <= bound => Ok((df, true)),
            BucketWidth::Exact(df) => Err(SearchError::BucketTooWide { df, bound }),
            BucketWidth::Approximate(df) => Ok((df, df <= bound)),
        }
    }

    /// [`SearchError::RingTooLarge`] for a ring of `buckets` buckets of width `df`, with the
    /// largest weight whose ring fits.
    fn ring_too_large(&self, buckets: f64, span: f64, dg_min: f64) -> SearchError {
        // The ring spans (1 + w)·dg_max / df buckets. With r = dg_max/dg_min and the safe width,
        // (1 + w)/(1 − w)·r ≤ B gives w ≤ (B − r)/(B + r); a hair below the bound, so that the
        // suggested weight passes the check.
        #[allow(clippy::cast_precision_loss)]
        let fit = MAX_RING_BUCKETS as f64 * 0.999;
        let ratio = span / (1.0 + self.w) / dg_min;
        let max_w = ((fit - ratio) / (fit + ratio)).max(0.0);
        // A given width: a ring of width d spans span / d buckets, so d ≥ span / fit.
        // An exact width above (1 − w)·dg_min is refused, so then only a smaller w can help.
        let wide_enough = span / fit;
        let min_df = match self.width {
            BucketWidth::Exact(_) if wide_enough > (1.0 - self.w) * dg_min => None,
            BucketWidth::Exact(_) | BucketWidth::Approximate(_) => Some(wide_enough),
            BucketWidth::Safe => None,
        };
        SearchError::RingTooLarge {
            buckets,
            max_w,
            min_df,
        }
    }
}

impl Search for LStar {
    /// # Errors
    /// [`SearchError`] if a node is out of range, `dg_min` and the bucket width do not allow the
    /// search, or the costs span more buckets than the ring may hold
    /// ([`SearchError::RingTooLarge`], before the search if the space reports `dg_max`, as soon as
    /// a key falls beyond the ring otherwise).
    fn search_with<S: Space>(
        &self,
        space: &S,
        start: NodeId,
        goal: NodeId,
        scratch: &mut Scratch,
        limits: &Limits,
    ) -> Result<SearchResult, SearchError> {
        check_nodes(space, start, goal)?;
        scratch.kernel_last = false;
        let (df, exact) = self.resolve_df(space)?;
        // Open keys span at most (1 + w)·dg_max above the current bucket (docs/design.md, "The
        // L* ring").
        let span = space.dg_max().map_or(0.0, |d| (1.0 + self.w) * d);
        let buckets = span / df;
        #[allow(clippy::cast_precision_loss)]
        if buckets > MAX_RING_BUCKETS as f64 {
            return Err(self.ring_too_large(buckets, span, space.dg_min()));
        }
        let queue = scratch
            .buckets
            .get_or_insert_with(|| LazyBucketQueue::new(df, span, exact));
        queue.configure(df, span, exact);
        let nodes = &mut scratch.nodes;
        // Approximate mode never reopens a closed node: see `BucketWidth::Approximate`.
        let result = if exact {
            run::<S, LazyBucketQueue, true>(space, start, goal, self.w, nodes, queue, limits)
        } else {
            run_approximate(space, start, goal, self.w, nodes, queue, limits)
        };
        match queue.overflow() {
            #[allow(clippy::cast_precision_loss)]
            Some(needed) => {
                Err(self.ring_too_large(needed as f64, needed as f64 * df, space.dg_min()))
            }
            None => Ok(result),
        }
    }
}

/// Which binary heap A\* uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum HeapKind {
    /// A position index per node and decrease-key in place: the default, measured faster than
    /// [`HeapKind::Lazy`] on the 2048×2048 bench (about 11 % fewer instructions and 10 % less
    /// time; see BENCHMARKS.md).
    #[default]
    DecreaseKey,
    /// Duplicates pushed on improvement, stale entries discarded when popped.
    Lazy,
}

/// A\*: best-first search on `f = g + h` with a binary-heap open list; ties go to higher `g`.
///
/// # Example
/// ```
/// use lstar_core::{AStar, CsrGraph};
///
/// let graph = CsrGraph::from_edges(3, &[(0, 1, 0.5), (1, 2, 0.25), (0, 2, 1.0)]).unwrap();
/// assert_eq!(AStar::default().search(&graph, 0, 2).unwrap().cost(), Some(0.75));
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct AStar {
    /// The heap variant.
    pub heap: HeapKind,
}

impl Search for AStar {
    /// # Errors
    /// [`SearchError::NodeOutOfRange`] or [`SearchError::TooManyNodes`].
    fn search_with<S: Space>(
        &self,
        space: &S,
        start: NodeId,
        goal: NodeId,
        scratch: &mut Scratch,
        limits: &Limits,
    ) -> Result<SearchResult, SearchError> {
        check_nodes(space, start, goal)?;
        scratch.kernel_last = false;
        let nodes = &mut scratch.nodes;
        Ok(match self.heap {
            HeapKind::DecreaseKey => {
                run::<S, _, true>(space, start, goal, 1.0, nodes, &mut scratch.heap, limits)
            }
            HeapKind::Lazy => {
                run::<S, _, true>(space, start, goal, 1.0, nodes, &mut scratch.lazy, limits)
            }
        })
    }
}

/// Dijkstra's algorithm: the engine with a zero heuristic and the decrease-key heap.
///
/// # Example
/// ```
/// use lstar_core::{CsrGraph, Dijkstra};
///
/// let graph = CsrGraph::from_edges(3, &[(0, 1, 0.5), (1, 2, 0.25), (0, 2, 1.0)]).unwrap();
/// assert_eq!(Dijkstra.search(&graph, 0, 2).unwrap().cost(), Some(0.75));
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Dijkstra;

impl Search for Dijkstra {
    /// # Errors
    /// [`SearchError::NodeOutOfRange`] or [`SearchError::TooManyNodes`].
    fn search_with<S: Space>(
        &self,
        space: &S,
        start: NodeId,
        goal: NodeId,
        scratch: &mut Scratch,
        limits: &Limits,
    ) -> Result<SearchResult, SearchError> {
        check_nodes(space, start, goal)?;
        scratch.kernel_last = false;
        let (nodes, heap) = (&mut scratch.nodes, &mut scratch.heap);
        Ok(run::<_, _, true>(
            &Blind(space),
            start,
            goal,
            0.0,
            nodes,
            heap,
            limits,
        ))
    }
}

/// One of the three searches, chosen at run time (for command lines and benchmarks).
///
/// # Example
/// ```
/// use lstar_core::{Algorithm, CsrGraph, Limits, Scratch};
///
/// let graph = CsrGraph::from_edges(2, &[(0, 1, 2.0)]).unwrap();
/// let mut scratch = Scratch::new();
/// for algorithm in Algorithm::all() {
///     let result = algorithm.search_with(&graph, 0, 1, &mut scratch, &Limits::default()).unwrap();
///     assert_eq!(result.cost(), Some(2.0), "{}", algorithm.name());
/// }
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Algorithm {
    /// L\*.
    LStar(LStar),
    /// A\*.
    AStar(AStar),
    /// Dijkstra.
    Dijkstra(Dijkstra),
}

impl Algorithm {
    /// The three searches with their defaults.
    #[must_use]
    pub fn all() -> [Self; 3] {
        [
            Self::LStar(LStar::default()),
            Self::AStar(AStar::default()),
            Self::Dijkstra(Dijkstra),
        ]
    }

    /// A short lower-case name: `lstar`, `astar` or `dijkstra`.
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Self::LStar(_) => "lstar",
            Self::AStar(_) => "astar",
            Self::Dijkstra(_) => "dijkstra",
        }
    }
}

impl Search for Algorithm {
    /// # Errors
    /// As the chosen search.
    fn search_with<S: Space>(
        &self,
        space: &S,
        start: NodeId,
        goal: NodeId,
        scratch: &mut Scratch,
        limits: &Limits,
    ) -> Result<SearchResult, SearchError> {
        match self {
            Self::LStar(a) => Search::search_with(a, space, start, goal, scratch, limits),
            Self::AStar(a) => Search::search_with(a, space, start, goal, scratch, limits),
            Self::Dijkstra(a) => Search::search_with(a, space, start, goal, scratch, limits),
        }
    }
}

/// A least-cost search over any [`Space`]: what [`LStar`], [`AStar`], [`Dijkstra`] and
/// [`Algorithm`] share. Each type also has the two methods as inherent methods, so that
/// `LStar::default().search(&space, start, goal)` works without importing this trait; import it
/// to write code generic over the search.
///
/// # Example
/// ```
/// use lstar_core::{AStar, CsrGraph, LStar, Search};
///
/// fn cost(search: &impl Search, graph: &CsrGraph) -> Option<f64> {
///     search.search(graph, 0, 2).ok()?.cost()
/// }
/// let graph = CsrGraph::from_edges(3, &[(0, 1, 1.0), (1, 2, 1.0), (0, 2, 2.5)]).unwrap();
/// assert_eq!(cost(&LStar::default(), &graph), Some(2.0));
/// assert_eq!(cost(&AStar::default(), &graph), Some(2.0));
/// ```
pub trait Search {
    /// Searches from `start` to `goal`, reusing `scratch` and honouring `limits`.
    ///
    /// # Errors
    /// [`SearchError`] naming why the search could not start (see each implementation).
    fn search_with<S: Space>(
        &self,
        space: &S,
        start: NodeId,
        goal: NodeId,
        scratch: &mut Scratch,
        limits: &Limits,
    ) -> Result<SearchResult, SearchError>;

    /// Searches with fresh scratch state and no limits.
    ///
    /// # Errors
    /// As [`search_with`](Search::search_with).
    fn search<S: Space>(
        &self,
        space: &S,
        start: NodeId,
        goal: NodeId,
    ) -> Result<SearchResult, SearchError> {
        self.search_with(space, start, goal, &mut Scratch::new(), &Limits::default())
    }
}

/// The [`Search`] methods as inherent methods, so that callers need not import the trait.
macro_rules! inherent_search {
    ($($search:ty),*) => {$(
        impl $search {
            /// [`Search::search`]: searches with fresh scratch state and no limits.
            ///
            /// # Errors
            /// As [`Search::search_with`] for this type.
            pub fn search<S: Space>(
                &self,
                space: &S,
                start: NodeId,
                goal: NodeId,
            ) -> Result<SearchResult, SearchError> {
                Search::search(self, space, start, goal)
            }

            /// [`Search::search_with`]: searches from `start` to `goal`, reusing `scratch` and
            /// honouring `limits`.
            ///
            /// # Errors
            /// As [`Search::search_with`] for this type.
            pub fn search_with<S: Space>(
                &self,
                space: &S,
                start: NodeId,
                goal: NodeId,
                scratch: &mut Scratch,
                limits: &Limits,
            ) -> Result<SearchResult, SearchError> {
                Search::search_with(self, space, start, goal, scratch, limits)
            }
        }
    )*};
}

inherent_search!(LStar, AStar, Dijkstra, Algorithm);
