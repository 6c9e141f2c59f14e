//! Memory for per-node arrays: huge pages on Linux (with the `huge-pages` feature), pages mapped
//! ahead of a full write ([`prefault`]), prefetching.
//!
//! A search over a large map touches its per-node arrays (the node slots, the heap positions, and
//! a terrain's heights and move masks) along a frontier that crosses many rows: with 4 KiB pages,
//! each expansion lands on pages of its own, and the TLB misses cost more than the search's
//! instructions (BENCHMARKS.md, "Terrain hot loop"). Transparent huge pages (2 MiB) remove most of
//! those misses. Kernels configured with `transparent_hugepage=madvise` (a common default) give
//! them only to memory marked with `madvise(MADV_HUGEPAGE)`, which is what
//! [`advise_huge_pages`] does with the `huge-pages` feature; it is a no-op without it, elsewhere, and the pages are ordinary ones if the
//! kernel has no huge page to give.

use alloc::vec::Vec;

/// Arrays smaller than this are left alone: they fit a few huge pages' worth of TLB entries
/// anyway.
#[cfg(all(feature = "huge-pages", target_os = "linux"))]
const MIN_BYTES: usize = 4 << 20;

/// Asks the kernel to back the spare and used capacity of `buf` with transparent huge pages.
///
/// Call it on a freshly reserved, still untouched buffer (before filling it), so that the pages
/// are huge as they are first touched; pages already touched are only merged later, if at all, by
/// the kernel's background scanner. Buffers under 4 MiB are ignored. Only an advice: it never
/// fails and changes no value.
///
/// # Example
/// ```
/// let mut heights: Vec<f32> = Vec::with_capacity(1 << 22);
/// lstar_core::mem::advise_huge_pages(&heights);
/// heights.resize(1 << 22, 0.0); // first touch: huge pages where the kernel has them
/// assert_eq!(heights.len(), 1 << 22);
/// ```
pub fn advise_huge_pages<T>(buf: &Vec<T>) {
    // The result is ignored on purpose: a kernel without THP answers EINVAL and nothing
    // changes.
    #[cfg(all(feature = "huge-pages", target_os = "linux"))]
    advise(buf, MIN_BYTES, libc::MADV_HUGEPAGE);
    #[cfg(not(all(feature = "huge-pages", target_os = "linux")))]
    let _ = buf;
}

/// `madvise(advice)` over the whole pages of `buf`'s capacity, if it spans `min_bytes` or more.
/// For advice that changes no byte of the range (`MADV_HUGEPAGE`, `MADV_POPULATE_WRITE`); the
/// result is ignored, as an advice may be unknown to the kernel.
#[cfg(all(any(feature = "huge-pages", feature = "prefault"), target_os = "linux"))]
fn advise<T>(buf: &Vec<T>, min_bytes: usize, advice: libc::c_int) {
    const PAGE: usize = 4096;
    let bytes = buf.capacity().saturating_mul(core::mem::size_of::<T>());
    let start = buf.as_ptr() as usize;
    let first = start.next_multiple_of(PAGE);
    let end = (start + bytes) & !(PAGE - 1);
    if bytes >= min_bytes && end > first {
        // SAFETY: `[first, end)` lies inside the allocation of `buf` (page-rounded inwards),
        // which stays mapped for the call; the callers' advice changes neither the contents nor
        // the validity of the memory (a populated page of a private anonymous mapping reads as
        // it would have been faulted in: zero, or what was written).
        unsafe {
            libc::madvise(first as *mut libc::c_void, end - first, advice);
        }
    }
}

/// Arrays smaller than this are not prefaulted: their few faults cost nothing worth a call.
#[cfg(all(feature = "prefault", target_os = "linux"))]
const MIN_PREFAULT_BYTES: usize = 1 << 20;

