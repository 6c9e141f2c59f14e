"""plan_many equals a loop of plan; lstar.dask.plan_many on a 2-process cluster equals plan_many."""

import pickle

import numpy as np
import pytest

import lstar


def random_pairs(dem: lstar.Raster, n: int, seed: int, **options):
    """n random pairs of cells the planner accepts (free, with a move out of / into them)."""
    rng = np.random.default_rng(seed)
    terrain = lstar.Terrain(dem, **options)
    free = np.argwhere(~np.isnan(dem.array))[:, ::-1]  # (col, row)
    pairs = []
    while len(pairs) < n:
        a, b = free[rng.integers(0, len(free), size=2)]
        pair = (tuple(map(int, a)), tuple(map(int, b)))
        try:
            terrain.check_pairs([pair])
        except ValueError:
            continue
        pairs.append(pair)
    return pairs


def same(a: lstar.Route, b: lstar.Route):
    assert (a.found, a.outcome) == (b.found, b.outcome)
    assert a.cost == b.cost
    np.testing.assert_array_equal(a.cells, b.cells)
    np.testing.assert_array_equal(a.xy, b.xy)
    assert a.stats["expansions"] == b.stats["expansions"]


@pytest.fixture(scope="module")
def jdem(jacksboro):
    return lstar.read(jacksboro)


@pytest.mark.parametrize("threads", [1, 2, None])
def test_plan_many_equals_loop(jdem, threads):
    options = {"max_slope": 0.15, "uphill_weight": 2.0}  # steep enough that some pairs fail
    pairs = random_pairs(jdem, 60, seed=threads or 0, **options)
    batch = lstar.plan_many(jdem, pairs, threads=threads, **options)
    assert len(batch) == len(pairs)
    for (s, g), got in zip(pairs, batch):
        same(got, lstar.plan(jdem, s, g, **options))
        assert tuple(got.cells[0]) == s and tuple(got.cells[-1]) == g if got.found else True
    assert any(r.found for r in batch) and any(not r.found for r in batch)


def test_plan_many_accepts_an_array_of_pairs(jdem):
    pairs = random_pairs(jdem, 10, seed=7)
    as_array = np.array([[*s, *g] for s, g in pairs], dtype=np.int32)
    for a, b in zip(lstar.plan_many(jdem, as_array), lstar.plan_many(jdem, pairs)):
        same(a, b)
    assert lstar.plan_many(jdem, []) == []


def test_routes_pickle(jdem):
    for route in lstar.plan_many(jdem, random_pairs(jdem, 5, seed=3)):
        back = pickle.loads(pickle.dumps(route))
        same(back, route)
        assert back.__geo_interface__ == route.__geo_interface__


def test_dask_local_cluster_equals_plan_many(jdem):
    distributed = pytest.importorskip("dask.distributed")
    import lstar.dask

    pairs = random_pairs(jdem, 250, seed=11, max_slope=0.3)
    expected = lstar.plan_many(jdem, pairs, max_slope=0.3)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        got = lstar.dask.plan_many(client, jdem, pairs, chunk=40, max_slope=0.3)
        # A plain float64 array with its transform, and a bad pair refused before anything is sent.
        again = lstar.dask.plan_many(
            client, jdem.array.astype(np.float64), pairs[:30], chunk=7,
            transform=jdem.transform, geographic=jdem.geographic, max_slope=0.3,
        )
        with pytest.raises(ValueError, match=r"pairs\[1\]: goal cell \(9999, 0\) is outside"):
            lstar.dask.plan_many(client, jdem, [pairs[0], ((0, 0), (9999, 0))], max_slope=0.3)
        with pytest.raises(ValueError, match="chunk 0"):
            lstar.dask.plan_many(client, jdem, pairs, chunk=0)
    assert len(got) == len(expected)
    for a, b in zip(got, expected):
        same(a, b)
    for a, b in zip(again, expected[:30]):
        same(a, b)
