//! Incremental replanning: D\* Lite (Koenig & Likhachev, 2002, the optimised version).
//!
//! The search runs backwards from the goal, so that a robot that advances (a moving start) keeps
//! every cost-to-goal it already knows; when edges change, only the nodes whose cost-to-goal
//! changes and that can matter for the current start are visited again.
//!
//! LPA\* searches forwards from the start: once the start moves every `g` it holds measures the
//! distance from the wrong node, so a moving start costs a fresh search. D\* Lite is LPA\* over
//! the reversed edges with a key correction `km` for the moving start; it is the one kept here.
//!
//! # Heuristic
//! The keys use `space.heuristic(start, node)`, a lower bound of the cost *from the start to*
//! `node`. Beyond the [`Space`] contract, D\* Lite needs the heuristic to obey the triangle
//! inequality, `h(a, c) ≤ h(a, b) + h(b, c)`, and `h(a, b) ≤ c(a, b)` for every edge. Every
//! heuristic of the form "lower bound of a metric" does (a zero heuristic, grid distances, the
//! terrain heuristics whose lower bound is subadditive). And it must not change when edges do:
//! keys queued earlier stay in the queue and must stay lower bounds, so a heuristic that reads
//! what an update changes (a climb term reading heights) can end a replan above the optimum.
//!
//! # Searches from scratch
//! D\* Lite's own loop is a binary heap with re-keying that evaluates the heuristic for every
//! key: as a search from scratch it is many times slower than L\*. So by default
//! ([`FreshSearch`]) the first plan, and every one after [`reset`](DStarLite::reset), settles
//! the costs to goal with the L\* bucket queue over the reversed edges instead, then derives
//! `rhs` and the queue from them: the state D\* Lite's invariants ask for, from which its loop
//! has (almost) nothing left to do.
//!
//! # Cancelling
//! With a cancel flag ([`with_cancel`](DStarLite::with_cancel)), a replan reads it when it
//! starts and every 1,024 expansions, and returns [`DStarError::Cancelled`] once it is set.
//! Stopping between two expansions is safe: each expansion leaves the invariants holding
//! (`rhs` is the least `c + g` over the successors, the queue holds exactly the nodes with
//! `g ≠ rhs`, its keys are lower bounds), so the work done is kept and the next replan goes on
//! from it. A search from scratch cancelled midway is forgotten instead, and the next replan
//! starts it again: its bucket queue is not kept, and D\* Lite's own loop would finish it slower.
//!
//! # Memory
//! 20 bytes per node (`g`, `rhs` as `f64`, a heap position as `u32`), plus 24 bytes per node in
//! the priority queue (its key and id). Nothing else grows with the number of replans. A search
//! from scratch with the bucket queue holds, while it runs, 8 more bytes per node (its bucket
//! links), a bit per node (settled), 4 bytes per node it reaches and its bucket ring.

mod seed;

pub use seed::FreshSearch;

use alloc::sync::Arc;
use alloc::vec;
use alloc::vec::Vec;
use core::sync::atomic::{AtomicBool, Ordering};

use crate::reverse::ReverseSpace;
use crate::space::{NodeId, Space};
use crate::stats::Stats;

/// A D\* Lite key: `(min(g, rhs) + h(start, node) + km, min(g, rhs))`, compared in order.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
struct Key(f64, f64);

const NOT_QUEUED: u32 = u32::MAX;

/// Expansions (and settlements of a search from scratch) between two reads of the cancel flag.
const CANCEL_POLL: u32 = 1024;

/// Relative slack of the stopping test. Along a straight move on even terrain the heuristic
/// equals the cost, so a node's key can tie with the start's; a rounding error (in the
/// heuristic, a sum of edge costs, or `km`) then leaves a node that matters unprocessed.
/// Processing nodes whose keys tie within this slack is always safe, and the rounding errors
/// are far below it.
const TIE_SLACK: f64 = 1e-10;

/// Whether `k` should still be processed before the start's key `start`.
fn before(k: Key, start: Key) -> bool {
    if start.0.is_finite() {
        k.0 <= start.0 + TIE_SLACK * start.0.abs()
    } else {
        k < start
    }
}

/// A binary min-heap of nodes by key that can find, re-key and remove any node.
#[derive(Clone, Debug, Default)]
struct KeyHeap {
    items: Vec<(Key, NodeId)>,
    /// The index in `items` of each node, or [`NOT_QUEUED`].
    pos: Vec<u32>,
}

