//! # lstar-terrain
//!
//! Elevation rasters, obstacle masks, neighbourhoods and slope-limited cost models, turned into a
//! [`lstar_core::Space`] the searches run on.
#![deny(missing_docs)]
#![warn(clippy::pedantic)]
#![allow(clippy::module_name_repetitions, clippy::must_use_candidate)]

mod error;
mod raster;

pub use error::TerrainError;
pub use raster::{Crs, GeoTransform, Raster};
