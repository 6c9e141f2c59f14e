//! Open lists: the only thing that differs between L\* and A\*.
//!
//! - [`BucketQueue`]: the L\* ring of doubly linked buckets over `f`, never sorted.
//! - [`BinaryHeapQueue`]: a binary heap with a position index for decrease-key (the A\* default),
//!   or with lazy deletion (duplicates are pushed and discarded when popped stale).

use alloc::vec::Vec;

use crate::space::NodeId;
use crate::stats::Stats;

const NIL: u32 = u32::MAX;
/// Set in `prev` when the node is the head of its bucket; the low bits then hold the ring slot.
const HEAD: u32 = 1 << 31;

/// The most buckets a [`BucketQueue`] ring may hold (2²⁶, 256 MiB of heads). A search whose keys
/// would need a larger ring stops, and [`BucketQueue::overflow`] says how many it needed.
pub const MAX_RING_BUCKETS: u64 = 1 << 26;

/// An open list keyed by `f`, as the search engine drives it.
///
/// The engine guarantees that a node is pushed only when it is not in the list, and that
/// [`decrease`](OpenList::decrease) is called only for a node in the list with a key no larger than
/// its current one.
pub trait OpenList {
    /// Empties the list and makes room for node ids below `nodes`. `f0` is the key of the start.
    fn reset(&mut self, nodes: usize, f0: f64);
    /// Inserts `node` with key `f`; `g` breaks ties where the list orders within a key.
    fn push(&mut self, node: NodeId, f: f64, g: f64, stats: &mut Stats);
    /// Lowers the key of a node that is in the list.
    fn decrease(&mut self, node: NodeId, f: f64, g: f64, stats: &mut Stats);
    /// Removes a node of the lowest key class, or `None` when the list is empty.
    fn pop(&mut self, stats: &mut Stats) -> Option<NodeId>;
    /// Pops until `fresh` accepts a node (returns `Some`), counting every node it refuses in
    /// [`Stats::stale_pops`]; returns what `fresh` made of the accepted node and the
    /// [`peek`](OpenList::peek) that follows its pop, or `None` once the list is empty. The
    /// statistics are those of the same [`pop`](OpenList::pop)s. The default pops one at a
    /// time; a list may hold its fields in locals across the refused pops.
    fn pop_fresh<T>(
        &mut self,
        stats: &mut Stats,
        mut fresh: impl FnMut(NodeId) -> Option<T>,
    ) -> Option<(T, Option<NodeId>)>
    where
        Self: Sized,
    {
        loop {
            let node = self.pop(stats)?;
            if let Some(t) = fresh(node) {
                return Some((t, self.peek()));
            }
            stats.stale_pops += 1;
        }
    }
    /// Entries currently held (duplicates included for a lazy heap).
    fn len(&self) -> usize;
    /// The node [`pop`](OpenList::pop) would return now, if cheap to tell; only a hint (pushes
    /// may change it), used to prefetch. The default is `None`.
    fn peek(&self) -> Option<NodeId> {
        None
    }
    /// Whether no entry is held.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Bytes of per-node state this list keeps (for memory reports).
    fn bytes_per_node(&self) -> usize;
    /// Whether the list could not hold a key it was given (a bounded ring outgrown): the search
    /// must stop, and its result is void. The engine asks at its limit checkpoints (every 1,024
    /// expansions), so that the hot path pays nothing. The default is `false`.
    fn overflowed(&self) -> bool {
        false
    }
}

/// The ring both bucket queues stand on: the key → bucket arithmetic, one list head per slot with
/// a bitmap of the non-empty slots, the bucket being emptied, the rounding guard's floor, and the
/// growth up to [`MAX_RING_BUCKETS`]. What a head points to (a node, a pool entry) is the
/// queue's business.
#[derive(Clone, Debug)]
struct Ring {
    inv_df: f64,
    f0: f64,
    exact: bool,
    /// First item of each slot's list, or `NIL`.
    heads: Vec<u32>,
    /// One bit per slot, set when its list is not empty.
    occupied: Vec<u64>,
    mask: u64,
    /// Absolute index of the bucket being emptied.
    cur: u64,
    /// Lowest absolute bucket a push may use.
    floor: u64,
    /// Buckets a key needed beyond [`MAX_RING_BUCKETS`] (0 if none).
    overflow: u64,
}

impl Ring {
    fn new(df: f64, span: f64, exact: bool) -> Self {
        let mut ring = Self {
            inv_df: 1.0,
            f0: 0.0,
            exact,
            heads: Vec::new(),
            occupied: Vec::new(),
            mask: 0,
            cur: 0,
            floor: 0,
            overflow: 0,
        };
        ring.configure(df, span, exact);
        ring
    }

