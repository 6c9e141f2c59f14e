//! Unit and model-based tests of the open lists: the L\* bucket ring and the binary heaps.

use std::collections::{BTreeMap, BTreeSet};

use lstar_core::queue::{BinaryHeapQueue, BucketQueue, LazyBucketQueue, OpenList};
use lstar_core::Stats;
use proptest::prelude::*;

const DF: f64 = 0.25;
const F0: f64 = 1.75;

/// A key in the middle of absolute bucket `bucket` (away from the boundaries, so that rounding
/// cannot move it).
fn key(bucket: u64, frac: f64) -> f64 {
    #[allow(clippy::cast_precision_loss)]
    let b = bucket as f64;
    F0 + (b + 0.05 + 0.9 * frac) * DF
}

fn assert_no_key_below_current(q: &BucketQueue) {
    let cur = q.current_bucket();
    for (node, bucket) in q.linked_buckets() {
        assert!(
            bucket >= cur,
            "node {node} in bucket {bucket} < current {cur}"
        );
    }
}

#[test]
fn bucket_of_matches_the_definition() {
    let mut q = BucketQueue::new(DF, 10.0, true);
    q.reset(4, F0);
    for b in [0u64, 1, 2, 63, 64, 1000, 123_456] {
        for frac in [0.0, 0.5, 1.0] {
            assert_eq!(q.bucket_of(key(b, frac)), b);
        }
    }
    // Below f0 and NaN saturate to bucket 0.
    assert_eq!(q.bucket_of(F0 - 1.0), 0);
    assert_eq!(q.bucket_of(f64::NAN), 0);
}

#[test]
fn lifo_within_a_bucket_and_buckets_in_order() {
    let mut q = BucketQueue::new(DF, 2.0, true);
    let mut stats = Stats::default();
    q.reset(10, F0);
    q.push(0, key(0, 0.5), 0.0, &mut stats);
    q.push(1, key(3, 0.1), 0.0, &mut stats);
    q.push(2, key(3, 0.9), 0.0, &mut stats);
    q.push(3, key(1, 0.5), 0.0, &mut stats);
    q.check_invariants().unwrap();
    assert_eq!(q.len(), 4);
    assert_eq!(q.pop(&mut stats), Some(0));
    assert_eq!(q.pop(&mut stats), Some(3));
    assert_eq!(q.current_bucket(), 1);
    // Same bucket: last in, first out.
    assert_eq!(q.pop(&mut stats), Some(2));
    assert_eq!(q.pop(&mut stats), Some(1));
    assert_eq!(q.current_bucket(), 3);
    assert_eq!(q.pop(&mut stats), None);
    assert!(q.is_empty());
    assert_eq!(stats.inserts, 4);
    assert_eq!(stats.pops, 4);
    // The scan moved from bucket 0 to 1, then to 3.
    assert_eq!(stats.buckets_visited, 3);
    q.check_invariants().unwrap();
}

#[test]
fn exact_guard_never_links_into_the_current_bucket() {
    let mut stats = Stats::default();
    for exact in [true, false] {
        let mut q = BucketQueue::new(DF, 2.0, exact);
        q.reset(10, F0);
        q.push(0, key(5, 0.5), 0.0, &mut stats);
        assert_eq!(q.pop(&mut stats), Some(0));
        assert_eq!(q.current_bucket(), 5);
        // A successor whose key rounds into the current bucket (or even below it).
        q.push(1, key(5, 0.9), 0.0, &mut stats);
        q.push(2, key(4, 0.9), 0.0, &mut stats);
        let buckets: BTreeMap<u32, u64> = q.linked_buckets().into_iter().collect();
        let expected = if exact { 6 } else { 5 };
        assert_eq!(buckets[&1], expected, "exact = {exact}");
        assert_eq!(buckets[&2], expected, "exact = {exact}");
        assert_no_key_below_current(&q);
        q.check_invariants().unwrap();
    }
}

