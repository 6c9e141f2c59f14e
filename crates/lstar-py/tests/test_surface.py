"""lstar.cost_surface: every settled cost equals the single-pair optimum; products agree."""

import math

import numpy as np
import pytest

import lstar


@pytest.fixture(scope="module")
def jdem(jacksboro):
    return lstar.read(jacksboro)


def test_surface_equals_single_pair_plans(jdem):
    sources = [(20, 30), (300, 250), (150, 100)]
    options = {"max_slope": 0.3, "uphill_weight": 2.0}
    surface = lstar.cost_surface(jdem, sources, **options)
    cost, alloc, back = surface.cost, surface.allocation, surface.backlinks
    assert cost.shape == alloc.shape == back.shape == jdem.array.shape
    rng = np.random.default_rng(2)
    terrain = lstar.Terrain(jdem, **options)
    for _ in range(25):
        c, r = int(rng.integers(0, 403)), int(rng.integers(0, 344))
        if np.isnan(jdem.array[r, c]):
            continue
        best = min(terrain.plan(s, (c, r)).cost for s in sources)
        if math.isinf(best):
            assert math.isinf(cost[r, c]) and alloc[r, c] == 0 and back[r, c] == 255
            continue
        assert math.isclose(cost[r, c], best, rel_tol=1e-9), (c, r)
        source = sources[alloc[r, c] - 1]
        assert math.isclose(terrain.plan(source, (c, r)).cost, best, rel_tol=1e-9)
        path = surface.path_from((c, r))
        assert tuple(path[0]) == source and tuple(path[-1]) == (c, r)
    for i, (c, r) in enumerate(sources):
        assert cost[r, c] == 0 and back[r, c] == 0 and alloc[r, c] == i + 1


def test_toward_surface_equals_plans_to_the_nearest_source(jdem):
    sources = [(20, 30), (300, 250), (150, 100)]
    options = {"max_slope": 0.3, "uphill_weight": 2.0}
    toward = lstar.cost_surface(jdem, sources, toward=True, **options)
    away = lstar.cost_surface(jdem, sources, **options)
    assert toward.toward and not away.toward
    terrain = lstar.Terrain(jdem, **options)
    rng = np.random.default_rng(3)
    compared = differ = 0
    while compared < 25:
        c, r = int(rng.integers(0, 403)), int(rng.integers(0, 344))
        if np.isnan(jdem.array[r, c]):
            continue
        compared += 1
        best = min(terrain.plan((c, r), s).cost for s in sources)
        cost = toward.cost[r, c]
        if math.isinf(best):
            assert math.isinf(cost) and toward.allocation[r, c] == 0
            continue
        assert math.isclose(cost, best, rel_tol=1e-9), (c, r)
        source = sources[toward.allocation[r, c] - 1]
        assert math.isclose(terrain.plan((c, r), source).cost, best, rel_tol=1e-9)
        path = toward.path_from((c, r))
        assert tuple(path[0]) == (c, r) and tuple(path[-1]) == source
        differ += not math.isclose(away.cost[r, c], cost, rel_tol=1e-6)
    # Climbing weighs 2 and descending 1: the two directions differ on this terrain.
    assert differ >= 10


def test_route_along_a_walked_path_costs_the_surface(jdem):
    options = {"max_slope": 0.3, "uphill_weight": 2.0}
    terrain = lstar.Terrain(jdem, **options)
    compared = 0
    for toward in (False, True):
        surface = terrain.cost_surface([(20, 30), (300, 250)], toward=toward)
        for c, r in [(100, 100), (390, 330), (5, 300), (250, 20)]:
            if not np.isfinite(surface.cost[r, c]):
                continue
            walked = surface.path_from((c, r))
            route = terrain.route_along(walked)
            assert route.found and route.stats["algorithm"] == "measured"
            assert math.isclose(route.cost, surface.cost[r, c], rel_tol=1e-9), (c, r, toward)
            np.testing.assert_array_equal(route.cells, walked)
            start, end = tuple(walked[0]), tuple(walked[-1])
            assert math.isclose(terrain.plan(start, end).cost, route.cost, rel_tol=1e-9)
            assert route.__geo_interface__["geometry"]["type"] == "LineString"
            assert route.metrics["length"] > 0 and route.xy.shape == walked.shape
            compared += 1
    assert compared >= 6
    with pytest.raises(ValueError, match=r"cells 0 \(0, 0\) and 1 \(5, 5\) are not a move"):
        terrain.route_along([(0, 0), (5, 5)])
    with pytest.raises(ValueError, match="outside the 403 x 344 raster"):
        terrain.route_along([(999, 0)])
    with pytest.raises(ValueError, match="at least one"):
        terrain.route_along([])


def test_max_cost_and_targets(jdem):
    full = lstar.cost_surface(jdem, [(200, 170)]).cost
    limited = lstar.cost_surface(jdem, [(200, 170)], max_cost=5000.0).cost
    inside = full <= 5000.0
    np.testing.assert_array_equal(limited[inside], full[inside])
    assert np.all(np.isinf(limited[~inside]))
    to = lstar.cost_surface(jdem, [(200, 170)], targets=[(10, 10), (390, 330)]).cost
    assert to[10, 10] == full[10, 10] and to[330, 390] == full[330, 390]


def test_geotiff_round_trip(data, tmp_path):
    dem = lstar.read(data / "dem" / "aletsch_200m.tif")
    surface = lstar.cost_surface(dem, [(100, 100)], max_cost=20000.0)
    out = tmp_path / "cost.tif"
    surface.to_geotiff(out)
    back = lstar.read(out)
    assert back.transform == dem.transform and back.crs == dem.crs == 2056
    expected = np.where(np.isinf(surface.cost), np.nan, surface.cost).astype(np.float32)
    np.testing.assert_array_equal(back.array, expected)


def test_bad_sources(jdem):
    with pytest.raises(ValueError, match="sources"):
        lstar.cost_surface(jdem, [])
    with pytest.raises(ValueError, match="sources"):
        lstar.cost_surface(jdem, [(1, 1), (1, 1)])
    with pytest.raises(ValueError, match="sources"):
        lstar.cost_surface(jdem, [(1, 1), (999, 1)])
    with pytest.raises(ValueError, match="max_cost"):
        lstar.cost_surface(jdem, [(1, 1)], max_cost=-1.0)
