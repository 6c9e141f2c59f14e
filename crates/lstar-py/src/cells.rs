//! A numpy array's buffer as the cells of a [`Raster`], shared instead of copied.

use std::sync::Arc;

use numpy::{PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;

/// A C-contiguous float32 array kept alive for as long as a raster uses its buffer.
pub struct NumpyCells {
    /// Holds a reference, so numpy neither frees nor resizes the buffer.
    _array: Py<PyArray2<f32>>,
    ptr: *const f32,
    len: usize,
}

// SAFETY: the buffer is only read, never through Python objects: `ptr` points into memory that
// `_array` owns and keeps allocated (numpy refuses to resize an array that has other
// references). Reading it from several threads is sound as long as nobody writes to it during a
// call, which the Python docs ask of the caller, as every numpy extension that releases the GIL
// does.
unsafe impl Send for NumpyCells {}
// SAFETY: as for `Send`: shared access is read-only.
unsafe impl Sync for NumpyCells {}

impl AsRef<[f32]> for NumpyCells {
    fn as_ref(&self) -> &[f32] {
        // SAFETY: `ptr`/`len` describe the contiguous buffer of `_array`, alive (see above).
        unsafe { std::slice::from_raw_parts(self.ptr, self.len) }
    }
}

impl NumpyCells {
    /// Shares `array`'s buffer, which must be C-contiguous (the Python side converts anything
    /// else once with `numpy.ascontiguousarray`).
    ///
    /// # Errors
    /// `ValueError` if the array is not C-contiguous.
    pub fn share(array: &Bound<'_, PyArray2<f32>>) -> PyResult<Arc<Self>> {
        if !array.is_c_contiguous() {
            return Err(pyo3::exceptions::PyValueError::new_err(
                "dem: expected a C-contiguous array (numpy.ascontiguousarray makes one)",
            ));
        }
        Ok(Arc::new(Self {
            _array: array.clone().unbind(),
            ptr: array.data().cast_const(),
            len: array.len(),
        }))
    }
}
