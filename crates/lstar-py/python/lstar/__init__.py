"""lstar: least-cost, slope-limited paths over terrain with the L* search.

A thin layer over the Rust library: numpy arrays in, routes out. ::

    import lstar
    dem = lstar.read("dem.tif")                      # Raster: .array, .transform, .crs
    route = lstar.plan(dem, (10, 20), (300, 240), max_slope=0.5)
    print(route.found, route.cost, route.length)
    routes = lstar.plan_many(dem, [((10, 20), (300, 240)), ((5, 5), (40, 90))])

Cells are ``(col, row)``; row 0 is the top (north) row of the array, as in GDAL and rasterio.
A DEM is a :class:`Raster` or any 2-D numeric numpy array (NaN = obstacle) given with
``transform=`` (GDAL order) or ``cell_size=``. A C-contiguous float32 array is used in place,
without a copy; any other dtype or layout (and a masked array, whose masked cells become NaN) is
converted to float32 once per call. Do not write to the array while a call runs on it.

Errors: bad parameters raise ``ValueError`` with the command line's wording (the keyword in
place of the flag); unreadable files raise ``OSError`` (``FileNotFoundError`` when missing) and
malformed ones ``ValueError``, both naming the file. No path is not an error: the route has
``found == False``. Ctrl-C during a call raises ``KeyboardInterrupt`` within a fraction of a
second.
"""

from __future__ import annotations

import inspect
import json
import math
import warnings
from typing import Any, Iterable, Optional, Sequence, Tuple, Union

import numpy as np

from ._lstar import Corridor, Surface
from ._lstar import Terrain as _Terrain
from ._lstar import __version__
from ._lstar import read as _read

__all__ = [
    "Corridor", "Raster", "Replanner", "Route", "SourcesSkippedWarning", "Surface", "Terrain",
    "read", "plan", "plan_many", "cost_surface", "corridor", "__version__",
]

Cell = Tuple[int, int]

OPTIONS_DOC = """
Cost model and search keywords (those of ``lstar plan``):

- ``connectivity``: 4, 8 (default) or 16 neighbours.
- ``max_slope``: largest uphill slope dh/ds of a move (default 0.85); ``None`` for no limit.
- ``max_downhill``: largest downhill slope -dh/ds (default: ``max_slope``).
- ``uphill_weight``, ``downhill_weight``: K_up (default 1) and K_down (default 0) of the move
  cost ``ds + K_up*max(dh, 0) + K_down*max(-dh, 0)``.
- ``surface``: cost the 3-D surface length ``sqrt(ds^2 + dh^2)`` instead.
- ``roughness``: K of the factor ``1 + K*roughness`` (local relief in a 3x3 window).
- ``vertical_scale``: multiplier of the heights (default 1).
- ``units``: ``"metric"`` (default) or ``"paper"`` (the founding paper's 10/14 move lengths).
- ``corner_cutting``: allow diagonal moves past obstacles (default False).
- ``cost``: the cost function, ``"slope"`` (default).
- ``algorithm``: ``"lstar"`` (default), ``"astar"`` or ``"dijkstra"``; all exact.
- ``w``, ``df``, ``approximate``: the L* parameters (see the command line's ``--w``).
- ``max_expansions``: stop a search after this many expansions (the route is then not found).
"""


class SourcesSkippedWarning(UserWarning):
    """Cells of a raster of sources (``source_raster=True``) lie on obstacles and start
    nothing; the message says how many and names the first, as ``lstar cost --sources R.tif``
    warns."""


