"""Named cost functions (`cost="tobler"`, as the CLI's --cost) price routes by their formula."""

import math

import numpy as np
import pytest

import lstar


def tobler_seconds(route: lstar.Route, dem: lstar.Raster, factor: float = 1.0) -> float:
    """Tobler's hiking time along the route, computed here from the cells (projected DEM)."""
    z = dem.array[route.cells[:, 1], route.cells[:, 0]].astype(np.float64)
    ds = np.hypot(*np.diff(route.xy, axis=0).T)
    dh = np.diff(z)
    speed = factor * 6.0 * np.exp(-3.5 * np.abs(dh / ds + 0.05)) / 3.6  # m/s
    return float(np.sum(ds / speed))


@pytest.mark.parametrize("name,factor", [("tobler", 1.0), ("tobler-offpath", 0.6)])
def test_tobler_route_costs_its_walking_time(data, name, factor):
    dem = lstar.read(data / "dem" / "aletsch_200m.tif")
    route = lstar.plan(dem, (10, 10), (340, 290), cost=name)
    assert route.found and route.cost_unit == "s"
    assert math.isclose(route.cost, tobler_seconds(route, dem, factor), rel_tol=1e-9)
    # Optimal: the Dijkstra reference agrees on the cost.
    reference = lstar.plan(dem, (10, 10), (340, 290), cost=name, algorithm="dijkstra")
    assert math.isclose(route.cost, reference.cost, rel_tol=1e-9)
    slope = lstar.plan(dem, (10, 10), (340, 290))
    assert slope.cost_unit == "cost" and slope.cost != route.cost


def test_every_named_function_plans_on_the_shipped_dem(jacksboro):
    dem = lstar.read(jacksboro)
    for name in ["tobler", "marquez-perez", "naismith-langmuir", "rwalk", "irmischer-clarke",
                 "llobera-sluckin", "herzog", "herzog-vehicle", "campbell2019"]:
        [a, b] = lstar.plan_many(dem, [((5, 5), (390, 330)), ((200, 20), (30, 300))], cost=name)
        for route, (s, g) in zip([a, b], [((5, 5), (390, 330)), ((200, 20), (30, 300))]):
            single = lstar.plan(dem, s, g, cost=name, algorithm="dijkstra")
            assert route.found == single.found, name
            if route.found:
                assert math.isclose(route.cost, single.cost, rel_tol=1e-9), name