impl KeyHeap {
    fn new(len: usize) -> Self {
        Self {
            items: Vec::new(),
            pos: vec![NOT_QUEUED; len],
        }
    }

    fn top(&self) -> Option<(Key, NodeId)> {
        self.items.first().copied()
    }

    fn len(&self) -> usize {
        self.items.len()
    }

    /// Inserts `node` or changes its key.
    fn set(&mut self, node: NodeId, key: Key, stats: &mut Stats) {
        let p = self.pos[node as usize];
        if p == NOT_QUEUED {
            stats.inserts += 1;
            self.items.push((key, node));
            let i = self.items.len() - 1;
            self.place(i);
            self.sift_up(i, stats);
        } else {
            stats.relinks += 1;
            let i = p as usize;
            let old = self.items[i].0;
            self.items[i].0 = key;
            if key < old {
                self.sift_up(i, stats);
            } else {
                self.sift_down(i, stats);
            }
        }
    }

    fn remove(&mut self, node: NodeId, stats: &mut Stats) {
        let p = self.pos[node as usize];
        if p == NOT_QUEUED {
            return;
        }
        stats.pops += 1;
        let i = p as usize;
        self.pos[node as usize] = NOT_QUEUED;
        let last = self.items.pop().expect("a queued node is in the heap");
        if i < self.items.len() {
            let old = self.items[i].0;
            self.items[i] = last;
            self.place(i);
            if last.0 < old {
                self.sift_up(i, stats);
            } else {
                self.sift_down(i, stats);
            }
        }
    }

    fn clear(&mut self) {
        for &(_, n) in &self.items {
            self.pos[n as usize] = NOT_QUEUED;
        }
        self.items.clear();
    }

    fn place(&mut self, i: usize) {
        // The heap holds at most len() < u32::MAX nodes.
        #[allow(clippy::cast_possible_truncation)]
        {
            self.pos[self.items[i].1 as usize] = i as u32;
        }
    }

    fn sift_up(&mut self, mut i: usize, stats: &mut Stats) {
        while i > 0 {
            let parent = (i - 1) / 2;
            if self.items[i].0 < self.items[parent].0 {
                self.items.swap(i, parent);
                self.place(i);
                self.place(parent);
                stats.sift_steps += 1;
                i = parent;
            } else {
                break;
            }
        }
    }

    fn sift_down(&mut self, mut i: usize, stats: &mut Stats) {
        let n = self.items.len();
        loop {
            let (l, r) = (2 * i + 1, 2 * i + 2);
            let mut best = i;
            if l < n && self.items[l].0 < self.items[best].0 {
                best = l;
            }
            if r < n && self.items[r].0 < self.items[best].0 {
                best = r;
            }
            if best == i {
                break;
            }
            self.items.swap(i, best);
            self.place(i);
            self.place(best);
            stats.sift_steps += 1;
            i = best;
        }
    }
}

/// Why a [`DStarLite`] call was refused or stopped. The planner is unchanged after an error,
/// except after [`Cancelled`](DStarError::Cancelled), which keeps the work done.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum DStarError {
    /// A node id is not below the space's `len()`.
    NodeOutOfRange {
        /// The id.
        node: NodeId,
        /// The space's `len()`.
        len: usize,
    },
    /// The planner was built for a space with a different number of nodes.
    SpaceChanged {
        /// Nodes when the planner was built.
        expected: usize,
        /// Nodes of the space passed now.
        got: usize,
    },
    /// The cancel flag ([`DStarLite::with_cancel`]) was set: the replan stopped between two
    /// expansions. The planner stays consistent; once the flag is cleared, the next replan
    /// goes on and gives the exact answer.
    Cancelled,
}

impl core::fmt::Display for DStarError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::NodeOutOfRange { node, len } => {
                write!(f, "node {node} is outside the space (it has {len} nodes)")
            }
            Self::SpaceChanged { expected, got } => write!(
                f,
                "the planner was built for {expected} nodes but the space has {got}"
            ),
            Self::Cancelled => write!(f, "the replan was cancelled"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for DStarError {}

/// What a [`DStarLite::replan`] found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Replan {
    /// The least cost from the current start to the goal, `None` if the goal is unreachable.
    pub cost: Option<f64>,
    /// The work of this replan alone: `expansions` counts nodes made consistent (the nodes it
    /// touched), `generated` the edges it looked at.
    pub stats: Stats,
}

