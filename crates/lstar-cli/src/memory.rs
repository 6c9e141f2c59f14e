//! The memory budget of `cost` and `corridor`: `--max-memory`, or by default what this machine
//! (or the container it runs in) has ([`lstar_io::memory::default_budget_gib`]).

use anyhow::{bail, Result};

/// The budget in GiB: `flag` when given (checked), else the machine's memory rounded down to a
/// tenth of a GiB.
///
/// # Errors
/// A `--max-memory` that is not a finite size > 0 (NaN would turn the check off).
pub fn budget_gib(flag: Option<f64>) -> Result<f64> {
    match flag {
        Some(gib) if gib.is_finite() && gib > 0.0 => Ok(gib),
        Some(gib) => bail!("--max-memory {gib}: expected a size in GiB > 0"),
        None => Ok(lstar_io::memory::default_budget_gib()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_given_budget_is_checked() {
        assert_eq!(budget_gib(Some(0.5)).unwrap().to_bits(), 0.5f64.to_bits());
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = budget_gib(Some(bad)).unwrap_err().to_string();
            assert!(e.starts_with("--max-memory") && e.contains("expected a size in GiB > 0"));
        }
        let default = budget_gib(None).unwrap();
        assert_eq!(
            default.to_bits(),
            lstar_io::memory::default_budget_gib().to_bits()
        );
    }
}
