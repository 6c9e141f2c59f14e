"""Type stubs of the Rust extension module ``lstar._lstar``."""

from os import PathLike
from typing import Any, Optional, Tuple, TypedDict, Union

from typing_extensions import Unpack

import numpy as np
import numpy.typing as npt

__version__: str

class PlanOptions(TypedDict, total=False):
    """The cost model and search keywords of ``lstar plan``, every one optional; their meaning
    and defaults are in ``lstar.OPTIONS_DOC`` (and in ``help(lstar.plan)``). Only for type
    checkers: the module has no such class at run time."""

    connectivity: int  # 4, 8 (default) or 16
    max_slope: Optional[float]  # default 0.85; None for no limit
    max_downhill: Optional[float]  # default: max_slope
    uphill_weight: Optional[float]  # default 1
    downhill_weight: Optional[float]  # default 0
    surface: bool  # default False
    roughness: Optional[float]
    vertical_scale: float  # default 1.0
    units: str  # "metric" (default) or "paper"
    corner_cutting: bool  # default False
    cost: str  # default "slope"
    algorithm: str  # "lstar" (default), "astar" or "dijkstra"
    w: Optional[float]
    df: Optional[float]
    approximate: bool  # default False
    max_expansions: Optional[int]

RawRoute = Tuple[str, Optional[float], npt.NDArray[np.int64], npt.NDArray[np.float64], dict, dict]

def read(
    path: Union[str, PathLike[str]],
    *,
    format: Optional[str] = None,
    cell_size: Optional[float] = None,
    max_cells: Optional[int] = None,
) -> Tuple[
    npt.NDArray[np.float32],
    Tuple[float, float, float, float, float, float],
    Optional[int],
    Optional[str],
    bool,
    Optional[float],
]: ...

class Surface:
    @property
    def cost(self) -> npt.NDArray[np.float64]: ...
    @property
    def backlinks(self) -> npt.NDArray[np.uint8]: ...
    @property
    def allocation(self) -> npt.NDArray[np.uint32]: ...
    @property
    def zones(self) -> npt.NDArray[np.uint32]: ...
    @property
    def sources(self) -> npt.NDArray[np.int64]: ...
    @property
    def toward(self) -> bool: ...
    @property
    def unit(self) -> str: ...
    def path_from(self, cell: Tuple[int, int]) -> npt.NDArray[np.int64]: ...
    def isochrones(self, levels: list[float], bands: bool = False) -> dict[str, Any]: ...
    def to_geotiff(self, path: Union[str, PathLike[str]]) -> None: ...

class Corridor:
    @property
    def excess(self) -> npt.NDArray[np.float64]: ...
    @property
    def optimum(self) -> float: ...
    @property
    def unit(self) -> str: ...
    def within(self, percent: float) -> npt.NDArray[np.bool_]: ...
    def to_geotiff(self, path: Union[str, PathLike[str]]) -> None: ...

class Replanner:
    def set_heights(
        self, cells: npt.NDArray[np.int64], heights: npt.NDArray[np.float64]
    ) -> int: ...
    def set_blocked(self, cells: npt.NDArray[np.int64], blocked: bool = True) -> int: ...
    def move_start(self, cell: Tuple[int, int]) -> None: ...
    def replan(self) -> RawRoute: ...

class Terrain:
    def __new__(
        cls,
        dem: npt.NDArray[np.float32],
        transform: Tuple[float, float, float, float, float, float],
        geographic: bool = False,
        epsg: Optional[int] = None,
        **options: Unpack[PlanOptions],
    ) -> "Terrain": ...
    @property
    def cost_unit(self) -> str: ...
    @property
    def shape(self) -> Tuple[int, int]: ...
    def plan(self, start: Tuple[int, int], goal: Tuple[int, int]) -> RawRoute: ...
    def cost_surface(
        self,
        sources: npt.NDArray[np.int64],
        max_cost: Optional[float] = None,
        targets: Optional[npt.NDArray[np.int64]] = None,
        toward: bool = False,
        max_memory: Optional[float] = None,
    ) -> Surface: ...
    def cost_surface_raster(
        self,
        values: npt.NDArray[np.float64],
        max_cost: Optional[float] = None,
        targets: Optional[npt.NDArray[np.int64]] = None,
        toward: bool = False,
        max_memory: Optional[float] = None,
    ) -> Tuple[Surface, Optional[str]]: ...
    def corridor(
        self, a: Tuple[int, int], b: Tuple[int, int], max_memory: Optional[float] = None
    ) -> Corridor: ...
    def replanner(self, start: Tuple[int, int], goal: Tuple[int, int]) -> Replanner: ...
    def route_along(self, cells: npt.NDArray[np.int64]) -> RawRoute: ...
    def check_pairs(self, pairs: npt.NDArray[np.int64]) -> None: ...
    def plan_many(
        self, pairs: npt.NDArray[np.int64], threads: Optional[int] = None
    ) -> list[RawRoute]: ...
