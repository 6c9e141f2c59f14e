"""cost_surface(..., source_raster=True): a raster of sources (bool mask or integer zones) gives
the surface of the explicit list of its cells, the zones of `lstar cost --sources R.tif
--allocation`, and skips its cells on obstacles with a warning, as the command line does."""

import os
import re

import numpy as np
import pytest

import lstar
from lstar import SourcesSkippedWarning

try:
    import rasterio
except ImportError:  # pragma: no cover - depends on the environment
    rasterio = None

OPTIONS = {"max_slope": 0.3, "uphill_weight": 2.0}


@pytest.fixture(scope="module")
def jdem(jacksboro):
    """The Jacksboro DEM with two blocks of nodata, so that some marked cells are obstacles."""
    dem = lstar.read(jacksboro)
    array = dem.array.copy()
    array[100:120, 50:90] = np.nan
    array[250:260, 300:310] = np.nan
    return lstar.Raster(array, dem.transform, dem.crs, dem.geographic)


def cells_of(mask):
    """The marked cells as (col, row), in row-major order: the order the raster numbers them."""
    rows, cols = np.nonzero(mask)
    return np.stack([cols, rows], axis=1).astype(np.int64)


def zones_by_list(by_list, zone_raster):
    """The zone of each cell's nearest source, by the list-based run's allocation (0: none)."""
    cells = by_list.sources
    alloc = by_list.allocation.astype(np.int64)
    zone = zone_raster[cells[:, 1], cells[:, 0]].astype(np.uint32)
    return np.where(alloc > 0, zone[np.maximum(alloc - 1, 0)], 0).astype(np.uint32)


def assert_same_surface(a, b):
    np.testing.assert_array_equal(a.cost, b.cost)  # bit for bit, inf where unreachable
    np.testing.assert_array_equal(a.backlinks, b.backlinks)
    np.testing.assert_array_equal(a.allocation, b.allocation)
    np.testing.assert_array_equal(a.sources, b.sources)


def random_zones(rng, shape, density, free):
    """Integer zones 1..9 at a random `density` of the cells where `free` (0 elsewhere)."""
    zones = rng.integers(1, 10, size=shape, dtype=np.int32)
    marked = (rng.random(shape) < density) & free
    return np.where(marked, zones, 0)


@pytest.mark.parametrize("toward", [False, True])
def test_jacksboro_raster_equals_its_cell_list(jdem, toward):
    rng = np.random.default_rng(11)
    free = ~np.isnan(jdem.array)
    zones = random_zones(rng, free.shape, 0.002, free)
    terrain = lstar.Terrain(jdem, **OPTIONS)
    by_list = terrain.cost_surface(cells_of(zones), toward=toward)
    for raster in (zones, zones.astype(np.uint16), zones > 0):
        by_raster = terrain.cost_surface(raster, source_raster=True, toward=toward)
        assert_same_surface(by_raster, by_list)
    by_zone = terrain.cost_surface(zones, source_raster=True, toward=toward)
    want = zones_by_list(by_list, zones)
    np.testing.assert_array_equal(by_zone.zones, want)
    assert set(np.unique(want)) - {0} == set(np.unique(zones)) - {0}
    # A mask's zones are all 1; a list's zones are its source numbers.
    mask = terrain.cost_surface(zones > 0, source_raster=True, toward=toward)
    np.testing.assert_array_equal(mask.zones, (mask.allocation > 0).astype(np.uint32))
    np.testing.assert_array_equal(by_list.zones, by_list.allocation)


def test_jacksboro_obstacle_cells_warn_and_are_skipped(jdem):
    rng = np.random.default_rng(12)
    free = ~np.isnan(jdem.array)
    zones = random_zones(rng, free.shape, 0.002, free)
    zones[105, 60], zones[101, 52], zones[255, 305] = 4, 6, 2  # on the holes
    first = (52, 101)  # in row-major order
    count, total = 3, int((zones != 0).sum())
    clean = np.where(free, zones, 0)
    terrain = lstar.Terrain(jdem, **OPTIONS)
    words = (
        f"sources: {count} of its {total} source cells are obstacles (nodata, masked or a "
        f"barrier) and start nothing; the first at cell {first}"
    )
    with pytest.warns(SourcesSkippedWarning, match=re.escape(words)):
        skipped = terrain.cost_surface(zones, source_raster=True)
    assert_same_surface(skipped, terrain.cost_surface(clean, source_raster=True))
    np.testing.assert_array_equal(skipped.zones, zones_by_list(terrain.cost_surface(cells_of(clean)), zones))
    # The module-level function warns at its caller's line too.
    with pytest.warns(SourcesSkippedWarning) as record:
        lstar.cost_surface(jdem, zones, source_raster=True, **OPTIONS)
    assert record[0].filename == __file__