#[test]
fn decrease_unlinks_and_relinks() {
    let mut q = BucketQueue::new(DF, 5.0, true);
    let mut stats = Stats::default();
    q.reset(8, F0);
    for node in 0..6 {
        q.push(node, key(10, f64::from(node) / 6.0), 0.0, &mut stats);
    }
    q.push(6, key(0, 0.0), 0.0, &mut stats);
    assert_eq!(q.pop(&mut stats), Some(6));
    // Unlink from the middle, the head and the tail of bucket 10's list.
    q.decrease(2, key(3, 0.5), 0.0, &mut stats);
    q.check_invariants().unwrap();
    q.decrease(5, key(4, 0.5), 0.0, &mut stats); // the head (last pushed)
    q.check_invariants().unwrap();
    q.decrease(0, key(4, 0.6), 0.0, &mut stats); // the tail (first pushed)
    q.check_invariants().unwrap();
    // A decrease within the same bucket keeps it there.
    q.decrease(3, key(10, 0.0), 0.0, &mut stats);
    q.check_invariants().unwrap();
    assert_eq!(stats.relinks, 4);
    assert_eq!(q.len(), 6);
    let buckets: BTreeMap<u32, u64> = q.linked_buckets().into_iter().collect();
    assert_eq!(
        buckets,
        BTreeMap::from([(0, 4), (1, 10), (2, 3), (3, 10), (4, 10), (5, 4)])
    );
    assert_eq!(q.pop(&mut stats), Some(2));
    let next_two: BTreeSet<u32> = [q.pop(&mut stats).unwrap(), q.pop(&mut stats).unwrap()].into();
    assert_eq!(next_two, BTreeSet::from([0, 5]));
    let rest: BTreeSet<u32> = (0..3).map(|_| q.pop(&mut stats).unwrap()).collect();
    assert_eq!(rest, BTreeSet::from([1, 3, 4]));
    assert_eq!(q.pop(&mut stats), None);
}

#[test]
fn ring_wraps_around_many_times() {
    // Span 10·df: a 64-slot ring. Keys advance by up to 12 buckets per step over ~40 ring lengths.
    let mut q = BucketQueue::new(DF, 10.0 * DF, true);
    assert_eq!(q.ring_len(), 64);
    let mut stats = Stats::default();
    q.reset(64, F0);
    let mut bucket = 0u64;
    let mut in_queue: BTreeMap<u32, u64> = BTreeMap::new();
    for node in 0..16u32 {
        let b = u64::from(node % 12);
        q.push(node, key(b, 0.5), 0.0, &mut stats);
        in_queue.insert(node, b);
    }
    let mut popped = 0u64;
    while popped < 40 * 64 {
        let node = q.pop(&mut stats).unwrap();
        let b = in_queue.remove(&node).unwrap();
        assert!(b >= bucket, "popped bucket {b} after {bucket}");
        assert_eq!(b, *in_queue.values().chain([&b]).min().unwrap());
        assert_eq!(q.current_bucket(), b);
        bucket = b;
        // Re-insert it 1..=12 buckets later.
        let later = b + 1 + (popped * 7 % 12);
        q.push(node, key(later, 0.3), 0.0, &mut stats);
        in_queue.insert(node, later);
        popped += 1;
        assert_no_key_below_current(&q);
    }
    q.check_invariants().unwrap();
    assert!(bucket > 10 * 64, "the ring wrapped only to bucket {bucket}");
    assert_eq!(stats.ring_growths, 0);
    assert_eq!(q.ring_len(), 64);
}