/// D\* Lite: the least cost from a moving start to a fixed goal, kept up to date as edges
/// change.
///
/// Use: build it with [`new`](DStarLite::new) (or [`with_fresh_search`] to choose how searches
/// from scratch are done), call [`replan`](DStarLite::replan); after
/// changing the space, pass the nodes whose *outgoing* edges changed (added, removed or re-priced)
/// to [`notify`](DStarLite::notify); as the robot advances call
/// [`move_start`](DStarLite::move_start); replan again. Always pass the same (changed) space.
///
/// Exact: each replan gives the cost a fresh search on the current space gives, to rounding.
/// Memory: 20 bytes per node (`g`, `rhs`, heap position) and 24 per queued node.
///
/// [`with_fresh_search`]: DStarLite::with_fresh_search
///
/// # Example
/// ```
/// use lstar_core::{DStarLite, NodeId, ReverseSpace, Space};
///
/// /// A dense cost matrix: `cost[u][v]` is the edge u → v, `∞` for none.
/// struct Matrix(Vec<Vec<f64>>);
/// impl Space for Matrix {
///     fn len(&self) -> usize { self.0.len() }
///     fn for_each_successor<F: FnMut(NodeId, f64)>(&self, u: NodeId, mut visit: F) {
///         for (v, &c) in self.0[u as usize].iter().enumerate() {
///             if c.is_finite() { visit(v as NodeId, c); }
///         }
///     }
///     fn heuristic(&self, _: NodeId, _: NodeId) -> f64 { 0.0 }
///     fn dg_min(&self) -> f64 { 1.0 }
/// }
/// impl ReverseSpace for Matrix {
///     fn for_each_predecessor<F: FnMut(NodeId, f64)>(&self, v: NodeId, mut visit: F) {
///         for (u, row) in self.0.iter().enumerate() {
///             if row[v as usize].is_finite() { visit(u as NodeId, row[v as usize]); }
///         }
///     }
/// }
///
/// // 0 → 1 → 3 costs 2; 0 → 2 → 3 costs 3.
/// let inf = f64::INFINITY;
/// let mut graph = Matrix(vec![
///     vec![inf, 1.0, 1.5, inf],
///     vec![inf, inf, inf, 1.0],
///     vec![inf, inf, inf, 1.5],
///     vec![inf, inf, inf, inf],
/// ]);
/// let mut planner = DStarLite::new(&graph, 0, 3).unwrap();
/// assert_eq!(planner.replan(&graph).unwrap().cost, Some(2.0));
///
/// // The edge 1 → 3 becomes expensive: node 1's outgoing edges changed.
/// graph.0[1][3] = 5.0;
/// planner.notify(&graph, &[1]).unwrap();
/// assert_eq!(planner.replan(&graph).unwrap().cost, Some(3.0));
/// assert_eq!(planner.path(&graph).unwrap(), vec![0, 2, 3]);
///
/// // The robot reached node 2.
/// planner.move_start(&graph, 2).unwrap();
/// assert_eq!(planner.replan(&graph).unwrap().cost, Some(1.5));
/// ```
#[derive(Clone, Debug)]
pub struct DStarLite {
    g: Vec<f64>,
    rhs: Vec<f64>,
    heap: KeyHeap,
    start: NodeId,
    goal: NodeId,
    km: f64,
    stats: Stats,
    /// Reused list of nodes to update after an expansion.
    buf: Vec<NodeId>,
    /// How searches from scratch are done.
    fresh: FreshSearch,
    /// A bucket-queue search from scratch is due at the next replan (nothing is known).
    seed_due: bool,
    /// Read when a replan starts and every `poll` expansions.
    cancel: Option<Arc<AtomicBool>>,
    poll: u32,
}

