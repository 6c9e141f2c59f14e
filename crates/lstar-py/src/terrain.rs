//! `lstar._lstar.Terrain`: a prepared terrain (raster, neighbourhood, cost model, search) that
//! plans one pair or a batch of pairs with the GIL released.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

use lstar::{CellProblem, Config, Endpoint, Limit, Limits, Outcome, Plan, Scratch, Stats};
use lstar_terrain::source_raster::{marked_cells, zone_of, MarkedCell, Skipped, ZONE_EXPECTED};
use lstar_terrain::{bytes_per_cell, Crs, GeoTransform, PathMetrics, Raster, TerrainOptions};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::{PyMemoryError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use rayon::prelude::*;

use crate::cells::NumpyCells;
use crate::corridor::Corridor;
use crate::errors;
use crate::interrupt;
use crate::options::Options;
use crate::prepared::{self, Prepared};
use crate::replan::Replanner;
use crate::surface::{Aligned, Surface};
use lstar_core::CostField;

/// A terrain prepared once for many searches: the elevation array (shared, not copied), the
/// move masks of the neighbourhood and cost function, and the search to run.
#[pyclass(module = "lstar._lstar", frozen)]
pub struct Terrain {
    planner: Box<dyn Prepared>,
    /// The planner's cancel flag (its `Limits` hold it), set when Ctrl-C is seen.
    cancel: Arc<AtomicBool>,
    /// Calls running now; the flag is cleared when the first one starts.
    active: AtomicUsize,
    /// Search state kept between calls, so a call does not allocate and page in (and later
    /// free) state the size of the raster again.
    scratches: Mutex<Vec<Scratch>>,
}

/// A `(col, row)` cell.
type Cell = (usize, usize);

/// Bytes per source of a raster of sources while the surface is made: its marked cell, its
/// signed cell and zone, and its node in the checks.
const SOURCE_BYTES: usize = std::mem::size_of::<MarkedCell>() + 16 + 4 + 4 + 16;

/// What bounds a cost-surface search, and which way it runs.
struct SurfaceSearch<'py> {
    max_cost: Option<f64>,
    targets: Option<PyReadonlyArray2<'py, i64>>,
    toward: bool,
}

/// The zone of each source of a raster, or why the first that is none is not, as the CLI's
/// `--allocation` says it.
fn zones_of(marked: &[MarkedCell]) -> Result<Vec<u32>, String> {
    marked
        .iter()
        .map(|m| {
            zone_of(m.value).ok_or_else(|| {
                let ((c, r), v) = (m.cell, m.value);
                format!(
                    "cell ({c}, {r}) of the raster of sources: value {v} is not {ZONE_EXPECTED}, \
                     so it cannot be a zone"
                )
            })
        })
        .collect()
}

/// One search's result, before it is turned into Python objects.
struct Planned {
    plan: Plan,
    search_ms: f64,
}

