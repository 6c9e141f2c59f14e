//! Memory budgets: what this machine (or the container it runs in) has, and whether a raster
//! at so many bytes per cell fits a budget, so that a run too large is refused before it
//! allocates rather than aborted by the allocator.
//!
//! ```
//! use lstar_io::memory::{default_budget_gib, shortfall};
//!
//! assert!(default_budget_gib() > 0.0);
//! // 1000² cells at 20 bytes each need 19.1 MiB: more than 0.01 GiB, less than 1 GiB.
//! let short = shortfall(1_000_000, 20.0, 0.01).unwrap();
//! assert_eq!(short.need_text(), "19.1 MiB");
//! assert_eq!(short.side, 732); // √(0.01 GiB / 20 B)
//! assert!(shortfall(1_000_000, 20.0, 1.0).is_none());
//! ```

/// The budget when the machine's memory cannot be read.
const FALLBACK_GIB: f64 = 24.0;

/// The default budget in GiB: the machine's memory ([`machine_gib`]) rounded down to a tenth
/// of a GiB, or 24 where it cannot be read.
#[must_use]
pub fn default_budget_gib() -> f64 {
    machine_gib().map_or(FALLBACK_GIB, |gib| {
        let tenths = (gib * 10.0).floor() / 10.0;
        if tenths > 0.0 {
            tenths
        } else {
            gib
        }
    })
}

/// Physical memory (`MemTotal` of `/proc/meminfo`), or the cgroup's limit when lower, in GiB;
/// `None` where neither can be read.
#[must_use]
pub fn machine_gib() -> Option<f64> {
    let meminfo = std::fs::read_to_string("/proc/meminfo").ok()?;
    let total = mem_total_bytes(&meminfo)?;
    let limit = std::fs::read_to_string("/sys/fs/cgroup/memory.max")
        .ok()
        .and_then(|text| text.trim().parse::<u64>().ok());
    let bytes = limit.map_or(total, |l| l.min(total));
    #[allow(clippy::cast_precision_loss)] // far below 2^53 bytes
    let gib = bytes as f64 / f64::from(1u32 << 30);
    (gib > 0.0).then_some(gib)
}

/// The `MemTotal: N kB` line of `/proc/meminfo`, in bytes.
fn mem_total_bytes(meminfo: &str) -> Option<u64> {
    let line = meminfo.lines().find(|l| l.starts_with("MemTotal:"))?;
    let mut words = line.split_whitespace().skip(1);
    let kib: u64 = words.next()?.parse().ok()?;
    (words.next() == Some("kB")).then(|| kib.saturating_mul(1024))
}

/// What a run beyond its budget would need.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shortfall {
    /// The bytes the run needs.
    pub need: f64,
    /// The side of the largest square raster that fits the budget, in cells.
    pub side: u64,
}

impl Shortfall {
    /// [`Shortfall::need`] as KiB, MiB or GiB, whichever shows it with a leading digit.
    #[must_use]
    pub fn need_text(&self) -> String {
        let mut size = self.need / 1024.0;
        for unit in ["KiB", "MiB"] {
            if size < 1024.0 {
                return format!("{size:.1} {unit}");
            }
            size /= 1024.0;
        }
        format!("{size:.1} GiB")
    }
}

/// `None` if `cells` cells at `per_cell` bytes each fit `budget_gib` GiB, else what they need.
#[must_use]
pub fn shortfall(cells: usize, per_cell: f64, budget_gib: f64) -> Option<Shortfall> {
    let budget = budget_gib * f64::from(1u32 << 30);
    #[allow(clippy::cast_precision_loss)]
    let need = cells as f64 * per_cell;
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let side = (budget / per_cell).sqrt() as u64;
    // NaN fails the test; budgets are checked to be finite and > 0 by their callers.
    (need > budget).then_some(Shortfall { need, side })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mem_total_is_read_in_bytes() {
        let text = "MemTotal:       24584892 kB\nMemFree:        1 kB\n";
        assert_eq!(mem_total_bytes(text), Some(24_584_892 * 1024));
        assert_eq!(mem_total_bytes("MemFree: 1 kB\n"), None);
        assert_eq!(mem_total_bytes("MemTotal: 12 MB\n"), None);
        assert_eq!(mem_total_bytes("MemTotal: lots kB\n"), None);
    }

    #[test]
    fn the_default_is_the_machines_memory_in_tenths() {
        let default = default_budget_gib();
        assert!(default.is_finite() && default > 0.0);
        match machine_gib() {
            Some(machine) => assert!(default <= machine && default > machine - 0.1 - 1e-9),
            None => assert!((default - FALLBACK_GIB).abs() < 1e-12),
        }
    }

    #[test]
    fn sizes_are_told_in_the_unit_that_fits() {
        let text = |need| Shortfall { need, side: 0 }.need_text();
        assert_eq!(text(5000.0), "4.9 KiB");
        assert_eq!(text(3.0 * 1024.0 * 1024.0), "3.0 MiB");
        assert_eq!(text(1.5 * f64::from(1u32 << 30)), "1.5 GiB");
    }
}