#[test]
fn ring_grows_when_a_key_falls_beyond_it() {
    let mut q = BucketQueue::new(DF, 0.0, true);
    let mut stats = Stats::default();
    q.reset(16, F0);
    assert_eq!(q.ring_len(), 64);
    q.push(0, key(3, 0.5), 0.0, &mut stats);
    q.push(1, key(40, 0.5), 0.0, &mut stats);
    assert_eq!(q.pop(&mut stats), Some(0));
    // 3 + 63 is the farthest bucket that fits; 3 + 64 does not.
    q.push(2, key(66, 0.5), 0.0, &mut stats);
    assert_eq!(stats.ring_growths, 0);
    q.push(3, key(67, 0.5), 0.0, &mut stats);
    assert_eq!(stats.ring_growths, 1);
    assert_eq!(q.ring_len(), 128);
    q.check_invariants().unwrap();
    // Far beyond: one growth straight to the needed size.
    q.push(4, key(3 + 5000, 0.5), 0.0, &mut stats);
    assert_eq!(stats.ring_growths, 2);
    assert!(q.ring_len() > 5000);
    q.check_invariants().unwrap();
    let buckets: BTreeMap<u32, u64> = q.linked_buckets().into_iter().collect();
    assert_eq!(
        buckets,
        BTreeMap::from([(1, 40), (2, 66), (3, 67), (4, 5003)])
    );
    let order: Vec<u32> = std::iter::from_fn(|| q.pop(&mut stats)).collect();
    assert_eq!(order, vec![1, 2, 3, 4]);
    // A reset and reconfigure with a span shrinks it again.
    q.configure(DF, 0.0, true);
    q.reset(16, F0);
    assert_eq!(q.ring_len(), 64);
    q.check_invariants().unwrap();
}

#[test]
fn reset_discards_open_nodes() {
    let mut q = BucketQueue::new(DF, 1.0, true);
    let mut stats = Stats::default();
    q.reset(8, F0);
    for node in 0..8 {
        q.push(node, key(u64::from(node) * 3, 0.5), 0.0, &mut stats);
    }
    q.reset(8, 0.0);
    assert!(q.is_empty());
    q.check_invariants().unwrap();
    assert!(q.linked_buckets().is_empty());
    assert_eq!(q.pop(&mut stats), None);
}

#[derive(Clone, Debug)]
enum Op {
    /// Push a node not in the queue, `offset` buckets after the current one.
    Push {
        pick: u32,
        offset: u64,
        frac: f64,
    },
    /// Lower the key of a node in the queue, to somewhere between the current bucket and its key.
    Decrease {
        pick: u32,
        frac: f64,
    },
    Pop,
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        4 => (any::<u32>(), prop_oneof![0u64..8, 0u64..70, 0u64..400], 0.0f64..1.0)
            .prop_map(|(pick, offset, frac)| Op::Push { pick, offset, frac }),
        2 => (any::<u32>(), 0.0f64..1.0).prop_map(|(pick, frac)| Op::Decrease { pick, frac }),
        3 => Just(Op::Pop),
    ]
}

const NODES: u32 = 48;

/// What the model test asks of a bucket queue beyond [`OpenList`].
trait RingQueue: OpenList {
    /// Whether a decrease leaves the node's older entry in place (lazy deletion).
    const LAZY: bool;
    fn build(df: f64, span: f64, exact: bool) -> Self;
    fn current(&self) -> u64;
    fn bucket(&self, f: f64) -> u64;
    fn check(&self) -> Result<(), String>;
    /// Every entry held, as `(node, absolute bucket)`.
    fn held(&self) -> Vec<(u32, u64)>;
}

/// Both queues answer [`RingQueue`] with inherent methods of the same names; `$held` lists
/// their entries.
macro_rules! ring_queue {
    ($queue:ty, $lazy:literal, $held:ident) => {
        impl RingQueue for $queue {
            const LAZY: bool = $lazy;
            fn build(df: f64, span: f64, exact: bool) -> Self {
                Self::new(df, span, exact)
            }
            fn current(&self) -> u64 {
                self.current_bucket()
            }
            fn bucket(&self, f: f64) -> u64 {
                self.bucket_of(f)
            }
            fn check(&self) -> Result<(), String> {
                self.check_invariants()
            }
            fn held(&self) -> Vec<(u32, u64)> {
                self.$held()
            }
        }
    };
}