/// Asks the kernel to map the whole capacity of `buf` now (`madvise(MADV_POPULATE_WRITE)`,
/// Linux 5.14 or later, with the `prefault` feature, on by default), for a buffer that is about
/// to be written from end to end.
///
/// Writing a fresh allocation faults in each 4 KiB page separately, and on a virtual machine
/// each fault is an exception costing microseconds; populating the range in one call does the
/// same work (pages allocated and zeroed) without them, about 40 % less time for a 134 MB array
/// here (BENCHMARKS.md, "Cost surfaces: pages mapped in one call"). Only for buffers written
/// entirely right away: for one a search touches sparsely it would map pages never used.
/// Buffers under 1 MiB are ignored. Only an advice: it never fails (an older kernel answers
/// EINVAL and the pages fault in as before) and changes no value.
///
/// # Example
/// ```
/// let mut costs: Vec<f64> = Vec::with_capacity(1 << 20);
/// lstar_core::mem::prefault(&costs);
/// costs.resize(1 << 20, f64::INFINITY); // no page faults left to take
/// assert_eq!(costs.len(), 1 << 20);
/// ```
pub fn prefault<T>(buf: &Vec<T>) {
    #[cfg(all(feature = "prefault", target_os = "linux"))]
    advise(buf, MIN_PREFAULT_BYTES, libc::MADV_POPULATE_WRITE);
    #[cfg(not(all(feature = "prefault", target_os = "linux")))]
    let _ = buf;
}

/// `len` copies of `value` in a fresh allocation, its pages mapped in one call first
/// ([`prefault`]): `vec![value; len]` for arrays that are written whole.
///
/// # Example
/// ```
/// let g = lstar_core::mem::filled(3, f64::INFINITY);
/// assert_eq!(g, vec![f64::INFINITY; 3]);
/// ```
pub fn filled<T: Clone>(len: usize, value: T) -> Vec<T> {
    let mut v = Vec::with_capacity(len);
    prefault(&v);
    v.resize(len, value);
    v
}

/// Grows `v` to `len` elements of `value` (never shrinks), advising huge pages for a new
/// allocation and mapping its pages before it is first written (every slot is written here).
pub(crate) fn grow_to<T: Clone>(v: &mut Vec<T>, len: usize, value: T) {
    if v.len() >= len {
        return;
    }
    if v.capacity() < len {
        let mut fresh = Vec::with_capacity(len);
        advise_huge_pages(&fresh);
        prefault(&fresh);
        fresh.extend_from_slice(v);
        *v = fresh;
    }
    v.resize(len, value);
}

/// Hints the processor to fetch the cache line holding `data[index]` into all cache levels, so
/// that a later read does not wait for memory. `index` may lie beyond `data` (a neighbour off the
/// map's edge, say): the address is computed with wrapping arithmetic and never read, so the
/// hint is then merely wasted. No bounds test, since the searches issue about a dozen of these
/// per expansion (BENCHMARKS.md, "Close to the machine"). Does nothing on targets other than
/// x86-64 (where no prefetch instruction is used). Never changes a value.
///
/// The searches call it on the next node to be expanded, one expansion ahead (see
/// [`Space::prefetch_successors`](crate::Space::prefetch_successors)).
///
/// # Example
/// ```
/// let heights = vec![0.0f32; 1000];
/// lstar_core::mem::prefetch(&heights, 640);
/// lstar_core::mem::prefetch(&heights, 5000); // out of range: a wasted hint, nothing else
/// lstar_core::mem::prefetch(&heights, usize::MAX); // the address wraps: the same
/// ```
#[inline(always)]
#[allow(clippy::inline_always)] // one instruction, in the innermost loops
pub fn prefetch<T>(data: &[T], index: usize) {
    #[cfg(target_arch = "x86_64")]
    {
        // `wrapping_add` makes any index a valid pointer computation; the pointer is only
        // handed to the prefetch instruction, which never faults and reads nothing the
        // program sees.
        let at = data.as_ptr().wrapping_add(index).cast::<i8>();
        // SAFETY: a prefetch has no architectural effect and never faults, whatever the
        // address (Intel SDM, PREFETCHh), so no bound on `at` is needed. (`_mm_prefetch` is a
        // safe function on recent compilers, hence the allowance.)
        #[allow(unused_unsafe)]
        unsafe {
            use core::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
            _mm_prefetch::<_MM_HINT_T0>(at);
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (data, index);
}