#[pymethods]
impl Terrain {
    /// Prepares `dem` (a C-contiguous float32 `(rows, cols)` array, NaN = obstacle, used in
    /// place) with the GDAL `transform` for searches under the given cost model.
    #[new]
    #[pyo3(signature = (
        dem, transform, geographic=false, epsg=None, *, connectivity=8, max_slope=Some(0.85),
        max_downhill=None, uphill_weight=None, downhill_weight=None, surface=false,
        roughness=None, vertical_scale=1.0, units="metric".to_owned(), corner_cutting=false,
        cost="slope".to_owned(), algorithm="lstar".to_owned(), w=None, df=None,
        approximate=false, max_expansions=None
    ))]
    #[allow(clippy::too_many_arguments, clippy::fn_params_excessive_bools)]
    fn new(
        py: Python<'_>,
        dem: &Bound<'_, PyArray2<f32>>,
        transform: [f64; 6],
        geographic: bool,
        epsg: Option<u32>,
        connectivity: usize,
        max_slope: Option<f64>,
        max_downhill: Option<f64>,
        uphill_weight: Option<f64>,
        downhill_weight: Option<f64>,
        surface: bool,
        roughness: Option<f64>,
        vertical_scale: f64,
        units: String,
        corner_cutting: bool,
        cost: String,
        algorithm: String,
        w: Option<f64>,
        df: Option<f64>,
        approximate: bool,
        max_expansions: Option<u64>,
    ) -> PyResult<Self> {
        let options = Options {
            connectivity,
            max_slope,
            max_downhill,
            uphill_weight,
            downhill_weight,
            surface,
            roughness,
            vertical_scale,
            units,
            corner_cutting,
            cost,
            algorithm,
            w,
            df,
            approximate,
        };
        let settings = options.settings()?;
        let (height, width) = (dem.shape()[0], dem.shape()[1]);
        let geotransform =
            GeoTransform::from_gdal(transform).map_err(|e| errors::value("transform", e))?;
        let raster = Raster::from_shared(width, height, NumpyCells::share(dem)?)
            .map_err(|e| errors::value("dem", e))?
            .with_geotransform(geotransform)
            .map_err(|e| errors::value("transform", e))?
            .with_crs(Crs {
                epsg,
                wkt: None,
                geographic,
            });
        let cancel = Arc::new(AtomicBool::new(false));
        let config = Config::new()
            .neighbourhood(settings.neighbourhood)
            .model(settings.model)
            .options(TerrainOptions {
                corners: settings.corners,
                obstacles: None,
                friction: None,
            })
            .algorithm(settings.algorithm)
            .limits(Limits {
                max_expansions,
                cancel: Some(Arc::clone(&cancel)),
            });
        let planner = py
            .detach(|| prepared::build(settings.cost.as_ref(), config, raster))
            .map_err(|e| errors::library("dem", &e))?;
        Ok(Self {
            planner,
            cancel,
            active: AtomicUsize::new(0),
            scratches: Mutex::new(Vec::new()),
        })
    }

    /// The unit of the costs: `cost` for the slope model, `s` for walking times, ...
    #[getter]
    fn cost_unit(&self) -> &'static str {
        self.planner.unit().symbol()
    }

    /// The address of the heights the searches read, to check that no copy was made.
    #[getter]
    fn data_ptr(&self) -> usize {
        self.planner.raster().data().as_ptr() as usize
    }

    /// The height and width in cells.
    #[getter]
    fn shape(&self) -> (usize, usize) {
        let raster = self.planner.raster();
        (raster.height(), raster.width())
    }

    /// Plans from `start` to `goal`, both `(col, row)`. Returns
    /// `(outcome, cost, cells, xy, metrics, stats)`.
    fn plan<'py>(
        &self,
        py: Python<'py>,
        start: (i64, i64),
        goal: (i64, i64),
    ) -> PyResult<Bound<'py, PyTuple>> {
        let from = self
            .cell(Endpoint::Start, start)
            .map_err(PyValueError::new_err)?;
        let to = self
            .cell(Endpoint::Goal, goal)
            .map_err(PyValueError::new_err)?;
        let _call = self.enter();
        let planned = interrupt::run(py, &self.cancel, || {
            let mut scratch = self.take_scratch();
            let planned = self.search(from, to, &mut scratch);
            self.give_back(scratch);
            planned
        })?
        .map_err(|e| errors::library("plan", &e))?;
        self.to_python(py, &planned)
    }

    /// The accumulated cost from the `(N, 2)` int64 `sources` (col, row), or of travelling to
    /// them if `toward`, to exhaustion, up to `max_cost`, or until every cell of `targets` is
    /// settled; the GIL released.
    #[pyo3(signature = (sources, max_cost=None, targets=None, toward=false, max_memory=None))]
    fn cost_surface(
        &self,
        py: Python<'_>,
        sources: PyReadonlyArray2<'_, i64>,
        max_cost: Option<f64>,
        targets: Option<PyReadonlyArray2<'_, i64>>,
        toward: bool,
        max_memory: Option<f64>,
    ) -> PyResult<Surface> {
        let cells = rows_of(&sources, "sources")?;
        self.check_memory("cost_surface", bytes_per_cell(true), max_memory)?;
        let search = SurfaceSearch {
            max_cost,
            targets,
            toward,
        };
        self.surface(py, &cells, &search, None)
    }

    /// As `cost_surface` from every cell of the float64 `(rows, cols)` raster of sources
    /// `values` other than 0 and NaN (nodata), each cell's value its zone, as `lstar cost
    /// --sources R.tif`. Cells on obstacles are dropped; returns the surface and the warning
    /// naming them (None: none was).
    #[pyo3(signature = (values, max_cost=None, targets=None, toward=false, max_memory=None))]
    fn cost_surface_raster(
        &self,
        py: Python<'_>,
        values: PyReadonlyArray2<'_, f64>,
        max_cost: Option<f64>,
        targets: Option<PyReadonlyArray2<'_, i64>>,
        toward: bool,
        max_memory: Option<f64>,
    ) -> PyResult<(Surface, Option<String>)> {
        let mut marked = self.marked_cells(&values)?;
        // Each source's cell, zone and node count against the budget too, as in the CLI.
        let raster = self.planner.raster();
        #[allow(clippy::cast_precision_loss)]
        let per_source = (marked.len() * SOURCE_BYTES) as f64 / raster.len().max(1) as f64;
        self.check_memory(
            "cost_surface",
            bytes_per_cell(true) + per_source,
            max_memory,
        )?;
        let of = marked.len();
        let skipped = self.planner.drop_blocked(&mut marked, of);
        if let Some(skipped) = skipped.filter(Skipped::all) {
            return Err(errors::value("sources", skipped));
        }
        #[allow(clippy::cast_possible_wrap)]
        let cells: Vec<(i64, i64)> = marked
            .iter()
            .map(|m| (m.cell.0 as i64, m.cell.1 as i64))
            .collect();
        let zones = zones_of(&marked);
        drop(marked);
        let search = SurfaceSearch {
            max_cost,
            targets,
            toward,
        };
        let surface = self.surface(py, &cells, &search, Some(zones))?;
        Ok((surface, skipped.map(|s| s.to_string())))
    }

    /// The corridor between `a` and `b` (col, row): per cell the extra cost of the best route
    /// from `a` to `b` through it, from a search forward from `a` and one over reversed moves
    /// from `b`; the GIL released.
    #[pyo3(signature = (a, b, max_memory=None))]
    fn corridor(
        &self,
        py: Python<'_>,
        a: (i64, i64),
        b: (i64, i64),
        max_memory: Option<f64>,
    ) -> PyResult<Corridor> {
        let ends = [("a", Endpoint::Start, a), ("b", Endpoint::Goal, b)];
        for (name, endpoint, cell) in ends {
            self.cell(endpoint, cell)
                .map_err(|e| errors::value(name, e))?;
        }
        if a == b {
            return Err(errors::value(
                "a, b",
                format!("both are the cell {a:?}: a corridor needs two different ends"),
            ));
        }
        self.check_memory(
            "corridor",
            lstar_terrain::Corridor::BYTES_PER_CELL,
            max_memory,
        )?;
        let field = CostField::new().with_cancel(Arc::clone(&self.cancel));
        let _call = self.enter();
        let corridor = interrupt::run(py, &self.cancel, || self.planner.corridor(a, b, &field))?
            .map_err(|e| errors::value("corridor", e))?;
        Ok(Corridor {
            computed: corridor,
            aligned: Aligned::of(self.planner.raster(), self.planner.unit().symbol()),
        })
    }

    /// A replanner from `start` to `goal` (col, row) on its own copy of this terrain (D* Lite;
    /// the cost model of this terrain, its search set aside).
    fn replanner(&self, start: (i64, i64), goal: (i64, i64)) -> PyResult<Replanner> {
        let from = self
            .cell(Endpoint::Start, start)
            .map_err(|e| errors::value("start", e))?;
        let to = self
            .cell(Endpoint::Goal, goal)
            .map_err(|e| errors::value("goal", e))?;
        let inner = self
            .planner
            .replanner(from, to)
            .map_err(|e| errors::value("replanner", e))?;
        let raster = self.planner.raster();
        Ok(Replanner {
            inner: Mutex::new(inner),
            shape: (raster.width(), raster.height()),
        })
    }

    /// The measures of the path through the `(N, 2)` int64 `cells` (col, row), in order, under
    /// this terrain's cost model (a walked `Surface.path_from`, or a route from elsewhere): the
    /// tuple `plan` returns, with algorithm "measured" and no expansions.
    fn route_along<'py>(
        &self,
        py: Python<'py>,
        cells: PyReadonlyArray2<'_, i64>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let raster = self.planner.raster();
        let cells = cells_inside(&cells, "cells", (raster.width(), raster.height()))?;
        if cells.is_empty() {
            return Err(errors::value(
                "cells",
                "expected at least one (col, row) cell",
            ));
        }
        let path = self
            .planner
            .measure(&cells)
            .map_err(|e| errors::value("cells", e))?;
        let stats = stats_dict(py, &Stats::default(), 0.0)?;
        stats.set_item("algorithm", "measured")?;
        route_tuple(py, "found", Some(&path), stats)
    }

    /// Checks every row `(c0, r0, c1, r1)` of `pairs` as `plan_many` does, without searching.
    fn check_pairs(&self, pairs: PyReadonlyArray2<'_, i64>) -> PyResult<()> {
        self.pair_cells(&pairs).map(drop)
    }

    /// Plans every row `(c0, r0, c1, r1)` of the int64 `pairs` array on `threads` threads
    /// (None: all cores), the GIL released for the whole batch. Returns a list of the tuples
    /// `plan` returns, in the order of `pairs`.
    #[pyo3(signature = (pairs, threads=None))]
    fn plan_many<'py>(
        &self,
        py: Python<'py>,
        pairs: PyReadonlyArray2<'py, i64>,
        threads: Option<usize>,
    ) -> PyResult<Vec<Bound<'py, PyTuple>>> {
        let cells = self.pair_cells(&pairs)?;
        let pool = match threads {
            Some(0) => return Err(errors::value("threads 0", "expected at least 1, or None")),
            Some(n) => Some(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(n)
                    .build()
                    .map_err(|e| errors::value("threads", e))?,
            ),
            None => None,
        };
        // Contiguous runs of pairs, a few per thread, each with one reused scratch.
        let workers = pool.as_ref().map_or_else(
            rayon::current_num_threads,
            rayon::ThreadPool::current_num_threads,
        );
        let run_len = cells.len().div_ceil(workers * 4).max(1);
        let batch = || -> Vec<Result<Planned, lstar::Error>> {
            cells
                .par_chunks(run_len)
                .flat_map_iter(|run| {
                    let mut scratch = self.take_scratch();
                    let planned: Vec<_> = run
                        .iter()
                        .map(|&(from, to)| self.search(from, to, &mut scratch))
                        .collect();
                    self.give_back(scratch);
                    planned
                })
                .collect()
        };
        let _call = self.enter();
        let results = interrupt::run(py, &self.cancel, || match &pool {
            Some(pool) => pool.install(batch),
            None => batch(),
        })?;
        results
            .into_iter()
            .enumerate()
            .map(|(i, r)| match r {
                Ok(planned) => self.to_python(py, &planned),
                Err(e) => Err(errors::library(&format!("pairs[{i}]"), &e)),
            })
            .collect()
    }
}

