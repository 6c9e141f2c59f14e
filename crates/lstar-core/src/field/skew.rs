//! The bucket queue swept in skewed bands (temporal blocking), for large frontiers on spaces
//! whose moves are short in ids (rasters).
//!
//! Once the frontier is large, each bucket pass of the plain queue sweeps the whole frontier,
//! and the cache lines it touches (costs, heights, move masks of three rows per crossing)
//! outgrow the L2 cache, so each bucket fetches again from farther away what the previous one
//! just used. Here `depth` consecutive buckets `k … k + depth − 1` (a *window*) are emptied
//! together: the ids are cut into bands of `2^shift ≥ reach` consecutive ids (`reach`: the
//! largest `|next − node|` of a move, [`Space::id_reach`](crate::Space::id_reach)), each bucket
//! of the window is kept as one list per band, and the lists are emptied in skewed order: at
//! step `t`, for `δ = 0, 1, …, depth − 1` in turn, the list of bucket `k + δ` in band
//! `t − δ·lag`. The lines bucket `k + δ` touches in band `a` are touched again by bucket
//! `k + δ + 1` `lag` steps later, while still in L2.
//!
//! # Why it is exact (`lag ≥ 2`)
//!
//! Positions are ordered by `(step, δ)`. Write `pos(δ, a) = (a + δ·lag, δ)`. A move changes the
//! band by at most one (`|next − node| ≤ reach ≤ 2^shift`), and lands in a later bucket than
//! its parent, or, through the rounding of `g · (1/dg_min)`, in the same one (the premise of the
//! plain queue, kept here: an entry never improves another entry of its own bucket).
//!
//! 1. A rounding successor (same bucket, band `a′`) of an entry processed at position
//!    `(δ, a)` goes to the list being emptied if `a′ ≤ a` (it is settled in this pass, as the
//!    plain queue does), else to list `(δ, a′)`, whose step is later. So an entry is processed
//!    at `(δ, a)` with its own band `≥ a − 1`. A second rounding step in a row cannot happen:
//!    it would put two moves of `≥ dg_min` inside one bucket `dg_min` wide.
//! 2. A successor in bucket `k + δ′`, `δ′ > δ`, lies in band `≥ a − 2` (one band from its
//!    parent, which is at most one band below the position, by 1), so its step is
//!    `≥ a − 2 + δ′·lag ≥ a + δ·lag + lag − 2 ≥ a + δ·lag`: with `δ′ > δ`, its position comes
//!    after the current one. Every push into the window therefore lands in a list not emptied
//!    yet (checked in debug builds), and pushes beyond the window go to the ring.
//! 3. Let `x` give node `y` its least cost, `x` in an earlier bucket (an earlier window is
//!    emptied first; the same bucket is the plain queue's premise). Every entry of `y` in its
//!    bucket `k + δ_y` is processed at band `≥ band(y)`, so not before step
//!    `band(y) + δ_y·lag`; `x` is processed at band `≤ band(x) + 1 ≤ band(y) + 2` and
//!    `δ_x ≤ δ_y − 1`, so at step `≤ band(y) + 2 + δ_y·lag − lag`, which is not later, with a
//!    smaller `δ`. So `x` is expanded before `y` is first popped, and `y` is settled with its
//!    least cost, as in the plain queue: the costs are the same to the bit; only the choice
//!    among equally cheap parents (and sources) differs.
//!
//! With `lag = 1`, point 2 fails only after a rounding step (a successor two bands below the
//! position, one step earlier); `lag = 0` fails on any move to a lower band.

use alloc::vec::Vec;

use super::{Buckets, Frontier};
use crate::space::NodeId;

/// The shape of a band sweep: see the module's documentation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Sweep {
    /// Buckets emptied together.
    pub depth: usize,
    /// Steps between a band of one bucket and the same band of the next (`≥ 2`).
    pub lag: usize,
    /// Smallest band, in ids (rounded up to a power of two, and to the space's reach).
    pub band: usize,
    /// Open entries from which a window is opened.
    pub min: usize,
    /// The smallest reach (in ids: about the raster's width) swept at all: on narrower
    /// rasters the frontier's lines fit the caches well enough and the sweep costs more than
    /// it saves.
    pub reach_min: usize,
}

/// The default sweep (BENCHMARKS.md, "Cost surfaces: a skewed band sweep").
pub(super) const SWEEP: Sweep = Sweep {
    depth: 8,
    lag: 2,
    band: 1 << 17,
    min: 1024,
    reach_min: 3072,
};

/// [`Buckets`] with windows of skewed band lists over it.
pub(super) struct Skewed {
    plain: Buckets,
    /// Band of an id: `id >> shift`.
    shift: u32,
    bands: usize,
    depth: usize,
    lag: usize,
    min: usize,
    /// The window's lists, bucket-major: list `(δ, a)` is `lists[δ·bands + a]`.
    lists: Vec<Vec<NodeId>>,
    /// Whether a window is being emptied.
    open: bool,
    /// The window's first bucket (`plain.base` is its last while it is open).
    first: u64,
    /// The position being emptied: its list is `plain.cur`.
    step: usize,
    delta: usize,
    /// Entries in `lists`.
    held: usize,
}