impl DStarLite {
    /// A planner from `start` to `goal` on `space`, with no search done yet; searches from
    /// scratch use the default [`FreshSearch`].
    ///
    /// # Errors
    /// [`DStarError::NodeOutOfRange`] if `start` or `goal` is not a node of `space`.
    pub fn new<S: ReverseSpace>(
        space: &S,
        start: NodeId,
        goal: NodeId,
    ) -> Result<Self, DStarError> {
        let len = space.len();
        for node in [start, goal] {
            if node as usize >= len {
                return Err(DStarError::NodeOutOfRange { node, len });
            }
        }
        let mut planner = Self {
            g: vec![f64::INFINITY; len],
            rhs: vec![f64::INFINITY; len],
            heap: KeyHeap::new(len),
            start,
            goal,
            km: 0.0,
            stats: Stats::default(),
            buf: Vec::new(),
            fresh: FreshSearch::default(),
            seed_due: false,
            cancel: None,
            poll: CANCEL_POLL,
        };
        planner.start_over(space);
        Ok(planner)
    }

    /// The same planner with searches from scratch (the first one included) done by `how`.
    #[must_use]
    pub fn with_fresh_search<S: ReverseSpace>(mut self, space: &S, how: FreshSearch) -> Self {
        self.fresh = how;
        self.stats = Stats::default();
        self.reset(space);
        self
    }

    /// How searches from scratch are done.
    pub fn fresh_search(&self) -> FreshSearch {
        self.fresh
    }

    /// The same planner, whose replans stop with [`DStarError::Cancelled`] soon after `flag`
    /// is set (it is read when a replan starts and every 1,024 expansions). Clear the flag and
    /// replan to go on: the answer is exact.
    ///
    /// # Example
    /// ```
    /// use std::sync::atomic::{AtomicBool, Ordering};
    /// use std::sync::Arc;
    /// use lstar_core::{DStarError, DStarLite, NodeId, ReverseSpace, Space};
    ///
    /// /// 0 → 1 → … → 9, each edge costing 1.
    /// struct Line;
    /// impl Space for Line {
    ///     fn len(&self) -> usize { 10 }
    ///     fn for_each_successor<F: FnMut(NodeId, f64)>(&self, u: NodeId, mut visit: F) {
    ///         if u < 9 { visit(u + 1, 1.0); }
    ///     }
    ///     fn heuristic(&self, _: NodeId, _: NodeId) -> f64 { 0.0 }
    ///     fn dg_min(&self) -> f64 { 1.0 }
    /// }
    /// impl ReverseSpace for Line {
    ///     fn for_each_predecessor<F: FnMut(NodeId, f64)>(&self, v: NodeId, mut visit: F) {
    ///         if v > 0 { visit(v - 1, 1.0); }
    ///     }
    /// }
    ///
    /// let flag = Arc::new(AtomicBool::new(false));
    /// let mut planner = DStarLite::new(&Line, 0, 9).unwrap().with_cancel(Arc::clone(&flag));
    /// flag.store(true, Ordering::Relaxed); // Ctrl-C, from another thread
    /// assert_eq!(planner.replan(&Line), Err(DStarError::Cancelled));
    /// flag.store(false, Ordering::Relaxed);
    /// assert_eq!(planner.replan(&Line).unwrap().cost, Some(9.0));
    /// ```
    #[must_use]
    pub fn with_cancel(mut self, flag: Arc<AtomicBool>) -> Self {
        self.cancel = Some(flag);
        self
    }

    /// Replaces the cancel flag (`None`: replans are never cancelled); see
    /// [`with_cancel`](DStarLite::with_cancel).
    pub fn set_cancel(&mut self, flag: Option<Arc<AtomicBool>>) {
        self.cancel = flag;
    }

    /// Reads the cancel flag every `every` expansions (at least 1) instead of 1,024: for tests
    /// that cancel at a given expansion.
    #[doc(hidden)]
    #[must_use]
    pub fn with_cancel_poll(mut self, every: u32) -> Self {
        self.poll = every.max(1);
        self
    }

    fn cancelled(&self) -> bool {
        self.cancel
            .as_ref()
            .is_some_and(|c| c.load(Ordering::Relaxed))
    }

    /// Queues the goal (D\* Lite's own start), or marks a bucket-queue search due.
    fn start_over<S: ReverseSpace>(&mut self, space: &S) {
        self.km = 0.0;
        if self.fresh == FreshSearch::Keyed {
            self.seed_due = false;
            self.rhs[self.goal as usize] = 0.0;
            let key = self.key(space, self.goal);
            self.heap.set(self.goal, key, &mut self.stats);
        } else {
            self.seed_due = true;
        }
    }

    /// Forgets everything but the start and the goal, as if built anew: the next replan is a
    /// full search. O(nodes).
    pub fn reset<S: ReverseSpace>(&mut self, space: &S) {
        self.g.fill(f64::INFINITY);
        self.rhs.fill(f64::INFINITY);
        self.heap.clear();
        self.start_over(space);
    }

