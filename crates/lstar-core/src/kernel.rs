//! Per-node state for search loops written for one kind of space (a terrain grid, say), kept in
//! [`Scratch`](crate::Scratch) beside the engine's own so that such a loop reuses the caller's
//! scratch and [`Scratch::expanded`](crate::Scratch::expanded) still answers for it.
//!
//! A node's state is 12 bytes: `g` and a 32-bit tag `generation << 6 | state << 4 | code`, where
//! `code` (4 bits) is the number of the move that reached the node, so that the path is rebuilt
//! by walking moves back instead of storing a parent id.
//!
//! ```
//! use lstar_core::kernel::{KernelTable, CLOSED, OPEN};
//!
//! let mut table = KernelTable::default();
//! let live = table.begin(4);
//! let slots = table.slots_mut();
//! slots[2].set(1.5, live | OPEN << 4 | 3);
//! assert_eq!(table.state(2), OPEN);
//! assert_eq!(table.state(1), 0); // unseen
//! let live = table.begin(4); // a new search: every old tag is stale
//! assert_eq!(table.state(2), 0);
//! table.slots_mut()[2].set(0.0, live | CLOSED << 4);
//! assert_eq!(table.state(2), CLOSED);
//! ```

use alloc::vec::Vec;

use crate::space::NodeId;

/// State of a node not reached in the current search.
pub const UNSEEN: u32 = 0;
/// State of a node in the open list.
pub const OPEN: u32 = 1;
/// State of a node taken out of the open list.
pub const CLOSED: u32 = 2;
/// State of a node open again after having been closed.
pub const REOPENED: u32 = 3;
/// Bits of a tag below the generation: state (2) and move code (4).
pub const LOW_BITS: u32 = 6;
/// The tag bits that hold the move code.
pub const CODE_MASK: u32 = 0xF;
/// Generations wrap below this, at which point the tags are cleared once.
pub const MAX_GENERATION: u32 = u32::MAX >> LOW_BITS;

/// One node's state: `g` and the tag, 12 bytes (packed to 4-byte alignment, so that a cache
/// line holds five and a third of them).
#[derive(Clone, Copy, Debug)]
#[repr(C, packed(4))]
pub struct Slot {
    /// Cost of the best path found so far (meaningful only when the tag is live).
    pub g: f64,
    /// `generation << 6 | state << 4 | code`.
    pub tag: u32,
}

impl Slot {
    /// Sets both fields.
    #[inline]
    pub fn set(&mut self, g: f64, tag: u32) {
        *self = Slot { g, tag };
    }
}

const FRESH: Slot = Slot {
    g: f64::INFINITY,
    tag: 0,
};

/// The 12-byte-per-node table, reused across searches through generation stamps.
#[derive(Clone, Debug, Default)]
pub struct KernelTable {
    slots: Vec<Slot>,
    generation: u32,
}

impl KernelTable {
    /// Bytes of state per node.
    pub const BYTES_PER_NODE: usize = core::mem::size_of::<Slot>();

    /// Starts a search over `nodes` nodes in O(1) amortised and returns `live`, the tag bits of
    /// this generation: a tag is live when `tag & !63 == live`.
    pub fn begin(&mut self, nodes: usize) -> u32 {
        crate::mem::grow_to(&mut self.slots, nodes, FRESH);
        self.generation += 1;
        if self.generation > MAX_GENERATION {
            for slot in &mut self.slots {
                slot.tag = 0;
            }
            self.generation = 1;
        }
        self.generation << LOW_BITS
    }

    /// The slots (at least as many as the last [`begin`](KernelTable::begin) asked for).
    pub fn slots_mut(&mut self) -> &mut [Slot] {
        &mut self.slots
    }

    /// The state of `node` in the current generation ([`UNSEEN`] beyond the table).
    pub fn state(&self, node: NodeId) -> u32 {
        match self.slots.get(node as usize) {
            Some(slot) if slot.tag >> LOW_BITS == self.generation => slot.tag >> 4 & 3,
            _ => UNSEEN,
        }
    }
}

/// What a search loop written for one space borrows from a [`Scratch`](crate::Scratch): the
/// 12-byte node table and the engine's open lists.
#[derive(Debug)]
pub struct KernelParts<'s> {
    /// The node table.
    pub table: &'s mut KernelTable,
    /// The L\* bucket queue, if an L\* search made one.
    pub buckets: &'s mut Option<crate::queue::LazyBucketQueue>,
    /// The A\* heap.
    pub heap: &'s mut crate::queue::DecreaseKeyHeap,
}