    /// Sets the bucket width and span; returns whether the ring was reallocated (and so emptied).
    fn configure(&mut self, df: f64, span: f64, exact: bool) -> bool {
        self.inv_df = 1.0 / df;
        self.exact = exact;
        let len = ring_len_for(span * self.inv_df);
        let reallocated = len != self.heads.len();
        if reallocated {
            self.heads = alloc::vec![NIL; len];
            self.occupied = alloc::vec![0; len / 64];
        }
        self.mask = len as u64 - 1;
        reallocated
    }

    /// Empties the ring (only its occupied slots are visited, and only when it `holds` any) and
    /// starts a search whose first key is `f0`.
    fn reset(&mut self, f0: f64, holds: bool) {
        if holds {
            for word in 0..self.occupied.len() {
                let mut bits = self.occupied[word];
                while bits != 0 {
                    let slot = (word << 6) | bits.trailing_zeros() as usize;
                    self.heads[slot] = NIL;
                    bits &= bits - 1;
                }
                self.occupied[word] = 0;
            }
        }
        self.overflow = 0;
        self.f0 = f0;
        self.cur = 0;
        self.floor = 0;
    }

    /// The bucket of key `f`, before the rounding guard: the one of `bucket_of` below 2⁶³
    /// buckets (beyond, it saturates at 2⁶³ instead of `u64::MAX`; either is far beyond any
    /// ring, so both end in [`grow`](Self::grow) alike). Three instructions instead of the dozen
    /// a saturating `f64 → u64` conversion takes on x86-64.
    #[inline]
    #[allow(clippy::cast_sign_loss)] // see the end
    fn bucket_of(&self, f: f64) -> u64 {
        /// The largest `f64` below 2⁶³.
        const LIMIT: f64 = 9_223_372_036_854_774_784.0;
        let k = (f - self.f0) * self.inv_df;
        // `>` and `<` are false for NaN, so NaN maps to 0.
        let k = if k > 0.0 { k } else { 0.0 };
        let k = if k < LIMIT { k } else { LIMIT };
        debug_assert!((0.0..LIMIT + 1.0).contains(&k));
        // SAFETY: `k` is finite and in [0, 2⁶³), so it is representable as an i64 after
        // truncation, as `to_int_unchecked` requires.
        let b = unsafe { k.to_int_unchecked::<i64>() };
        debug_assert!(b >= 0);
        // `k ≥ 0`, so `b` is too: a cast (`unsigned_abs` would take three instructions).
        b as u64
    }

    /// The bucket a push of key `f` goes to: its own, raised to the floor (the rounding guard).
    #[allow(clippy::inline_always)] // the push of every improved successor
    #[inline(always)]
    fn target(&self, f: f64) -> u64 {
        self.bucket_of(f).max(self.floor)
    }

    /// Whether `bucket` lies beyond the ring, so that [`grow`](Self::grow) must make room first.
    #[allow(clippy::inline_always)] // the push of every improved successor
    #[inline(always)]
    fn beyond(&self, bucket: u64) -> bool {
        bucket - self.cur > self.mask
    }

    #[inline]
    fn slot(&self, bucket: u64) -> usize {
        #[allow(clippy::cast_possible_truncation)]
        let s = (bucket & self.mask) as usize;
        s
    }

    /// Makes `item` the head of `slot`, whose head was `old` (marking the slot occupied if it was
    /// empty).
    #[allow(clippy::inline_always)] // the push of every improved successor
    #[inline(always)]
    fn set_head(&mut self, slot: usize, item: u32, old: u32) {
        if old == NIL {
            *self.word_mut(slot) |= 1 << (slot & 63);
        }
        *self.head_mut(slot) = item;
    }

    /// The head of `slot`, which must come from [`slot`](Self::slot) (or be below the ring's
    /// length).
    #[allow(clippy::inline_always)] // every push and pop
    #[inline(always)]
    fn head(&self, slot: usize) -> u32 {
        debug_assert!(slot < self.heads.len());
        // SAFETY: `slot` is `bucket & mask` (or a bit of `occupied`), and `mask` is always
        // `heads.len() − 1` (`configure`, `grow`), so `slot < heads.len()`.
        unsafe { *self.heads.get_unchecked(slot) }
    }

    #[allow(clippy::inline_always)] // every push and pop
    #[inline(always)]
    fn head_mut(&mut self, slot: usize) -> &mut u32 {
        debug_assert!(slot < self.heads.len());
        // SAFETY: as in `head`.
        unsafe { self.heads.get_unchecked_mut(slot) }
    }

