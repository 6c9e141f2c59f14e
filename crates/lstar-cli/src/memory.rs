//! The memory budget of `cost` and `corridor`: `--max-memory`, or by default what this machine
//! (or the container it runs in) has.

use anyhow::{bail, Result};

/// The budget when the machine's memory cannot be read.
const FALLBACK_GIB: f64 = 24.0;

/// The budget in GiB: `flag` when given (checked), else the machine's memory rounded down to a
/// tenth of a GiB.
///
/// # Errors
/// A `--max-memory` that is not a finite size > 0 (NaN would turn the check off).
pub fn budget_gib(flag: Option<f64>) -> Result<f64> {
    match flag {
        Some(gib) if gib.is_finite() && gib > 0.0 => Ok(gib),
        Some(gib) => bail!("--max-memory {gib}: expected a size in GiB > 0"),
        None => Ok(machine_gib().map_or(FALLBACK_GIB, |gib| {
            let tenths = (gib * 10.0).floor() / 10.0;
            if tenths > 0.0 {
                tenths
            } else {
                gib
            }
        })),
    }
}

/// Physical memory (`MemTotal` of `/proc/meminfo`), or the cgroup's limit when lower, in GiB.
fn machine_gib() -> Option<f64> {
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
    fn a_given_budget_is_checked_and_the_default_is_positive() {
        assert_eq!(budget_gib(Some(0.5)).unwrap().to_bits(), 0.5f64.to_bits());
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = budget_gib(Some(bad)).unwrap_err().to_string();
            assert!(e.starts_with("--max-memory") && e.contains("expected a size in GiB > 0"));
        }
        let default = budget_gib(None).unwrap();
        assert!(default.is_finite() && default > 0.0);
        if let Some(machine) = machine_gib() {
            assert!(default <= machine && default > machine - 0.1 - 1e-9);
        }
    }
}
