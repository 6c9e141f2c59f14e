//! Numbers in messages, readable at any magnitude.

use core::fmt;

/// Displays an `f64` as Rust's shortest form within `[1e-4, 1e12)` (and `0`, NaN, ±inf), and in
/// scientific notation outside, so that an error about `1e308` or `5e-324` does not print
/// hundreds of digits.
///
/// ```
/// use lstar_core::Readable;
/// assert_eq!(Readable(0.5).to_string(), "0.5");
/// assert_eq!(Readable(1e308).to_string(), "1e308");
/// assert_eq!(Readable(5e-324).to_string(), "5e-324");
/// assert_eq!(Readable(-2.0).to_string(), "-2");
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Readable(pub f64);

impl fmt::Display for Readable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let magnitude = self.0.abs();
        if magnitude == 0.0 || (1e-4..1e12).contains(&magnitude) || !self.0.is_finite() {
            write!(f, "{}", self.0)
        } else {
            write!(f, "{:e}", self.0)
        }
    }
}
