//! Textbook Dijkstra on `std::collections::BinaryHeap` with lazy deletion: the independent
//! reference the search tests compare with. It reads a graph only through `Space`'s successor
//! loop and shares no code with the searches. Each test crate includes this file with
//! `#[path = "…/testing/dijkstra.rs"] mod dijkstra;`.
#![allow(dead_code)] // each test crate uses a part

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use lstar_core::{NodeId, Space};

/// A queue entry: a tentative cost and its node, the cheapest first.
#[derive(PartialEq)]
struct Item(f64, NodeId);

impl Eq for Item {}

impl PartialOrd for Item {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Item {
    fn cmp(&self, other: &Self) -> Ordering {
        other.0.total_cmp(&self.0)
    }
}

/// The cost from `start` to every node (infinity where unreachable), settling nodes until
/// `goal` is settled or the queue is empty. Only the settled nodes' costs are final.
fn costs_until<S: Space>(space: &S, start: NodeId, goal: Option<NodeId>) -> Vec<f64> {
    let mut dist = vec![f64::INFINITY; space.len()];
    let mut heap = BinaryHeap::new();
    dist[start as usize] = 0.0;
    heap.push(Item(0.0, start));
    while let Some(Item(d, node)) = heap.pop() {
        if d > dist[node as usize] {
            continue;
        }
        if Some(node) == goal {
            break;
        }
        space.for_each_successor(node, |to, c| {
            let nd = d + c;
            if nd < dist[to as usize] {
                dist[to as usize] = nd;
                heap.push(Item(nd, to));
            }
        });
    }
    dist
}

/// The cost from `start` to every node, infinity where unreachable.
pub fn dijkstra_all<S: Space>(space: &S, start: NodeId) -> Vec<f64> {
    costs_until(space, start, None)
}

/// The cost of the cheapest path from `start` to `goal`, or `None`.
pub fn dijkstra_cost<S: Space>(space: &S, start: NodeId, goal: NodeId) -> Option<f64> {
    let d = costs_until(space, start, Some(goal))[goal as usize];
    d.is_finite().then_some(d)
}
