"""lstar.plan gives what `lstar plan --json` gives for the same file, cells and options."""

import numpy as np
import pytest

import lstar

# (python keywords, the same as CLI flags)
OPTION_SETS = [
    ({}, []),
    ({"max_slope": 0.3}, ["--max-slope", "0.3"]),
    ({"max_slope": 0.5, "max_downhill": 0.2, "uphill_weight": 3.0, "downhill_weight": 0.5},
     ["--max-slope", "0.5", "--max-downhill", "0.2", "--uphill-weight", "3", "--downhill-weight", "0.5"]),
    ({"connectivity": 16, "surface": True}, ["--connectivity", "16", "--surface"]),
    ({"connectivity": 4, "algorithm": "astar"}, ["--connectivity", "4", "--algorithm", "astar"]),
    ({"algorithm": "dijkstra", "roughness": 0.1}, ["--algorithm", "dijkstra", "--roughness", "0.1"]),
    ({"max_slope": None, "corner_cutting": True, "vertical_scale": 2.0},
     ["--no-slope-limit", "--corner-cutting", "--vertical-scale", "2"]),
    ({"units": "paper", "w": 0.5}, ["--units", "paper", "--w", "0.5"]),
]


def assert_same(route: lstar.Route, out: dict):
    assert route.found == out["found"]
    assert route.stats["expansions"] == out["expanded"]
    assert route.stats["list_accesses"] == out["list_accesses"]
    assert route.stats["algorithm"] == out["algorithm"]
    if out["found"]:
        assert route.cost == out["cost"]
        assert route.length == out["length"]
        assert route.metrics["ascent"] == out["ascent"]
        assert route.metrics["max_slope"] == out["max_slope"]
        np.testing.assert_array_equal(route.cells, np.array(out["path"]).reshape(-1, 2))
    else:
        assert route.cost == float("inf") and route.cells.shape == (0, 2)


@pytest.mark.parametrize("keywords,flags", OPTION_SETS)
def test_jacksboro_every_option(cli, jacksboro, keywords, flags):
    dem = lstar.read(jacksboro)
    for start, goal in [((5, 5), (390, 330)), ((200, 20), (30, 300))]:
        out = cli("plan", jacksboro, "--from", "%d,%d" % start, "--to", "%d,%d" % goal, "--json", *flags)
        assert_same(lstar.plan(dem, start, goal, **keywords), out)


@pytest.mark.parametrize(
    "name,start,goal",
    [
        ("aletsch_200m.tif", (10, 10), (340, 290)),
        ("topotoolbox_bigtujunga_30m.tif", (20, 30), (1100, 600)),
        ("N44W072.hgt", (100, 100), (1100, 1000)),  # geographic: lengths by latitude
        ("lidar_dem_1m.tif", (1, 1), (399, 399)),
    ],
)
def test_real_dems(cli, data, name, start, goal):
    path = data / "dem" / name
    out = cli("plan", path, "--from", "%d,%d" % start, "--to", "%d,%d" % goal, "--json", "--max-slope", "0.6")
    route = lstar.plan(lstar.read(path), start, goal, max_slope=0.6)
    assert out["found"], "the chosen pair should be reachable"
    assert_same(route, out)


def test_no_path_matches_cli(cli, tmp_path):
    island = np.zeros((20, 20), dtype=np.float32)
    island[:, 10] = np.nan  # a wall from top to bottom
    path = tmp_path / "island.npy"
    np.save(path, island)
    out = cli("plan", path, "--from", "2,2", "--to", "15,15", "--cell-size", "1", "--json")
    route = lstar.plan(lstar.read(path, cell_size=1.0), (2, 2), (15, 15))
    assert not out["found"] and not route.found
    assert route.outcome == out["outcome"] == "unreachable"
    assert_same(route, out)


def test_no_move_is_no_path_like_the_cli(cli, data):
    # No move out of the start under a 1 % slope limit: the CLI says no path (exit 1).
    path = data / "dem" / "aletsch_200m.tif"
    out = cli("plan", path, "--from", "10,10", "--to", "340,290", "--max-slope", "0.01", "--json")
    route = lstar.plan(lstar.read(path), (10, 10), (340, 290), max_slope=0.01)
    assert (route.found, route.outcome) == (False, "unreachable")
    assert_same(route, out)
    [a, b] = lstar.plan_many(lstar.read(path), [((1, 1), (1, 1)), ((10, 10), (340, 290))], max_slope=0.01)
    assert a.found and not b.found


def test_moving_ai_map(cli, data):
    maps = sorted((data / "movingai" / "maps" / "dao").glob("*.map"))[:3]
    for path in maps:
        grid = lstar.read(path)
        free = np.argwhere(~np.isnan(grid.array))  # (row, col)
        (r0, c0), (r1, c1) = free[0], free[-1]
        out = cli("plan", path, "--from", f"{c0},{r0}", "--to", f"{c1},{r1}", "--json")
        assert_same(lstar.plan(grid, (int(c0), int(r0)), (int(c1), int(r1))), out)