    /// The bitmap word of `slot` (a slot below the ring's length).
    #[allow(clippy::inline_always)] // every push and pop that fills or empties a slot
    #[inline(always)]
    fn word_mut(&mut self, slot: usize) -> &mut u64 {
        debug_assert!(slot >> 6 < self.occupied.len());
        // SAFETY: `occupied` has `heads.len() / 64` words (`configure`, `grow`; the ring has
        // at least 64 slots) and `slot < heads.len()`.
        unsafe { self.occupied.get_unchecked_mut(slot >> 6) }
    }

    /// Makes `next` the head of `slot` after its head left (marking the slot empty if `next` is
    /// `NIL`).
    #[allow(clippy::inline_always)] // every pop
    #[inline(always)]
    fn drop_head(&mut self, slot: usize, next: u32) {
        *self.head_mut(slot) = next;
        if next == NIL {
            *self.word_mut(slot) &= !(1 << (slot & 63));
        }
    }

    /// The head of the bucket being emptied, `NIL` if it is empty.
    #[inline]
    fn current_head(&self) -> u32 {
        self.head(self.slot(self.cur))
    }

    /// Moves to the first non-empty bucket (the ring must hold an item) and returns its slot.
    /// From then on a push goes no lower than this bucket, or the next one in exact mode.
    #[allow(clippy::inline_always)] // every pop
    #[inline(always)]
    fn advance(&mut self, stats: &mut Stats) -> usize {
        let mut cur = self.cur;
        let slot = self.advance_from(&mut cur, stats);
        self.cur = cur;
        self.floor = cur + u64::from(self.exact);
        slot
    }

    /// [`advance`](Self::advance) from bucket `cur`, which it moves on, leaving the ring's
    /// `cur` and `floor` to the caller: a loop of pops can hold `cur` in a register.
    #[allow(clippy::inline_always)] // every pop
    #[inline(always)]
    fn advance_from(&self, cur: &mut u64, stats: &mut Stats) -> usize {
        let mut slot = self.slot(*cur);
        if self.head(slot) == NIL {
            let skip = next_occupied(&self.occupied, slot, self.heads.len());
            stats.buckets_visited += skip as u64;
            *cur += skip as u64;
            slot = self.slot(*cur);
        }
        slot
    }

    /// Replaces the ring by an empty one large enough for `bucket` (twice as large at least),
    /// and returns the old heads with their mask, for the queue to move its lists with
    /// [`lists`]. Past [`MAX_RING_BUCKETS`] it records the overflow instead and returns `None`.
    #[cold]
    #[inline(never)]
    fn grow(&mut self, bucket: u64, stats: &mut Stats) -> Option<(Vec<u32>, u64)> {
        let old_len = self.heads.len();
        let needed = (bucket - self.cur).saturating_add(1);
        let new_len = needed
            .checked_next_power_of_two()
            .unwrap_or(u64::MAX)
            .max(old_len as u64 * 2);
        if new_len > MAX_RING_BUCKETS {
            self.overflow = self.overflow.max(needed);
            return None;
        }
        stats.ring_growths += 1;
        let old_mask = self.mask;
        #[allow(clippy::cast_possible_truncation)] // at most MAX_RING_BUCKETS
        let new_len = new_len as usize;
        let old_heads = core::mem::replace(&mut self.heads, alloc::vec![NIL; new_len]);
        self.occupied = alloc::vec![0; new_len / 64];
        self.mask = new_len as u64 - 1;
        Some((old_heads, old_mask))
    }

    /// [`grow`](Self::grow), moving every list whole into its slot of the larger ring (its
    /// items keep their order): for a queue whose lists hold no slot of their own.
    #[cold]
    #[inline(never)]
    fn grow_moving_lists(&mut self, bucket: u64, stats: &mut Stats) {
        let Some((old_heads, old_mask)) = self.grow(bucket, stats) else {
            return;
        };
        for (bucket, head) in lists(&old_heads, self.cur, old_mask) {
            let slot = self.slot(bucket);
            self.set_head(slot, head, NIL);
        }
    }

    /// `(absolute bucket, head)` of every non-empty slot.
    fn lists(&self) -> impl Iterator<Item = (u64, u32)> + '_ {
        lists(&self.heads, self.cur, self.mask)
    }

    /// Checks the bitmap against the heads; for tests.
    fn check_bitmap(&self) -> Result<(), alloc::string::String> {
        for (slot, &head) in self.heads.iter().enumerate() {
            let bit = self.occupied[slot >> 6] >> (slot & 63) & 1 == 1;
            if bit != (head != NIL) {
                return Err(alloc::format!(
                    "slot {slot}: bitmap says {bit}, head is {head}"
                ));
            }
        }
        Ok(())
    }

    fn overflow(&self) -> Option<u64> {
        (self.overflow != 0).then_some(self.overflow)
    }
}