class Raster:
    """An elevation grid with its georeferencing, as :func:`read` returns it.

    Attributes:
        array: float32 ``(rows, cols)`` numpy array, NaN where the file has nodata.
        transform: GDAL geotransform ``(x0, dx, 0, y0, 0, dy)``, as rasterio's
            ``transform.to_gdal()``.
        crs: the EPSG code (int) when known, else the WKT (str), else None.
        geographic: whether map units are degrees (then lengths are converted to metres by
            latitude).
        nodata: the value the file used for nodata, if any.
    """

    def __init__(
        self,
        array: np.ndarray,
        transform: Sequence[float],
        crs: Union[int, str, None] = None,
        geographic: bool = False,
        nodata: Optional[float] = None,
    ) -> None:
        self.array = array
        self.transform = tuple(float(v) for v in transform)
        self.crs = crs
        self.geographic = bool(geographic)
        self.nodata = nodata

    @property
    def cell_size(self) -> Tuple[float, float]:
        """``(width, height)`` of a cell in map units, both positive."""
        return (abs(self.transform[1]), abs(self.transform[5]))

    @property
    def shape(self) -> Tuple[int, int]:
        """``(rows, cols)``."""
        return self.array.shape

    def __repr__(self) -> str:
        rows, cols = self.array.shape
        return f"Raster({rows} x {cols}, cell {self.cell_size}, crs={self.crs!r})"


class Route:
    """A planned route. Picklable; ``__geo_interface__`` is a GeoJSON Feature.

    Attributes:
        found: whether a path was found. False when the goal is unreachable under the cost
            model or ``max_expansions`` stopped the search (see ``outcome``).
        outcome: ``"found"``, ``"unreachable"`` or ``"max_expansions"``.
        cost: the path's cost in ``cost_unit`` (``inf`` when not found).
        cost_unit: ``"cost"`` for the slope model; a time or energy unit for the cost
            functions that have one.
        length: planar length in metres (map units for projected rasters); NaN when not found.
        cells: ``(N, 2)`` int64 array of ``(col, row)``, start first; empty when not found.
        xy: ``(N, 2)`` float64 map coordinates of the cell centres, in the raster's CRS.
        stats: the search counters (``expansions``, ``list_accesses``, ...), ``search_ms`` and
            ``algorithm``.
        metrics: ``length``, ``surface_length``, ``ascent``, ``descent``, ``max_slope``.
        crs: the raster's CRS (EPSG code, WKT or None), for geopandas.
    """

    def __init__(self, raw: tuple, cost_unit: str, crs: Union[int, str, None]) -> None:
        outcome, cost, cells, xy, metrics, stats = raw
        self.found: bool = outcome == "found"
        self.outcome: str = outcome
        self.cost: float = math.inf if cost is None else cost
        self.cost_unit = cost_unit
        self.length: float = metrics.get("length", math.nan)
        self.cells: np.ndarray = cells
        self.xy: np.ndarray = xy
        self.metrics: dict = metrics
        self.stats: dict = stats
        self.crs = crs

    def __repr__(self) -> str:
        if not self.found:
            return f"Route(found=False, outcome={self.outcome!r})"
        return (
            f"Route(cost={self.cost:.6g} {self.cost_unit}, length={self.length:.6g}, "
            f"{len(self.cells)} cells)"
        )

    @property
    def __geo_interface__(self) -> dict:
        """A GeoJSON Feature: LineString of the cell centres (a Point for a one-cell route,
        null when not found), in the raster's CRS, with the route's measures as properties."""
        coords = self.xy.tolist()
        if not self.found:
            geometry = None
        elif len(coords) == 1:
            geometry = {"type": "Point", "coordinates": coords[0]}
        else:
            geometry = {"type": "LineString", "coordinates": coords}
        properties = {
            "found": self.found,
            "cost": self.cost if self.found else None,
            "cost_unit": self.cost_unit,
            **self.metrics,
            "algorithm": self.stats.get("algorithm"),
            "expansions": self.stats.get("expansions"),
        }
        return {"type": "Feature", "geometry": geometry, "properties": properties}

    def to_geojson(self) -> str:
        """The route as a GeoJSON Feature string (coordinates in the raster's CRS)."""
        return json.dumps(self.__geo_interface__)


