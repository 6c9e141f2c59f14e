//! # lstar-core
//!
//! Least-cost path search over any graph with dense node ids: **L\***, A\* and Dijkstra, sharing
//! one engine and differing only in the open list.
//!
//! L\* (Niewola & Podsędkowski, 2018) keeps its open list as a ring of unsorted buckets of width
//! `df` over `f = g + w·h` with `0 ≤ w < 1`. With a consistent heuristic and
//! `df ≤ (1 − w)·dg_min`, every successor lands in a strictly later bucket, so each bucket can be
//! emptied in any order and the result is exactly optimal, with float costs, at O(1) per
//! open-list operation.
//!
//! ```
//! use lstar_core::{AStar, CsrGraph, Dijkstra, LStar};
//!
//! // A 3-node graph: the direct edge 0 → 2 costs more than the detour through 1.
//! let graph = CsrGraph::from_edges(3, &[(0, 1, 1.0), (1, 2, 1.0), (0, 2, 2.5)]).unwrap();
//! let result = LStar::default().search(&graph, 0, 2).unwrap();
//! assert_eq!(result.path().unwrap().nodes, vec![0, 1, 2]);
//! assert_eq!(result.cost(), Some(2.0));
//! assert_eq!(AStar::default().search(&graph, 0, 2).unwrap().cost(), Some(2.0));
//! assert_eq!(Dijkstra.search(&graph, 0, 2).unwrap().cost(), Some(2.0));
//! println!("{} list accesses", result.stats.list_accesses());
//! ```
//!
//! - Implement [`Space`] for your graph, or use [`CsrGraph`] / [`FnSpace`].
//! - Reuse a [`Scratch`] across queries (one per thread); a new query costs nothing per node it
//!   does not touch.
//! - Every result carries [`Stats`]; [`Stats::list_accesses`] is the founding paper's measure.
//!
//! Features: `std` (default) implements `std::error::Error`; without it the crate is
//! `no_std + alloc`. `huge-pages` asks Linux for transparent huge pages for the per-node arrays
//! (`madvise`, see [`mem`]) and brings the crate's only dependency, `libc`. The `lstar` command
//! enables it.
#![cfg_attr(not(feature = "std"), no_std)]
#![deny(missing_docs)]
#![warn(clippy::pedantic)]
#![allow(clippy::module_name_repetitions, clippy::must_use_candidate)]

extern crate alloc;

mod dstar;
mod field;
mod graph;
pub mod kernel;
pub mod mem;
pub mod queue;
mod readable;
mod reverse;
pub mod rng;
mod search;
mod space;
mod stats;

pub use dstar::{DStarError, DStarLite, FreshSearch, Replan};
pub use field::{
    CostField, Field, FieldError, FieldOutcome, FieldQueue, MoveCodes, CODE_NONE, CODE_SOURCE,
    NO_PARENT, NO_SOURCE,
};
pub use graph::{CsrGraph, FnSpace, GraphError, Heuristic, ZeroHeuristic};
pub use readable::Readable;
pub use reverse::{ReverseSpace, Reversed};
pub use search::{
    AStar, Algorithm, BucketWidth, Dijkstra, HeapKind, LStar, Limit, Limits, Outcome, Path,
    Scratch, Search, SearchError, SearchResult,
};
pub use space::{NodeId, Space};
pub use stats::Stats;
