"""A C-contiguous float32 array is used in place; anything else is converted once."""

import tracemalloc

import numpy as np

import lstar


def terrain_pointer(terrain: lstar.Terrain) -> int:
    return terrain._terrain.data_ptr


def make_dem(dtype=np.float32):
    rng = np.random.default_rng(5)
    return (rng.random((600, 700)) * 3).astype(dtype)


def test_float32_array_is_shared():
    dem = make_dem()
    terrain = lstar.Terrain(dem, cell_size=10.0)
    assert terrain_pointer(terrain) == dem.ctypes.data
    assert terrain.raster.array is dem


def test_read_raster_is_shared(jacksboro):
    dem = lstar.read(jacksboro)
    assert dem.array.dtype == np.float32 and dem.array.flags.c_contiguous
    assert terrain_pointer(lstar.Terrain(dem)) == dem.array.ctypes.data


def test_other_dtypes_and_layouts_are_converted():
    dem = make_dem()
    for other in (dem.astype(np.float64), np.asfortranarray(dem), dem[:, ::2], dem.astype(np.int16)):
        terrain = lstar.Terrain(other, cell_size=10.0)
        shared = terrain.raster.array
        assert terrain_pointer(terrain) == shared.ctypes.data != other.ctypes.data
        np.testing.assert_array_equal(shared, np.asarray(other, dtype=np.float32))


def peak_bytes(dem) -> int:
    tracemalloc.start()
    try:
        lstar.plan(dem, (0, 0), (699, 599), cell_size=10.0, max_slope=None)
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def test_no_copy_seen_by_tracemalloc():
    dem = make_dem()
    cells_bytes = dem.size * 4
    # numpy's allocations are traced: the float64 input is copied into a float32 array once...
    assert peak_bytes(dem.astype(np.float64)) >= cells_bytes
    # ...and a float32 input allocates nothing of its size.
    assert peak_bytes(dem) < cells_bytes // 10