/// Counts a running call; the first call to start clears a cancel flag left by an interrupt.
struct Call<'t>(&'t Terrain);

impl Drop for Call<'_> {
    fn drop(&mut self) {
        self.0.active.fetch_sub(1, Ordering::AcqRel);
    }
}

impl Terrain {
    /// Most scratches kept: one per thread of a batch is what is ever reused.
    const KEPT_SCRATCHES: usize = 16;

    /// The source cells of a raster of sources on this terrain's grid.
    ///
    /// # Errors
    /// `ValueError` naming `sources` for another shape, or no source cell.
    fn marked_cells(&self, values: &PyReadonlyArray2<'_, f64>) -> PyResult<Vec<MarkedCell>> {
        let raster = self.planner.raster();
        let (rows, cols) = (raster.height(), raster.width());
        let view = values.as_array();
        if view.dim() != (rows, cols) {
            let (r, c) = view.dim();
            return Err(errors::value(
                "sources",
                format!(
                    "a raster of sources of shape ({r}, {c}), but the DEM has shape ({rows}, \
                     {cols}): it must be on the DEM's grid"
                ),
            ));
        }
        let marked = marked_cells(view.iter().copied(), cols);
        if marked.is_empty() {
            return Err(errors::value(
                "sources",
                "no cell of the raster of sources holds a source (a value other than 0, False \
                 and NaN)",
            ));
        }
        Ok(marked)
    }