/// `(absolute bucket, head)` of every non-empty slot of `heads`, a ring of mask `mask` whose
/// current bucket is `cur`.
fn lists(heads: &[u32], cur: u64, mask: u64) -> impl Iterator<Item = (u64, u32)> + '_ {
    let cur_slot = cur & mask;
    heads
        .iter()
        .enumerate()
        .filter(|&(_, &head)| head != NIL)
        .map(move |(slot, &head)| (cur + ((slot as u64).wrapping_sub(cur_slot) & mask), head))
}

/// Offset from `from` to the next set bit of `occupied` (a ring of `ring` slots), wrapping.
///
/// A function of the bitmap rather than a method of [`Ring`]: should a call stay out of line, a
/// reference to the ring would let the queue escape, and the engine's loop would reload the
/// queue's fields at every pop (measured: 888 → 914 Ir per expansion on the 1024² plan).
#[inline]
fn next_occupied(occupied: &[u64], from: usize, ring: usize) -> usize {
    let words = occupied.len();
    let mut word = from >> 6;
    let mut bits = occupied[word] & (u64::MAX << (from & 63));
    // The ring holds at least one item, so at most `words + 1` words are read.
    for _ in 0..=words {
        if bits != 0 {
            let slot = (word << 6) | bits.trailing_zeros() as usize;
            return (slot.wrapping_sub(from)) & (ring - 1);
        }
        word = (word + 1) % words;
        bits = occupied[word];
    }
    unreachable!("an open item is always linked")
}

/// Ring length for keys spanning `buckets` buckets: a power of two, at least 64.
fn ring_len_for(buckets: f64) -> usize {
    let wanted = if buckets.is_finite() && buckets < f64::from(1u32 << 22) {
        // Finite, non-negative and bounded, so truncation is the intended floor.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let b = buckets as usize;
        b + 3
    } else {
        1 << 10
    };
    wanted.next_power_of_two().max(64)
}

/// The methods both bucket queues answer from their ring alike; `$held` is the queue's count of
/// what it holds, which a reallocated ring empties.
macro_rules! ring_methods {
    ($queue:ty, $held:ident) => {
        impl $queue {
            /// Changes the bucket width and ring span; the queue must be reset before use.
            pub fn configure(&mut self, df: f64, span: f64, exact: bool) {
                if self.ring.configure(df, span, exact) {
                    self.$held = 0;
                }
            }

            /// Number of buckets in the ring.
            #[must_use]
            pub fn ring_len(&self) -> usize {
                self.ring.heads.len()
            }

            /// Absolute index of the bucket being emptied.
            #[must_use]
            pub fn current_bucket(&self) -> u64 {
                self.ring.cur
            }

            /// Buckets a key needed when the ring would have outgrown [`MAX_RING_BUCKETS`], if it
            /// did in the last search. Keys beyond the ring are then linked into wrapped slots
            /// (the lists stay consistent, the order does not), the search stops at its next
            /// checkpoint, and its result must not be trusted.
            #[must_use]
            pub fn overflow(&self) -> Option<u64> {
                self.ring.overflow()
            }
        }
    };
}

ring_methods!(BucketQueue, open);
ring_methods!(LazyBucketQueue, len);

/// The L\* open list: a ring of buckets ("sub-lists") of width `df` over `f`.
///
/// Each bucket is a doubly linked list threaded through two `u32` arrays indexed by node, so
/// unlinking a node whose `g` improved is O(1). Inside a bucket, nodes are pushed and popped at the
/// head (LIFO, as in the author's pseudocode). A bitmap of non-empty slots lets the scan jump over
/// runs of empty buckets 64 at a time.
///
/// With `exact` set, a key is never placed in the bucket being emptied or an earlier one: a
/// successor that float rounding would put there goes to the next bucket instead. This is the
/// guard of docs/design.md ("The L\* ring"); with a safe `df`, such a successor's true key already lies in a
/// later bucket, so the guard only mends rounding.
#[derive(Clone, Debug)]
pub struct BucketQueue {
    ring: Ring,
    open: usize,
    /// `[prev, next]` per node, side by side so that a relink touches one cache line.
    links: Vec<[u32; 2]>,
}

impl BucketQueue {
    /// A queue of bucket width `df`, with a ring sized for keys spanning `span` above the current
    /// bucket (it grows if needed). `exact` enables the rounding guard.
    #[must_use]
    pub fn new(df: f64, span: f64, exact: bool) -> Self {
        Self {
            ring: Ring::new(df, span, exact),
            open: 0,
            links: Vec::new(),
        }
    }

    /// The absolute bucket a key maps to, before the rounding guard.
    #[must_use]
    pub fn bucket_of(&self, f: f64) -> u64 {
        // `as` saturates: negative keys and NaN map to 0, huge keys to u64::MAX.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let b = ((f - self.ring.f0) * self.ring.inv_df) as u64;
        b
    }

