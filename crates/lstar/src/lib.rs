//! # lstar
//!
//! Least-cost, slope-limited paths over terrain, in one dependency: read a DEM, build a
//! [`Planner`], ask for paths. The searches (L\*, A\*, Dijkstra) are exact; every path comes with
//! its [`PathMetrics`] and the search's [`Stats`].
//!
//! ```
//! use lstar::{Planner, Scratch};
//!
//! let planner = Planner::from_file("../lstar-cli/assets/jacksboro_fault_dem.asc")?;
//! let plan = planner.plan((20, 320), (380, 25), &mut Scratch::new())?;
//! let m = plan.metrics.expect("a path");
//! println!("cost {:.0}: {:.1} km, {:.0} m up, {} expansions", m.cost, m.planar_length / 1e3, m.ascent, plan.stats.expansions);
//! # assert!(m.max_slope <= 0.85 && m.cost > m.planar_length);
//! # Ok::<(), lstar::Error>(())
//! ```
//!
//! (The README's example, run from the repository root.)
//!
//! - [`Config`] → [`Builder`] → [`Planner`], in the manner of `regex-automata`: plain settings,
//!   a builder that takes a raster (owned, borrowed or read from a file) and a cost function,
//!   and a planner that answers many queries, each with a reusable [`Scratch`].
//! - [`Planner::plan`] checks the start and the goal before searching (outside the raster, on
//!   an obstacle, without an allowed move) and says which cell and why.
//! - One error type, [`Error`], with `From` conversions from each crate's errors.
//! - The cost function is a type parameter: [`SlopeCost`] (the founding paper's) by default, or
//!   any [`MoveCost`] through [`Builder::cost`].
//!
//! The crates behind it stay available: `lstar_core` (the search engine over any graph),
//! `lstar_terrain` (rasters, cost models, the terrain space) and `lstar_io` (readers and
//! writers), re-exported here under their own names.
#![forbid(unsafe_code)]
#![deny(missing_docs)]
#![warn(clippy::pedantic)]
#![allow(clippy::module_name_repetitions, clippy::must_use_candidate)]

mod error;
mod planner;

pub use error::{CellProblem, Endpoint, Error};
pub use planner::{Builder, Config, Plan, Planner};

pub use {lstar_core, lstar_io, lstar_terrain};

pub use lstar_core::{
    AStar, Algorithm, BucketWidth, Dijkstra, HeapKind, LStar, Limit, Limits, NodeId, Outcome, Path,
    Scratch, SearchError, Space, Stats,
};
pub use lstar_io::{read_raster, Format, IoError, IoErrorKind, ReadOptions};
pub use lstar_terrain::{
    Corners, CostModel, CostUnit, Crs, DsUnits, GeoTransform, Length, MoveCost, Neighbourhood,
    PathMetrics, PathStep, Raster, Roughness, RoughnessSource, SlopeCost, SlopeLimit, TerrainError,
    TerrainOptions, TerrainSpace,
};

/// The README's code examples, compiled as doctests so they stay true.
#[doc = include_str!("../../../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
