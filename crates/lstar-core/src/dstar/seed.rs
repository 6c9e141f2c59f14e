//! A D\* Lite search from scratch with the L\* bucket queue.
//!
//! D\* Lite is correct from any `g` as long as its invariants hold: `rhs(u)` is
//! `min over successors v of c(u, v) + g(v)` (0 at the goal) and the queue holds exactly the
//! nodes with `g ≠ rhs`, keyed by the current start. So the costs to goal may come from any
//! search, here one over the reversed edges with the L\* open list ([`BucketQueue`]): O(1) per
//! node, directed at the start by `h(start, ·)`, and exact for every node it settles. It keeps
//! D\* Lite's own state as it goes: settling `u` sums `c + g(u)` into the `rhs` of every
//! predecessor (the very additions D\* Lite makes, settled or not), so at the end `rhs` is the
//! least sum over the settled successors, as the invariant wants, and `g = rhs` holds bit for
//! bit on the settled nodes unless rounding lowered an `rhs` later. The open nodes (`g = ∞`) and
//! any such node are queued with their keys, and D\* Lite's loop does the rest.

use alloc::vec::Vec;
use core::sync::atomic::Ordering;

use crate::queue::{BucketQueue, OpenList};
use crate::reverse::ReverseSpace;
use crate::search::LStar;
use crate::space::NodeId;
use crate::stats::Stats;

use super::{DStarError, DStarLite};

/// How [`DStarLite`] searches from scratch (its first replan and each one after
/// [`reset`](DStarLite::reset)). Every way gives the same costs; they differ in speed and in
/// what is known for later replans.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum FreshSearch {
    /// D\* Lite's own loop from the goal (a binary heap of keys, the heuristic per key).
    Keyed,
    /// An L\* search from the goal over the reversed edges (the bucket queue, keys
    /// `g + w·h(start, ·)` with L\*'s default `w`), stopped once the start is settled.
    #[default]
    ToStart,
    /// The same search run until every node that reaches the goal is settled: every later
    /// start is known, at the price of the whole map.
    Exhaustive,
}

/// How the bucket search from scratch ended.
enum Settled {
    /// Nodes settled and edges looked at.
    Done(u64, u64),
    /// The bucket ring overflowed.
    Overflowed,
    /// The cancel flag was set.
    Cancelled,
}

impl DStarLite {
    /// Runs the search from scratch due at this replan: the bucket search when the space's
    /// `dg_min` allows one, else D\* Lite's own loop (which [`compute`](DStarLite::compute)
    /// runs). A cancelled bucket search is forgotten: the next replan starts it again.
    pub(super) fn seed<S: ReverseSpace>(
        &mut self,
        space: &S,
        stats: &mut Stats,
    ) -> Result<(), DStarError> {
        self.seed_due = false;
        let lstar = LStar::default();
        let width = match self.fresh {
            FreshSearch::Keyed => None,
            _ => lstar.resolve_df(space).ok(),
        };
        if let Some(width) = width {
            let mut touched = core::mem::take(&mut self.buf);
            touched.clear();
            let settled = self.settle(space, lstar, width, &mut touched);
            if let Settled::Done(settled, generated) = settled {
                stats.expansions += settled;
                stats.generated += generated;
                self.queue_inconsistent(space, &touched, stats);
                self.buf = touched;
                return Ok(());
            }
            // Only the touched nodes have a g or an rhs; the queue is still empty.
            for &u in &touched {
                self.g[u as usize] = f64::INFINITY;
                self.rhs[u as usize] = f64::INFINITY;
            }
            self.buf = touched;
            if let Settled::Cancelled = settled {
                self.seed_due = true;
                return Err(DStarError::Cancelled);
            }
            // A ring too large for the costs' spread: use the loop.
        }
        self.rhs[self.goal as usize] = 0.0;
        let key = self.key(space, self.goal);
        self.heap.set(self.goal, key, stats);
        Ok(())
    }

    /// The L\* search from the goal over the reversed edges, as D\* Lite's loop would do it
    /// with another queue: `rhs` is the least `c + g` over the settled successors seen so far
    /// (the tentative cost of an open node), and settling a node sets `g = rhs`. `touched` gets
    /// every node given an `rhs`. `g` and `rhs` are all `∞` before. `(df, exact)` is
    /// [`LStar::resolve_df`] of `lstar` on `space`.
    fn settle<S: ReverseSpace>(
        &mut self,
        space: &S,
        lstar: LStar,
        (df, exact): (f64, bool),
        touched: &mut Vec<NodeId>,
    ) -> Settled {
        let w = lstar.w();
        let span = space.dg_max().map_or(0.0, |d| (1.0 + w) * d);
        let mut open = BucketQueue::new(df, span, exact);
        let (start, goal, stop) = (self.start, self.goal, self.fresh == FreshSearch::ToStart);
        let mut work = Stats::default();
        let f0 = w * space.heuristic(start, goal);
        open.reset(self.g.len(), f0);
        self.rhs[goal as usize] = 0.0;
        touched.push(goal);
        open.push(goal, f0, 0.0, &mut work);
        let (g, rhs) = (&mut self.g, &mut self.rhs);
        let (mut settled, mut generated) = (0u64, 0u64);
        let (every, cancel) = (self.poll, self.cancel.as_deref());
        let mut poll = every;
        while let Some(u) = open.pop(&mut work) {
            if open.overflowed() {
                return Settled::Overflowed;
            }
            poll -= 1;
            if poll == 0 {
                poll = every;
                if cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
                    return Settled::Cancelled;
                }
            }
            let gu = rhs[u as usize];
            g[u as usize] = gu;
            settled += 1;
            space.for_each_predecessor(u, |p, c| {
                generated += 1;
                let j = p as usize;
                // The sum D* Lite's rhs takes for the edge p → u (`c + g`, the same bits).
                let through = c + gu;
                if through < rhs[j] {
                    let reached = rhs[j].is_finite();
                    rhs[j] = through;
                    // A settled node (finite g) keeps its g; the queue below sees the change.
                    if !g[j].is_finite() {
                        let f = through + w * space.heuristic(start, p);
                        if reached {
                            open.decrease(p, f, through, &mut work);
                        } else {
                            touched.push(p);
                            open.push(p, f, through, &mut work);
                        }
                    }
                }
            });
            // After the relaxation: the start's predecessors need its sum in their rhs too
            // (the start may move back to one of them).
            if stop && u == start {
                break;
            }
        }
        Settled::Done(settled, generated)
    }

    /// Queues the inconsistent `touched` nodes: the open ones (`g = ∞`) and any settled node
    /// whose `rhs` fell after it was settled (rounding). Every other node has `g = rhs = ∞`.
    fn queue_inconsistent<S: ReverseSpace>(
        &mut self,
        space: &S,
        touched: &[NodeId],
        stats: &mut Stats,
    ) {
        for &u in touched {
            let i = u as usize;
            // Exact: a settled g is the rhs it was given, and rhs only ever falls.
            #[allow(clippy::float_cmp)]
            if self.g[i] != self.rhs[i] {
                let key = self.key(space, u);
                self.heap.set(u, key, stats);
            }
        }
        stats.peak_open = stats.peak_open.max(self.heap.len() as u64);
    }
}