    /// The surface from `cells` with `search`'s limits and targets, the GIL released; `zones`
    /// are the zones of a raster's sources (or why one is no zone).
    fn surface(
        &self,
        py: Python<'_>,
        cells: &[(i64, i64)],
        search: &SurfaceSearch<'_>,
        zones: Option<Result<Vec<u32>, String>>,
    ) -> PyResult<Surface> {
        let mut field = CostField::new().with_cancel(Arc::clone(&self.cancel));
        if let Some(limit) = search.max_cost {
            field = field
                .with_max_cost(limit)
                .map_err(|e| errors::value(&format!("max_cost {limit}"), e))?;
        }
        if let Some(targets) = &search.targets {
            let nodes = rows_of(targets, "targets")?
                .iter()
                .enumerate()
                .map(|(i, &(c, r))| {
                    let cell = usize::try_from(c).ok().zip(usize::try_from(r).ok());
                    cell.and_then(|(c, r)| self.planner.node(c, r))
                        .ok_or_else(|| {
                            errors::value(
                                &format!("targets[{i}]"),
                                format!("cell ({c}, {r}) is outside the raster"),
                            )
                        })
                })
                .collect::<PyResult<Vec<_>>>()?;
            field = field.with_targets(&nodes);
        }
        let (toward, _call) = (search.toward, self.enter());
        let surface = interrupt::run(py, &self.cancel, || {
            self.planner.surface(cells, &field, toward)
        })?
        .map_err(|e| errors::value("sources", e))?;
        Ok(Surface {
            field: surface,
            aligned: Aligned::of(self.planner.raster(), self.planner.unit().symbol()),
            zones,
        })
    }