    #[inline]
    fn link(&mut self, node: NodeId, bucket: u64) {
        let slot = self.ring.slot(bucket);
        let head = self.ring.heads[slot];
        #[allow(clippy::cast_possible_truncation)]
        let tag = HEAD | slot as u32;
        self.links[node as usize] = [tag, head];
        if head != NIL {
            self.links[head as usize][0] = node;
        }
        self.ring.set_head(slot, node, head);
    }

    #[inline]
    fn unlink(&mut self, node: NodeId) {
        let [prev, next] = self.links[node as usize];
        if prev & HEAD != 0 {
            self.ring.drop_head((prev & !HEAD) as usize, next);
            if next != NIL {
                self.links[next as usize][0] = prev;
            }
        } else {
            self.links[prev as usize][1] = next;
            if next != NIL {
                self.links[next as usize][0] = prev;
            }
        }
    }

    #[allow(clippy::inline_always)] // measured: 1.427 → 1.410 G Ir on the bench (BENCHMARKS.md)
    #[inline(always)]
    fn place(&mut self, node: NodeId, f: f64, stats: &mut Stats) {
        let bucket = self.ring.target(f);
        if self.ring.beyond(bucket) {
            self.grow(bucket, stats);
        }
        self.link(node, bucket);
    }

    /// Resizes the ring so that `bucket` fits, re-linking every open node into its slot of the
    /// larger ring. Beyond [`MAX_RING_BUCKETS`] the ring records the overflow instead, and the
    /// node is linked into its wrapped slot so that the lists stay consistent.
    #[cold]
    #[inline(never)]
    fn grow(&mut self, bucket: u64, stats: &mut Stats) {
        let Some((old_heads, old_mask)) = self.ring.grow(bucket, stats) else {
            return;
        };
        for (bucket, head) in lists(&old_heads, self.ring.cur, old_mask) {
            let mut node = head;
            while node != NIL {
                let following = self.links[node as usize][1];
                self.link(node, bucket);
                node = following;
            }
        }
    }

    /// Checks the ring's invariants; for tests. Returns a description of the first violation.
    ///
    /// # Errors
    /// A message naming the broken invariant.
    pub fn check_invariants(&self) -> Result<(), alloc::string::String> {
        use alloc::format;
        self.ring.check_bitmap()?;
        let mut count = 0;
        for (slot, &head) in self.ring.heads.iter().enumerate() {
            let mut prev = HEAD | u32::try_from(slot).unwrap_or(0);
            let mut node = head;
            while node != NIL {
                if self.links[node as usize][0] != prev {
                    return Err(format!("slot {slot}: node {node} has a wrong back link"));
                }
                count += 1;
                if count > self.open {
                    return Err(format!("more linked nodes than the {} open", self.open));
                }
                prev = node;
                node = self.links[node as usize][1];
            }
        }
        if count == self.open {
            Ok(())
        } else {
            Err(format!("{count} linked nodes, {} open", self.open))
        }
    }

    /// The absolute buckets of every linked node, for tests of the no-key-below-current rule.
    #[must_use]
    pub fn linked_buckets(&self) -> Vec<(NodeId, u64)> {
        let mut out = Vec::new();
        for (bucket, head) in self.ring.lists() {
            let mut node = head;
            while node != NIL {
                out.push((node, bucket));
                node = self.links[node as usize][1];
            }
        }
        out
    }
}

impl OpenList for BucketQueue {
    fn reset(&mut self, nodes: usize, f0: f64) {
        self.ring.reset(f0, self.open > 0);
        crate::mem::grow_to(&mut self.links, nodes, [NIL, NIL]);
        self.open = 0;
    }

    #[allow(clippy::inline_always)] // kept inline in both engines (exact, approximate)
    #[inline(always)]
    fn push(&mut self, node: NodeId, f: f64, _g: f64, stats: &mut Stats) {
        stats.inserts += 1;
        self.place(node, f, stats);
        self.open += 1;
    }

    #[allow(clippy::inline_always)] // kept inline in both engines (exact, approximate)
    #[inline(always)]
    fn decrease(&mut self, node: NodeId, f: f64, _g: f64, stats: &mut Stats) {
        stats.relinks += 1;
        self.unlink(node);
        self.place(node, f, stats);
    }

    #[allow(clippy::inline_always)] // kept inline in both engines (exact, approximate)
    #[inline(always)]
    fn pop(&mut self, stats: &mut Stats) -> Option<NodeId> {
        if self.open == 0 {
            return None;
        }
        let slot = self.ring.advance(stats);
        let node = self.ring.heads[slot];
        let next = self.links[node as usize][1];
        self.ring.drop_head(slot, next);
        if next != NIL {
            self.links[next as usize][0] = self.links[node as usize][0];
        }
        self.open -= 1;
        stats.pops += 1;
        Some(node)
    }

