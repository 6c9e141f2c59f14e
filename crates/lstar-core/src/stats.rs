//! Counters every search reports.

use core::ops::AddAssign;

/// What a search did, counted the same way for every algorithm.
///
/// The open-list counters follow the founding paper's notion of *list accesses*: every operation
/// that touches the open list counts once, and so does every internal step such an operation takes
/// (a heap sift step, a bucket the L\* scan passes over). See [`Stats::list_accesses`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Nodes taken out of the open list and expanded (their successors enumerated), counting
    /// re-expansions. The goal, which is taken out but not expanded, is not counted.
    pub expansions: u64,
    /// Edges examined: successor callbacks received during expansions.
    pub generated: u64,
    /// Nodes put into the open list for the first time, or again after being closed.
    pub inserts: u64,
    /// Nodes already open whose `g` improved: a decrease-key (binary heap) or a duplicate push
    /// (L\* buckets, lazy-deletion heap; D\* Lite's bucket seed: an unlink and re-link).
    pub relinks: u64,
    /// Removals of the minimum from the open list, including the stale ones discarded.
    pub pops: u64,
    /// Pops that returned a stale duplicate (L\* and the lazy-deletion heap: the older entry of a
    /// node pushed again); at most one per relink.
    pub stale_pops: u64,
    /// Levels a heap entry moved while sifting up or down (A\*, Dijkstra).
    pub sift_steps: u64,
    /// Buckets the L\* scan moved past to reach the next non-empty one, empty ones included
    /// (L\* only).
    pub buckets_visited: u64,
    /// Expansions of a node that had been expanded before in the same search. Zero for L\* with a
    /// safe bucket width and for A\* with a consistent heuristic, up to float rounding.
    pub reexpansions: u64,
    /// Largest number of entries held by the open list at once.
    pub peak_open: u64,
    /// Times the L\* bucket ring had to grow because a key fell beyond it.
    pub ring_growths: u64,
}

impl Stats {
    /// Total list accesses: `inserts + relinks + pops + sift_steps + buckets_visited`.
    ///
    /// This is the quantity of the founding paper's Table III: every insert, re-link or
    /// decrease-key and pop of the open list, plus each heap sift step for A\* and each bucket
    /// visited for L\*.
    #[must_use]
    pub fn list_accesses(&self) -> u64 {
        self.inserts + self.relinks + self.pops + self.sift_steps + self.buckets_visited
    }
}

impl AddAssign for Stats {
    fn add_assign(&mut self, other: Self) {
        self.expansions += other.expansions;
        self.generated += other.generated;
        self.inserts += other.inserts;
        self.relinks += other.relinks;
        self.pops += other.pops;
        self.stale_pops += other.stale_pops;
        self.sift_steps += other.sift_steps;
        self.buckets_visited += other.buckets_visited;
        self.reexpansions += other.reexpansions;
        self.peak_open = self.peak_open.max(other.peak_open);
        self.ring_growths += other.ring_growths;
    }
}
