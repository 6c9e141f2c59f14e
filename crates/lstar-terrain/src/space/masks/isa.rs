//! Which instruction-set copy of the mask loops runs: the one compiled for AVX2 when the
//! processor has it (`is_x86_feature_detected!`, whose answer the standard library caches),
//! else the baseline one (SSE2 on x86-64, the only copy on other targets). Tests can ask for the
//! baseline on their thread and see which copies ran.

#[cfg(test)]
use std::cell::Cell;

#[cfg(test)]
thread_local! {
    /// Set by a test to run the baseline copies on this thread.
    pub(super) static FORCE_BASELINE: Cell<bool> = const { Cell::new(false) };
    /// How many times a copy ran on this thread: (baseline, AVX2).
    pub(super) static RUNS: Cell<(u32, u32)> = const { Cell::new((0, 0)) };
}

/// Whether the AVX2 copies may run.
#[cfg(target_arch = "x86_64")]
pub(super) fn avx2() -> bool {
    #[cfg(test)]
    if FORCE_BASELINE.get() {
        return false;
    }
    is_x86_feature_detected!("avx2")
}

/// Counts a run of a baseline copy (tests only).
#[allow(clippy::missing_const_for_fn)] // not const with the test bookkeeping
pub(super) fn note_baseline() {
    #[cfg(test)]
    RUNS.set((RUNS.get().0 + 1, RUNS.get().1));
}

/// Counts a run of an AVX2 copy (tests only).
#[cfg(target_arch = "x86_64")]
#[allow(clippy::missing_const_for_fn)]
pub(super) fn note_avx2() {
    #[cfg(test)]
    RUNS.set((RUNS.get().0, RUNS.get().1 + 1));
}
