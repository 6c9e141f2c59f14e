"""Type stubs of the public API of ``lstar``: the keywords of the cost model and search are
``PlanOptions``, written once in ``_lstar.pyi``, so editors complete them everywhere."""

from os import PathLike
from typing import Any, Iterable, Optional, Sequence, Tuple, Union

from typing_extensions import Unpack

import numpy as np
import numpy.typing as npt

__version__: str
OPTIONS_DOC: str

Cell = Tuple[int, int]
Pair = Tuple[Cell, Cell]
Transform = Union[Sequence[float], Any]  # GDAL order, or an affine.Affine
CellSize = Union[float, Tuple[float, float]]
Dem = Union["Raster", npt.NDArray[Any]]
# `(col, row)` cells; with `source_raster=True` only, a 2-D bool, integer (zones, 0: none) or
# float (NaN: nodata) array of the DEM's shape (rows, cols), every other cell a source.
Sources = Union[Iterable[Cell], npt.NDArray[Any]]

class SourcesSkippedWarning(UserWarning): ...

class Raster:
    array: npt.NDArray[np.float32]
    transform: Tuple[float, float, float, float, float, float]
    crs: Union[int, str, None]
    geographic: bool
    nodata: Optional[float]
    def __init__(
        self,
        array: npt.NDArray[np.float32],
        transform: Sequence[float],
        crs: Union[int, str, None] = None,
        geographic: bool = False,
        nodata: Optional[float] = None,
    ) -> None: ...
    @property
    def cell_size(self) -> Tuple[float, float]: ...
    @property
    def shape(self) -> Tuple[int, int]: ...

class Route:
    found: bool
    outcome: str
    cost: float
    cost_unit: str
    length: float
    cells: npt.NDArray[np.int64]
    xy: npt.NDArray[np.float64]
    metrics: dict[str, float]
    stats: dict[str, Any]
    crs: Union[int, str, None]
    @property
    def __geo_interface__(self) -> dict[str, Any]: ...
    def to_geojson(self) -> str: ...

class Replanner:
    def set_heights(
        self,
        cells: Union[Iterable[Cell], npt.NDArray[np.integer]],
        heights: Union[Sequence[float], npt.NDArray[np.floating]],
    ) -> int: ...
    def set_blocked(
        self, cells: Union[Iterable[Cell], npt.NDArray[np.integer]], blocked: bool = True
    ) -> int: ...
    def move_start(self, cell: Cell) -> None: ...
    def replan(self) -> Route: ...

from ._lstar import PlanOptions
from ._lstar import Corridor as Corridor
from ._lstar import Surface as Surface

class Terrain:
    raster: Raster
    def __init__(
        self,
        dem: Dem,
        *,
        transform: Optional[Transform] = None,
        cell_size: Optional[CellSize] = None,
        geographic: Optional[bool] = None,
        **options: Unpack[PlanOptions],
    ) -> None: ...
    def plan(self, start: Cell, goal: Cell) -> Route: ...
    def cost_surface(
        self,
        sources: Sources,
        *,
        source_raster: bool = False,
        max_cost: Optional[float] = None,
        targets: Optional[Iterable[Cell]] = None,
        toward: bool = False,
        max_memory: Optional[float] = None,
    ) -> Surface: ...
    def corridor(self, a: Cell, b: Cell, *, max_memory: Optional[float] = None) -> Corridor: ...
    def replanner(self, start: Cell, goal: Cell) -> Replanner: ...
    def route_along(self, cells: Union[Iterable[Cell], npt.NDArray[np.integer]]) -> Route: ...
    def check_pairs(self, pairs: Union[Iterable[Pair], npt.NDArray[np.integer]]) -> None: ...
    def plan_many(
        self, pairs: Union[Iterable[Pair], npt.NDArray[np.integer]], *, threads: Optional[int] = None
    ) -> list[Route]: ...

def read(
    path: Union[str, PathLike[str]],
    *,
    format: Optional[str] = None,
    cell_size: Optional[float] = None,
    max_cells: Optional[int] = None,
) -> Raster: ...
def plan(
    dem: Dem,
    start: Cell,
    goal: Cell,
    *,
    transform: Optional[Transform] = None,
    cell_size: Optional[CellSize] = None,
    geographic: Optional[bool] = None,
    **options: Unpack[PlanOptions],
) -> Route: ...
def plan_many(
    dem: Dem,
    pairs: Union[Iterable[Pair], npt.NDArray[np.integer]],
    *,
    threads: Optional[int] = None,
    transform: Optional[Transform] = None,
    cell_size: Optional[CellSize] = None,
    geographic: Optional[bool] = None,
    **options: Unpack[PlanOptions],
) -> list[Route]: ...
def cost_surface(
    dem: Dem,
    sources: Sources,
    *,
    source_raster: bool = False,
    max_cost: Optional[float] = None,
    targets: Optional[Iterable[Cell]] = None,
    toward: bool = False,
    max_memory: Optional[float] = None,
    transform: Optional[Transform] = None,
    cell_size: Optional[CellSize] = None,
    geographic: Optional[bool] = None,
    **options: Unpack[PlanOptions],
) -> Surface: ...
def corridor(
    dem: Dem,
    a: Cell,
    b: Cell,
    *,
    max_memory: Optional[float] = None,
    transform: Optional[Transform] = None,
    cell_size: Optional[CellSize] = None,
    geographic: Optional[bool] = None,
    **options: Unpack[PlanOptions],
) -> Corridor: ...
def as_raster(
    dem: Dem,
    *,
    transform: Optional[Transform] = None,
    cell_size: Optional[CellSize] = None,
    geographic: Optional[bool] = None,
) -> Raster: ...
def as_pairs(pairs: Any) -> npt.NDArray[np.int64]: ...