impl Skewed {
    /// A sweep over `n` ids whose moves reach `reach` ids at most.
    pub(super) fn new(plain: Buckets, n: usize, reach: usize, sweep: Sweep) -> Self {
        let band = sweep.band.max(reach).max(1).next_power_of_two();
        let shift = band.trailing_zeros();
        let bands = (n >> shift) + 1;
        // The window's buckets must have distinct slots of the ring.
        let depth = sweep.depth.clamp(1, plain.ring.len() - 1);
        Self {
            plain,
            shift,
            bands,
            depth,
            lag: sweep.lag,
            min: sweep.min,
            lists: (0..depth * bands).map(|_| Vec::new()).collect(),
            open: false,
            first: 0,
            step: 0,
            delta: 0,
            held: 0,
        }
    }

    /// Files `node` of bucket `first + delta` into its list.
    #[inline]
    fn file(&mut self, delta: usize, node: NodeId) {
        let band = (node >> self.shift) as usize;
        self.lists[delta * self.bands + band].push(node);
        self.held += 1;
    }

    /// Opens a window at the bucket `plain.cur` holds, taking the next `depth − 1` buckets off
    /// the ring.
    fn open_window(&mut self) {
        self.first = self.plain.base;
        let cur = core::mem::take(&mut self.plain.cur);
        for &node in &cur {
            self.file(0, node);
        }
        self.plain.cur = cur;
        self.plain.cur.clear();
        for delta in 1..self.depth {
            let slot = self.plain.slot(self.first + delta as u64);
            let entries = core::mem::take(&mut self.plain.ring[slot]);
            self.plain.pending -= entries.len();
            for &node in &entries {
                self.file(delta, node);
            }
            self.plain.ring[slot] = entries;
            self.plain.ring[slot].clear();
        }
        self.plain.base = self.first + self.depth as u64 - 1;
        self.open = true;
        self.step = 0;
        self.delta = 0;
    }

    /// Moves `plain.cur` on to the next list of the window holding entries, from the current
    /// position on (included); false once the window is empty.
    fn next_list(&mut self) -> bool {
        while self.held > 0 && self.step < self.bands + self.depth * self.lag {
            let (step, delta) = (self.step, self.delta);
            if let Some(band) = step.checked_sub(delta * self.lag) {
                if band < self.bands {
                    let list = &mut self.lists[delta * self.bands + band];
                    if !list.is_empty() {
                        core::mem::swap(&mut self.plain.cur, list);
                        self.held -= self.plain.cur.len();
                        return true;
                    }
                }
            }
            self.delta += 1;
            if self.delta == self.depth {
                self.delta = 0;
                self.step += 1;
            }
        }
        false
    }
}

// Without `inline(always)` the compiler calls `push` and `pop` from the loop: 19 more
// instructions per settled cell (callgrind, 512², sweep forced).
#[allow(clippy::inline_always)]
impl Frontier for Skewed {
    #[inline(always)]
    fn push(&mut self, node: NodeId, g: f64) {
        if !self.open {
            self.plain.push(node, g);
            return;
        }
        let b = self.plain.bucket(g);
        if b > self.plain.base {
            self.plain.push(node, g);
            return;
        }
        // Never before the bucket being emptied (moves cost ≥ 0), but a rounding step may
        // land in it.
        // `b ≤ base < first + depth`, and never before the bucket being emptied.
        #[allow(clippy::cast_possible_truncation)]
        let delta = ((b - self.first) as usize).max(self.delta);
        let band = (node >> self.shift) as usize;
        debug_assert!(
            (band + delta * self.lag, delta) > (self.step, self.delta) || delta == self.delta,
            "node {node} of bucket +{delta}, band {band}: its list was emptied (now step {}, \
             bucket +{})",
            self.step,
            self.delta
        );
        if delta == self.delta && band <= self.step - delta * self.lag {
            // A rounding successor of the list being emptied, in its band or below: settled in
            // this pass, as the plain queue does.
            self.plain.cur.push(node);
            return;
        }
        self.lists[delta * self.bands + band].push(node);
        self.held += 1;
    }

    #[inline(always)]
    fn pop(&mut self) -> Option<NodeId> {
        loop {
            if let Some(node) = self.plain.cur.pop() {
                return Some(node);
            }
            if self.open {
                if self.next_list() {
                    continue;
                }
                debug_assert_eq!(self.held, 0, "entries left behind in the window");
                self.open = false;
            }
            if !self.plain.next_bucket() {
                return None;
            }
            if self.plain.cur.len() + self.plain.pending >= self.min {
                self.open_window();
            } else {
                self.plain.order_if_large();
            }
        }
    }

    #[inline]
    fn peek(&self) -> Option<NodeId> {
        self.plain.peek()
    }
}