class Replanner:
    """A goal and a moving start on a terrain that changes as a robot discovers it, replanned
    with D* Lite (exact: each route costs what a fresh search on the changed terrain gives).

    Made by :meth:`Terrain.replanner`, on its own copy of the terrain. ::

        robot = lstar.Terrain(dem, max_slope=0.5).replanner((10, 20), (300, 240))
        route = robot.replan()
        robot.set_blocked([(120, 80), (121, 80)])        # seen by the robot's sensors
        robot.move_start(tuple(route.cells[5]))
        route = robot.replan()                          # route.stats["fresh"]: from scratch?
    """

    def __init__(self, raw: Any, cost_unit: str, crs: Union[int, str, None]) -> None:
        self._raw, self._unit, self._crs = raw, cost_unit, crs

    def set_heights(self, cells: Any, heights: Any) -> int:
        """Sets the heights of ``cells`` (``(col, row)`` each); NaN makes a cell an obstacle.
        Returns how many cells' moves changed; raises ``ValueError`` (nothing changed) for a
        cell outside the raster or a count of heights that differs."""
        values = np.ascontiguousarray(np.asarray(heights, dtype=np.float64).reshape(-1))
        return self._raw.set_heights(_cells(cells, "cells"), values)

    def set_blocked(self, cells: Any, blocked: bool = True) -> int:
        """Blocks ``cells``, or frees them with ``blocked=False`` (a nodata cell stays an
        obstacle). Returns how many cells' moves changed."""
        return self._raw.set_blocked(_cells(cells, "cells"), bool(blocked))

    def move_start(self, cell: Cell) -> None:
        """Moves the start to ``cell`` as the robot advances."""
        self._raw.move_start(_cell(cell, "cell"))

    def replan(self) -> Route:
        """The least-cost route from the current start to the goal on the terrain as it is now
        (``found == False`` when the goal became unreachable)."""
        return Route(self._raw.replan(), self._unit, self._crs)


class Terrain:
    """A DEM prepared once for many searches (move masks, cost model, search).

    ``Terrain(dem, transform=None, cell_size=None, geographic=None, **options)`` takes the same
    arguments as :func:`plan` without the cells.
    """

    def __init__(
        self,
        dem: Union[Raster, np.ndarray],
        *,
        transform: Any = None,
        cell_size: Union[float, Tuple[float, float], None] = None,
        geographic: Optional[bool] = None,
        **options: Any,
    ) -> None:
        raster = as_raster(dem, transform=transform, cell_size=cell_size, geographic=geographic)
        self.raster = raster
        epsg = raster.crs if isinstance(raster.crs, int) else None
        self._terrain = _Terrain(
            raster.array, raster.transform, raster.geographic, epsg, **options
        )

    def plan(self, start: Cell, goal: Cell) -> Route:
        """The least-cost route from ``start`` to ``goal``, both ``(col, row)``."""
        raw = self._terrain.plan(_cell(start, "start"), _cell(goal, "goal"))
        return Route(raw, self._terrain.cost_unit, self.raster.crs)

    def cost_surface(
        self,
        sources: Any,
        *,
        source_raster: bool = False,
        max_cost: Optional[float] = None,
        targets: Optional[Iterable[Cell]] = None,
        toward: bool = False,
        max_memory: Optional[float] = None,
    ) -> Surface:
        """The accumulated cost from ``sources`` (``(col, row)`` cells, or with
        ``source_raster=True`` a raster of sources on this DEM's grid), or to them if
        ``toward`` (see :func:`cost_surface`)."""
        return _surface(
            self, sources, source_raster, (max_cost, targets, toward, max_memory), stacklevel=3
        )

    def corridor(self, a: Cell, b: Cell, *, max_memory: Optional[float] = None) -> Corridor:
        """The corridor between ``a`` and ``b`` (see :func:`corridor`)."""
        return self._terrain.corridor(_cell(a, "a"), _cell(b, "b"), max_memory)

    def replanner(self, start: Cell, goal: Cell) -> Replanner:
        """A :class:`Replanner` from ``start`` to ``goal`` under this terrain's cost model, on
        its own copy of the terrain (changes to it leave this one as it is). Raises
        ``ValueError`` for an end outside the raster or on an obstacle; a terrain with a
        roughness term cannot change (``ValueError`` at the first change)."""
        raw = self._terrain.replanner(_cell(start, "start"), _cell(goal, "goal"))
        return Replanner(raw, self._terrain.cost_unit, self.raster.crs)

    def route_along(self, cells: Any) -> Route:
        """The :class:`Route` through ``cells`` (``(col, row)`` in order, e.g. a
        ``Surface.path_from`` walk), measured under this terrain's cost model: its cost, lengths,
        climb, map coordinates and GeoJSON. Raises ``ValueError`` for a cell outside the raster
        or on an obstacle, or two consecutive cells that are not a move the model accepts."""
        raw = self._terrain.route_along(_cells(cells, "cells"))
        return Route(raw, self._terrain.cost_unit, self.raster.crs)

    def check_pairs(self, pairs: Iterable[Tuple[Cell, Cell]]) -> None:
        """Raises ``ValueError`` naming the first pair whose start or goal is outside the
        raster or on an obstacle, as :meth:`plan_many` would, without searching."""
        self._terrain.check_pairs(as_pairs(pairs))

    def plan_many(self, pairs: Iterable[Tuple[Cell, Cell]], *, threads: Optional[int] = None) -> list:
        """Routes for every ``(start, goal)`` pair, in order, on ``threads`` threads."""
        raws = self._terrain.plan_many(as_pairs(pairs), threads)
        unit, crs = self._terrain.cost_unit, self.raster.crs
        return [Route(raw, unit, crs) for raw in raws]