ring_queue!(BucketQueue, false, linked_buckets);
ring_queue!(LazyBucketQueue, true, entries);

/// A bucket queue as it should be: bucket → entries (a node more than once in a lazy queue,
/// whose decrease adds an entry and leaves the old one, as the engine expects).
#[derive(Default)]
struct RingModel {
    entries: BTreeMap<u64, Vec<u32>>,
    /// Nodes the engine would call open, with the bucket and key of their latest entry.
    open: BTreeMap<u32, (u64, f64)>,
    /// Lowest bucket a key may be linked to: the current one, or the next once popping began
    /// with the guard on.
    floor: u64,
}

impl RingModel {
    fn remove(&mut self, bucket: u64, node: u32) -> bool {
        let Some(nodes) = self.entries.get_mut(&bucket) else {
            return false;
        };
        let Some(at) = nodes.iter().position(|&n| n == node) else {
            return false;
        };
        nodes.swap_remove(at);
        if nodes.is_empty() {
            self.entries.remove(&bucket);
        }
        true
    }

    /// Applies `op` to the queue and to the model, checking what a pop returns.
    fn apply<Q: RingQueue>(
        &mut self,
        q: &mut Q,
        op: &Op,
        exact: bool,
        stats: &mut Stats,
    ) -> Result<(), TestCaseError> {
        match *op {
            Op::Push { pick, offset, frac } => {
                let free: Vec<u32> = (0..NODES).filter(|n| !self.open.contains_key(n)).collect();
                if free.is_empty() {
                    return Ok(());
                }
                let node = free[pick as usize % free.len()];
                let f = key(q.current() + offset, frac);
                let b = q.bucket(f).max(self.floor);
                q.push(node, f, 0.0, stats);
                self.entries.entry(b).or_default().push(node);
                self.open.insert(node, (b, f));
            }
            Op::Decrease { pick, frac } => {
                if self.open.is_empty() {
                    return Ok(());
                }
                let (&node, &(old_b, old_f)) = self
                    .open
                    .iter()
                    .nth(pick as usize % self.open.len())
                    .unwrap();
                let lowest = key(q.current(), 0.0);
                let f = lowest + (old_f - lowest).max(0.0) * frac;
                let b = q.bucket(f).max(self.floor);
                q.decrease(node, f, 0.0, stats);
                if !Q::LAZY {
                    prop_assert!(self.remove(old_b, node));
                }
                self.entries.entry(b).or_default().push(node);
                self.open.insert(node, (b, f));
            }
            Op::Pop => {
                let got = q.pop(stats);
                let Some(&b) = self.entries.keys().next() else {
                    prop_assert_eq!(got, None);
                    return Ok(());
                };
                let node = got.expect("model has entries");
                prop_assert!(
                    self.remove(b, node),
                    "popped {} not in lowest bucket {}",
                    node,
                    b
                );
                prop_assert_eq!(q.current(), b);
                self.open.remove(&node);
                self.floor = b + u64::from(exact);
            }
        }
        Ok(())
    }

    /// Checks the queue's invariants and that it holds exactly the model's entries, none below
    /// the current bucket.
    fn compare<Q: RingQueue>(&self, q: &Q) -> Result<(), TestCaseError> {
        q.check().map_err(TestCaseError::fail)?;
        let mut held = q.held();
        held.sort_unstable();
        let mut expected: Vec<(u32, u64)> = self
            .entries
            .iter()
            .flat_map(|(&b, nodes)| nodes.iter().map(move |&n| (n, b)))
            .collect();
        expected.sort_unstable();
        prop_assert_eq!(q.len(), expected.len());
        if !Q::LAZY {
            prop_assert_eq!(q.len(), self.open.len());
        }
        prop_assert_eq!(&held, &expected);
        let cur = q.current();
        prop_assert!(held.iter().all(|&(_, b)| b >= cur));
        Ok(())
    }
}

