//! # lstar-terrain
//!
//! Elevation rasters, obstacle masks, neighbourhoods and slope-limited cost models, turned into a
//! [`lstar_core::Space`] the searches run on.
//!
//! ```
//! use lstar_core::{AStar, Dijkstra, LStar};
//! use lstar_terrain::{
//!     reachable, CostModel, GeoTransform, Length, Neighbourhood, PathMetrics, Raster, Roughness,
//!     TerrainInfo, TerrainSpace,
//! };
//!
//! // A 20 m-cell DEM: a ridge of 30 m across the middle, with a saddle of 8 m at column 6.
//! let (w, h) = (8, 5);
//! let z: Vec<f32> = (0..w * h)
//!     .map(|i| if i / w == 2 { if i % w == 6 { 8.0 } else { 30.0 } } else { 0.0 })
//!     .collect();
//! let dem = Raster::new(w, h, z).unwrap().with_geotransform(GeoTransform::unit(20.0)).unwrap();
//!
//! // The slope rule (0.85 up and down) with surface length and a roughness term combined.
//! let model = CostModel::slope_rule()
//!     .with_length(Length::Surface)
//!     .with_roughness(Roughness::relief(0.01))
//!     .unwrap();
//! let space = TerrainSpace::new(&dem, Neighbourhood::Eight, model).unwrap();
//! let (start, goal) = (space.node(0, 0).unwrap(), space.node(0, 4).unwrap());
//!
//! let found = LStar::default().search(&space, start, goal).unwrap();
//! let path = found.path().unwrap();
//! assert!(path.nodes.iter().any(|&n| space.cell(n) == (6, 2)), "crosses at the saddle");
//! let cost = path.cost;
//! assert!((AStar::default().search(&space, start, goal).unwrap().cost().unwrap() - cost).abs() < 1e-9);
//! assert!((Dijkstra.search(&space, start, goal).unwrap().cost().unwrap() - cost).abs() < 1e-9);
//!
//! let metrics = PathMetrics::compute(&space, &path.nodes).unwrap();
//! assert!(metrics.max_slope <= 0.85);
//! assert_eq!(metrics.ascent, 8.0);
//! assert!(reachable(&space, start)[goal as usize]);
//! assert!(TerrainInfo::of(&space).forbidden_share() > 0.0);
//! ```
//!
//! - [`Raster`] holds heights (`f32`, NaN = nodata) with a [`GeoTransform`] and a [`Crs`];
//!   geographic rasters get metric cell sizes per row ([`Raster::metric_cell_size`]).
//! - [`CostModel`] is a value: the slope rule, climb and descent weights, planar or surface
//!   length, a roughness multiplier, in metres or in the founding paper's 10/14 units. Its docs
//!   give each formula, `dg_min` and the heuristic.
//! - [`MoveCost`] is the contract of a cost function (what a move costs from its planar length
//!   and height change, its unit, its lower bound and bounds); [`SlopeCost`], the founding
//!   paper's, is the default. [`TerrainSpace::with_cost`] takes any other, monomorphised.
//! - [`TerrainSpace`] decides every move once (bounds, obstacles, [`Corners`], slope rule) and
//!   keeps a 16-bit mask per cell, so a search only computes costs.
//! - [`PathMetrics`], [`reachable`] and [`TerrainInfo`] serve the writers and `lstar info`.
//! - [`source_raster`] reads the sources and zones of a raster of sources (r.cost's
//!   `start_raster`) for the command line and the Python package alike.
#![deny(missing_docs)]
#![warn(clippy::pedantic)]
#![allow(clippy::module_name_repetitions, clippy::must_use_candidate)]

mod analysis;
mod cost;
mod error;
mod friction;
pub mod functions;
mod metrics;
mod move_cost;
mod neighbourhood;
mod overflow;
mod raster;
mod replan;
pub mod source_raster;
mod space;
mod surface;

pub use analysis::{reachable, TerrainInfo};
pub use cost::{CostModel, DsUnits, Length, Roughness, RoughnessSource, SlopeCost, SlopeLimit};
pub use error::TerrainError;
pub use friction::{Friction, FrictionMode};
pub use metrics::{PathMetrics, PathStep};
pub use move_cost::{CostUnit, MoveCost};
pub use neighbourhood::{Corners, Neighbourhood};
pub use raster::{
    metres_per_degree_lat, metres_per_degree_lon, Crs, GeoTransform, Raster, SharedCells,
};
pub use replan::{ReplanError, ReplanStep, Replanner};
pub use space::update::{CellChange, Change, UpdateError};
pub use space::{TerrainOptions, TerrainSpace};
pub use surface::{
    bytes_per_cell, source_nodes, walk_backlinks, Corridor, CostSurface, SurfaceError,
    BACKLINK_NONE, BACKLINK_SOURCE,
};