def read(
    path: Any,
    *,
    format: Optional[str] = None,
    cell_size: Optional[float] = None,
    max_cells: Optional[int] = None,
) -> Raster:
    """Reads a raster file into a :class:`Raster` (no copy of the decoded cells).

    Formats: GeoTIFF (``.tif``), ESRI ASCII (``.asc``), SRTM (``.hgt``), ``.npy``, PNG
    heightmaps and Moving AI ``.map``, chosen by the extension or ``format`` (``"tif"``,
    ``"asc"``, ``"hgt"``, ``"npy"``, ``"png"``, ``"map"``). ``cell_size`` applies to formats
    without georeferencing; ``max_cells`` (default 2**28) refuses larger rasters before
    allocating.

    Raises ``FileNotFoundError``/``OSError`` if the file cannot be read and ``ValueError`` if it
    is malformed, both naming the file.
    """
    array, transform, epsg, wkt, geographic, nodata = _read(
        path, format=format, cell_size=cell_size, max_cells=max_cells
    )
    crs = epsg if epsg is not None else wkt
    return Raster(array, transform, crs=crs, geographic=geographic, nodata=nodata)


def plan(
    dem: Union[Raster, np.ndarray],
    start: Cell,
    goal: Cell,
    *,
    transform: Any = None,
    cell_size: Union[float, Tuple[float, float], None] = None,
    geographic: Optional[bool] = None,
    **options: Any,
) -> Route:
    """The least-cost route on ``dem`` from ``start`` to ``goal``, both ``(col, row)``.

    ``dem`` is a :class:`Raster`, or a 2-D numpy array (NaN = obstacle) with ``transform=``
    (GDAL order, or an ``affine.Affine`` as rasterio gives) or ``cell_size=`` (a number or
    ``(dx, dy)``); ``geographic=True`` if its units are degrees.
    """
    return Terrain(
        dem, transform=transform, cell_size=cell_size, geographic=geographic, **options
    ).plan(start, goal)