    fn len(&self) -> usize {
        self.open
    }

    #[inline]
    fn peek(&self) -> Option<NodeId> {
        // The current bucket only: successors never land in it (exact mode), so its head is
        // the next pop unless it is empty.
        let head = self.ring.current_head();
        (head != NIL).then_some(head)
    }

    fn bytes_per_node(&self) -> usize {
        2 * core::mem::size_of::<u32>()
    }

    fn overflowed(&self) -> bool {
        self.ring.overflow != 0
    }
}

/// The L\* open list of the search engine: the ring of [`BucketQueue`] with lazy deletion, so
/// that it keeps no per-node array.
///
/// A bucket is a singly linked list of entries in a shared pool (`[node, next]`, recycled
/// through a free list), pushed and popped at its head (LIFO). A node whose `g` improves is not
/// unlinked: it is pushed again, and the engine skips the older entry when it pops a closed node
/// (counted in [`Stats::stale_pops`]). The memory is 8 bytes per entry held, which scales with
/// the open list, instead of [`BucketQueue`]'s 8 bytes per node of the space (BENCHMARKS.md,
/// "Close to the machine").
///
/// Exactness is that of [`BucketQueue`]: an entry goes into the bucket of its key (not below
/// the one after the current bucket in exact mode), and an older entry of a node, which lies in
/// the same or a later bucket unless the rounding guard moved the newer one up, at worst expands
/// the node with its current `g` in the current bucket, where its key already lies.
#[derive(Clone, Debug)]
pub struct LazyBucketQueue {
    /// Heads are pool indices.
    ring: Ring,
    /// Entries held, stale ones included.
    len: usize,
    /// `[node, next entry]`.
    pool: Vec<[u32; 2]>,
    /// First free pool entry, or `NIL`.
    free: u32,
}

impl LazyBucketQueue {
    /// A queue of bucket width `df`, with a ring sized for keys spanning `span` above the current
    /// bucket (it grows if needed). `exact` enables the rounding guard.
    #[must_use]
    pub fn new(df: f64, span: f64, exact: bool) -> Self {
        Self {
            ring: Ring::new(df, span, exact),
            len: 0,
            pool: Vec::new(),
            free: NIL,
        }
    }

    /// The absolute bucket a key maps to, before the rounding guard.
    #[must_use]
    pub fn bucket_of(&self, f: f64) -> u64 {
        self.ring.bucket_of(f)
    }

    /// The node of every entry held, with its absolute bucket, for tests.
    #[must_use]
    pub fn entries(&self) -> Vec<(NodeId, u64)> {
        let mut out = Vec::new();
        for (bucket, head) in self.ring.lists() {
            let mut e = head;
            while e != NIL {
                let [node, next] = self.pool[e as usize];
                out.push((node, bucket));
                e = next;
            }
        }
        out
    }

    /// Checks the ring's invariants (bitmap against heads, entries against the count); for
    /// tests.
    ///
    /// # Errors
    /// A message naming the broken invariant.
    pub fn check_invariants(&self) -> Result<(), alloc::string::String> {
        self.ring.check_bitmap()?;
        let held = self.entries().len();
        if held == self.len {
            Ok(())
        } else {
            Err(alloc::format!(
                "{held} entries linked, {} counted",
                self.len
            ))
        }
    }

    /// Pool entry `e`, an entry linked in the ring or in the free list.
    #[allow(clippy::inline_always)] // every push and pop
    #[inline(always)]
    fn entry_mut(&mut self, e: u32) -> &mut [u32; 2] {
        debug_assert!((e as usize) < self.pool.len());
        // SAFETY: entries are only made by `pool.push` in `link` and the pool is only cleared
        // by `reset`, which empties the ring and the free list with it: every entry the ring
        // or the free list links is below `pool.len()`.
        unsafe { self.pool.get_unchecked_mut(e as usize) }
    }

    /// Links a pool entry for `node` at the head of `bucket`'s slot.
    #[allow(clippy::inline_always)] // the push of every improved successor
    #[inline(always)]
    fn link(&mut self, node: NodeId, bucket: u64) {
        let slot = self.ring.slot(bucket);
        let head = self.ring.head(slot);
        let e = if self.free == NIL {
            // Only when the pool grows, so off the common path.
            assert!(
                self.pool.len() < NIL as usize,
                "more than 2^32 - 1 open entries"
            );
            #[allow(clippy::cast_possible_truncation)]
            let e = self.pool.len() as u32;
            self.pool.push([node, head]);
            e
        } else {
            let e = self.free;
            let entry = self.entry_mut(e);
            let next_free = entry[1];
            *entry = [node, head];
            self.free = next_free;
            e
        };
        self.ring.set_head(slot, e, head);
    }

