"""Arrays from rasterio and from lstar.read give the same rasters and the same routes."""

import numpy as np
import pytest

import lstar

import rasterio


@pytest.mark.parametrize(
    "name,pairs",
    [
        ("aletsch_200m.tif", [((10, 10), (340, 290)), ((200, 5), (30, 250))]),
        ("topotoolbox_bigtujunga_30m.tif", [((20, 30), (1100, 600)), ((600, 300), (5, 600))]),
        ("lidar_dem_1m.tif", [((1, 1), (399, 399))]),
    ],
)
def test_same_as_lstar_read(data, name, pairs):
    path = data / "dem" / name
    ours = lstar.read(path)
    with rasterio.open(path) as src:
        band = src.read(1, masked=True)  # nodata masked
        transform = src.transform
        assert ours.transform == pytest.approx(transform.to_gdal(), rel=0, abs=1e-6)
        assert ours.crs == src.crs.to_epsg()
        geographic = src.crs.is_geographic
    # The same cells: equal values, NaN exactly where rasterio masks nodata.
    np.testing.assert_array_equal(np.isnan(ours.array), np.ma.getmaskarray(band))
    np.testing.assert_array_equal(ours.array, np.ma.filled(band.astype(np.float32), np.nan))
    for start, goal in pairs:
        a = lstar.plan(ours, start, goal, max_slope=0.6)
        # A masked array (any dtype) and an Affine transform, as rasterio gives them.
        b = lstar.plan(band, start, goal, transform=transform, geographic=geographic, max_slope=0.6)
        assert a.found and b.found
        assert a.cost == b.cost
        np.testing.assert_array_equal(a.cells, b.cells)
        np.testing.assert_allclose(a.xy, b.xy, rtol=0, atol=1e-6)