def plan_many(
    dem: Union[Raster, np.ndarray],
    pairs: Iterable[Tuple[Cell, Cell]],
    *,
    threads: Optional[int] = None,
    transform: Any = None,
    cell_size: Union[float, Tuple[float, float], None] = None,
    geographic: Optional[bool] = None,
    **options: Any,
) -> list:
    """Routes for every ``(start, goal)`` pair of ``pairs``, in order.

    The terrain is prepared once and shared; the searches run in parallel on ``threads``
    threads (None: every core) with the GIL released for the whole batch. ``pairs`` is a
    sequence of ``((c0, r0), (c1, r1))`` or an ``(N, 4)`` integer array. Every pair is checked
    before any search starts; a bad one raises ``ValueError`` naming its index.
    """
    return Terrain(
        dem, transform=transform, cell_size=cell_size, geographic=geographic, **options
    ).plan_many(pairs, threads=threads)


def cost_surface(
    dem: Union[Raster, np.ndarray],
    sources: Any,
    *,
    source_raster: bool = False,
    max_cost: Optional[float] = None,
    targets: Optional[Iterable[Cell]] = None,
    toward: bool = False,
    max_memory: Optional[float] = None,
    transform: Any = None,
    cell_size: Union[float, Tuple[float, float], None] = None,
    geographic: Optional[bool] = None,
    **options: Any,
) -> Surface:
    """The accumulated-cost surface from ``sources``, one search.

    ``sources`` are ``(col, row)`` cells (a sequence of pairs or an ``(N, 2)`` integer array);
    with ``source_raster=True`` it is instead a raster of sources, as ``lstar cost --sources
    R.tif`` and r.cost's ``start_raster`` take: a 2-D array of the DEM's shape ``(rows, cols)``,
    bool or integer zones (or float, NaN read as nodata; a masked array's masked cells are
    nodata), whose every cell other than 0, False and nodata is a source. Only the keyword makes
    an array a raster, so an ``(N, 2)`` array is never mistaken for one (or the reverse) when
    the DEM is 2 cells wide. Source cells on obstacles are skipped with a
    :class:`SourcesSkippedWarning` naming how many and the first; a raster whose source cells
    are all obstacles, that holds none, has another shape or a dtype other than bool, integer
    or float raises ``ValueError`` naming ``sources``.

    Searches to exhaustion, or up to ``max_cost`` (nothing beyond it is settled), or until every
    cell of ``targets`` is settled. With ``toward=True`` the cost is that of travelling from
    each cell to its nearest source (over reversed moves: climbing and descending keep their own
    costs), as "time to reach the hut" needs. The :class:`Surface` has ``.cost`` (float64, inf
    where unreachable), ``.backlinks`` (uint8: 0 at a source, 255 unreachable, else the move
    into the cell; reversed for ``toward``), ``.allocation`` (uint32: the 1-based number of the
    nearest source, a row of ``.sources`` (the source cells in that order, a raster's in
    row-major order); 0 unreachable), ``.zones`` (uint32: what ``lstar cost --allocation``
    writes, the nearest source's value for a raster of sources, else as ``.allocation``;
    ``ValueError`` if that value is not a whole number from 1 to 4294967295),
    ``.path_from((col, row))`` (the cells between the nearest source and the cell, in travel
    order), ``.toward``, ``.unit`` (as a :class:`Route`'s ``cost_unit``),
    ``.isochrones(levels, bands=False)`` (GeoJSON dict) and ``.to_geotiff(path)``. Sources given
    as cells outside the raster, on obstacles or repeated raise ``ValueError``. A raster whose
    surface would need more than ``max_memory`` GiB (default: the machine's memory) raises
    ``MemoryError`` before anything is allocated.
    """
    terrain = Terrain(
        dem, transform=transform, cell_size=cell_size, geographic=geographic, **options
    )
    return _surface(
        terrain, sources, source_raster, (max_cost, targets, toward, max_memory), stacklevel=3
    )


