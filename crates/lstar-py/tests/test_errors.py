"""Bad inputs raise the documented exceptions, with the command line's words."""

import subprocess
import sys
import textwrap

import numpy as np
import pytest

import lstar

# (keywords, CLI flags, the flag's name in the CLI message, the keyword's name in ours)
BAD_OPTIONS = [
    ({"max_slope": -1.0}, ["--max-slope", "-1"], "--max-slope / --max-downhill", "max_slope / max_downhill"),
    ({"max_downhill": float("nan")}, ["--max-downhill", "NaN"], "--max-slope / --max-downhill", "max_slope / max_downhill"),
    ({"uphill_weight": -2.0}, ["--uphill-weight", "-2"], "--uphill-weight", "uphill_weight"),
    ({"downhill_weight": float("inf")}, ["--downhill-weight", "inf"], "--downhill-weight", "downhill_weight"),
    ({"roughness": -1.0}, ["--roughness", "-1"], "--roughness", "roughness"),
    ({"vertical_scale": 0.0}, ["--vertical-scale", "0"], "--vertical-scale", "vertical_scale"),
    ({"w": 1.5}, ["--w", "1.5"], "--w 1.5", "w 1.5"),
    ({"df": -1.0}, ["--df", "-1"], "--df", "df"),
]


def cli_message(cli, jacksboro, flags):
    proc = cli("plan", jacksboro, "--from", "1,1", "--to", "5,5", *flags, check_json=False)
    assert proc.returncode == 2, proc.stderr
    return proc.stderr.strip()


@pytest.mark.parametrize("keywords,flags,flag,keyword", BAD_OPTIONS)
def test_bad_option_has_the_cli_words(cli, jacksboro, keywords, flags, flag, keyword):
    dem = lstar.read(jacksboro)
    with pytest.raises(ValueError) as err:
        lstar.plan(dem, (1, 1), (5, 5), **keywords)
    ours = str(err.value)
    theirs = cli_message(cli, jacksboro, flags)
    assert ours.startswith(keyword + ":"), ours
    assert flag in theirs, theirs
    # The same words after the name: ours with the keyword, the CLI's with the flag.
    assert theirs.endswith(ours[len(keyword):]), (theirs, ours)


@pytest.mark.parametrize(
    "keywords,match",
    [
        ({"algorithm": "bfs"}, "algorithm 'bfs'|algorithm \"bfs\""),
        ({"algorithm": "astar", "w": 0.5}, "apply to algorithm=\"lstar\" only"),
        ({"approximate": True}, "approximate: needs df"),
        ({"cost": "nope"}, "cost nope: unknown cost function `nope`; known functions: slope, tobler"),
        ({"cost": "tobler", "uphill_weight": 2.0}, "apply to cost=\"slope\" only, not to cost=\"tobler\""),
        ({"cost": "rwalk:zz=1"}, "cost rwalk:zz=1: "),
        ({"units": "feet"}, "units \"feet\": expected metric or paper"),
    ],
)
def test_bad_choices(jacksboro, keywords, match):
    with pytest.raises(ValueError, match=match):
        lstar.plan(lstar.read(jacksboro), (1, 1), (5, 5), **keywords)


def test_bad_connectivity(cli, jacksboro):
    # The CLI's parser refuses it before its config does, with the same expectation.
    theirs = cli_message(cli, jacksboro, ["--connectivity", "5"])
    with pytest.raises(ValueError, match="connectivity 5: expected 4, 8 or 16") as err:
        lstar.plan(lstar.read(jacksboro), (1, 1), (5, 5), connectivity=5)
    assert "expected 4, 8 or 16" in theirs and str(err.value).endswith("expected 4, 8 or 16")


def test_unknown_keyword_is_a_type_error(jacksboro):
    with pytest.raises(TypeError, match="max_slop"):
        lstar.plan(lstar.read(jacksboro), (1, 1), (5, 5), max_slop=0.3)


def test_bad_cells(cli, jacksboro):
    dem = lstar.read(jacksboro)
    with pytest.raises(ValueError) as err:
        lstar.plan(dem, (1, 1), (500, 5))
    proc = cli("plan", jacksboro, "--from", "1,1", "--to", "500,5", check_json=False)
    assert proc.returncode == 2 and str(err.value) in proc.stderr
    with pytest.raises(ValueError, match=r"start cell \(-1, 0\) is outside the 403 x 344 raster"):
        lstar.plan(dem, (-1, 0), (5, 5))
    hole = dem.array.copy()
    hole[5, 5] = np.nan
    with pytest.raises(ValueError, match=r"goal cell \(5, 5\) is an obstacle"):
        lstar.plan(hole, (1, 1), (5, 5), transform=dem.transform)
    with pytest.raises(ValueError, match=r"pairs\[2\]: start cell \(0, 400\) is outside"):
        lstar.plan_many(dem, [((1, 1), (2, 2)), ((1, 1), (3, 3)), ((0, 400), (1, 1))])
    with pytest.raises(ValueError, match="start: expected a \\(col, row\\) pair"):
        lstar.plan(dem, 7, (5, 5))
    with pytest.raises(ValueError, match="pairs: expected"):
        lstar.plan_many(dem, [(1.5, 2.0, 3.0, 4.0)])
    with pytest.raises(ValueError, match="threads 0"):
        lstar.plan_many(dem, [((1, 1), (2, 2))], threads=0)