def test_random_small_dems():
    rng = np.random.default_rng(5)
    compared = 0
    for trial in range(60):
        rows, cols = int(rng.integers(1, 14)), int(rng.integers(1, 14))
        if trial % 5 == 0:
            cols = 2  # (rows, 2): a raster only because the keyword says so
        heights = rng.normal(0.0, 3.0, size=(rows, cols)).astype(np.float32)
        heights[rng.random((rows, cols)) < 0.15] = np.nan
        free = ~np.isnan(heights)
        zones = random_zones(rng, (rows, cols), 0.3, np.ones((rows, cols), bool))
        clean = np.where(free, zones, 0)
        if not clean.any():
            continue
        options = {"connectivity": [4, 8, 16][trial % 3], "max_slope": 1.5}
        terrain = lstar.Terrain(heights, cell_size=1.0, **options)
        blocked = int(((zones != 0) & ~free).sum())
        if blocked:
            with pytest.warns(SourcesSkippedWarning, match=f"{blocked} of its {int((zones != 0).sum())}"):
                by_raster = terrain.cost_surface(zones, source_raster=True)
        else:
            by_raster = terrain.cost_surface(zones, source_raster=True)
        by_list = terrain.cost_surface(cells_of(clean))
        assert_same_surface(by_raster, by_list)
        np.testing.assert_array_equal(by_raster.zones, zones_by_list(by_list, zones))
        compared += 1
    assert compared >= 40


def test_an_n_by_2_array_is_cells_unless_the_keyword_says_raster():
    heights = np.zeros((4, 2), dtype=np.float32)
    cells = np.array([[1, 0], [0, 3], [1, 2], [0, 1]], dtype=np.int64)  # the DEM's shape
    terrain = lstar.Terrain(heights, cell_size=1.0)
    as_cells = terrain.cost_surface(cells)
    np.testing.assert_array_equal(as_cells.sources, cells)
    as_raster = terrain.cost_surface(cells, source_raster=True)
    np.testing.assert_array_equal(as_raster.sources, cells_of(cells))  # every non-zero cell
    np.testing.assert_array_equal(as_raster.zones[cells != 0], cells[cells != 0])


def test_float_rasters_read_nan_as_nodata_and_masked_cells_too():
    heights = np.zeros((5, 6), dtype=np.float32)
    terrain = lstar.Terrain(heights, cell_size=10.0)
    values = np.full((5, 6), np.nan)
    values[1, 1], values[3, 4], values[0, 5] = 7.0, 3.0, 0.0
    surface = terrain.cost_surface(values, source_raster=True)
    np.testing.assert_array_equal(surface.sources, [[1, 1], [4, 3]])
    assert set(np.unique(surface.zones)) == {3, 7}
    masked = np.ma.masked_array(np.array(values), mask=np.zeros((5, 6), bool))
    masked[np.isnan(values)] = 9  # masked cells are nodata, whatever value lies under them
    masked[np.isnan(values)] = np.ma.masked
    np.testing.assert_array_equal(terrain.cost_surface(masked, source_raster=True).sources,
                                  surface.sources)
    # A value that is no zone still makes a source; only its zone is refused.
    values[3, 4] = 2.5
    half = terrain.cost_surface(values, source_raster=True)
    assert half.sources.shape == (2, 2)
    with pytest.raises(ValueError, match=re.escape(
            "sources: cell (4, 3) of the raster of sources: value 2.5 is not a whole number from 1 "
            "to 4294967295")):
        half.zones


