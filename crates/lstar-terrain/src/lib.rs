//! # lstar-terrain
//!
//! Elevation rasters, obstacle masks, neighbourhoods and slope-limited cost models, turned into a
//! [`lstar_core::Space`] the searches run on.
#![deny(missing_docs)]
#![warn(clippy::pedantic)]
#![allow(clippy::module_name_repetitions, clippy::must_use_candidate)]

mod analysis;
mod cost;
mod error;
mod metrics;
mod neighbourhood;
mod raster;
mod space;

pub use analysis::{reachable, TerrainInfo};
pub use cost::{CostModel, DsUnits, Length, Roughness, RoughnessSource, SlopeLimit};
pub use error::TerrainError;
pub use metrics::{PathMetrics, PathStep};
pub use neighbourhood::{Corners, Neighbourhood};
pub use raster::{metres_per_degree_lat, metres_per_degree_lon, Crs, GeoTransform, Raster};
pub use space::{TerrainOptions, TerrainSpace};
