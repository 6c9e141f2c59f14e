//! Adapters that turn a general graph (a road network, a PRM, a visibility graph) into a [`Space`].

use alloc::vec::Vec;
use core::fmt;

use crate::space::{NodeId, Space};

/// A directed graph in compressed sparse row form, with an optional heuristic closure.
///
/// # Example
/// A small road network with straight-line distances as the heuristic:
/// ```
/// use lstar_core::{CsrGraph, LStar, AStar, Dijkstra};
///
/// let xy = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (2.0, 1.0)];
/// let edges = [(0, 1, 1.0), (1, 2, 1.0), (0, 2, 1.5), (2, 3, 1.0), (1, 3, 3.0)];
/// let graph = CsrGraph::from_edges(4, &edges).unwrap().with_heuristic(move |a, b| {
///     let (pa, pb): ((f64, f64), (f64, f64)) = (xy[a as usize], xy[b as usize]);
///     ((pa.0 - pb.0).powi(2) + (pa.1 - pb.1).powi(2)).sqrt()
/// });
/// let lstar = LStar::default().search(&graph, 0, 3).unwrap();
/// assert_eq!(lstar.cost(), Some(2.5));
/// assert_eq!(lstar.path().unwrap().nodes, vec![0, 2, 3]);
/// assert_eq!(AStar::default().search(&graph, 0, 3).unwrap().cost(), Some(2.5));
/// assert_eq!(Dijkstra.search(&graph, 0, 3).unwrap().cost(), Some(2.5));
/// ```
#[derive(Clone)]
pub struct CsrGraph<H = ZeroHeuristic> {
    offsets: Vec<u32>,
    targets: Vec<NodeId>,
    costs: Vec<f64>,
    dg_min: f64,
    dg_max: f64,
    heuristic: H,
}

impl<H> fmt::Debug for CsrGraph<H> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("CsrGraph")
            .field("nodes", &(self.offsets.len() - 1))
            .field("edges", &self.targets.len())
            .field("dg_min", &self.dg_min)
            .finish_non_exhaustive()
    }
}

/// The heuristic that is always zero: valid for any graph, turns A\* into Dijkstra.
#[derive(Clone, Copy, Debug, Default)]
pub struct ZeroHeuristic;

/// Something that estimates the remaining cost between two nodes.
pub trait Heuristic {
    /// The estimate from `node` to `goal`.
    fn estimate(&self, node: NodeId, goal: NodeId) -> f64;
}

impl Heuristic for ZeroHeuristic {
    fn estimate(&self, _: NodeId, _: NodeId) -> f64 {
        0.0
    }
}

impl<F: Fn(NodeId, NodeId) -> f64> Heuristic for F {
    fn estimate(&self, node: NodeId, goal: NodeId) -> f64 {
        self(node, goal)
    }
}

/// Why a graph could not be built.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum GraphError {
    /// An edge names a node `>= nodes`.
    NodeOutOfRange {
        /// Position of the edge in the input.
        edge: usize,
        /// The offending node id.
        node: NodeId,
        /// Number of nodes of the graph.
        nodes: usize,
    },
    /// An edge cost is negative, NaN or infinite.
    BadCost {
        /// Position of the edge in the input.
        edge: usize,
        /// The offending cost.
        cost: f64,
    },
    /// More nodes or edges than `u32` ids can address.
    TooLarge,
}

impl fmt::Display for GraphError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NodeOutOfRange { edge, node, nodes } => write!(
                f,
                "edge {edge}: node {node} is out of range (the graph has {nodes} nodes)"
            ),
            Self::BadCost { edge, cost } => {
                write!(f, "edge {edge}: cost {cost} is not a finite number >= 0")
            }
            Self::TooLarge => f.write_str("graph has more nodes or edges than u32 ids can address"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for GraphError {}

impl CsrGraph<ZeroHeuristic> {
    /// Builds a graph of `nodes` nodes from directed edges `(from, to, cost)`.
    ///
    /// Its `dg_min` is the smallest edge cost (1.0 for a graph without edges, where any positive
    /// bound holds), and its `dg_max` the largest.
    ///
    /// # Errors
    /// [`GraphError`] if an edge names a missing node or has a negative, NaN or infinite cost.
    pub fn from_edges(nodes: usize, edges: &[(NodeId, NodeId, f64)]) -> Result<Self, GraphError> {
        if nodes >= u32::MAX as usize || edges.len() >= u32::MAX as usize {
            return Err(GraphError::TooLarge);
        }
        let mut degree = alloc::vec![0u32; nodes + 1];
        let mut dg_min = f64::INFINITY;
        let mut dg_max = 0.0f64;
        for (i, &(from, to, cost)) in edges.iter().enumerate() {
            for node in [from, to] {
                if node as usize >= nodes {
                    return Err(GraphError::NodeOutOfRange {
                        edge: i,
                        node,
                        nodes,
                    });
                }
            }
            if !(cost.is_finite() && cost >= 0.0) {
                return Err(GraphError::BadCost { edge: i, cost });
            }
            degree[from as usize + 1] += 1;
            dg_min = dg_min.min(cost);
            dg_max = dg_max.max(cost);
        }
        if edges.is_empty() {
            // No edge: any positive bound holds vacuously. Infinity would make L* reject the graph.
            dg_min = 1.0;
        }
        for i in 1..=nodes {
            degree[i] += degree[i - 1];
        }
        let offsets = degree;
        let mut fill = offsets.clone();
        let mut targets = alloc::vec![0; edges.len()];
        let mut costs = alloc::vec![0.0; edges.len()];
        for &(from, to, cost) in edges {
            let slot = &mut fill[from as usize];
            targets[*slot as usize] = to;
            costs[*slot as usize] = cost;
            *slot += 1;
        }
        Ok(Self {
            offsets,
            targets,
            costs,
            dg_min,
            dg_max,
            heuristic: ZeroHeuristic,
        })
    }
}

impl<H> CsrGraph<H> {
    /// Replaces the heuristic. It must be admissible and consistent (see [`Space`]).
    pub fn with_heuristic<H2: Heuristic>(self, heuristic: H2) -> CsrGraph<H2> {
        CsrGraph {
            offsets: self.offsets,
            targets: self.targets,
            costs: self.costs,
            dg_min: self.dg_min,
            dg_max: self.dg_max,
            heuristic,
        }
    }

    /// Number of edges.
    #[must_use]
    pub fn edge_count(&self) -> usize {
        self.targets.len()
    }

    /// The edges leaving `node`, as `(target, cost)`.
    pub fn edges(&self, node: NodeId) -> impl Iterator<Item = (NodeId, f64)> + '_ {
        let lo = self.offsets[node as usize] as usize;
        let hi = self.offsets[node as usize + 1] as usize;
        self.targets[lo..hi]
            .iter()
            .copied()
            .zip(self.costs[lo..hi].iter().copied())
    }
}

