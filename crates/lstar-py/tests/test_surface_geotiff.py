"""The GeoTIFFs `lstar cost` and Surface.to_geotiff write read back in rasterio as the same
cells, type, nodata, CRS and transform as the surface lstar.cost_surface computes in memory."""

import os

import numpy as np
import pytest

import lstar

try:
    import rasterio
except ImportError:  # pragma: no cover - depends on the environment
    rasterio = None

# Wider than 1024^2 cells in total, so the writer tiles; neither side a multiple of 256, so the
# last tiles of each row and column are padded.
W, H = 1100, 1030
SOURCES = [(40, 50), (900, 700), (500, 1000)]
EPSG = 32611
ORIGIN = (500_000.0, 4_100_000.0)
CELL = 10.0


@pytest.fixture(scope="module")
def rio():
    if rasterio is None:
        if os.environ.get("CI") == "true":
            pytest.fail("rasterio is not installed (required when CI=true)")
        pytest.skip("rasterio is not installed")
    return rasterio


@pytest.fixture(scope="module")
def dem_file(rio, tmp_path_factory):
    """A smooth generated DEM with nodata holes, written by rasterio (EPSG:32611, 10 m)."""
    rows, cols = np.mgrid[0:H, 0:W].astype(np.float64)
    z = 300.0 * np.sin(cols / 90.0) * np.cos(rows / 70.0) + 0.2 * cols
    z[(cols % 97 < 6) & (rows % 53 < 20)] = -9999.0  # holes (nodata)
    path = tmp_path_factory.mktemp("dem") / "dem.tif"
    profile = {
        "driver": "GTiff", "width": W, "height": H, "count": 1, "dtype": "float32",
        "crs": f"EPSG:{EPSG}", "nodata": -9999.0,
        "transform": rio.Affine(CELL, 0.0, ORIGIN[0], 0.0, -CELL, ORIGIN[1]),
    }
    with rio.open(path, "w", **profile) as dst:
        dst.write(z.astype(np.float32), 1)
    return path


@pytest.fixture(scope="module")
def surface(dem_file):
    return lstar.cost_surface(lstar.read(dem_file), SOURCES)


def read_band(rio, path):
    """The band as stored (nodata not masked), with its profile."""
    with rio.open(path) as src:
        assert src.count == 1
        return src.read(1), src.profile, src.crs, src.transform


def check_georeferencing(rio, path, dem_file):
    _, profile, crs, transform = read_band(rio, path)
    with rio.open(dem_file) as dem:
        assert crs == dem.crs and crs.to_epsg() == EPSG
        assert transform == dem.transform
        assert (profile["width"], profile["height"]) == (W, H)
    return profile


@pytest.mark.parametrize("cost_type,dtype", [("f64", np.float64), ("f32", np.float32)])
def test_cli_products_read_back_identically(rio, cli, dem_file, surface, tmp_path, cost_type, dtype):
    cost, back, alloc = (tmp_path / n for n in ("cost.tif", "back.tif", "alloc.tif"))
    flags = [a for c, r in SOURCES for a in ("--from", f"{c},{r}")]
    proc = cli("cost", dem_file, *flags, "--out", cost, "--backlinks", back, "--allocation", alloc,
               "--cost-type", cost_type, "--quiet", check_json=False)
    assert proc.returncode == 0, proc.stderr

    values, profile, *_ = read_band(rio, cost)
    assert check_georeferencing(rio, cost, dem_file) == profile
    assert profile["dtype"] == np.dtype(dtype).name and profile["nodata"] == -1.0
    assert profile["compress"].lower() == "deflate" and profile["tiled"]
    reached = np.isfinite(surface.cost)
    assert reached.sum() > W * H // 2 and (~reached).sum() > 0
    np.testing.assert_array_equal(values == -1.0, ~reached)
    np.testing.assert_array_equal(values[reached], surface.cost[reached].astype(dtype))

    codes, profile, *_ = read_band(rio, back)
    check_georeferencing(rio, back, dem_file)
    assert profile["dtype"] == "uint8" and profile["nodata"] == 255
    np.testing.assert_array_equal(codes, surface.backlinks)

    numbers, profile, *_ = read_band(rio, alloc)
    check_georeferencing(rio, alloc, dem_file)
    assert profile["dtype"] == "uint32" and profile["nodata"] == 0
    np.testing.assert_array_equal(numbers, surface.allocation)
    assert set(np.unique(numbers)) == {0, 1, 2, 3}


def test_to_geotiff_reads_back_identically(rio, dem_file, surface, tmp_path):
    out = tmp_path / "surface.tif"
    surface.to_geotiff(out)
    values, profile, *_ = read_band(rio, out)
    check_georeferencing(rio, out, dem_file)
    assert profile["dtype"] == "float64" and profile["nodata"] == -1.0
    expected = np.where(np.isfinite(surface.cost), surface.cost, -1.0)
    np.testing.assert_array_equal(values, expected)


def test_to_geotiff_says_which_way_the_costs_run(rio, dem_file, surface, tmp_path):
    toward = lstar.cost_surface(lstar.read(dem_file), SOURCES, toward=True)
    for surf, travel in [(surface, "from_source"), (toward, "to_source")]:
        out = tmp_path / f"{travel}.tif"
        surf.to_geotiff(out)
        with rio.open(out) as src:
            assert src.tags()["LSTAR_TRAVEL"] == travel
            assert src.tags()["LSTAR_COST_UNIT"] == surf.unit == "cost"


def test_to_geotiff_names_the_unit_of_the_costs(rio, dem_file, tmp_path):
    timed = lstar.cost_surface(lstar.read(dem_file), SOURCES[:1], cost="tobler", max_cost=600.0)
    assert timed.unit == "s"
    out = tmp_path / "tobler.tif"
    timed.to_geotiff(out)
    with rio.open(out) as src:
        assert src.tags()["LSTAR_COST_UNIT"] == "s"
        assert src.tags()["LSTAR_TRAVEL"] == "from_source"


def test_corridor_geotiff_reads_back_identically(rio, dem_file, tmp_path):
    corridor = lstar.corridor(lstar.read(dem_file), SOURCES[0], SOURCES[1], cost="tobler")
    out = tmp_path / "corridor.tif"
    corridor.to_geotiff(out)
    values, profile, *_ = read_band(rio, out)
    check_georeferencing(rio, out, dem_file)
    assert profile["dtype"] == "float64" and profile["nodata"] == -1.0
    expected = np.where(np.isfinite(corridor.excess), corridor.excess, -1.0)
    np.testing.assert_array_equal(values, expected)
    with rio.open(out) as src:
        assert src.tags()["LSTAR_PRODUCT"] == "corridor"
        assert src.tags()["LSTAR_COST_UNIT"] == corridor.unit == "s"