    /// Refuses a product of `per_cell` bytes per cell of this raster beyond `max_memory` GiB
    /// (default: the machine's memory) with `MemoryError`, before it allocates: a failed
    /// allocation would abort the Python process.
    fn check_memory(&self, what: &str, per_cell: f64, max_memory: Option<f64>) -> PyResult<()> {
        let budget = match max_memory {
            Some(gib) if gib.is_finite() && gib > 0.0 => gib,
            Some(gib) => {
                return Err(errors::value(
                    "max_memory",
                    format!("{gib}: expected a size in GiB > 0"),
                ))
            }
            None => lstar_io::memory::default_budget_gib(),
        };
        let raster = self.planner.raster();
        let cells = raster.width() * raster.height();
        match lstar_io::memory::shortfall(cells, per_cell, budget) {
            None => Ok(()),
            Some(short) => Err(PyMemoryError::new_err(format!(
                "{what}: the raster has {cells} cells; at {per_cell:.2} bytes per cell it needs \
                 {}, more than max_memory {budget} GiB (which fits about {side} x {side} cells)",
                short.need_text(),
                side = short.side
            ))),
        }
    }

    fn enter(&self) -> Call<'_> {
        if self.active.fetch_add(1, Ordering::AcqRel) == 0 {
            self.cancel.store(false, Ordering::Relaxed);
        }
        Call(self)
    }

    fn take_scratch(&self) -> Scratch {
        self.scratches
            .lock()
            .ok()
            .and_then(|mut kept| kept.pop())
            .unwrap_or_default()
    }

    fn give_back(&self, scratch: Scratch) {
        if let Ok(mut kept) = self.scratches.lock() {
            if kept.len() < Self::KEPT_SCRATCHES {
                kept.push(scratch);
            }
        }
    }

    fn search(
        &self,
        from: (usize, usize),
        to: (usize, usize),
        scratch: &mut Scratch,
    ) -> Result<Planned, lstar::Error> {
        if self.cancel.load(Ordering::Relaxed) {
            // Interrupted: the rest of a batch is skipped, the caller raises KeyboardInterrupt.
            return Ok(Planned {
                plan: Plan {
                    outcome: Outcome::LimitReached(Limit::Cancelled),
                    metrics: None,
                    stats: Stats::default(),
                },
                search_ms: 0.0,
            });
        }
        let t = Instant::now();
        let plan = match self.planner.plan(from, to, scratch) {
            // As the CLI: a start with no move out, or a goal with none in, is no path.
            Err(lstar::Error::Cell {
                problem: CellProblem::NoMove,
                ..
            }) => Plan {
                outcome: Outcome::Unreachable,
                metrics: None,
                stats: Stats::default(),
            },
            other => other?,
        };
        let search_ms = t.elapsed().as_secs_f64() * 1e3;
        Ok(Planned { plan, search_ms })
    }

    /// A start or goal as the library's cell, or the library's message for one outside.
    fn cell(&self, endpoint: Endpoint, (c, r): (i64, i64)) -> Result<(usize, usize), String> {
        let cell = usize::try_from(c).ok().zip(usize::try_from(r).ok());
        let Some(cell) = cell else {
            let (w, h) = (
                self.planner.raster().width(),
                self.planner.raster().height(),
            );
            return Err(format!(
                "{endpoint} cell ({c}, {r}) is outside the {w} x {h} raster (columns 0..{w}, rows 0..{h})"
            ));
        };
        self.planner
            .check(endpoint, cell)
            .map(|()| cell)
            .map_err(|e| e.to_string())
    }

    /// Checks every pair (outside, obstacle) before any search, naming the first bad one.
    fn pair_cells(&self, pairs: &PyReadonlyArray2<'_, i64>) -> PyResult<Vec<(Cell, Cell)>> {
        let view = pairs.as_array();
        if view.ncols() != 4 {
            return Err(errors::value(
                "pairs",
                format!(
                    "expected (start, goal) pairs of (col, row) cells, got rows of {} numbers",
                    view.ncols()
                ),
            ));
        }
        view.rows()
            .into_iter()
            .enumerate()
            .map(|(i, p)| {
                let bad = |e: String| PyValueError::new_err(format!("pairs[{i}]: {e}"));
                let from = self.cell(Endpoint::Start, (p[0], p[1])).map_err(bad)?;
                let to = self.cell(Endpoint::Goal, (p[2], p[3])).map_err(bad)?;
                Ok((from, to))
            })
            .collect()
    }

    fn to_python<'py>(&self, py: Python<'py>, planned: &Planned) -> PyResult<Bound<'py, PyTuple>> {
        let plan = &planned.plan;
        let outcome = match plan.outcome {
            Outcome::Found(_) => "found",
            Outcome::Unreachable => "unreachable",
            Outcome::LimitReached(Limit::Expansions) => "max_expansions",
            Outcome::LimitReached(Limit::Cancelled) => "cancelled",
        };
        let stats = stats_dict(py, &plan.stats, planned.search_ms)?;
        stats.set_item("algorithm", self.planner.algorithm())?;
        route_tuple(py, outcome, plan.metrics.as_ref(), stats)
    }
}