def _surface(
    terrain: Terrain, sources: Any, source_raster: bool, search: tuple, stacklevel: int
) -> Surface:
    """:meth:`Terrain.cost_surface`, warning at the caller's line (``stacklevel``)."""
    max_cost, targets, toward, max_memory = search
    targets = None if targets is None else _cells(targets, "targets")
    if not source_raster:
        _refuse_raster(sources, terrain.raster.shape)
        return terrain._terrain.cost_surface(
            _cells(sources, "sources"), max_cost, targets, bool(toward), max_memory
        )
    values = _source_values(sources)
    surface, skipped = terrain._terrain.cost_surface_raster(
        values, max_cost, targets, bool(toward), max_memory
    )
    if skipped is not None:
        warnings.warn(f"sources: {skipped}", SourcesSkippedWarning, stacklevel=stacklevel)
    return surface


def _source_values(sources: Any) -> np.ndarray:
    """A raster of sources as C-contiguous float64 (exact for every uint32 zone), NaN where it
    has nodata (a masked array's masked cells)."""
    if isinstance(sources, np.ma.MaskedArray):
        if sources.dtype.kind not in "biuf":
            raise ValueError(_dtype_refusal(sources.dtype))
        sources = np.ma.filled(sources.astype(np.float64), np.nan)
    array = np.asarray(sources)
    if array.dtype.kind not in "biuf":
        raise ValueError(_dtype_refusal(array.dtype))
    if array.ndim != 2:
        raise ValueError(
            "sources: a raster of sources must be a 2-D array (rows, cols) of the DEM's shape, "
            f"got {array.ndim} dimensions"
        )
    return np.ascontiguousarray(array, dtype=np.float64)


def _dtype_refusal(dtype: Any) -> str:
    return (
        "sources: a raster of sources must be bool, integer zones (0: no source) or float "
        f"(NaN: nodata), got dtype {dtype}"
    )


def _refuse_raster(sources: Any, shape: Tuple[int, int]) -> None:
    """Refuses, with the keyword that reads it, an array that can only be a raster of sources
    (bool, or of the DEM's shape and not (N, 2)), rather than reading its rows as cells."""
    if not isinstance(sources, np.ndarray) or sources.ndim != 2:
        return
    if sources.dtype.kind == "b" or (sources.shape == tuple(shape) and sources.shape[1] != 2):
        raise ValueError(
            f"sources: an array of shape {sources.shape} and dtype {sources.dtype} is read as a "
            "raster of sources only with source_raster=True; as cells it must be (N, 2) "
            "integers (col, row)"
        )


def corridor(
    dem: Union[Raster, np.ndarray],
    a: Cell,
    b: Cell,
    *,
    max_memory: Optional[float] = None,
    transform: Any = None,
    cell_size: Union[float, Tuple[float, float], None] = None,
    geographic: Optional[bool] = None,
    **options: Any,
) -> Corridor:
    """The corridor between cells ``a`` and ``b`` (``(col, row)``), as ``lstar corridor``.

    Per cell, how much more the best route from ``a`` to ``b`` through it costs than the
    least-cost route, from one search forward from ``a`` and one over reversed moves from ``b``
    (climbing and descending keep their own costs). The :class:`Corridor` has ``.excess``
    (float64, 0 on least-cost routes, inf where no route passes), ``.optimum``, ``.unit``,
    ``.within(percent)`` (bool: the cells within ``percent`` % of the optimum) and
    ``.to_geotiff(path)``. Ends outside the raster, on obstacles or in one cell raise
    ``ValueError``; ``b`` not reachable from ``a`` gives ``optimum == inf``. ``max_memory`` is as
    in :func:`cost_surface`.
    """
    return Terrain(
        dem, transform=transform, cell_size=cell_size, geographic=geographic, **options
    ).corridor(a, b, max_memory=max_memory)


for _documented in (plan, plan_many, cost_surface, corridor, Terrain):
    _documented.__doc__ = inspect.cleandoc(_documented.__doc__ or "") + "\n" + OPTIONS_DOC


