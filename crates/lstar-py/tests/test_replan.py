"""Terrain.replanner: after every change and move, the replanned route costs what a fresh
lstar.plan gives on a copy of the DEM changed the same way (blocked cells as NaN)."""

import math
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import lstar

OPTIONS = {"max_slope": 0.3, "uphill_weight": 2.0, "downhill_weight": 0.5}
A, B = (20, 30), (300, 250)


@pytest.fixture(scope="module")
def jdem(jacksboro):
    return lstar.read(jacksboro)


def fresh(jdem, heights, start, goal):
    raster = lstar.Raster(heights, jdem.transform, jdem.crs, jdem.geographic)
    return lstar.plan(raster, start, goal, **OPTIONS)


def check(route, reference, start):
    assert route.found == reference.found
    if reference.found:
        assert math.isclose(route.cost, reference.cost, rel_tol=1e-9)
        assert tuple(route.cells[0]) == start and tuple(route.cells[-1]) == B
    else:
        assert math.isinf(route.cost) and route.cells.shape == (0, 2)


def square(centre, radius, shape):
    c0, r0 = centre
    rows, cols = shape
    return [(c, r) for r in range(max(r0 - radius, 0), min(r0 + radius + 1, rows))
            for c in range(max(c0 - radius, 0), min(c0 + radius + 1, cols))]


def test_replans_equal_fresh_plans_on_the_changed_dem(jdem):
    heights = jdem.array.copy()
    robot = lstar.Terrain(jdem, **OPTIONS).replanner(A, B)
    start = A
    route = robot.replan()
    check(route, fresh(jdem, heights, start, B), start)
    assert route.stats["fresh"] and route.stats["algorithm"] == "dstar_lite"
    rng = np.random.default_rng(11)
    repaired = 0
    for _ in range(8):
        cells = route.cells
        # An obstacle seen ahead on the route, and a patch of terrain measured anew beside it.
        ahead = tuple(int(v) for v in cells[min(len(cells) // 2, len(cells) - 2)])
        wall = [c for c in square(ahead, 2, heights.shape) if c not in (start, B)]
        robot.set_blocked(wall)
        for c, r in wall:
            heights[r, c] = np.nan
        patch = square((ahead[0] + 8, ahead[1] - 6), 3, heights.shape)
        patch = [(c, r) for c, r in patch if not np.isnan(heights[r, c]) and (c, r) not in (start, B)]
        new = (np.array([heights[r, c] for c, r in patch], dtype=np.float64)
               + rng.choice([-30.0, 25.0], size=len(patch))).astype(np.float32)
        robot.set_heights(patch, new)
        for (c, r), z in zip(patch, new):
            heights[r, c] = z
        # The robot advances a few cells along its route (not onto the new obstacles).
        step = next((tuple(int(v) for v in cells[k]) for k in range(min(6, len(cells) - 1), 0, -1)
                     if not np.isnan(heights[cells[k][1], cells[k][0]])), start)
        robot.move_start(step)
        start = step
        route = robot.replan()
        check(route, fresh(jdem, heights, start, B), start)
        repaired += not route.stats["fresh"]
        if not route.found:
            break
    assert repaired >= 3, "most replans should repair the previous search"


def test_a_walled_goal_is_unreachable_until_freed(jdem):
    robot = lstar.Terrain(jdem, **OPTIONS).replanner(A, B)
    first = robot.replan()
    ring = [c for c in square(B, 2, jdem.array.shape) if max(abs(c[0] - B[0]), abs(c[1] - B[1])) == 2]
    assert robot.set_blocked(ring) > 0
    walled = robot.replan()
    assert not walled.found and walled.outcome == "unreachable"
    robot.set_blocked(ring, blocked=False)
    again = robot.replan()
    assert again.found and math.isclose(again.cost, first.cost, rel_tol=1e-9)


def test_the_terrain_of_a_replanner_is_its_own(jdem):
    terrain = lstar.Terrain(jdem, **OPTIONS)
    before = terrain.plan(A, B).cost
    robot = terrain.replanner(A, B)
    robot.set_blocked(square((160, 140), 30, jdem.array.shape))
    assert terrain.plan(A, B).cost == before


def test_bad_replanner_input(jdem):
    terrain = lstar.Terrain(jdem, **OPTIONS)
    with pytest.raises(ValueError, match="^goal: goal cell .* is outside"):
        terrain.replanner(A, (5000, 1))
    robot = terrain.replanner(A, B)
    with pytest.raises(ValueError, match="heights: 1 heights for 2 cells"):
        robot.set_heights([(1, 1), (2, 2)], [3.0])
    with pytest.raises(ValueError, match=r"cells: cell 1 \(9999, 0\) is outside"):
        robot.set_blocked([(1, 1), (9999, 0)])
    robot.set_blocked([(21, 30)])
    with pytest.raises(ValueError, match="cell"):
        robot.move_start((21, 30))
    # Refused calls changed nothing: the route is the fresh plan's.
    heights = jdem.array.copy()
    heights[30, 21] = np.nan
    check(robot.replan(), fresh(jdem, heights, A, B), A)


def test_ctrl_c_interrupts_a_replan_and_the_replanner_stays_exact():
    # A smooth 2500 x 2500 DEM where climbs cost 100 times their height: the first replan is a
    # long search (about a second), interrupted 0.2 s in as Ctrl-C does.
    code = """
        import _thread, threading, time
        import numpy as np
        import lstar
        n = 2500
        c = np.arange(n, dtype=np.float32)
        dem = (np.sin(c * 0.01)[None, :] * 0.3 + np.cos(c * 0.013)[:, None] * 0.3).astype(np.float32)
        options = dict(cell_size=1.0, uphill_weight=100.0)
        robot = lstar.Terrain(dem, **options).replanner((0, 0), (n - 1, n - 1))
        fired = []
        def ctrl_c():
            fired.append(time.perf_counter())
            _thread.interrupt_main()
        threading.Timer(0.2, ctrl_c).start()
        try:
            robot.replan()
            print("finished")
        except KeyboardInterrupt:
            print("interrupted after", time.perf_counter() - fired[0])
        t = time.perf_counter()
        route = robot.replan()
        print("replanned in", time.perf_counter() - t)
        print("costs", route.cost, lstar.plan(dem, (0, 0), (n - 1, n - 1), **options).cost)
        mid = tuple(int(v) for v in route.cells[len(route.cells) // 2])
        robot.set_blocked([mid])
        walled = dem.copy()
        walled[mid[1], mid[0]] = np.nan
        fresh = lstar.plan(walled, (0, 0), (n - 1, n - 1), **options).cost
        print("repaired", robot.replan().cost, fresh)
    """
    proc = subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True, timeout=300
    )
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    assert lines[0].startswith("interrupted after"), proc.stdout
    assert float(lines[0].split()[-1]) < 1.0
    # The full replan takes longer than the delay: the interrupt came during the search.
    assert float(lines[1].split()[-1]) > 0.2, proc.stdout
    for line in lines[2:4]:
        got, want = (float(v) for v in line.split()[1:])
        assert math.isclose(got, want, rel_tol=1e-9), line