/// The tuple `Terrain.plan` returns: outcome, cost, cells, map coordinates, measures, stats.
pub(crate) fn route_tuple<'py>(
    py: Python<'py>,
    outcome: &str,
    path: Option<&PathMetrics>,
    stats: Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyTuple>> {
    let steps = path.map_or(&[][..], |m| &m.steps[..]);
    let n = steps.len();
    #[allow(clippy::cast_possible_wrap)]
    let cells: Vec<i64> = steps
        .iter()
        .flat_map(|s| [s.col as i64, s.row as i64])
        .collect();
    let xy: Vec<f64> = steps.iter().flat_map(|s| [s.x, s.y]).collect();
    let cells = PyArray1::from_vec(py, cells).reshape([n, 2])?;
    let xy = PyArray1::from_vec(py, xy).reshape([n, 2])?;
    let metrics = PyDict::new(py);
    if let Some(m) = path {
        metrics.set_item("length", m.planar_length)?;
        metrics.set_item("surface_length", m.surface_length)?;
        metrics.set_item("ascent", m.ascent)?;
        metrics.set_item("descent", m.descent)?;
        metrics.set_item("max_slope", m.max_slope)?;
    }
    let cost = path.map(|m| m.cost);
    (outcome, cost, cells, xy, metrics, stats).into_pyobject(py)
}

