//! The Rust half of the `lstar` Python package: `lstar._lstar`.
//!
//! A thin layer: it turns numpy arrays into rasters (sharing a C-contiguous float32 buffer
//! instead of copying it), keyword arguments into the terrain crates' cost model and search
//! settings, Rust errors into Python exceptions, and releases the GIL while searching. The
//! Python package (`python/lstar`) wraps the tuples returned here into `Raster` and `Route`.

#![deny(missing_docs)]
#![warn(clippy::pedantic)]
// PyO3 passes arguments by value; the doc comments are the Python docstrings.
#![allow(clippy::needless_pass_by_value, clippy::doc_markdown)]

mod cells;
mod corridor;
mod errors;
mod interrupt;
mod options;
mod prepared;
mod read;
mod replan;
mod surface;
mod terrain;

use pyo3::prelude::*;

/// The extension module `lstar._lstar`.
#[pymodule]
fn _lstar(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(read::read, m)?)?;
    m.add_class::<terrain::Terrain>()?;
    m.add_class::<surface::Surface>()?;
    m.add_class::<corridor::Corridor>()?;
    m.add_class::<replan::Replanner>()?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