@pytest.mark.parametrize(
    "sources,words",
    [
        (np.ones((4, 6), dtype=np.int32), "sources: a raster of sources of shape (4, 6), but the DEM "
         "has shape (5, 6): it must be on the DEM's grid"),
        (np.ones((6, 5), dtype=bool), "shape (6, 5), but the DEM has shape (5, 6)"),
        (np.zeros((5, 6), dtype=np.int64), "sources: no cell of the raster of sources holds a source"),
        (np.full((5, 6), np.nan), "sources: no cell of the raster of sources holds a source"),
        (np.ones((5, 6), dtype=complex), "sources: a raster of sources must be bool, integer zones"),
        (np.full((5, 6), "a"), "got dtype <U1"),
        (np.ones((5, 6, 1), dtype=np.int32), "sources: a raster of sources must be a 2-D array"),
    ],
)
def test_bad_rasters_are_refused_naming_sources(sources, words):
    terrain = lstar.Terrain(np.zeros((5, 6), dtype=np.float32), cell_size=1.0)
    with pytest.raises(ValueError, match=re.escape(words)):
        terrain.cost_surface(sources, source_raster=True)


def test_all_obstacles_and_a_raster_without_the_keyword_are_refused():
    heights = np.zeros((5, 6), dtype=np.float32)
    heights[2, 3] = heights[4, 0] = np.nan
    marks = np.zeros((5, 6), dtype=np.uint8)
    marks[2, 3] = marks[4, 0] = 1
    with pytest.raises(ValueError, match=re.escape(
            "sources: all its 2 source cells are obstacles (nodata, masked or a barrier), the "
            "first at cell (3, 2)")):
        lstar.cost_surface(heights, marks, source_raster=True, cell_size=1.0)
    for raster in (marks, marks > 0):
        with pytest.raises(ValueError, match="read as a raster of sources only with source_raster=True"):
            lstar.cost_surface(heights, raster, cell_size=1.0)


@pytest.fixture(scope="module")
def rio():
    if rasterio is None:
        if os.environ.get("CI") == "true":
            pytest.fail("rasterio is not installed (required when CI=true)")
        pytest.skip("rasterio is not installed")
    return rasterio


def write_tif(rio, path, array, transform, nodata):
    profile = {
        "driver": "GTiff", "width": array.shape[1], "height": array.shape[0], "count": 1,
        "dtype": array.dtype.name, "nodata": nodata, "transform": rio.Affine.from_gdal(*transform),
    }
    with rio.open(path, "w", **profile) as dst:
        dst.write(array, 1)


def read_tif(rio, path):
    with rio.open(path) as src:
        return src.read(1)


@pytest.mark.parametrize("dtype", ["int32", "float32"])
def test_cli_parity(rio, cli, jdem, tmp_path, dtype):
    dem_file = tmp_path / "dem.tif"
    write_tif(rio, dem_file, np.nan_to_num(jdem.array, nan=-9999.0), jdem.transform, -9999.0)
    rng = np.random.default_rng(13)
    zones = random_zones(rng, jdem.array.shape, 0.001, np.ones(jdem.array.shape, bool))
    zones[110, 70] = 5  # on a hole: skipped by both
    values = zones.astype(dtype)
    if dtype == "float32":
        values[0, :10] = np.nan  # nodata: no source, for both
    zone_file = tmp_path / "zones.tif"
    write_tif(rio, zone_file, np.nan_to_num(values, nan=-9999.0), jdem.transform, -9999.0)
    cost_file, alloc_file = tmp_path / "c.tif", tmp_path / "a.tif"
    proc = cli("cost", dem_file, "--sources", zone_file, "--out", cost_file, "--allocation",
               alloc_file, "--max-slope", "0.3", "--uphill-weight", "2", check_json=False)
    assert proc.returncode == 0, proc.stderr
    with pytest.warns(SourcesSkippedWarning) as record:
        surface = lstar.cost_surface(lstar.read(dem_file), values, source_raster=True, **OPTIONS)
    # The same warning, the keyword in place of the flag and its file.
    said = proc.stderr.split(f"--sources {zone_file}: ", 1)[1].strip()
    assert str(record[0].message) == f"sources: {said}"
    cost = read_tif(rio, cost_file)
    np.testing.assert_array_equal(np.where(cost == -1.0, np.inf, cost), surface.cost)
    np.testing.assert_array_equal(read_tif(rio, alloc_file), surface.zones)
    assert set(np.unique(surface.zones)) - {0} <= set(np.unique(zones)) - {0}