/// The `(col, row)` rows of an `(N, 2)` array.
pub(crate) fn rows_of(array: &PyReadonlyArray2<'_, i64>, what: &str) -> PyResult<Vec<(i64, i64)>> {
    let view = array.as_array();
    if view.ncols() != 2 {
        return Err(errors::value(what, "expected (col, row) cells"));
    }
    Ok(view.rows().into_iter().map(|r| (r[0], r[1])).collect())
}

/// `(c, r)` as a cell of a raster of `(width, height)` cells, if inside it.
pub(crate) fn inside(
    (c, r): (i64, i64),
    (width, height): (usize, usize),
) -> Option<(usize, usize)> {
    let (c, r) = (usize::try_from(c).ok()?, usize::try_from(r).ok()?);
    (c < width && r < height).then_some((c, r))
}

/// The rows of an `(N, 2)` array as cells inside a raster of `shape`, naming the first outside.
pub(crate) fn cells_inside(
    array: &PyReadonlyArray2<'_, i64>,
    what: &str,
    shape: (usize, usize),
) -> PyResult<Vec<(usize, usize)>> {
    rows_of(array, what)?
        .into_iter()
        .enumerate()
        .map(|(i, (c, r))| {
            inside((c, r), shape).ok_or_else(|| {
                let (w, h) = shape;
                errors::value(
                    what,
                    format!("cell {i} ({c}, {r}) is outside the {w} x {h} raster"),
                )
            })
        })
        .collect()
}

/// Every counter of the search, by the names of `lstar plan --json`'s `stats`.
pub(crate) fn stats_dict<'py>(
    py: Python<'py>,
    s: &Stats,
    search_ms: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (name, value) in [
        ("expansions", s.expansions),
        ("generated", s.generated),
        ("inserts", s.inserts),
        ("relinks", s.relinks),
        ("pops", s.pops),
        ("stale_pops", s.stale_pops),
        ("sift_steps", s.sift_steps),
        ("buckets_visited", s.buckets_visited),
        ("reexpansions", s.reexpansions),
        ("peak_open", s.peak_open),
        ("ring_growths", s.ring_growths),
        ("list_accesses", s.list_accesses()),
    ] {
        d.set_item(name, value)?;
    }
    d.set_item("search_ms", search_ms)?;
    Ok(d)
}