def as_raster(
    dem: Union[Raster, np.ndarray],
    *,
    transform: Any = None,
    cell_size: Union[float, Tuple[float, float], None] = None,
    geographic: Optional[bool] = None,
) -> Raster:
    """``dem`` as a :class:`Raster` over a C-contiguous float32 array (the same array when it
    is one already, else a converted copy)."""
    if isinstance(dem, Raster):
        if transform is not None or cell_size is not None:
            raise ValueError("transform/cell_size: a Raster carries its own georeferencing")
        array = _float32(dem.array)
        geo = dem.geographic if geographic is None else geographic
        return Raster(array, dem.transform, dem.crs, geo, dem.nodata)
    array = _float32(dem)
    return Raster(array, _transform(transform, cell_size), None, bool(geographic))


def as_pairs(pairs: Any) -> np.ndarray:
    """``pairs`` as an ``(N, 4)`` int64 array of ``(c0, r0, c1, r1)``."""
    array = np.asarray(pairs)
    if array.size == 0:
        return np.zeros((0, 4), dtype=np.int64)
    if array.dtype.kind not in "iu" or array.shape[-1:] not in ((2,), (4,)):
        raise ValueError(
            "pairs: expected ((col, row), (col, row)) pairs of integer cells or an (N, 4) "
            f"integer array, got an array of shape {array.shape} and dtype {array.dtype}"
        )
    return np.ascontiguousarray(array.reshape(-1, 4), dtype=np.int64)


def _float32(dem: Any) -> np.ndarray:
    if isinstance(dem, np.ma.MaskedArray):
        dem = np.ma.filled(dem.astype(np.float32), np.nan)
    array = np.asarray(dem)
    if array.ndim != 2:
        raise ValueError(f"dem: expected a 2-D array (rows, cols), got {array.ndim} dimensions")
    if array.dtype.kind not in "fiu":
        raise ValueError(f"dem: expected a numeric array, got dtype {array.dtype}")
    return np.ascontiguousarray(array, dtype=np.float32)


def _transform(transform: Any, cell_size: Any) -> Tuple[float, ...]:
    if transform is not None and cell_size is not None:
        raise ValueError("transform/cell_size: give one of them, not both")
    if transform is not None:
        if hasattr(transform, "to_gdal"):  # affine.Affine, as rasterio gives
            transform = transform.to_gdal()
        values = tuple(float(v) for v in transform)
        if len(values) != 6:
            raise ValueError(
                f"transform: expected GDAL's 6 coefficients (x0, dx, rx, y0, ry, dy), got {len(values)}"
            )
        return values
    if cell_size is None:
        raise ValueError(
            "dem: a numpy array needs transform= (GDAL order) or cell_size= to give lengths"
        )
    dx, dy = (cell_size, cell_size) if np.isscalar(cell_size) else cell_size
    for v in (dx, dy):
        if not (math.isfinite(v) and v > 0):
            raise ValueError(f"cell_size {v}: expected a finite length > 0")
    return (0.0, float(dx), 0.0, 0.0, 0.0, -float(dy))


def _cells(cells: Any, what: str) -> np.ndarray:
    array = np.asarray(list(cells) if not isinstance(cells, np.ndarray) else cells)
    if array.size == 0:
        return np.zeros((0, 2), dtype=np.int64)
    if array.dtype.kind not in "iu" or array.ndim != 2 or array.shape[1] != 2:
        raise ValueError(f"{what}: expected (col, row) cells of integers, got shape {array.shape}")
    return np.ascontiguousarray(array, dtype=np.int64)


def _cell(cell: Any, what: str) -> Cell:
    try:
        col, row = cell
        return (int(col), int(row))
    except (TypeError, ValueError):
        raise ValueError(f"{what}: expected a (col, row) pair of integers, got {cell!r}") from None