    /// The current start.
    pub fn start(&self) -> NodeId {
        self.start
    }

    /// The goal.
    pub fn goal(&self) -> NodeId {
        self.goal
    }

    /// Nodes waiting in the priority queue.
    pub fn queued(&self) -> usize {
        self.heap.len()
    }

    /// The known cost from `node` to the goal (`∞` if unknown or unreachable), the one-step
    /// lookahead `rhs`. Exact for the start and the nodes of [`path`](DStarLite::path) after a
    /// replan.
    pub fn cost_to_goal(&self, node: NodeId) -> f64 {
        self.rhs
            .get(node as usize)
            .copied()
            .unwrap_or(f64::INFINITY)
    }

    fn check<S: ReverseSpace>(&self, space: &S, node: Option<NodeId>) -> Result<(), DStarError> {
        let len = space.len();
        if len != self.g.len() {
            return Err(DStarError::SpaceChanged {
                expected: self.g.len(),
                got: len,
            });
        }
        match node {
            Some(node) if node as usize >= len => Err(DStarError::NodeOutOfRange { node, len }),
            _ => Ok(()),
        }
    }

    /// Moves the start to `node` (the robot advanced). Costs O(1); the next replan repairs.
    ///
    /// # Errors
    /// [`DStarError::NodeOutOfRange`] or [`DStarError::SpaceChanged`]; the planner is unchanged.
    pub fn move_start<S: ReverseSpace>(
        &mut self,
        space: &S,
        node: NodeId,
    ) -> Result<(), DStarError> {
        self.check(space, Some(node))?;
        // Keys queued so far stay lower bounds: h(old, v) ≤ h(old, new) + h(new, v).
        if !self.seed_due {
            self.km += space.heuristic(self.start, node);
        }
        self.start = node;
        Ok(())
    }

    /// Tells the planner that the outgoing edges of `nodes` changed in `space` (which must be
    /// the changed space). Costs one expansion per node.
    ///
    /// # Errors
    /// [`DStarError::NodeOutOfRange`] (no node is taken then) or [`DStarError::SpaceChanged`].
    pub fn notify<S: ReverseSpace>(
        &mut self,
        space: &S,
        nodes: &[NodeId],
    ) -> Result<(), DStarError> {
        self.check(space, None)?;
        if let Some(&node) = nodes.iter().find(|&&n| n as usize >= self.g.len()) {
            return Err(DStarError::NodeOutOfRange {
                node,
                len: self.g.len(),
            });
        }
        if self.seed_due {
            // The coming search from scratch reads the changed space.
            return Ok(());
        }
        let mut stats = Stats::default();
        for &u in nodes {
            if u != self.goal {
                self.rhs[u as usize] = self.best_successor(space, u, &mut stats);
            }
            self.update_vertex(space, u, &mut stats);
        }
        self.stats += stats;
        Ok(())
    }

    /// Repairs the costs to goal until the start's is exact and returns it.
    ///
    /// # Errors
    /// [`DStarError::SpaceChanged`] if `space` is not the size the planner was built for;
    /// [`DStarError::Cancelled`] if the cancel flag is set (the work done is kept, and counted
    /// in the stats of the next replan that finishes).
    pub fn replan<S: ReverseSpace>(&mut self, space: &S) -> Result<Replan, DStarError> {
        self.check(space, None)?;
        if self.cancelled() {
            return Err(DStarError::Cancelled);
        }
        let mut stats = core::mem::take(&mut self.stats);
        let mut searched = Ok(());
        if self.seed_due {
            searched = self.seed(space, &mut stats);
        }
        if searched.is_ok() {
            searched = self.compute(space, &mut stats);
        }
        if let Err(e) = searched {
            self.stats = stats;
            return Err(e);
        }
        // The loop may stop with the start overconsistent: its rhs is the answer.
        let g = self.rhs[self.start as usize];
        Ok(Replan {
            cost: g.is_finite().then_some(g),
            stats,
        })
    }

