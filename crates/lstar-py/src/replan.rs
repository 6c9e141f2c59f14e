//! `lstar._lstar.Replanner`: a terrain, a goal and a moving start, replanned with D* Lite as
//! cells change (a robot discovering its terrain), the GIL released; Ctrl-C stops a replan.

use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex};
use std::time::Instant;

use lstar_terrain::{CellChange, Change};
use numpy::{PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::errors;
use crate::interrupt;
use crate::prepared::Replanning;
use crate::terrain::{cells_inside, inside, route_tuple, stats_dict};

/// A replanner over its own copy of a terrain.
#[pyclass(module = "lstar._lstar", frozen)]
pub struct Replanner {
    pub(crate) inner: Mutex<Box<dyn Replanning>>,
    /// Columns and rows of the raster.
    pub(crate) shape: (usize, usize),
}

#[pymethods]
impl Replanner {
    /// Sets the heights of the `(N, 2)` int64 `cells` (col, row) to the N `heights` (NaN makes
    /// a cell nodata, an obstacle; a height on a nodata cell frees it); returns how many
    /// cells' moves changed. Nothing changes if any cell is refused.
    fn set_heights(
        &self,
        py: Python<'_>,
        cells: PyReadonlyArray2<'_, i64>,
        heights: PyReadonlyArray1<'_, f64>,
    ) -> PyResult<usize> {
        let cells = self.cells(&cells)?;
        let heights = heights.as_array();
        if heights.len() != cells.len() {
            return Err(errors::value(
                "heights",
                format!("{} heights for {} cells", heights.len(), cells.len()),
            ));
        }
        #[allow(clippy::cast_possible_truncation)] // heights are kept as f32
        let changes: Vec<CellChange> = cells
            .iter()
            .zip(heights.iter())
            .map(|(&(col, row), &z)| CellChange {
                col,
                row,
                change: Change::Height(z as f32),
            })
            .collect();
        self.update(py, &changes)
    }

    /// Blocks the `(N, 2)` int64 `cells` (col, row), or frees them with `blocked=False` (a
    /// nodata cell stays an obstacle); returns how many cells' moves changed.
    #[pyo3(signature = (cells, blocked=true))]
    fn set_blocked(
        &self,
        py: Python<'_>,
        cells: PyReadonlyArray2<'_, i64>,
        blocked: bool,
    ) -> PyResult<usize> {
        let changes: Vec<CellChange> = self
            .cells(&cells)?
            .into_iter()
            .map(|(col, row)| CellChange {
                col,
                row,
                change: Change::Obstacle(blocked),
            })
            .collect();
        self.update(py, &changes)
    }

    /// Moves the start to `cell` (col, row) as the robot advances.
    fn move_start(&self, py: Python<'_>, cell: (i64, i64)) -> PyResult<()> {
        let cell = self.cell(cell).map_err(|e| errors::value("cell", e))?;
        py.detach(|| self.with(|r| r.move_start(cell)))?
            .map_err(|e| errors::value("cell", e))
    }

    /// The least-cost route from the current start to the goal on the terrain as it is now:
    /// the tuple `Terrain.plan` returns, with algorithm "dstar_lite" and `fresh` (whether the
    /// replan searched from scratch) among the stats. Ctrl-C raises `KeyboardInterrupt` (once
    /// another thread's replan of this replanner, if one runs, is done); the replanner keeps
    /// what the replan did and the next one gives the exact route.
    fn replan<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let t = Instant::now();
        // A flag per call: Ctrl-C stops this replan, not one another thread runs.
        let cancel = Arc::new(AtomicBool::new(false));
        let done = interrupt::run(py, &cancel, || self.with(|r| r.replan(&cancel)))??
            .map_err(|e| PyRuntimeError::new_err(format!("lstar: internal error: {e}")))?;
        let Some((step, metrics)) = done else {
            // Only `interrupt::run` sets the flag, and it returns the signal's exception then.
            return Err(PyKeyboardInterrupt::new_err("replan cancelled"));
        };
        let stats = stats_dict(py, &step.stats, t.elapsed().as_secs_f64() * 1e3)?;
        stats.set_item("algorithm", "dstar_lite")?;
        stats.set_item("fresh", step.fresh)?;
        let outcome = if metrics.is_some() {
            "found"
        } else {
            "unreachable"
        };
        route_tuple(py, outcome, metrics.as_ref(), stats)
    }
}

impl Replanner {
    /// Runs `work` on the replanner. Called with the GIL released only: a thread waiting here
    /// then never holds the GIL that the holder of the lock needs to return.
    fn with<T>(&self, work: impl FnOnce(&mut dyn Replanning) -> T) -> PyResult<T> {
        let mut inner = self.inner.lock().map_err(|_| {
            PyRuntimeError::new_err("lstar: a replan failed earlier (a Rust panic)")
        })?;
        Ok(work(inner.as_mut()))
    }

    fn update(&self, py: Python<'_>, changes: &[CellChange]) -> PyResult<usize> {
        py.detach(|| self.with(|r| r.update(changes)))?
            .map_err(|e| errors::value("cells", e))
    }

    /// `(col, row)` inside the raster, or why not.
    fn cell(&self, (c, r): (i64, i64)) -> Result<(usize, usize), String> {
        let (w, h) = self.shape;
        inside((c, r), self.shape)
            .ok_or_else(|| format!("cell ({c}, {r}) is outside the {w} x {h} raster"))
    }

    fn cells(&self, cells: &PyReadonlyArray2<'_, i64>) -> PyResult<Vec<(usize, usize)>> {
        cells_inside(cells, "cells", self.shape)
    }
}