    #[allow(clippy::inline_always)] // the push of every improved successor
    #[inline(always)]
    fn place(&mut self, node: NodeId, f: f64, stats: &mut Stats) {
        let bucket = self.ring.target(f);
        if self.ring.beyond(bucket) {
            self.ring.grow_moving_lists(bucket, stats);
        }
        self.link(node, bucket);
        self.len += 1;
    }
}

impl OpenList for LazyBucketQueue {
    fn reset(&mut self, _nodes: usize, f0: f64) {
        self.ring.reset(f0, self.len > 0);
        // The pool keeps its capacity for the next search.
        self.pool.clear();
        self.free = NIL;
        self.len = 0;
    }

    #[allow(clippy::inline_always)] // kept inline in both engines (exact, approximate)
    #[inline(always)]
    fn push(&mut self, node: NodeId, f: f64, _g: f64, stats: &mut Stats) {
        stats.inserts += 1;
        self.place(node, f, stats);
    }

    /// Pushes the node again; its older entry is skipped when popped.
    #[allow(clippy::inline_always)] // kept inline in both engines (exact, approximate)
    #[inline(always)]
    fn decrease(&mut self, node: NodeId, f: f64, _g: f64, stats: &mut Stats) {
        stats.relinks += 1;
        self.place(node, f, stats);
    }

    #[allow(clippy::inline_always)] // kept inline in both engines (exact, approximate)
    #[inline(always)]
    fn pop(&mut self, stats: &mut Stats) -> Option<NodeId> {
        if self.len == 0 {
            return None;
        }
        let slot = self.ring.advance(stats);
        let e = self.ring.head(slot);
        let free = self.free;
        let entry = self.entry_mut(e);
        let [node, next] = *entry;
        entry[1] = free;
        self.ring.drop_head(slot, next);
        self.free = e;
        self.len -= 1;
        stats.pops += 1;
        Some(node)
    }

    /// The pops of [`pop`](OpenList::pop) with the count, the free list, the current bucket
    /// and the counters in locals, stored once: a pool entry's store could otherwise alias
    /// them, so that each refused pop stored every one of them.
    #[allow(clippy::inline_always)] // the grid loop's only pop
    #[inline(always)]
    fn pop_fresh<T>(
        &mut self,
        stats: &mut Stats,
        mut fresh: impl FnMut(NodeId) -> Option<T>,
    ) -> Option<(T, Option<NodeId>)> {
        let (mut len, mut free, mut cur) = (self.len, self.free, self.ring.cur);
        let (mut popped, mut stale) = (0u64, 0u64);
        let found = loop {
            if len == 0 {
                break None;
            }
            let slot = self.ring.advance_from(&mut cur, stats);
            let e = self.ring.head(slot);
            let entry = self.entry_mut(e);
            let [node, next] = *entry;
            entry[1] = free;
            self.ring.drop_head(slot, next);
            free = e;
            len -= 1;
            popped += 1;
            if let Some(t) = fresh(node) {
                break Some((t, next));
            }
            stale += 1;
        };
        self.len = len;
        self.free = free;
        self.ring.cur = cur;
        if popped > 0 {
            self.ring.floor = cur + u64::from(self.ring.exact);
        }
        stats.pops += popped;
        stats.stale_pops += stale;
        let (t, next) = found?;
        // `next` is now the head of the current bucket: `peek`'s answer.
        debug_assert_eq!(next, self.ring.current_head());
        debug_assert!(next == NIL || (next as usize) < self.pool.len());
        // SAFETY: a linked entry is below `pool.len()` (`entry_mut`).
        let ahead = (next != NIL).then(|| unsafe { self.pool.get_unchecked(next as usize)[0] });
        Some((t, ahead))
    }

    fn len(&self) -> usize {
        self.len
    }

    fn peek(&self) -> Option<NodeId> {
        let head = self.ring.current_head();
        debug_assert!(head == NIL || (head as usize) < self.pool.len());
        // SAFETY: a head that is not `NIL` is a linked entry, below `pool.len()` (`entry_mut`).
        (head != NIL).then(|| unsafe { self.pool.get_unchecked(head as usize)[0] })
    }

    fn bytes_per_node(&self) -> usize {
        0
    }

    fn overflowed(&self) -> bool {
        self.ring.overflow != 0
    }
}

#[derive(Clone, Copy, Debug)]
struct Entry {
    f: f64,
    g: f64,
    node: NodeId,
}

impl Entry {
    /// Heap order: lower `f` first; on equal `f`, higher `g` (closer to the goal) first.
    #[inline]
    #[allow(clippy::float_cmp)] // ties are exact by design
    fn before(&self, other: &Self) -> bool {
        self.f < other.f || (self.f == other.f && self.g > other.g)
    }
}