def test_bad_arrays():
    good = np.zeros((4, 5), dtype=np.float32)
    with pytest.raises(ValueError, match="dem: expected a 2-D array"):
        lstar.plan(np.zeros((2, 3, 4)), (0, 0), (1, 1), cell_size=1.0)
    with pytest.raises(ValueError, match="dem: expected a numeric array"):
        lstar.plan(good.astype(bool), (0, 0), (1, 1), cell_size=1.0)
    with pytest.raises(ValueError, match="needs transform= .* or cell_size="):
        lstar.plan(good, (0, 0), (1, 1))
    with pytest.raises(ValueError, match="cell_size -2"):
        lstar.plan(good, (0, 0), (1, 1), cell_size=-2)
    with pytest.raises(ValueError, match="transform: rotated geotransform"):
        lstar.plan(good, (0, 0), (1, 1), transform=(0, 1, 0.5, 0, 0, -1))
    with pytest.raises(ValueError, match="transform: pixel_x = 0 is not a valid cell size"):
        lstar.plan(good, (0, 0), (1, 1), transform=(0, 0, 0, 0, 0, -1))
    with pytest.raises(ValueError, match="dem: raster is empty"):
        lstar.plan(np.zeros((0, 3), dtype=np.float32), (0, 0), (1, 1), cell_size=1.0)


def test_bad_files(tmp_path):
    missing = tmp_path / "missing.tif"
    with pytest.raises(FileNotFoundError, match="missing.tif"):
        lstar.read(missing)
    garbage = tmp_path / "garbage.tif"
    garbage.write_bytes(b"not a tiff at all")
    with pytest.raises(ValueError, match="garbage.tif"):
        lstar.read(garbage)
    short = tmp_path / "short.asc"
    short.write_text("ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n")
    with pytest.raises(ValueError, match="short.asc"):
        lstar.read(short)
    with pytest.raises(ValueError, match="notes.txt"):
        lstar.read(tmp_path / "notes.txt")
    with pytest.raises(OSError, match=str(tmp_path)):
        lstar.read(tmp_path, format="tif")  # a directory
    with pytest.raises(ValueError, match="format \"jpeg\""):
        lstar.read(garbage, format="jpeg")


def test_no_path_is_not_an_error():
    island = np.zeros((20, 20), dtype=np.float32)
    island[:, 10] = np.nan  # a wall from top to bottom
    route = lstar.plan(island, (2, 2), (15, 15), cell_size=1.0)
    assert (route.found, route.outcome) == (False, "unreachable")
    assert route.cost == float("inf") and np.isnan(route.length)
    assert route.cells.shape == (0, 2) and route.xy.shape == (0, 2)
    assert route.__geo_interface__["geometry"] is None
    limited = lstar.plan(island, (2, 2), (8, 15), cell_size=1.0, max_expansions=3)
    assert (limited.found, limited.outcome) == (False, "max_expansions")
    [a, b] = lstar.plan_many(island, [((2, 2), (15, 15)), ((2, 2), (8, 15))], cell_size=1.0)
    assert not a.found and b.found


def run_python(code: str, timeout: float = 120):
    return subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True, timeout=timeout
    )


def test_panic_never_aborts_python(data):
    # An extreme roughness weight overflows a ring size in the search; whatever the library
    # does with it, Python gets an exception or an answer, and goes on.
    proc = run_python(f"""
        import lstar
        dem = lstar.read({str(data / "dem" / "lidar_dem_1m.tif")!r})
        try:
            print("route", lstar.plan(dem, (1, 1), (399, 399), roughness=1e308).found)
        except Exception as e:
            print("raised", type(e).__name__, e)
        print("still alive")
    """)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines()[-1] == "still alive"


def test_ctrl_c_interrupts_within_a_second(data):
    proc = run_python(f"""
        import _thread, threading, time
        import lstar
        dem = lstar.read({str(data / "dem" / "N44W072.hgt")!r})
        pairs = [((5, 5), (1195, 1195))] * 400          # minutes of work
        fired = []
        def ctrl_c():
            fired.append(time.perf_counter())
            _thread.interrupt_main()                    # what Ctrl-C does
        threading.Timer(1.0, ctrl_c).start()
        try:
            lstar.plan_many(dem, pairs, threads=2, algorithm="dijkstra")
            print("finished")
        except KeyboardInterrupt:
            print("interrupted after", time.perf_counter() - fired[0])
        try:
            lstar.plan(dem, (5, 5), (1195, 1195), algorithm="dijkstra", max_slope=None, roughness=1.0)
            print("finished single")
        except KeyboardInterrupt:
            print("impossible")
        threading.Timer(0.3, ctrl_c).start()
        try:
            for _ in range(100):
                lstar.plan(dem, (5, 5), (1195, 1195), algorithm="dijkstra")
            print("finished loop")
        except KeyboardInterrupt:
            print("interrupted after", time.perf_counter() - fired[1])
    """)
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    assert lines[0].startswith("interrupted after"), proc.stdout
    assert float(lines[0].split()[-1]) < 1.0
    assert lines[1] == "finished single"  # the interrupt does not leak into the next call
    assert lines[2].startswith("interrupted after"), proc.stdout
    assert float(lines[2].split()[-1]) < 1.0
