//! Long calls run on a worker thread without the GIL, while the calling thread watches
//! Python's signal state, so that Ctrl-C raises `KeyboardInterrupt` promptly.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Arc};
use std::time::Duration;

use pyo3::prelude::*;

use crate::errors;

/// How often the caller looks at Python's signal state while a search runs.
const POLL: Duration = Duration::from_millis(50);

/// Runs `work` on a scoped thread with the GIL released. Every [`POLL`] the calling thread
/// runs Python's signal handlers; if one raises (Ctrl-C → `KeyboardInterrupt`), `cancel` is
/// set, which stops the search within a few thousand expansions, and the exception is
/// returned. The caller clears `cancel` before the next call. A panic in `work` becomes `RuntimeError`.
///
/// # Errors
/// The exception of a signal handler, or `RuntimeError` for a panic.
pub fn run<T: Send>(
    py: Python<'_>,
    cancel: &Arc<AtomicBool>,
    work: impl FnOnce() -> T + Send,
) -> PyResult<T> {
    std::thread::scope(|scope| {
        let (done, mut wait) = mpsc::channel::<()>();
        let handle = scope.spawn(move || {
            let out = work();
            // The receiver lives until the join below; a failed send is harmless.
            let _ = done.send(());
            out
        });
        loop {
            // The receiver is not `Sync`, so it moves into the GIL-free closure and back.
            let finished;
            (finished, wait) = py.detach(move || {
                let finished = !matches!(
                    wait.recv_timeout(POLL),
                    Err(mpsc::RecvTimeoutError::Timeout)
                );
                (finished, wait)
            });
            if finished {
                break;
            }
            if let Err(signal) = py.check_signals() {
                cancel.store(true, Ordering::Relaxed);
                py.detach(|| {
                    let _ = handle.join();
                });
                return Err(signal);
            }
        }
        py.detach(|| handle.join())
            .map_err(|payload| errors::panic(payload.as_ref()))
    })
}