/// A binary min-heap on `f` (ties broken towards higher `g`), for A\* and Dijkstra.
///
/// With `DECREASE_KEY`, a position index per node lets a node whose `g` improved move up in place.
/// Without it, the improved node is pushed again and the stale entry is discarded when popped
/// (lazy deletion; the engine recognises it because the node is then already closed).
#[derive(Clone, Debug, Default)]
pub struct BinaryHeapQueue<const DECREASE_KEY: bool> {
    heap: Vec<Entry>,
    pos: Vec<u32>,
}

/// The heap with a position index (decrease-key in place): the A\* default.
pub type DecreaseKeyHeap = BinaryHeapQueue<true>;
/// The heap with lazy deletion.
pub type LazyHeap = BinaryHeapQueue<false>;

impl<const DECREASE_KEY: bool> BinaryHeapQueue<DECREASE_KEY> {
    /// An empty heap.
    #[must_use]
    pub fn new() -> Self {
        Self {
            heap: Vec::new(),
            pos: Vec::new(),
        }
    }

    #[inline]
    fn set(&mut self, index: usize, entry: Entry) {
        if DECREASE_KEY {
            #[allow(clippy::cast_possible_truncation)]
            let i = index as u32;
            self.pos[entry.node as usize] = i;
        }
        self.heap[index] = entry;
    }

    #[inline]
    fn sift_up(&mut self, mut index: usize, entry: Entry, stats: &mut Stats) {
        while index > 0 {
            let parent = (index - 1) / 2;
            let above = self.heap[parent];
            if !entry.before(&above) {
                break;
            }
            self.set(index, above);
            index = parent;
            stats.sift_steps += 1;
        }
        self.set(index, entry);
    }

    #[inline]
    fn sift_down(&mut self, mut index: usize, entry: Entry, stats: &mut Stats) {
        let len = self.heap.len();
        loop {
            let left = 2 * index + 1;
            if left >= len {
                break;
            }
            let right = left + 1;
            let child = if right < len && self.heap[right].before(&self.heap[left]) {
                right
            } else {
                left
            };
            let below = self.heap[child];
            if !below.before(&entry) {
                break;
            }
            self.set(index, below);
            index = child;
            stats.sift_steps += 1;
        }
        self.set(index, entry);
    }

    /// Checks the heap order and the position index; for tests.
    ///
    /// # Errors
    /// A message naming the broken invariant.
    pub fn check_invariants(&self) -> Result<(), alloc::string::String> {
        for i in 1..self.heap.len() {
            if self.heap[i].before(&self.heap[(i - 1) / 2]) {
                return Err(alloc::format!("entry {i} is before its parent"));
            }
        }
        if DECREASE_KEY {
            for (i, e) in self.heap.iter().enumerate() {
                if self.pos[e.node as usize] as usize != i {
                    return Err(alloc::format!("node {} has a wrong position", e.node));
                }
            }
        }
        Ok(())
    }
}

impl<const DECREASE_KEY: bool> OpenList for BinaryHeapQueue<DECREASE_KEY> {
    fn reset(&mut self, nodes: usize, _f0: f64) {
        self.heap.clear();
        if DECREASE_KEY {
            crate::mem::grow_to(&mut self.pos, nodes, 0);
        }
    }

    #[inline]
    fn push(&mut self, node: NodeId, f: f64, g: f64, stats: &mut Stats) {
        stats.inserts += 1;
        let entry = Entry { f, g, node };
        self.heap.push(entry);
        self.sift_up(self.heap.len() - 1, entry, stats);
    }

    #[inline]
    fn decrease(&mut self, node: NodeId, f: f64, g: f64, stats: &mut Stats) {
        stats.relinks += 1;
        let entry = Entry { f, g, node };
        if DECREASE_KEY {
            let index = self.pos[node as usize] as usize;
            self.sift_up(index, entry, stats);
        } else {
            self.heap.push(entry);
            self.sift_up(self.heap.len() - 1, entry, stats);
        }
    }

    #[inline]
    fn pop(&mut self, stats: &mut Stats) -> Option<NodeId> {
        let top = *self.heap.first()?;
        let last = self.heap.pop()?;
        if !self.heap.is_empty() {
            self.sift_down(0, last, stats);
        }
        stats.pops += 1;
        Some(top.node)
    }

    fn len(&self) -> usize {
        self.heap.len()
    }

    #[inline]
    fn peek(&self) -> Option<NodeId> {
        self.heap.first().map(|e| e.node)
    }

    fn bytes_per_node(&self) -> usize {
        if DECREASE_KEY {
            core::mem::size_of::<u32>()
        } else {
            0
        }
    }
}