impl<H: Heuristic> Space for CsrGraph<H> {
    fn len(&self) -> usize {
        self.offsets.len() - 1
    }

    #[inline]
    fn for_each_successor<F: FnMut(NodeId, f64)>(&self, node: NodeId, mut visit: F) {
        for (to, cost) in self.edges(node) {
            visit(to, cost);
        }
    }

    #[inline]
    fn heuristic(&self, node: NodeId, goal: NodeId) -> f64 {
        self.heuristic.estimate(node, goal)
    }

    fn dg_min(&self) -> f64 {
        self.dg_min
    }

    fn dg_max(&self) -> Option<f64> {
        Some(self.dg_max)
    }
}

/// A [`Space`] made of closures: for graphs that are generated on the fly.
///
/// # Example
/// An implicit ring of `n` nodes where each node links to its next two:
/// ```
/// use lstar_core::{FnSpace, LStar};
///
/// let n = 100u32;
/// let ring = FnSpace::new(
///     n as usize,
///     move |node, visit: &mut dyn FnMut(u32, f64)| {
///         visit((node + 1) % n, 1.0);
///         visit((node + 2) % n, 1.5);
///     },
///     |_, _| 0.0,
///     1.0,
/// );
/// let result = LStar::default().search(&ring, 0, 5).unwrap();
/// assert_eq!(result.cost(), Some(4.0)); // 1.5 + 1.5 + 1.0
/// ```
pub struct FnSpace<S, H> {
    len: usize,
    successors: S,
    heuristic: H,
    dg_min: f64,
    dg_max: Option<f64>,
}

impl<S, H> fmt::Debug for FnSpace<S, H> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("FnSpace")
            .field("len", &self.len)
            .field("dg_min", &self.dg_min)
            .field("dg_max", &self.dg_max)
            .finish_non_exhaustive()
    }
}

impl<S, H> FnSpace<S, H>
where
    S: Fn(NodeId, &mut dyn FnMut(NodeId, f64)),
    H: Fn(NodeId, NodeId) -> f64,
{
    /// A space of `len` nodes whose edges come from `successors` and whose estimate comes from
    /// `heuristic`; `dg_min` is the smallest edge cost the closure ever reports.
    pub fn new(len: usize, successors: S, heuristic: H, dg_min: f64) -> Self {
        Self {
            len,
            successors,
            heuristic,
            dg_min,
            dg_max: None,
        }
    }

    /// The same space with `dg_max`, the largest edge cost the closure ever reports. L\* then
    /// sizes its ring before the search, and refuses a cost range too wide for its weight up
    /// front ([`SearchError::RingTooLarge`](crate::SearchError::RingTooLarge)) instead of
    /// partway through.
    ///
    /// # Example
    /// ```
    /// use lstar_core::{FnSpace, LStar, SearchError};
    ///
    /// let costs = [1e-3, 1e9];
    /// let line = FnSpace::new(
    ///     3,
    ///     move |node, visit: &mut dyn FnMut(u32, f64)| {
    ///         if node < 2 { visit(node + 1, costs[node as usize]); }
    ///     },
    ///     |_, _| 0.0,
    ///     1e-3,
    /// )
    /// .with_dg_max(1e9);
    /// let err = LStar::default().search(&line, 0, 2).unwrap_err();
    /// assert!(matches!(err, SearchError::RingTooLarge { .. }));
    /// ```
    #[must_use]
    pub fn with_dg_max(self, dg_max: f64) -> Self {
        Self {
            dg_max: Some(dg_max),
            ..self
        }
    }
}

impl<S, H> Space for FnSpace<S, H>
where
    S: Fn(NodeId, &mut dyn FnMut(NodeId, f64)),
    H: Fn(NodeId, NodeId) -> f64,
{
    fn len(&self) -> usize {
        self.len
    }
    fn for_each_successor<F: FnMut(NodeId, f64)>(&self, node: NodeId, mut visit: F) {
        (self.successors)(node, &mut visit);
    }
    fn heuristic(&self, node: NodeId, goal: NodeId) -> f64 {
        (self.heuristic)(node, goal)
    }
    fn dg_min(&self) -> f64 {
        self.dg_min
    }
    fn dg_max(&self) -> Option<f64> {
        self.dg_max
    }
}
