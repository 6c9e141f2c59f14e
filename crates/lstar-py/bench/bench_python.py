"""Benchmarks of the Python package (figures in BENCHMARKS.md, section "Python").

    LSTAR_DATA=... python crates/lstar-py/bench/bench_python.py overhead
    LSTAR_DATA=... python crates/lstar-py/bench/bench_python.py batch [--pairs 10000]
    LSTAR_DATA=... python crates/lstar-py/bench/bench_python.py skimage [--pairs 200]
    LSTAR_DATA=... python crates/lstar-py/bench/bench_python.py dask [--pairs 2000]

The DEM is the 1024 x 1024 north-west corner of the SRTM3 tile N44W072 (derived from the real
tile, geographic, lengths by latitude). Pairs are uniform random free cells, seed 1.
"""

import argparse
import os
import statistics
import time
from pathlib import Path

import numpy as np

import lstar


def dem_1024() -> lstar.Raster:
    src = lstar.read(Path(os.environ["LSTAR_DATA"]) / "dem" / "N44W072.hgt")
    array = np.ascontiguousarray(src.array[:1024, :1024])
    return lstar.Raster(array, src.transform, src.crs, src.geographic)


def random_pairs(n: int, seed: int = 1) -> np.ndarray:
    return np.random.default_rng(seed).integers(0, 1024, size=(n, 4))


def overhead(args):
    dem = dem_1024()
    terrain = lstar.Terrain(dem)
    rows = []
    for start, goal in [((0, 0), (1023, 1023)), ((1023, 0), (0, 1023)), ((10, 500), (1000, 520))]:
        walls, searches = [], []
        for _ in range(args.runs):
            t = time.perf_counter()
            route = terrain.plan(start, goal)
            walls.append((time.perf_counter() - t) * 1e3)
            searches.append(route.stats["search_ms"])
        wall, search = statistics.median(walls), statistics.median(searches)
        # Paired: each call's wall time minus its own search time.
        extra = statistics.median(w - s for w, s in zip(walls, searches))
        full = statistics.median(
            _timed(lambda: lstar.plan(dem, start, goal)) for _ in range(max(3, args.runs // 3))
        )
        rows.append((start, goal, route.stats["expansions"], search, wall, full))
        print(f"{start}->{goal}: {route.stats['expansions']} expansions, search {search:.2f} ms, "
              f"Terrain.plan {wall:.2f} ms (overhead {extra:.3f} ms = "
              f"{100 * extra / search:.2f} %), lstar.plan incl. preparation {full:.2f} ms")


def _timed(f) -> float:
    t = time.perf_counter()
    f()
    return (time.perf_counter() - t) * 1e3


def batch(args):
    terrain = lstar.Terrain(dem_1024())
    pairs = random_pairs(args.pairs)
    for threads in (1, 2):
        times = []
        for _ in range(args.runs):
            t = time.perf_counter()
            routes = terrain.plan_many(pairs, threads=threads)
            times.append(time.perf_counter() - t)
        dt = statistics.median(times)
        print(f"plan_many {len(pairs)} pairs, threads={threads}: {dt:.2f} s (median of "
              f"{args.runs}), {len(pairs) / dt:.1f} pairs/s, {sum(r.found for r in routes)} found")


def skimage(args):
    from skimage.graph import route_through_array

    dem = dem_1024()
    pairs = random_pairs(args.pairs)
    # Isotropic: unit cells, cost = move length (skimage's geometric MCP over a cost of 1).
    terrain = lstar.Terrain(dem.array, cell_size=1.0, max_slope=None, uphill_weight=0.0)
    costs = np.ones(dem.array.shape)
    t = time.perf_counter()
    ours = terrain.plan_many(pairs, threads=1)
    t_ours = time.perf_counter() - t
    t = time.perf_counter()
    theirs = [route_through_array(costs, (r0, c0), (r1, c1), fully_connected=True, geometric=True)
              for c0, r0, c1, r1 in pairs]
    t_theirs = time.perf_counter() - t
    worst = max(abs(a.cost - b[1]) / max(b[1], 1e-12) for a, b in zip(ours, theirs))
    print(f"{len(pairs)} pairs, isotropic, 1 thread: lstar {len(pairs) / t_ours:.1f} pairs/s, "
          f"skimage route_through_array {len(pairs) / t_theirs:.1f} pairs/s "
          f"({t_theirs / t_ours:.1f}x); largest relative cost difference {worst:.2e} "
          "(skimage cuts corners, lstar does not)")


def dask(args):
    from dask.distributed import Client, LocalCluster

    import lstar.dask

    dem = dem_1024()
    t = time.perf_counter()
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        print(f"cluster start {time.perf_counter() - t:.2f} s")
        for n in (20, 200, args.pairs):
            pairs = random_pairs(n, seed=n)
            t = time.perf_counter()
            local = lstar.plan_many(dem, pairs, threads=2)
            t_local = time.perf_counter() - t
            t = time.perf_counter()
            remote = lstar.dask.plan_many(client, dem, pairs, chunk=max(1, n // 8))
            t_dask = time.perf_counter() - t
            assert all(a.cost == b.cost for a, b in zip(local, remote))
            print(f"{n} pairs: plan_many(threads=2) {n / t_local:.1f} pairs/s ({t_local:.2f} s), "
                  f"lstar.dask.plan_many {n / t_dask:.1f} pairs/s ({t_dask:.2f} s), "
                  f"overhead {t_dask - t_local:+.2f} s")


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("what", choices=["overhead", "batch", "skimage", "dask"])
    parser.add_argument("--pairs", type=int, default=None)
    parser.add_argument("--runs", type=int, default=None)
    args = parser.parse_args()
    defaults = {"overhead": (0, 15), "batch": (10000, 3), "skimage": (200, 1), "dask": (2000, 1)}
    pairs, runs = defaults[args.what]
    args.pairs = args.pairs or pairs
    args.runs = args.runs or runs
    globals()[args.what](args)
