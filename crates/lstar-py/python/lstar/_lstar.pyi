"""Type stubs of the Rust extension module ``lstar._lstar``."""

from os import PathLike
from typing import Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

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
    def path_from(self, cell: Tuple[int, int]) -> npt.NDArray[np.int64]: ...
    def to_geotiff(self, path: Union[str, PathLike[str]]) -> None: ...

class Terrain:
    def __new__(
        cls,
        dem: npt.NDArray[np.float32],
        transform: Tuple[float, float, float, float, float, float],
        geographic: bool = False,
        epsg: Optional[int] = None,
        *,
        connectivity: int = 8,
        max_slope: Optional[float] = 0.85,
        max_downhill: Optional[float] = None,
        uphill_weight: Optional[float] = None,
        downhill_weight: Optional[float] = None,
        surface: bool = False,
        roughness: Optional[float] = None,
        vertical_scale: float = 1.0,
        units: str = "metric",
        corner_cutting: bool = False,
        cost: str = "slope",
        algorithm: str = "lstar",
        w: Optional[float] = None,
        df: Optional[float] = None,
        approximate: bool = False,
        max_expansions: Optional[int] = None,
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
    ) -> Surface: ...
    def check_pairs(self, pairs: npt.NDArray[np.int64]) -> None: ...
    def plan_many(
        self, pairs: npt.NDArray[np.int64], threads: Optional[int] = None
    ) -> list[RawRoute]: ...