/// The ring of `Q` against [`RingModel`], after every operation.
fn ring_matches_model<Q: RingQueue>(
    exact: bool,
    span: f64,
    ops: &[Op],
) -> Result<(), TestCaseError> {
    let mut q = Q::build(DF, span, exact);
    let mut stats = Stats::default();
    q.reset(NODES as usize, F0);
    let mut model = RingModel::default();
    for op in ops {
        model.apply(&mut q, op, exact, &mut stats)?;
        model.compare(&q)?;
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn bucket_queue_matches_model(exact: bool, span in 0.0f64..20.0, ops in prop::collection::vec(op(), 1..300)) {
        ring_matches_model::<BucketQueue>(exact, span, &ops)?;
    }

    #[test]
    fn lazy_bucket_queue_matches_model(exact: bool, span in 0.0f64..20.0, ops in prop::collection::vec(op(), 1..300)) {
        ring_matches_model::<LazyBucketQueue>(exact, span, &ops)?;
    }
}

#[derive(Clone, Debug)]
enum HeapOp {
    Push { pick: u32, f: f64, g: f64 },
    Decrease { pick: u32, frac: f64 },
    Pop,
}

fn heap_op() -> impl Strategy<Value = HeapOp> {
    prop_oneof![
        4 => (any::<u32>(), prop_oneof![0.0f64..100.0, (0u32..10).prop_map(f64::from)], 0.0f64..10.0)
            .prop_map(|(pick, f, g)| HeapOp::Push { pick, f, g }),
        2 => (any::<u32>(), 0.0f64..1.0).prop_map(|(pick, frac)| HeapOp::Decrease { pick, frac }),
        3 => Just(HeapOp::Pop),
    ]
}

/// Drives a heap with a model of its entries (live and, for the lazy heap, stale); checks order
/// and invariants after every step.
fn heap_model<const DK: bool>(ops: &[HeapOp]) -> Result<(), TestCaseError> {
    let mut heap = BinaryHeapQueue::<DK>::new();
    let mut stats = Stats::default();
    heap.reset(NODES as usize, 0.0);
    // Nodes in the list (the engine's "open"), with their current key.
    let mut live: BTreeMap<u32, (f64, f64)> = BTreeMap::new();
    // Every entry the heap holds: (node, f).
    let mut entries: Vec<(u32, f64)> = Vec::new();
    for op in ops {
        match *op {
            HeapOp::Push { pick, f, g } => {
                let free: Vec<u32> = (0..NODES).filter(|n| !live.contains_key(n)).collect();
                if free.is_empty() {
                    continue;
                }
                let node = free[pick as usize % free.len()];
                heap.push(node, f, g, &mut stats);
                live.insert(node, (f, g));
                entries.push((node, f));
            }
            HeapOp::Decrease { pick, frac } => {
                if live.is_empty() {
                    continue;
                }
                let (&node, &(f, g)) = live.iter().nth(pick as usize % live.len()).unwrap();
                let nf = f * frac;
                heap.decrease(node, nf, g, &mut stats);
                live.insert(node, (nf, g));
                if DK {
                    entries.retain(|e| e.0 != node);
                }
                entries.push((node, nf));
            }
            HeapOp::Pop => {
                let got = heap.pop(&mut stats);
                if entries.is_empty() {
                    prop_assert_eq!(got, None);
                    continue;
                }
                let node = got.unwrap();
                let min = entries.iter().map(|e| e.1).fold(f64::INFINITY, f64::min);
                #[allow(clippy::float_cmp)]
                let at = entries.iter().position(|e| e.0 == node && e.1 == min);
                prop_assert!(
                    at.is_some(),
                    "popped node {} has no entry at the minimum {}",
                    node,
                    min
                );
                entries.swap_remove(at.unwrap());
                live.remove(&node);
            }
        }
        heap.check_invariants().map_err(TestCaseError::fail)?;
        prop_assert_eq!(heap.len(), entries.len());
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn decrease_key_heap_matches_model(ops in prop::collection::vec(heap_op(), 1..300)) {
        heap_model::<true>(&ops)?;
    }

    #[test]
    fn lazy_heap_matches_model(ops in prop::collection::vec(heap_op(), 1..300)) {
        heap_model::<false>(&ops)?;
    }
}

#[test]
fn heap_breaks_ties_towards_higher_g() {
    let mut heap = BinaryHeapQueue::<true>::new();
    let mut stats = Stats::default();
    heap.reset(4, 0.0);
    heap.push(0, 5.0, 1.0, &mut stats);
    heap.push(1, 5.0, 3.0, &mut stats);
    heap.push(2, 5.0, 2.0, &mut stats);
    heap.push(3, 4.0, 0.0, &mut stats);
    let order: Vec<u32> = std::iter::from_fn(|| heap.pop(&mut stats)).collect();
    assert_eq!(order, vec![3, 1, 2, 0]);
    assert!(stats.sift_steps > 0);
}

/// `pop_fresh` against what it stands for: pops one at a time, each refused node counted
/// stale, then `peek`. Two copies of a lazy queue take the same pushes and decreases (any
/// node, any key: the lazy queue keeps no per-node state); at every pop both must return the
/// same node and hint and count the same statistics, and after every operation they must hold
/// the same entries in the same current bucket (so later pushes meet the same floor).
fn pop_fresh_matches_pops(
    exact: bool,
    span: f64,
    stale: &[bool],
    ops: &[Op],
) -> Result<(), TestCaseError> {
    let mut fresh_q = LazyBucketQueue::new(DF, span, exact);
    let (mut fresh_stats, mut ref_stats) = (Stats::default(), Stats::default());
    fresh_q.reset(NODES as usize, F0);
    let mut ref_q = fresh_q.clone();
    let refused = |node: u32| stale[node as usize % stale.len()];
    for op in ops {
        match *op {
            Op::Push { pick, offset, frac } => {
                let f = key(ref_q.current_bucket() + offset, frac);
                fresh_q.push(pick % NODES, f, 0.0, &mut fresh_stats);
                ref_q.push(pick % NODES, f, 0.0, &mut ref_stats);
            }
            Op::Decrease { pick, frac } => {
                let f = key(ref_q.current_bucket(), frac);
                fresh_q.decrease(pick % NODES, f, 0.0, &mut fresh_stats);
                ref_q.decrease(pick % NODES, f, 0.0, &mut ref_stats);
            }
            Op::Pop => {
                let got =
                    fresh_q.pop_fresh(&mut fresh_stats, |node| (!refused(node)).then_some(node));
                let want = loop {
                    let Some(node) = ref_q.pop(&mut ref_stats) else {
                        break None;
                    };
                    if !refused(node) {
                        break Some((node, ref_q.peek()));
                    }
                    ref_stats.stale_pops += 1;
                };
                prop_assert_eq!(got, want);
            }
        }
        prop_assert_eq!(&fresh_stats, &ref_stats);
        prop_assert_eq!(fresh_q.entries(), ref_q.entries());
        prop_assert_eq!(fresh_q.current_bucket(), ref_q.current_bucket());
        prop_assert_eq!(fresh_q.len(), ref_q.len());
        fresh_q.check_invariants().map_err(TestCaseError::fail)?;
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn lazy_pop_fresh_matches_pops(
        exact: bool,
        span in 0.0f64..20.0,
        stale in prop::collection::vec(any::<bool>(), 1..6),
        ops in prop::collection::vec(op(), 1..300),
    ) {
        pop_fresh_matches_pops(exact, span, &stale, &ops)?;
    }
}
