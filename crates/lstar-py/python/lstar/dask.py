"""``lstar.dask.plan_many``: a batch of routes across a Dask cluster.

Plain Python on top of :func:`lstar.plan_many`: the DEM is scattered once to every worker, the
pairs are cut into chunks of ``chunk`` pairs, each chunk is planned by ``lstar.plan_many`` on a
worker (which prepares the terrain once and reuses it for the following chunks), and the routes
are gathered in the order of ``pairs``. ::

    from dask.distributed import Client, LocalCluster
    import lstar, lstar.dask

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True) as cluster, \\
            Client(cluster) as client:
        routes = lstar.dask.plan_many(client, lstar.read("dem.tif"), pairs, chunk=500)

The same call works on any cluster (``Client("tcp://scheduler:8786")``, dask-jobqueue,
dask-kubernetes, Coiled): every worker needs the ``lstar`` package installed, in the same
version, and enough memory for the DEM (4 bytes a cell) plus the prepared terrain (about 2
bytes a cell). Routes travel back pickled.
"""

from __future__ import annotations

from typing import Any, Iterable, Optional, Tuple, Union

import numpy as np

import lstar

__all__ = ["plan_many"]

# One prepared terrain per worker process, reused while the same scattered DEM and options come.
_PREPARED: dict = {}


def plan_many(
    client: Any,
    dem: Union[lstar.Raster, np.ndarray],
    pairs: Iterable[Tuple[Tuple[int, int], Tuple[int, int]]],
    *,
    chunk: int = 1000,
    threads: Optional[int] = 1,
    transform: Any = None,
    cell_size: Union[float, Tuple[float, float], None] = None,
    geographic: Optional[bool] = None,
    **options: Any,
) -> list:
    """Routes for every ``(start, goal)`` pair, planned on the workers of ``client``.

    Arguments are those of :func:`lstar.plan_many`, plus ``client`` (a
    ``dask.distributed.Client``) and ``chunk`` (pairs per task, default 1000). ``threads`` is
    the number of threads each task uses (default 1, since Dask already runs one task per worker
    thread). The DEM, the options and every pair are checked here first, so a bad input raises
    ``ValueError`` before anything is sent.
    """
    if not (isinstance(chunk, int) and chunk >= 1):
        raise ValueError(f"chunk {chunk!r}: expected an integer >= 1")
    raster = lstar.as_raster(dem, transform=transform, cell_size=cell_size, geographic=geographic)
    pairs = lstar.as_pairs(pairs)
    # The options and every start and goal are checked by the local library before the
    # cluster sees them.
    lstar.Terrain(raster, **options).check_pairs(pairs)
    if len(pairs) == 0:
        return []
    [remote] = client.scatter([raster], broadcast=True)
    chunks = [pairs[i : i + chunk] for i in range(0, len(pairs), chunk)]
    futures = client.map(
        _plan_chunk, chunks, raster=remote, threads=threads, options=options, pure=False
    )
    routes = []
    for part in client.gather(futures):
        routes.extend(part)
    return routes


def _plan_chunk(
    pairs: np.ndarray, *, raster: lstar.Raster, threads: Optional[int], options: dict
) -> list:
    key = (id(raster), repr(sorted(options.items())))
    prepared = _PREPARED.get(key)
    if prepared is None:
        _PREPARED.clear()
        # The raster is kept in the value, so its id is not reused while the entry lives.
        prepared = _PREPARED[key] = (raster, lstar.Terrain(raster, **options))
    return prepared[1].plan_many(pairs, threads=threads)
