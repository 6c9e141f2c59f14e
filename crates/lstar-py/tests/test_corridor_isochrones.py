"""lstar.corridor: the excess through a cell equals plans A -> cell -> B minus the optimum;
Surface.isochrones and Corridor give what `lstar cost --isochrones` and `lstar corridor` give."""

import json
import math

import numpy as np
import pytest

import lstar

# Climbing and descending cost differently, so A -> u and u -> B are not mirror images.
OPTIONS = {"max_slope": 0.3, "uphill_weight": 2.0, "downhill_weight": 0.5}
FLAGS = ["--max-slope", "0.3", "--uphill-weight", "2", "--downhill-weight", "0.5"]
A, B = (20, 30), (300, 250)


@pytest.fixture(scope="module")
def jdem(jacksboro):
    return lstar.read(jacksboro)


@pytest.fixture(scope="module")
def corridor(jdem):
    return lstar.corridor(jdem, A, B, **OPTIONS)


def test_excess_equals_plans_through_the_cell(jdem, corridor):
    terrain = lstar.Terrain(jdem, **OPTIONS)
    optimum = terrain.plan(A, B).cost
    assert math.isclose(corridor.optimum, optimum, rel_tol=1e-9)
    assert corridor.excess.shape == jdem.array.shape and corridor.unit == "cost"
    rng = np.random.default_rng(5)
    finite = compared = 0
    while compared < 30:
        c, r = int(rng.integers(0, 403)), int(rng.integers(0, 344))
        if np.isnan(jdem.array[r, c]):
            continue
        compared += 1
        through = terrain.plan(A, (c, r)).cost + terrain.plan((c, r), B).cost
        if math.isinf(through):
            assert math.isinf(corridor.excess[r, c]), (c, r)
            continue
        finite += 1
        assert math.isclose(corridor.excess[r, c], through - optimum, abs_tol=1e-9 * optimum), (c, r)
    assert finite >= 20, "the sample should mostly reach both ends"


def test_the_least_cost_route_lies_in_every_corridor(jdem, corridor):
    route = lstar.plan(jdem, A, B, **OPTIONS)
    on_route = corridor.excess[route.cells[:, 1], route.cells[:, 0]]
    assert np.all(on_route <= 1e-9 * corridor.optimum)
    narrow, wide = corridor.within(0.5), corridor.within(10.0)
    assert narrow.dtype == np.bool_ and narrow.shape == jdem.array.shape
    assert np.all(narrow[route.cells[:, 1], route.cells[:, 0]])
    assert np.all(wide[narrow]) and wide.sum() > narrow.sum()
    outside = corridor.excess[~wide]
    assert np.all(outside > 0.1 * corridor.optimum)


def test_corridor_matches_the_command_line(cli, jacksboro, corridor, tmp_path):
    out = cli("corridor", jacksboro, "--from", "%d,%d" % A, "--to", "%d,%d" % B,
              "--out", tmp_path / "c.tif", "--mask", tmp_path / "m.tif", "--within", "5",
              "--json", *FLAGS)
    assert out["optimum"] == corridor.optimum
    assert out["cells_within"] == int(corridor.within(5.0).sum())


def test_bad_corridor_ends(jdem, corridor):
    with pytest.raises(ValueError, match="a, b: both are the cell"):
        lstar.corridor(jdem, A, A)
    with pytest.raises(ValueError, match="^b: goal cell .* is outside"):
        lstar.corridor(jdem, A, (5000, 1))
    with pytest.raises(ValueError, match="percent"):
        corridor.within(0.0)


def test_unreachable_end_gives_an_infinite_optimum():
    island = np.zeros((20, 20), dtype=np.float32)
    island[:, 10] = np.nan  # a wall from top to bottom
    walled = lstar.corridor(island, (2, 2), (15, 15), cell_size=1.0)
    assert math.isinf(walled.optimum) and np.all(np.isinf(walled.excess))
    assert not walled.within(5.0).any()


@pytest.mark.parametrize("bands", [False, True])
def test_isochrones_match_the_command_line(cli, jacksboro, jdem, tmp_path, bands):
    levels = [400.0, 1500.0, 3000.0]
    surface = lstar.cost_surface(jdem, [A, B], toward=True, **OPTIONS)
    ours = surface.isochrones(levels, bands=bands)
    file = tmp_path / "iso.geojson"
    band_flag = ["--bands"] if bands else []
    cli("cost", jacksboro, "--from", "%d,%d" % A, "--from", "%d,%d" % B, "--toward",
        "--out", tmp_path / "c.tif", "--isochrones", file, "--levels", "400,1500,3000",
        "--json", *band_flag, *FLAGS)
    theirs = json.loads(file.read_text())
    assert ours == theirs
    features = ours["features"]
    assert len(features) == 3
    for feature in features:
        assert feature["properties"]["travel"] == "to_source"
        assert feature["properties"]["cost_unit"] == "cost"
        geometry = feature["geometry"]
        assert geometry["type"] == ("MultiPolygon" if bands else "MultiLineString")
        assert geometry["coordinates"], "every level is crossed on this DEM"
    if not bands:
        assert [f["properties"]["level"] for f in features] == levels


def test_bad_isochrone_levels(jdem):
    surface = lstar.cost_surface(jdem, [A], max_cost=500.0)
    with pytest.raises(ValueError, match="levels: isochrone levels must increase"):
        surface.isochrones([200.0, 100.0])
    with pytest.raises(ValueError, match="levels: isochrone level 1 = -1"):
        surface.isochrones([-1.0])


def test_a_run_beyond_max_memory_is_refused_before_it_allocates(jdem):
    cells = jdem.array.size  # 403 x 344
    with pytest.raises(MemoryError, match=rf"cost_surface: the raster has {cells} cells; at 19.12 "
                       r"bytes per cell it needs 2.5 MiB, more than max_memory 0.001 GiB"):
        lstar.cost_surface(jdem, [A], max_memory=0.001)
    with pytest.raises(MemoryError, match=r"corridor: .* at 38.40 bytes per cell it needs 5.1 MiB"):
        lstar.corridor(jdem, A, B, max_memory=0.001)
    with pytest.raises(ValueError, match="max_memory: NaN: expected a size in GiB > 0"):
        lstar.cost_surface(jdem, [A], max_memory=float("nan"))
    # The same budget with room to spare runs, and by default the machine's memory is the budget.
    assert lstar.cost_surface(jdem, [A], max_memory=0.01).cost[A[1], A[0]] == 0.0
    assert lstar.corridor(jdem, A, B, max_memory=0.01).optimum > 0.0