    /// The path from the start to the goal after a replan: from each node the successor with
    /// the least edge cost plus cost-to-goal. `None` if the goal is unreachable.
    pub fn path<S: ReverseSpace>(&self, space: &S) -> Option<Vec<NodeId>> {
        let mut node = self.start;
        if !self.rhs.get(node as usize)?.is_finite() {
            return None;
        }
        let mut path = vec![node];
        // A simple path has at most len() nodes; more means a replan is missing.
        while node != self.goal && path.len() <= self.g.len() {
            let mut best = (f64::INFINITY, node);
            space.for_each_successor(node, |v, c| {
                let through = c + self.g[v as usize];
                if through < best.0 {
                    best = (through, v);
                }
            });
            if !best.0.is_finite() {
                return None;
            }
            node = best.1;
            path.push(node);
        }
        (node == self.goal).then_some(path)
    }

    fn key<S: Space>(&self, space: &S, node: NodeId) -> Key {
        let i = node as usize;
        let m = self.g[i].min(self.rhs[i]);
        Key(m + space.heuristic(self.start, node) + self.km, m)
    }

    /// `min over successors v of c(u, v) + g(v)`.
    fn best_successor<S: Space>(&self, space: &S, u: NodeId, stats: &mut Stats) -> f64 {
        let mut best = f64::INFINITY;
        space.for_each_successor(u, |v, c| {
            stats.generated += 1;
            best = best.min(c + self.g[v as usize]);
        });
        best
    }

    fn update_vertex<S: Space>(&mut self, space: &S, u: NodeId, stats: &mut Stats) {
        let i = u as usize;
        // Exact: rhs is always computed by the same additions as the g it is compared with.
        #[allow(clippy::float_cmp)]
        if self.g[i] == self.rhs[i] {
            self.heap.remove(u, stats);
        } else {
            let key = self.key(space, u);
            self.heap.set(u, key, stats);
        }
        stats.peak_open = stats.peak_open.max(self.heap.len() as u64);
    }

    /// D\* Lite's loop, until the start is consistent and no queued key comes before its.
    /// Cancelled between two expansions, where the invariants hold.
    fn compute<S: ReverseSpace>(&mut self, space: &S, stats: &mut Stats) -> Result<(), DStarError> {
        let s = self.start as usize;
        let mut poll = self.poll;
        while let Some((k_old, u)) = self.heap.top() {
            if !(before(k_old, self.key(space, self.start)) || self.rhs[s] > self.g[s]) {
                break;
            }
            poll -= 1;
            if poll == 0 {
                poll = self.poll;
                if self.cancelled() {
                    return Err(DStarError::Cancelled);
                }
            }
            let k_new = self.key(space, u);
            let i = u as usize;
            if k_old < k_new {
                stats.stale_pops += 1;
                self.heap.set(u, k_new, stats);
            } else if self.g[i] > self.rhs[i] {
                stats.expansions += 1;
                self.g[i] = self.rhs[i];
                self.heap.remove(u, stats);
                let gu = self.g[i];
                let goal = self.goal;
                let mut lowered = core::mem::take(&mut self.buf);
                lowered.clear();
                space.for_each_predecessor(u, |p, c| {
                    stats.generated += 1;
                    if p != goal && c + gu < self.rhs[p as usize] {
                        self.rhs[p as usize] = c + gu;
                        lowered.push(p);
                    }
                });
                for &p in &lowered {
                    self.update_vertex(space, p, stats);
                }
                self.buf = lowered;
            } else {
                stats.expansions += 1;
                stats.reexpansions += 1;
                self.raise(space, u, stats);
            }
        }
        Ok(())
    }

    /// The underconsistent case: `g(u)` was too low; forget it and recompute the `rhs` of the
    /// nodes that took their value from it.
    fn raise<S: ReverseSpace>(&mut self, space: &S, u: NodeId, stats: &mut Stats) {
        let g_old = self.g[u as usize];
        self.g[u as usize] = f64::INFINITY;
        let mut from_u = core::mem::take(&mut self.buf);
        from_u.clear();
        space.for_each_predecessor(u, |p, c| {
            stats.generated += 1;
            // Exact: rhs(p) came from u if and only if it is this very sum.
            #[allow(clippy::float_cmp)]
            if p != self.goal && self.rhs[p as usize] == c + g_old {
                from_u.push(p);
            }
        });
        for &p in &from_u {
            self.rhs[p as usize] = self.best_successor(space, p, stats);
            self.update_vertex(space, p, stats);
        }
        self.buf = from_u;
        self.update_vertex(space, u, stats);
    }
}
